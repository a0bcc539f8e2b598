#!/usr/bin/python3
"""Metrics recomputed from a bag equal the trainer's own.

Whole task-1 episodes run through the lockstep graph (graph_episode.launch); this test records
/fish/odom, /fish/joint_states, /fish/energy and /fish/target into a bag with the rosbag API, runs
scripts/analyze --bag on it, and compares the metrics with evaluate_gait: the core Rollout of the
same episode in process (what AscTrainer::evaluate computes), with the same CPG parameters and the
same compensator policy (the node's untrained SAC, saved by the node and loaded by evaluate_gait).
With that policy the hand gait drifts and misses the target (crosses its finish line 0.19 m wide);
a tail offset of 0.01 rad straightens it enough to reach it. Both episodes are checked: the bag
runs on past the end, and the analysis must end each episode where the core does."""
import csv
import importlib.machinery
import importlib.util
import json
import math
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostest
from asc_fish.msg import FishEnergy, JointCommand
from asc_fish.srv import FilePath, ResetSim, SetCpgParams
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
ANALYZE = os.path.join(ROOT, "scripts", "analyze")
TASK = os.path.join(ROOT, "config", "task1.yaml")
# config/cpg_hand_gait.yaml, in the order of SetCpgParams.srv; REACHING adds a tail offset.
HAND = {"amplitude": [0.2, 0.3, 0.4, 0.5], "frequency": [1.1] * 4,
        "phase": [-1.5707963267948966, 0.8, 0.8, 0.8], "offset": [0.0] * 4}
REACHING = dict(HAND, offset=[0.0, 0.0, 0.0, 0.01])
TARGET = (4.0, 0.0)  # config/task1.yaml
REACH = 0.1
TIME_LIMIT = 40.0
TAIL = 0.2  # s recorded past the end of the episode: analyze must find the end itself
KEYS = ("speed_mps", "energy_j", "energy_per_m", "deviation_pct")
# Positions and energies cross the graph and the bag as the same float64s (measured: equal to the
# last bit). The duration differs: the bag's comes from stamps (whole nanoseconds, here exact
# multiples of 20 ms) and the core's is its state.time, a running sum of 0.02 s steps that is
# ~7e-13 s off after 1100 ticks, so the speed differs by ~3e-14 relative. 1e-9 bounds the stamps'
# own rounding (0.5 ns / 20 s) with room to spare and still refuses any tick of difference (1e-3).
RTOL = 1e-9



class Recorder:
    """The messages of one episode (stamped from its first state on), for the bag."""

    def __init__(self):
        self.lock = threading.Condition()
        self.msgs = []  # (topic, msg)
        self.target = None
        self.nonzero_compensation = False
        self.start = None  # the episode's first stamp; earlier messages are dropped
        self.end = None  # stamp of the first odometry where the core's Task ends the episode
        self.latest = {}
        self.keep = False
        subs = [("/fish/odom", Odometry), ("/fish/joint_states", JointState), ("/fish/energy", FishEnergy)]
        self.subs = [rospy.Subscriber(t, c, self.on_msg, callback_args=t, queue_size=100000, tcp_nodelay=True)
                     for t, c in subs]
        self.subs.append(rospy.Subscriber("/fish/target", PointStamped, self.on_target))
        self.subs.append(rospy.Subscriber("/fish/compensation", JointCommand, self.on_comp))

    def prepare(self):
        """Before the reset: from now on everything is kept, as the sim publishes the episode's first
        state before the reset service answers with its stamp."""
        with self.lock:
            self.msgs, self.latest, self.end, self.start, self.keep = [], {}, None, None, True

    def begin(self, stamp):
        """The reset answered: keep the episode's messages (stamped from `stamp` on)."""
        with self.lock:
            self.start = stamp
            kept, self.msgs = self.msgs, []
            for topic, msg in kept:
                self.add(topic, msg)

    def on_target(self, msg):
        with self.lock:
            self.target = msg
            self.lock.notify_all()

    def on_comp(self, msg):
        with self.lock:
            self.nonzero_compensation |= any(v != 0.0 for v in msg.position)
            self.lock.notify_all()

    def on_msg(self, msg, topic):
        with self.lock:
            if self.start is None:
                if self.keep:
                    self.msgs.append((topic, msg))
                return
            self.add(topic, msg)

    def add(self, topic, msg):
        if msg.header.stamp >= self.start:
            self.msgs.append((topic, msg))
            self.latest[topic] = max(self.latest.get(topic, self.start), msg.header.stamp)
            if topic == "/fish/odom" and self.end is None:
                # Only to know when to stop recording; the analysis finds the end itself.
                p = msg.pose.pose.position
                dx, dy = p.x - TARGET[0], p.y - TARGET[1]
                if (math.hypot(dx, dy) <= REACH or dx > 0.0  # reached, or past the finish line x = 4
                        or (msg.header.stamp - self.start).to_sec() >= TIME_LIMIT):
                    self.end = msg.header.stamp
            self.lock.notify_all()

    def episode_over(self):
        """The episode has ended and every topic has moved TAIL seconds past its end."""
        if self.end is None:
            return False
        end = self.end + rospy.Duration(TAIL)
        return len(self.latest) == 3 and all(s >= end for s in self.latest.values())

    def wait(self, pred, seconds):
        with self.lock:
            return self.lock.wait_for(pred, timeout=seconds)


class BagMetrics(unittest.TestCase):
    rec = None

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="bag_metrics_")
        if BagMetrics.rec is None:
            for s in ("mujoco_fish_sim/reset", "sac_compensator/save_policy", "cpg_global/set_params"):
                rospy.wait_for_service(s, timeout=60.0)
            BagMetrics.rec = Recorder()
        rec = BagMetrics.rec
        # The compensator acts only once it has the latched target (from a rostopic process that
        # may come up last); before that the episode would differ from the in-process one.
        self.assertTrue(rec.wait(lambda: rec.target is not None and rec.nonzero_compensation, 60.0),
                        "no target or no non-zero compensation: is the graph running?")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def episode(self, gait):
        """Runs `gait` through the graph and in process -> (bag metrics row, core metrics, duration of
        the recorded episode up to the recorder's end)."""
        rec = BagMetrics.rec
        policy = os.path.join(self.dir, "policy.bin")
        r = rospy.ServiceProxy("sac_compensator/save_policy", FilePath)(policy)
        self.assertTrue(r.success, r.message)
        params = os.path.join(self.dir, "params.yaml")
        with open(params, "w") as f:
            for k in ("amplitude", "frequency", "phase", "offset"):
                f.write("%s: [%s]\n" % (k, ", ".join(repr(float(v)) for v in gait[k])))
        vec = gait["amplitude"] + gait["frequency"] + gait["phase"] + gait["offset"]
        r = rospy.ServiceProxy("cpg_global/set_params", SetCpgParams)(vec)
        self.assertTrue(r.success, r.message)

        wall0 = time.monotonic()
        rec.prepare()
        reset = rospy.ServiceProxy("mujoco_fish_sim/reset", ResetSim)()
        self.assertTrue(reset.success, reset.message)
        rec.begin(reset.stamp)
        self.assertTrue(rec.wait(rec.episode_over, 90.0),
                        "the episode from %.3f s did not end in 90 s wall (latest %s)"
                        % (reset.stamp.to_sec(), {k: v.to_sec() for k, v in rec.latest.items()}))
        with rec.lock:
            msgs, target, end = list(rec.msgs), rec.target, rec.end
            rec.start, rec.keep = None, False
        print("recorded %d messages over %.2f s of sim time in %.1f s wall"
              % (len(msgs), (max(m.header.stamp for _, m in msgs) - reset.stamp).to_sec(), time.monotonic() - wall0))

        for topic in ("/fish/odom", "/fish/joint_states", "/fish/energy"):
            first = min(m.header.stamp for t, m in msgs if t == topic)
            self.assertEqual(first, reset.stamp, "%s: the episode's first state is missing" % topic)

        bag_path = os.path.join(self.dir, "episode.bag")
        with rosbag.Bag(bag_path, "w") as bag:
            bag.write("/fish/target", target, reset.stamp)
            for topic, m in sorted(msgs, key=lambda tm: tm[1].header.stamp):
                bag.write(topic, m, m.header.stamp)

        p = subprocess.run(["/usr/bin/python3", ANALYZE, "--bag", bag_path, "--task", TASK, "--out", self.dir],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(os.path.join(self.dir, "metrics.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 1, rows)

        p = subprocess.run([find_node("evaluate_gait"), "--task", TASK, "--params", params, "--policy", policy],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        core = json.loads(p.stdout)
        print("core: %s" % json.dumps(core))
        print("bag:  %s" % dict(rows[0]))
        return rows[0], core, (end - reset.stamp).to_sec()

    def assert_agree(self, bag_m, core, recorded_end):
        # The bag's episode ends where the core's does, although the bag runs on past it.
        self.assertEqual(bag_m["success"], "1" if core["success"] else "0")
        self.assertAlmostEqual(float(bag_m["duration_s"]), core["duration_s"], delta=1e-8)
        self.assertAlmostEqual(recorded_end, core["duration_s"], delta=1e-8)
        worst = 0.0
        for k in KEYS:
            b, c = float(bag_m[k]), core[k]
            self.assertTrue(math.isfinite(b) and math.isfinite(c), (k, b, c))
            rel = abs(b - c) / abs(c)
            worst = max(worst, rel)
            print("%-14s bag %.17g core %.17g relative difference %.3g" % (k, b, c, rel))
            self.assertLessEqual(rel, RTOL, "%s: bag %r, core %r" % (k, b, c))
        print("worst relative difference: %.3g" % worst)

    def test_an_episode_that_reaches_the_target(self):
        bag_m, core, end = self.episode(REACHING)
        # Not a trivial episode: the fish swam to the target and spent energy doing it.
        self.assertTrue(core["success"], core)
        self.assertEqual(core["reason"], "reached_target", core)
        self.assertGreater(core["energy_j"], 1.0)
        self.assertGreater(core["speed_mps"], 0.05)
        self.assert_agree(bag_m, core, end)

    def test_an_episode_that_misses_the_target(self):
        bag_m, core, end = self.episode(HAND)
        self.assertFalse(core["success"], core)
        self.assertEqual(core["reason"], "passed_target", core)
        self.assertGreater(core["deviation_pct"], 2.5, "outside the reach radius (0.1 m of 4 m)")
        self.assert_agree(bag_m, core, end)


class EpisodeEnd(unittest.TestCase):
    """analyze ends an episode where core Task::update does, on synthetic trajectories."""

    def setUp(self):
        loader = importlib.machinery.SourceFileLoader("analyze_script", ANALYZE)
        spec = importlib.util.spec_from_loader("analyze_script", loader)
        self.mod = importlib.util.module_from_spec(spec)
        loader.exec_module(self.mod)

    def swim(self, vx, y, seconds):
        t = np.arange(int(round(seconds / 0.02)) + 1) * 0.02
        return {"t": t + 3.0, "x": vx * t, "y": np.full_like(t, y), "energy": 2.0 * t}

    def test_the_time_limit_ends_the_episode(self):
        task = self.mod.Task((0.0, 0.0), [(4.0, 0.0)], 0.1, "t", time_limit=2.0)
        m = self.mod.episode_metrics(self.swim(0.1, 0.0, 5.0), task)
        self.assertAlmostEqual(m["duration_s"], 2.0, delta=1e-9)
        self.assertAlmostEqual(m["energy_j"], 4.0, delta=1e-9)
        self.assertAlmostEqual(m["speed_mps"], 0.1, delta=1e-9)
        self.assertFalse(m["success"])

    def test_crossing_the_finish_line_outside_the_radius_ends_it_unsuccessfully(self):
        task = self.mod.Task((0.0, 0.0), [(4.0, 0.0)], 0.1, "t")
        m = self.mod.episode_metrics(self.swim(0.5, 0.3, 12.0), task)
        self.assertAlmostEqual(m["duration_s"], 8.02, delta=1e-9)  # the first sample with x > 4
        self.assertAlmostEqual(m["deviation_pct"], math.hypot(0.01, 0.3) / 4.0 * 100.0, delta=1e-9)
        self.assertFalse(m["success"])

    def test_a_task_file_without_a_time_limit_is_refused(self):
        path = os.path.join(tempfile.mkdtemp(prefix="bag_metrics_task_"), "task.yaml")
        with open(path, "w") as f:
            f.write("start: {x: 0.0, y: 0.0}\ntargets: [[4.0, 0.0]]\nreach_radius: 0.1\n")
        with self.assertRaisesRegex(self.mod.AnalysisError, "time_limit"):
            self.mod.Task.load(path)
        shutil.rmtree(os.path.dirname(path))


def suite():
    load = unittest.TestLoader().loadTestsFromTestCase
    return unittest.TestSuite([load(EpisodeEnd), load(BagMetrics)])


if __name__ == "__main__":
    rospy.init_node("bag_metrics_test")
    rostest.rosrun("asc_fish", "bag_metrics", "__main__.suite")
