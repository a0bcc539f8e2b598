#!/usr/bin/python3
"""The trainer node trains (tiny schedule; backend ~backend: inproc, or graph where every episode
runs through the topics), publishes /trainer/status with increasing
episodes and /fish/target, writes the results folder, and runs its demonstration episodes through
the graph (the simulated fish moves)."""
import bisect
import csv
import json
import os
import subprocess
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from asc_fish.msg import FishEnergy, TrainerStatus
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from std_srvs.srv import Trigger

PLANNED = 2 * 5 + 2 + 1 * 5  # test/ros/trainer_tiny.yaml


class TrainerNodeTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.statuses = []
        self.targets = []
        self.max_x = 0.0
        rospy.Subscriber("trainer/status", TrainerStatus, self.on_status, queue_size=100)
        rospy.Subscriber("fish/target", PointStamped, self.on_target, queue_size=10)
        rospy.Subscriber("fish/odom", Odometry, self.on_odom, queue_size=100)
        self.energies = []
        rospy.Subscriber("fish/energy", FishEnergy, self.on_energy, queue_size=1000)
        self.dir = rospy.get_param("trainer/results_dir")

    def on_status(self, msg):
        with self.lock:
            self.statuses.append(msg)

    def on_target(self, msg):
        with self.lock:
            self.targets.append(msg)

    def on_odom(self, msg):
        with self.lock:
            self.max_x = max(self.max_x, msg.pose.pose.position.x)

    def on_energy(self, msg):
        with self.lock:
            self.energies.append(msg.energy)

    def wait_done(self, seconds):
        end = time.time() + seconds
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if self.statuses and self.statuses[-1].state in ("done", "error"):
                    return self.statuses[-1]
            time.sleep(0.05)
        return None

    def start(self):
        rospy.wait_for_service("trainer/start", 20.0)
        # Let the subscriptions connect before the first status is published.
        end = time.time() + 10.0
        while time.time() < end:
            with self.lock:
                if self.statuses and self.targets:
                    break
            time.sleep(0.05)
        reply = rospy.ServiceProxy("trainer/start", Trigger)()
        self.assertTrue(reply.success, reply.message)
        again = rospy.ServiceProxy("trainer/start", Trigger)()
        self.assertFalse(again.success, "a second start while training must be refused")

    def test_trains_publishes_and_writes_results(self):
        # ~autostarted: the trainer started on its own before the graph's nodes were up
        # (trainer_graph_late.test); it waited for them and trained as if they had been first.
        if not rospy.get_param("~autostarted", False):
            self.start()
        # ~shipped: the shipped task-1 config on a short schedule (trainer_graph_shipped.test).
        self.shipped = rospy.get_param("~shipped", False)
        last = self.wait_done(840.0 if self.shipped else 240.0)  # wall s: CI may share the two cores
        self.assertIsNotNone(last, "no final /trainer/status")
        self.assertEqual(last.state, "done")
        self.assertEqual(last.backend, rospy.get_param("~backend"))
        global PLANNED
        if self.shipped:
            PLANNED = last.episodes_total
        self.assertEqual(last.episode, PLANNED)
        self.assert_statuses_and_target()
        self.assert_results()

    def assert_statuses_and_target(self):
        with self.lock:
            running = [s for s in self.statuses if s.state == "running"]
            targets = list(self.targets)
        # One status per ES generation (3) and per compensator episode (2).
        self.assertGreaterEqual(len(running), 5, [s.episode for s in running])
        episodes = [s.episode for s in running]
        self.assertEqual(episodes, sorted(set(episodes)), "episodes must increase")
        self.assertEqual(running[-1].episode, PLANNED)
        self.assertTrue(all(s.episodes_total == PLANNED for s in running))
        self.assertEqual({s.module for s in running}, {"cpg", "compensator"})
        self.assertEqual([s.phase for s in running][0], "es0")
        self.assertIn("sac1", [s.phase for s in running])

        self.assertTrue(targets, "no /fish/target")
        self.assertEqual(targets[-1].header.frame_id, "world")
        self.assertAlmostEqual(targets[-1].point.x, 0.5)
        self.assertAlmostEqual(targets[-1].point.y, 0.0)

    def assert_results(self):
        with open(os.path.join(self.dir, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["episodes"], PLANNED)
        for key in ("initial", "final"):
            for field in ("speed_mps", "energy_j", "energy_per_m", "deviation_pct", "success"):
                self.assertIn(field, summary[key])
        self.assertGreater(summary["initial"]["speed_mps"], 0.05)
        with open(os.path.join(self.dir, "episodes.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([int(r["episode"]) for r in rows], list(range(1, PLANNED + 1)))
        self.assertEqual(rows[0]["phase"], "es0")
        self.assertEqual(rows[-1]["phase"], "es1")
        # Episodes ran through the graph (inproc: the demonstrations): the simulated fish swam.
        with self.lock:
            self.assertGreater(self.max_x, 0.2)
        if rospy.get_param("~backend") == "graph":
            # Each episode's energy is the simulator's own integral at the episode's last tick (the
            # sim resets it to 0), not the 50 Hz estimate from the joint states (about 25 % low).
            with self.lock:
                published = sorted(self.energies)
            for r in rows:
                e = float(r["energy_j"])
                self.assertGreater(e, 0.0)
                i = bisect.bisect_left(published, e * (1 - 1e-7))
                self.assertTrue(i < len(published) and published[i] <= e * (1 + 1e-7),
                                "episode %s: energy %s J was never published on /fish/energy" % (r["episode"], e))
            self.assert_es0_equals_in_process(rows, summary["seed"])
        if self.shipped:
            self.assert_policy_is_the_track_prior_one()

    def assert_policy_is_the_track_prior_one(self):
        # The graph's sac_compensator learnt with the trainer's learner (track observation, mirror,
        # prior), not config/sac.yaml's heading one: the policy file says so (compensator.h's layout:
        # magic, version, algorithm, obs_dim, ...; version 4 holds a prior).
        import struct
        with open(os.path.join(self.dir, "policy.bin"), "rb") as f:
            data = f.read()
        self.assertEqual(data[:8], b"ASCFPOL\0")
        version, = struct.unpack_from("<I", data, 8)
        n, = struct.unpack_from("<I", data, 12)
        obs_dim, = struct.unpack_from("<I", data, 16 + n)
        self.assertEqual(version, 4, "a policy with a prior is version 4")
        self.assertEqual(data[16:16 + n], b"sac")
        self.assertEqual(obs_dim, 3, "the track observation has 3 entries")

    def assert_es0_equals_in_process(self, rows, seed):
        # The nodes are the core, for training too: phase es0 through the graph (open loop, the same
        # ES seeded the same way, in the same randomised worlds when ~randomisation is set) is the
        # in-process es0 of train_asc, row for row, tick for tick.
        out = tempfile.mkdtemp(prefix="trainer_graph_inproc_")
        args = ["rosrun", "asc_fish", "train_asc", "--results", os.path.join(out, "run"),
                "--task", rospy.get_param("trainer/task"), "--config", rospy.get_param("trainer/train_config"),
                "--seed", str(seed), "--threads", "1", "--quiet"]
        randomisation = rospy.get_param("trainer/randomisation", "")
        if randomisation:
            args += ["--randomisation", randomisation]
        proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                              timeout=300)
        self.assertEqual(proc.returncode, 0, proc.stdout)
        with open(os.path.join(out, "run", "episodes.csv")) as f:
            inproc = [r for r in csv.DictReader(f) if r["phase"] == "es0"]
        graph = [r for r in rows if r["phase"] == "es0"]
        self.assertEqual(len(graph), len(inproc))
        fields = ("score", "speed_mps", "energy_j", "deviation_pct", "success", "steps", "fitness")
        for g, i in zip(graph, inproc):
            self.assertEqual([g[k] for k in fields], [i[k] for k in fields], "es0 episode %s" % g["episode"])
        # Beyond es0 the learner's floats enter (ROS messages round the state): printed, and with the
        # shipped config asserted to round-off (docs/trainer.md).
        with open(os.path.join(out, "run", "episodes.csv")) as f:
            every = list(csv.DictReader(f))
        same = sum(1 for g, i in zip(rows, every) if [g[k] for k in fields] == [i[k] for k in fields])
        worst = max((abs(float(g["score"]) - float(i["score"])) for g, i in zip(rows, every)), default=0.0)
        print("graph vs in process: es0 %d rows equal; all phases %d of %d rows equal, largest score difference %.3g"
              % (len(graph), same, len(rows), worst))
        if self.shipped:
            # The shipped task-1 learner (track observation) learns through the graph as in process:
            # the compensator phases and the ES after them agree too, to round-off (measured: bit for bit).
            self.assertEqual(len(every), len(rows))
            self.assertLess(worst, 1e-6)


if __name__ == "__main__":
    rospy.init_node("trainer_node_test")
    rostest.rosrun("asc_fish", "trainer_node", TrainerNodeTest)
