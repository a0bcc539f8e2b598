#!/usr/bin/env python3
"""run.launch driver:=sim controller:=hand after its route and near a wall (test/ros/run_done_*.test).

~scenario:
- stop (on_done default): after "route done" fish_goal sends fish/estop, servo_mux goes to the safe
  pose, and the fish glides to rest: below 0.1 m/s 3 s later, less than 0.5 m on 5 s later;
- hold (on_done:=hold hold_radius:=1.0): stopped after the route, and the glide stays inside the
  radius;
- fence (on_done:=continue tank:="-1 4.7 -1 1"): the fish swims on past the target and is stopped at
  the margin (0.6 m, the default) before the wall x_max, named on the console and /diagnostics; it glides to rest
  before the wall.
The figures it prints (speed, distance, clearance) are the ones docs/run.md quotes.
"""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_msgs.msg import Bool

TARGET = (4.0, 0.0)  # config/task1.yaml


class RunDone(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.odom, self.estop, self.log, self.diag = [], [], [], {}
        rospy.Subscriber("fish/odom", Odometry, self.on_odom)
        rospy.Subscriber("fish/estop", Bool, self.on_estop)
        rospy.Subscriber("/rosout", Log, self.on_log)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag)

    def on_odom(self, m):
        v = m.twist.twist.linear
        with self.lock:
            self.odom.append((m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y, math.hypot(v.x, v.y)))

    def on_estop(self, m):
        with self.lock:
            self.estop.append((self.odom[-1][0] if self.odom else 0.0, m.data))

    def on_log(self, m):
        if m.name.endswith("fish_goal"):
            with self.lock:
                self.log.append((m.level, m.msg))

    def on_diag(self, m):
        with self.lock:
            for s in m.status:
                self.diag[s.name.split("/")[-1]] = (s.level, {kv.key: kv.value for kv in s.values})

    def wait_for(self, cond, timeout, what):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if cond():
                    return
            time.sleep(0.05)
        with self.lock:
            self.fail("timed out waiting for %s; fish_goal said: %s" % (what, [l for _, l in self.log]))

    def stopped_at(self):
        """The first estop true: its sim time and the odometry sample then."""
        self.wait_for(lambda: any(d for _, d in self.estop) and self.odom, 90, "fish/estop true")
        with self.lock:
            t0 = next(t for t, d in self.estop if d)
            return t0, min(self.odom, key=lambda o: abs(o[0] - t0))

    def sample(self, t):
        """The odometry sample at sim time t (waits for it)."""
        self.wait_for(lambda: self.odom and self.odom[-1][0] >= t, 60, "sim time %.1f" % t)
        with self.lock:
            return min(self.odom, key=lambda o: abs(o[0] - t))

    def glide(self, t0, at):
        later3, later5 = self.sample(t0 + 3.0), self.sample(t0 + 5.0)
        moved = math.hypot(later5[1] - at[1], later5[2] - at[2])
        print("stopped at t %.2f (%.3f, %.3f) %.3f m/s; +3 s: %.3f m/s; +5 s: %.3f m/s, %.3f m on" %
              (t0, at[1], at[2], at[3], later3[3], later5[3], moved))
        self.assertLess(later3[3], 0.1)
        self.assertLess(moved, 0.5)  # swimming on it would be 1.5 m or more
        with self.lock:
            self.assertTrue(all(d for t, d in self.estop if t >= t0), self.estop)  # never released
        return later5

    def mux_estop(self):
        self.wait_for(lambda: "servo_mux" in self.diag and self.diag["servo_mux"][1].get("estop") == "true", 10,
                      "servo_mux's diagnostics saying estop true")

    def said(self, text):
        """fish_goal's log line that contains text (/rosout comes a little after fish/estop)."""
        self.wait_for(lambda: any(text in l for _, l in self.log), 10, "fish_goal saying '%s'" % text)
        with self.lock:
            return next((lvl, l) for lvl, l in self.log if text in l)

    def test_after_the_route(self):
        scenario = rospy.get_param("~scenario")
        t0, at = self.stopped_at()
        if scenario == "stop":
            self.said("route done: ")  # the waypoint reached, or missed (retries:=0)
            self.said("on_done stop:")
            self.glide(t0, at)
            self.mux_estop()
        elif scenario == "hold":
            self.said("on_done hold:")
            later = self.glide(t0, at)
            d = math.hypot(later[1] - TARGET[0], later[2] - TARGET[1])
            print("hold: %.3f m from the target 5 s after the stop (radius 1.0 m)" % d)
            self.assertLess(d, 1.0)
            self.wait_for(lambda: self.diag.get("fish_goal", (0, {}))[1].get("state") == "holding", 10, "state holding")
        elif scenario == "fence":
            self.said("on_done continue:")  # swam on past the target
            level, line = self.said("geofence")
            self.assertEqual(level, Log.ERROR)
            self.assertIn("wall x_max (x = 4.7)", line)
            clearance = 4.7 - at[1]
            print("geofence: stopped %.3f m before the wall at %.3f m/s" % (clearance, at[3]))
            self.assertGreater(clearance, 0.5)
            self.assertLessEqual(clearance, 0.6 + 0.01)
            later = self.glide(t0, at)
            print("geofence: %.3f m before the wall 5 s later" % (4.7 - later[1]))
            self.assertLess(later[1], 4.7)
            self.wait_for(lambda: self.diag.get("fish_goal", (0, {}))[1].get("wall") == "x_max", 10, "the wall on /diagnostics")
            with self.lock:
                self.assertEqual(self.diag["fish_goal"][0], 2)  # ERROR
            self.mux_estop()
        else:
            self.fail("~scenario = %r" % scenario)


if __name__ == "__main__":
    rospy.init_node("run_done_test")
    rostest.rosrun("asc_fish", "run_done", RunDone, sys.argv)
