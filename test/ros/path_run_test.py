#!/usr/bin/env python3
"""A path run through the graph (test/ros/path_run.test, run.launch path_dir:=test/ros/path_fixture).

fish_goal publishes waypoint 0, then waypoint 1 once the fish has reached waypoint 0; cpg_global
then runs segment 1's parameters (get_params), without a restart of its oscillators (the commands
stay continuous across the switch); a nav_msgs/Path on fish/path with a duplicate waypoint is
refused (the route in force stays), a good one replaces the route.
"""
import math
import os
import threading
import time
import unittest

import rospy
import rostest
import yaml
from asc_fish.msg import JointCommand
from asc_fish.srv import GetCpgParams
from geometry_msgs.msg import PointStamped, PoseStamped
from nav_msgs.msg import Odometry, Path
from std_msgs.msg import Int32

FIXTURE = os.path.join(os.path.dirname(os.path.realpath(__file__)), "path_fixture")


def seg_params(i):
    p = yaml.safe_load(open(os.path.join(FIXTURE, "segment_%d" % i, "cpg_params.yaml")))
    return p["amplitude"] + p["frequency"] + p["phase"] + p["offset"]


class PathRun(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.index, self.target, self.nose, self.cmds = [], None, None, []
        rospy.Subscriber("fish/waypoint_index", Int32, self.on_index)
        rospy.Subscriber("fish/target", PointStamped, self.on_target)
        rospy.Subscriber("fish/odom", Odometry, self.on_odom)
        rospy.Subscriber("fish/cpg_command", JointCommand, self.on_cmd)
        self.path_pub = rospy.Publisher("fish/path", Path, queue_size=1, latch=True)

    def on_index(self, m):
        with self.lock:
            self.index.append((m.data, self.nose))

    def on_target(self, m):
        with self.lock:
            self.target = (m.point.x, m.point.y)

    def on_odom(self, m):
        with self.lock:
            self.nose = (m.pose.pose.position.x, m.pose.pose.position.y)

    def on_cmd(self, m):
        with self.lock:
            self.cmds.append((m.header.stamp.to_sec(), list(m.position)))

    def wait_for(self, cond, timeout, what):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if cond():
                    return
            time.sleep(0.05)
        self.fail("timed out waiting for " + what)

    def send_path(self, points):
        msg = Path()
        msg.header.frame_id = "world"
        for x, y in points:
            p = PoseStamped()
            p.pose.position.x, p.pose.position.y = x, y
            msg.poses.append(p)
        self.path_pub.publish(msg)

    def test_path(self):
        self.wait_for(lambda: self.index and self.index[-1][0] == 0 and self.target == (0.7, 0.0), 30,
                      "waypoint 0 in force")
        self.wait_for(lambda: self.index and self.index[-1][0] == 1, 60, "waypoint 1 in force")
        with self.lock:
            nose = self.index[-1][1]
            self.assertEqual(self.target, (1.6, 0.3))
        self.assertLess(math.hypot(nose[0] - 0.7, nose[1]), 0.3, "switched far from waypoint 0")
        rospy.wait_for_service("cpg_global/get_params", 10)
        get = rospy.ServiceProxy("cpg_global/get_params", GetCpgParams)
        self.wait_for(lambda: list(get().params) == seg_params(1), 5, "segment 1's CPG parameters")
        # No restart: consecutive commands around the switch move like the gait, not from rest.
        time.sleep(1.0)
        with self.lock:
            cmds = list(self.cmds)
        steps = [max(abs(a - b) for a, b in zip(c1[1], c0[1])) for c0, c1 in zip(cmds, cmds[1:]) if c1[0] > c0[0]]
        self.assertGreater(len(steps), 100)
        self.assertLess(max(steps[20:]), 0.12, "a command jumped more than the rated 6 rad/s allows")

        # A duplicate waypoint on fish/path is refused; the route in force stays.
        n = len(self.index)
        self.send_path([(3.0, 0.0), (4.0, 0.0), (3.05, 0.0)])
        time.sleep(1.0)
        with self.lock:
            self.assertEqual(len(self.index), n)
            self.assertEqual(self.target, (1.6, 0.3))
        # A good one replaces it, from where the fish is.
        self.send_path([(3.0, 0.0), (4.0, 0.5)])
        self.wait_for(lambda: self.target == (3.0, 0.0) and self.index[-1][0] == 0, 5, "the new route")


if __name__ == "__main__":
    rospy.init_node("path_run_test")
    rostest.rosrun("asc_fish", "path_run", PathRun)
