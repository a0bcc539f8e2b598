#!/usr/bin/python3
"""A bad power meter with energy_source power: the test is the meter (fish/power_meter stamped by
/clock, 1 A on a 6 V rail) and spoils it a second after the training starts: ~mode stops (no more
samples) or nan (NaN voltages). No episode is scored on it: each is named in the trainer's log
(/rosout) and on /diagnostics, and after three in a row the training fails naming the meter."""
import math
import os
import threading
import time
import unittest

import rospy
import rostest
from asc_fish.msg import TrainerStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Clock, Log
from sensor_msgs.msg import BatteryState
from std_srvs.srv import Trigger


class TrainerPowerBadTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.mode = rospy.get_param("~mode")
        self.statuses, self.diagnostics, self.logs = [], [], []
        self.spoil_after = None  # sim time (s) from which the meter is spoilt
        self.meter = rospy.Publisher("fish/power_meter", BatteryState, queue_size=100)
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=100)
        rospy.Subscriber("trainer/status", TrainerStatus, self.on_status, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        self.dir = rospy.get_param("trainer/results_dir")

    def on_clock(self, msg):
        with self.lock:
            spoilt = self.spoil_after is not None and msg.clock.to_sec() > self.spoil_after
        if spoilt and self.mode == "stops":
            return
        sample = BatteryState()
        sample.header.stamp = msg.clock
        sample.voltage = float("nan") if spoilt else 6.0
        sample.current = 1.0
        self.meter.publish(sample)

    def on_status(self, msg):
        with self.lock:
            self.statuses.append(msg)

    def on_diagnostics(self, msg):
        with self.lock:
            self.diagnostics += [s for s in msg.status if s.name == "trainer: power meter"]

    def on_log(self, msg):
        if msg.name == "/trainer":
            with self.lock:
                self.logs.append(msg.msg)

    def test_a_bad_meter_scores_no_episode_and_is_named(self):
        rospy.wait_for_service("trainer/start", 20.0)
        end = time.time() + 10.0
        while time.time() < end:
            with self.lock:
                if self.statuses and self.meter.get_num_connections() > 0:
                    break
            time.sleep(0.05)
        with self.lock:
            self.spoil_after = rospy.Time.now().to_sec() + 1.0
        reply = rospy.ServiceProxy("trainer/start", Trigger)()
        self.assertTrue(reply.success, reply.message)
        last = None
        end = time.time() + 180.0
        while time.time() < end and last is None:
            with self.lock:
                if self.statuses and self.statuses[-1].state in ("done", "error"):
                    last = self.statuses[-1]
            time.sleep(0.05)
        self.assertIsNotNone(last, "no final /trainer/status")
        self.assertEqual(last.state, "error", "a training on a %s meter must fail" % self.mode)
        time.sleep(1.0)  # the last log lines and diagnostics
        why = "stale" if self.mode == "stops" else "voltage is nan"
        with self.lock:
            logs, diagnostics = list(self.logs), list(self.diagnostics)
        unscored = [m for m in logs if "episode not scored" in m and "fish/power_meter" in m]
        self.assertTrue(unscored, logs[-10:])
        self.assertTrue(any(why in m for m in unscored), unscored)
        self.assertTrue(any("3 episodes in a row" in m for m in logs), logs[-5:])
        errors = [d.message for d in diagnostics if d.level == DiagnosticStatus.ERROR]
        self.assertTrue(any(why in m for m in errors), [d.message for d in diagnostics])
        # Nothing was scored from the spoilt meter: at most the episodes before it spoilt.
        path = os.path.join(self.dir, "episodes.csv")
        rows = open(path).read().splitlines()[1:] if os.path.exists(path) else []
        self.assertLess(len(rows), 17)


if __name__ == "__main__":
    rospy.init_node("trainer_power_bad_test")
    rostest.rosrun("asc_fish", "trainer_power_bad", TrainerPowerBadTest)
