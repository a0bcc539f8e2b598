#!/usr/bin/env python3
"""A real-fish training that resets itself (test/ros/swim_back_rehearsal.test).

Between episodes the trainer swims the tank's fish back to the start (~reset swim_back). The test
never acts as the operator: training must end with every planned episode, no operator asked for, a
return recorded before every episode (returns.csv: the start each had, within start_tolerance of the
task's start) and the totals in returns.json.
"""
import csv
import json
import math
import os
import threading
import time
import unittest

import rospy
import rostest
from asc_fish.msg import TrainerStatus


class SwimBackRehearsal(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states = []
        rospy.Subscriber("/trainer/status", TrainerStatus, self.on_status, queue_size=100)

    def on_status(self, m):
        with self.lock:
            if not self.states or self.states[-1] != m.state:
                self.states.append(m.state)

    def test_no_operator(self):
        deadline = time.time() + 840
        while time.time() < deadline:
            with self.lock:
                if self.states and self.states[-1] in ("done", "error"):
                    break
            time.sleep(0.2)
        with self.lock:
            states = list(self.states)
        self.assertTrue(states and states[-1] == "done", "training did not finish: %s" % states)
        self.assertNotIn("waiting_for_operator", states, "the operator was asked for")
        self.assertIn("returning", states)
        results = rospy.get_param("/trainer/results_dir")
        tolerance = rospy.get_param("/trainer/start_tolerance")
        summary = json.load(open(os.path.join(results, "summary.json")))
        rows = list(csv.DictReader(open(os.path.join(results, "returns.csv"))))
        totals = json.load(open(os.path.join(results, "returns.json")))
        for r in rows:
            off = math.hypot(float(r["start_x"]), float(r["start_y"]))
            print("return %s: %s s, %s J, %s attempt(s), start %.3f m off, heading %s rad" % (
                r["return"], r["time_s"], r["energy_j"], r["attempts"], off, r["start_yaw"]))
            self.assertEqual(r["outcome"], "swim_back")
            self.assertLessEqual(off, tolerance)
            self.assertGreaterEqual(float(r["energy_j"]), 0.0)  # a fish already at the start only rests, held
        print("swim back rehearsal: %d episodes, %d returns, %.1f s and %.1f J of returns" % (
            summary["episodes"], len(rows), totals["time_s"] - 100.0, totals["energy_j"] - 50.0))
        self.assertEqual(summary["episodes"], 3)
        self.assertGreaterEqual(len(rows), summary["episodes"])
        # The launch file left an earlier trainer's totals in the folder (2 returns, 100 s, 50 J, one
        # operator call): this run's returns are numbered and summed on from them.
        self.assertEqual([int(r["return"]) for r in rows], list(range(3, 3 + len(rows))))
        self.assertEqual(totals["returns"], 2 + len(rows))
        self.assertEqual(totals["operator_calls"], 1)
        self.assertAlmostEqual(totals["time_s"], 100.0 + sum(float(r["time_s"]) for r in rows), delta=0.01 * len(rows))
        self.assertGreater(totals["energy_j"], 50.0)


if __name__ == "__main__":
    rospy.init_node("swim_back_rehearsal_test")
    rostest.rosrun("asc_fish", "swim_back_rehearsal", SwimBackRehearsal)
