#!/usr/bin/env python3
"""Two fish in one roscore (test/ros/two_fish.test): each graph keeps to its namespace.

Each fish gets its own goal, swims, and publishes its own tf frames; every topic of a fish is
published and subscribed only by nodes of that fish (and this test); nothing lives under /fish/.
"""
import math
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from tf2_msgs.msg import TFMessage

FISH = {"fish_a": (4.0, 0.0), "fish_b": (2.5, 2.5)}  # config/task1.yaml, task2.yaml


class TwoFish(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.targets, self.odom, self.frames = {}, {f: [] for f in FISH}, {}
        for f in FISH:
            rospy.Subscriber("/%s/fish/target" % f, PointStamped, self.on_target, f)
            rospy.Subscriber("/%s/fish/odom" % f, Odometry, self.on_odom, f)
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=100)

    def on_target(self, m, f):
        with self.lock:
            self.targets[f] = (m.point.x, m.point.y)

    def on_odom(self, m, f):
        with self.lock:
            self.odom[f].append((m.pose.pose.position.x, m.pose.pose.position.y, m.child_frame_id))

    def on_tf(self, m):
        with self.lock:
            for t in m.transforms:
                self.frames[t.child_frame_id] = t.header.frame_id

    def test_two_fish_keep_apart(self):
        deadline = time.time() + 60.0
        while time.time() < deadline:
            with self.lock:
                moved = all(len(o) > 10 and math.hypot(o[-1][0] - o[0][0], o[-1][1] - o[0][1]) > 0.2
                            for o in self.odom.values())
            if moved and len(self.targets) == 2:
                break
            time.sleep(0.1)
        with self.lock:
            for f, goal in FISH.items():
                self.assertIn(f, self.targets, "no goal on /%s/fish/target" % f)
                self.assertAlmostEqual(self.targets[f][0], goal[0])
                self.assertAlmostEqual(self.targets[f][1], goal[1])
                o = self.odom[f]
                self.assertGreater(len(o), 10, "no odometry on /%s/fish/odom" % f)
                self.assertGreater(math.hypot(o[-1][0] - o[0][0], o[-1][1] - o[0][1]), 0.2, "%s does not swim" % f)
                self.assertEqual(o[-1][2], f + "/head")
                for link in ("head", "link1", "link2", "link3", "link4"):
                    self.assertIn(f + "/" + link, self.frames, "no tf frame %s/%s" % (f, link))

        pubs, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        me = rospy.get_name()
        shared = ("/rosout", "/rosout_agg", "/diagnostics", "/tf", "/tf_static", "/clock")
        checked = 0
        for topic, nodes in pubs + subs:
            self.assertFalse(topic.startswith("/fish/"), "%s is outside both namespaces (%s)" % (topic, nodes))
            if topic in shared:
                continue
            for f in FISH:
                if topic.startswith("/%s/" % f):
                    checked += 1
                    for n in nodes:
                        self.assertTrue(n == me or n.startswith("/%s/" % f),
                                        "%s of %s is used by %s (crosstalk)" % (topic, f, n))
        self.assertGreater(checked, 10)
        print("topics checked: %d" % checked)


if __name__ == "__main__":
    rospy.init_node("two_fish_test")
    rostest.rosrun("asc_fish", "two_fish", TwoFish)
