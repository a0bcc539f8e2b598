#!/usr/bin/python3
"""energy_source power through the graph: the trainer trains a tiny schedule, scoring each episode
with the simulator's emulated meter (fish/power_meter); each episode's metered energy is within
~tolerance of the simulator's own integral (/fish/energy at the episode's last tick), and the meter
is reported healthy on /diagnostics. Prints the relative errors (the meter's against the simulator's)."""
import csv
import os
import threading
import time
import unittest

import rospy
import rostest
from asc_fish.msg import FishEnergy, TrainerStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import BatteryState, JointState
from std_srvs.srv import Trigger

TICK_NS = 20000000
MARKER = "episode_start"


class TrainerPowerTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.statuses, self.markers, self.diagnostics = [], [], []
        self.energy = {}  # stamp (ns) -> the simulator's integral
        self.samples = 0
        rospy.Subscriber("trainer/status", TrainerStatus, self.on_status, queue_size=100)
        rospy.Subscriber("fish/energy", FishEnergy, self.on_energy, queue_size=1000)
        rospy.Subscriber("fish/joint_states", JointState, self.on_joints, queue_size=1000)
        rospy.Subscriber("fish/power_meter", BatteryState, self.on_meter, queue_size=1000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)
        self.compensator_logs = []
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        self.dir = rospy.get_param("trainer/results_dir")

    def on_status(self, msg):
        with self.lock:
            self.statuses.append(msg)

    def on_energy(self, msg):
        with self.lock:
            self.energy[msg.header.stamp.to_nsec()] = msg.energy

    def on_joints(self, msg):
        if msg.header.frame_id == MARKER:
            with self.lock:
                self.markers.append(msg.header.stamp.to_nsec())

    def on_meter(self, msg):
        with self.lock:
            self.samples += 1

    def on_diagnostics(self, msg):
        with self.lock:
            self.diagnostics += [s for s in msg.status if s.name == "trainer: power meter"]

    def on_log(self, msg):
        if msg.name == "/sac_compensator":
            with self.lock:
                self.compensator_logs.append(msg.msg)

    def energy_at(self, stamp):
        # The simulator's stamps are doubles made ROS times: within a microsecond of the tick's.
        best = min(self.energy, key=lambda s: abs(s - stamp))
        return self.energy[best] if abs(best - stamp) < 1000 else None

    def test_metered_energy_is_the_simulators(self):
        rospy.wait_for_service("trainer/start", 20.0)
        end = time.time() + 10.0
        while time.time() < end:
            with self.lock:
                if self.statuses and self.samples > 0:
                    break
            time.sleep(0.05)
        reply = rospy.ServiceProxy("trainer/start", Trigger)()
        self.assertTrue(reply.success, reply.message)
        last = None
        end = time.time() + 840.0  # wall s: a whole task's episodes on two shared cores
        while time.time() < end and last is None:
            with self.lock:
                if self.statuses and self.statuses[-1].state in ("done", "error"):
                    last = self.statuses[-1]
            time.sleep(0.05)
        self.assertIsNotNone(last, "no final /trainer/status")
        self.assertEqual(last.state, "done")
        planned = rospy.get_param("~episodes")
        self.assertEqual(last.episode, planned)
        with open(os.path.join(self.dir, "episodes.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), planned)
        # Each episode began at a reset (marked); its last tick is `steps` ticks later. The episode's
        # simulator energy is the closest of those at `steps` ticks after a marker.
        with self.lock:
            markers = list(self.markers)
        errors = []
        for r in rows:
            metered, steps = float(r["energy_j"]), int(r["steps"])
            self.assertGreater(metered, 0.0)
            with self.lock:
                candidates = [self.energy_at(m + steps * TICK_NS) for m in markers]
            sims = [e for e in candidates if e]
            self.assertTrue(sims, "episode %s: no simulator energy %d ticks after a reset" % (r["episode"], steps))
            sim = min(sims, key=lambda e: abs(e - metered))
            errors.append((metered - sim) / sim)
        worst = max(abs(e) for e in errors)
        mean = sum(errors) / len(errors)
        print("\nmeter %s Hz, noise %s A: %d episodes, relative error of the metered energy: mean %+.4f %%, "
              "worst %.4f %%" % (rospy.get_param("~rate"), rospy.get_param("~noise"), len(errors), 100 * mean,
                                 100 * worst))
        self.assertLess(worst, rospy.get_param("~tolerance"), errors)
        with self.lock:
            levels = [d.level for d in self.diagnostics]
        self.assertTrue(levels, "no /diagnostics of the power meter")
        self.assertNotIn(DiagnosticStatus.ERROR, levels, "the meter was reported failing")
        # The compensator's reward was the meter's on every tick it learnt from.
        with self.lock:
            logs = list(self.compensator_logs)
        self.assertFalse([m for m in logs if "no transition learnt" in m or "refused" in m], logs)


if __name__ == "__main__":
    rospy.init_node("trainer_power_test")
    rostest.rosrun("asc_fish", "trainer_power", TrainerPowerTest)
