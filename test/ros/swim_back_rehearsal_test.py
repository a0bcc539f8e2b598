#!/usr/bin/env python3
"""A real-fish training that resets itself (test/ros/swim_back_rehearsal.test).

Between episodes the trainer swims the tank's fish back to the start (~reset swim_back). The test
never acts as the operator: training must end with every planned episode, no operator asked for, a
return recorded before every episode (returns.csv: the start each had, within start_tolerance of the
task's start) and the totals in returns.json. The second return is stopped (~stop) a few seconds
in: the fish is held, its leg recorded as `stopped` (it was swum and spent), nothing scored, and
~start resumes the training with another return.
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
from std_srvs.srv import Trigger


class SwimBackRehearsal(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states = []
        self.changed = time.time()
        rospy.Subscriber("/trainer/status", TrainerStatus, self.on_status, queue_size=100)

    def on_status(self, m):
        with self.lock:
            if not self.states or self.states[-1] != m.state:
                self.states.append(m.state)
                self.changed = time.time()

    def wait_for(self, done, seconds):
        deadline = time.time() + seconds
        while time.time() < deadline:
            with self.lock:
                if done(self.states):
                    return True
            time.sleep(0.1)
        return False

    def stop_the_second_return(self, results):
        """~stop 3 s into the second return; then the stopped leg is in returns.csv, ~start resumes."""
        def in_second_return(states):
            return states.count("returning") >= 2 and states[-1] == "returning" and time.time() - self.changed > 3.0
        self.assertTrue(self.wait_for(in_second_return, 600), "no second return")
        rospy.ServiceProxy("/trainer/stop", Trigger)()
        self.assertTrue(self.wait_for(lambda s: s[-1] in ("stopped", "error"), 60), "~stop did not stop")
        with self.lock:
            self.assertEqual(self.states[-1], "stopped")
        rows = list(csv.DictReader(open(os.path.join(results, "returns.csv"))))
        self.assertEqual(rows[-1]["outcome"], "stopped", rows[-1])
        self.assertGreater(float(rows[-1]["time_s"]), 1.0, rows[-1])  # what was swum is counted
        episodes = os.path.join(results, "episodes.csv")
        scored = len(open(episodes).read().splitlines()) - 1 if os.path.exists(episodes) else 0
        reply = rospy.ServiceProxy("/trainer/start", Trigger)()
        self.assertTrue(reply.success, reply.message)
        return scored

    def test_no_operator(self):
        results = rospy.get_param("/trainer/results_dir")
        scored_at_stop = self.stop_the_second_return(results)
        self.wait_for(lambda s: s[-1] in ("done", "error"), 840)
        with self.lock:
            states = list(self.states)
        self.assertTrue(states and states[-1] == "done", "training did not finish: %s" % states)
        self.assertNotIn("waiting_for_operator", states, "the operator was asked for")
        self.assertIn("returning", states)
        tolerance = rospy.get_param("/trainer/start_tolerance")
        summary = json.load(open(os.path.join(results, "summary.json")))
        rows = list(csv.DictReader(open(os.path.join(results, "returns.csv"))))
        totals = json.load(open(os.path.join(results, "returns.json")))
        for r in rows:
            off = math.hypot(float(r["start_x"]), float(r["start_y"]))
            print("return %s: %s s, %s J, %s attempt(s), start %.3f m off, heading %s rad" % (
                r["return"], r["time_s"], r["energy_j"], r["attempts"], off, r["start_yaw"]))
            if r["outcome"] == "stopped":
                continue
            self.assertEqual(r["outcome"], "swim_back")
            self.assertLessEqual(off, tolerance)
            self.assertGreaterEqual(float(r["energy_j"]), 0.0)  # a fish already at the start only rests, held
        print("swim back rehearsal: %d episodes, %d returns, %.1f s and %.1f J of returns" % (
            summary["episodes"], len(rows), totals["time_s"] - 100.0, totals["energy_j"] - 50.0))
        self.assertEqual(summary["episodes"], 3)
        self.assertLess(scored_at_stop, 3)
        self.assertEqual([r["outcome"] for r in rows].count("stopped"), 1)
        self.assertGreaterEqual(len(rows), summary["episodes"] + 1)  # the stopped leg, then one before each episode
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
