#!/usr/bin/python3
"""A bad power meter with energy_source power: the test is the meter (fish/power_meter, 1 A on a
6 V rail) and spoils it from a stamp a second after the training starts: ~mode stops (no samples
stamped later) or nan (NaN voltages from there). The lockstep graph runs far faster than this
Python node can answer /clock, so the meter leads: on each /clock message it publishes samples up
to LEAD seconds of sim time ahead (the rail's power is constant, so a sample stamped ahead is as
true as one stamped late), so the trainer rarely outruns it; when it does, that too is a named
meter problem and an unscored episode. No episode is scored on it: each is named in the trainer's log
(/rosout) and on /diagnostics, and after three in a row the training fails naming the meter (on
/trainer/status)."""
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


LEAD = 0.05    # s of sim time the samples are stamped ahead of /clock: within the trainer's
               # ~power_timeout (0.1 s), which is how much history it keeps between episodes
PERIOD = 0.01  # s of sim time between samples (a 100 Hz meter)


class TrainerPowerBadTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.mode = rospy.get_param("~mode")
        self.statuses, self.diagnostics, self.logs = [], [], []
        self.spoil_after = None  # sim time (s) from which the meter is spoilt
        self.next_stamp = 0.0    # sim time (s) of the next sample to publish
        self.meter = rospy.Publisher("fish/power_meter", BatteryState, queue_size=100)
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=100)
        rospy.Subscriber("trainer/status", TrainerStatus, self.on_status, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        self.dir = rospy.get_param("trainer/results_dir")

    def on_clock(self, msg):
        self.publish_up_to(msg.clock.to_sec() + LEAD)

    def publish_up_to(self, until):
        """Samples every PERIOD s of sim time after the last one published, up to `until`."""
        with self.lock:
            while self.next_stamp <= until:
                t = self.next_stamp
                self.next_stamp += PERIOD
                spoilt = self.spoil_after is not None and t > self.spoil_after
                if spoilt and self.mode == "stops":
                    continue
                sample = BatteryState()
                sample.header.stamp = rospy.Time.from_sec(t)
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
                if self.statuses and self.meter.get_num_connections() >= 2:  # the trainer and sac_compensator
                    break
            time.sleep(0.05)
        now = rospy.Time.now().to_sec()
        with self.lock:
            self.spoil_after = now + 1.0
        self.publish_up_to(now + LEAD)  # before the first reset's clock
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
        # Which of the meter's problems a tick meets first depends on how far this Python meter
        # trails the lockstep graph (stale, no sample yet or within the timeout, or the refused NaN
        # sample itself); each names fish/power_meter. The exact reasons are core power_meter_test's.
        reasons = ("stale", "no sample", "refused", "voltage is nan")
        with self.lock:
            logs, diagnostics = list(self.logs), list(self.diagnostics)
        unscored = [m for m in logs if "episode not scored" in m and "fish/power_meter" in m]
        self.assertTrue(unscored, logs[-10:])
        self.assertTrue(any(any(r in m for r in reasons) for m in unscored), unscored)
        # The status says why it failed: latched, it is not lost to the node's shutdown as a
        # /rosout line may be.
        self.assertIn("3 episodes in a row", last.message)
        self.assertIn("fish/power_meter", last.message)
        errors = [d.message for d in diagnostics if d.level == DiagnosticStatus.ERROR]
        self.assertTrue(any(any(r in m for r in reasons) for m in errors), [d.message for d in diagnostics])
        # Nothing was scored from the spoilt meter: at most the episodes before it spoilt.
        path = os.path.join(self.dir, "episodes.csv")
        rows = open(path).read().splitlines()[1:] if os.path.exists(path) else []
        self.assertLess(len(rows), 17)


if __name__ == "__main__":
    rospy.init_node("trainer_power_bad_test")
    rostest.rosrun("asc_fish", "trainer_power_bad", TrainerPowerBadTest)
