#!/usr/bin/python3
"""A bag whose recorder was killed (SIGKILL, as a power cut or a graph killed whole leaves it) is
still read by scripts/analyze, through a repaired copy, and the file itself is left untouched.

The test runs rosbag's own recorder (`rosrun rosbag record`, as launch/record.launch does) with small
chunks, publishes a fish swimming straight at a known speed, SIGKILLs the recorder, and checks:
the recorder left NAME.bag.active that rosbag refuses (unindexed); `analyze --bag` on it measures the
speed that was published and recovers more messages than `rosbag reindex` would (which drops the
chunk left open); the file's bytes and its folder are unchanged; `analyze --repair` writes a closed
copy rosbag opens; `--bag NAME.bag` names the .active file left beside it; fit_model (the C++
reader) names the command that repairs it.
"""
import csv
import hashlib
import math
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "analyze")
TOPICS = ["/fish/odom", "/fish/joint_states", "/fish/target"]
SPEED = 0.2      # m/s along +x, toward a target far ahead
RATE = 100.0     # Hz of odometry and joint states
SECONDS = 3.0
CHUNK_KB = 64    # several closed chunks and one left open (rosbag record's default is 768 KB)


def run(*args):
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    p = subprocess.run(["/usr/bin/python3", SCRIPT] + list(args), capture_output=True, text=True,
                       timeout=120, env=env)
    return p.returncode, p.stdout + p.stderr


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def count(bag_path, topic):
    with rosbag.Bag(bag_path) as b:
        return b.get_message_count(topic_filters=[topic])


def reindexed_by_rosbag(path, tmp):
    """What `rosbag reindex` recovers from a copy of `path` (its own algorithm, through its API)."""
    copy = os.path.join(tmp, "rosbag_reindex.bag")
    shutil.copyfile(path, copy)
    with rosbag.Bag(copy, "a", allow_unindexed=True) as b:
        try:
            for _ in b.reindex():
                pass
        except Exception:  # as rosbag reindex does
            pass
    return count(copy, "/fish/odom")


class CrashedBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("crashed_bag_test")
        cls.tmp = tempfile.mkdtemp(prefix="asc_fish_crashed_bag_")
        cls.bag_dir = os.path.join(cls.tmp, "bags")
        os.makedirs(cls.bag_dir)
        cls.bag = os.path.join(cls.bag_dir, "episode.bag")
        env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
        # rosrun execs the recorder: this pid is rosbag's record process itself.
        cls.recorder = subprocess.Popen(["rosrun", "rosbag", "record", "-O", cls.bag,
                                         "--chunksize=%d" % CHUNK_KB] + TOPICS,
                                        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        cls.published = cls.publish()
        time.sleep(1.0)  # the recorder's queue written out: what is lost is what the kill cuts short
        os.kill(cls.recorder.pid, signal.SIGKILL)
        cls.recorder.wait(timeout=10)

    @classmethod
    def publish(cls):
        target = rospy.Publisher("/fish/target", PointStamped, queue_size=1, latch=True)
        odom = rospy.Publisher("/fish/odom", Odometry, queue_size=1000)
        joints = rospy.Publisher("/fish/joint_states", JointState, queue_size=1000)
        deadline = time.time() + 30
        while time.time() < deadline and not all(p.get_num_connections() for p in (target, odom, joints)):
            time.sleep(0.05)
        assert all(p.get_num_connections() for p in (target, odom, joints)), "the recorder never subscribed"
        time.sleep(0.5)  # subscriptions complete on both ends
        t0 = rospy.Time.now()
        g = PointStamped()
        g.header.stamp, g.header.frame_id = t0, "world"
        g.point.x = 10.0
        target.publish(g)
        n = 0
        rate = rospy.Rate(RATE)
        while n < int(SECONDS * RATE):
            stamp = rospy.Time.now()
            o = Odometry()
            o.header.stamp, o.header.frame_id = stamp, "world"
            o.pose.pose.position.x = SPEED * (stamp - t0).to_sec()
            o.pose.pose.orientation.w = 1.0
            odom.publish(o)
            j = JointState()
            j.header.stamp = stamp
            j.name = ["joint1", "joint2", "joint3", "joint4"]
            j.position, j.velocity, j.effort = [0.1] * 4, [0.2] * 4, [0.3] * 4
            joints.publish(j)
            n += 1
            rate.sleep()
        return n

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def active(self):
        return self.bag + ".active"

    def test_the_recorder_left_an_unindexed_bag(self):
        # The fixture is what a killed recorder leaves: no NAME.bag, and rosbag refuses NAME.bag.active.
        self.assertFalse(os.path.exists(self.bag))
        self.assertTrue(os.path.isfile(self.active()))
        with self.assertRaises(rosbag.ROSBagUnindexedException):
            rosbag.Bag(self.active())

    def test_analyze_reads_it_and_leaves_it_untouched(self):
        before, listing = sha256(self.active()), sorted(os.listdir(self.bag_dir))
        out = os.path.join(self.tmp, "out_analyze")
        os.makedirs(out)
        rc, text = run("--bag", self.active(), "--out", out)
        self.assertEqual(rc, 0, text)
        self.assertIn("not closed by its recorder", text)
        with open(os.path.join(out, "metrics.csv"), newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["source"] == "bag"]
        self.assertEqual(len(rows), 1, rows)
        # x = SPEED * (stamp - t0) toward a target straight ahead: progress / duration is SPEED.
        self.assertTrue(math.isclose(float(rows[0]["speed_mps"]), SPEED, rel_tol=1e-6), rows[0])
        self.assertEqual(sha256(self.active()), before, "analyze changed the user's bag")
        self.assertEqual(sorted(os.listdir(self.bag_dir)), listing, "analyze wrote next to the bag")

    def test_repair_keeps_the_chunk_left_open(self):
        repaired = os.path.join(self.tmp, "repaired.bag")
        rc, text = run("--repair", self.active(), repaired)
        self.assertEqual(rc, 0, text)
        got = count(repaired, "/fish/odom")
        by_rosbag = reindexed_by_rosbag(self.active(), self.tmp)
        print("odometry published %d, repaired %d, rosbag reindex %d" % (self.published, got, by_rosbag))
        # rosbag reindex drops the open chunk; the repair keeps every complete record of it. What a
        # SIGKILL may lose is the recorder's unflushed write buffer (a few KB), not a chunk.
        self.assertGreater(got, by_rosbag)
        self.assertGreaterEqual(got, self.published - CHUNK_KB * 1024 // 700)
        self.assertLessEqual(got, self.published)
        self.assertEqual(count(repaired, "/fish/target"), 1)
        with rosbag.Bag(repaired) as b:
            stamps = [m.header.stamp.to_sec() for _, m, _ in b.read_messages(topics=["/fish/odom"])]
        self.assertEqual(stamps, sorted(stamps))

    def test_repair_never_overwrites_the_bag(self):
        rc, text = run("--repair", self.active(), self.active())
        self.assertEqual(rc, 2, text)
        self.assertIn("must not be BAG", text)

    def test_the_closed_name_points_to_the_active_file(self):
        rc, text = run("--bag", self.bag, "--out", self.tmp)
        self.assertEqual(rc, 2, text)
        self.assertIn(self.active(), text)

    def test_fit_model_says_how_to_repair_it(self):
        # The C++ bag reader (fit_model) refuses it, naming the command that writes a closed copy.
        p = subprocess.run([find_node("fit_model"), self.active()], capture_output=True, text=True, timeout=120)
        self.assertNotEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("not closed by its recorder", p.stderr)
        self.assertIn("analyze --repair " + self.active(), p.stderr)

    def test_a_file_that_is_not_a_bag_is_refused(self):
        junk = os.path.join(self.tmp, "junk.bag.active")
        with open(junk, "wb") as f:
            f.write(b"not a bag at all\n" * 10)
        rc, text = run("--bag", junk, "--out", self.tmp)
        self.assertEqual(rc, 2, text)
        self.assertIn("junk.bag.active", text)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "crashed_bag", CrashedBag)
