#!/usr/bin/python3
"""~stop then ~start through the trainer node during a compensator phase: the phase starts again from
the learner saved at its start (nothing of the stopped attempt remains), so the run ends exactly as an
uninterrupted one: the same episodes.csv, cpg_params.yaml and policy.bin (seeded, deterministic)."""
import os
import shutil
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from std_srvs.srv import Trigger

from asc_fish.msg import TrainerStatus

import trainer_proc

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "trainer_restart.yaml")


def slurp(path):
    with open(path, "rb") as f:
        return f.read()


def completed_phases(state_path):
    with open(state_path) as f:
        for line in f:
            if line.startswith("completed_phases:"):
                return int(line.split(":")[1])
    return 0


class TrainerRestart(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="trainer_restart_")
        self.statuses = []
        self.cv = threading.Condition()

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def params(self, results):
        return dict(task=trainer_proc.TASK, train_config=CONFIG, results_dir=results, demo="false", threads=2)

    def on_status(self, msg):
        with self.cv:
            self.statuses.append(msg)
            self.cv.notify_all()

    def wait_for(self, what, proc, seconds=60, since=0):
        end = time.time() + seconds
        with self.cv:
            while time.time() < end and proc.poll() is None:
                found = [m for m in self.statuses[since:] if what(m)]
                if found:
                    return found[0]
                self.cv.wait(0.1)
        return None

    def call(self, name, service):
        rospy.wait_for_service("/%s/%s" % (name, service), 20)
        return rospy.ServiceProxy("/%s/%s" % (name, service), Trigger)()

    def test_stop_and_start_in_a_compensator_phase_end_as_the_uninterrupted_run(self):
        ref = os.path.join(self.tmp, "ref")
        rc, out = trainer_proc.run(100, **self.params(ref))
        self.assertEqual(rc, 0, out)

        rospy.Subscriber("/trainer/status", TrainerStatus, self.on_status)
        dir_ = os.path.join(self.tmp, "restarted")
        log_path = os.path.join(self.tmp, "restarted.log")
        proc, log = trainer_proc.start(log_path, **self.params(dir_))
        name = trainer_proc.last_name()
        try:
            in_sac1 = self.wait_for(lambda m: m.state == "running" and m.module == "compensator", proc)
            self.assertIsNotNone(in_sac1, "no compensator episode was reported:\n" + open(log_path).read())
            self.assertEqual(in_sac1.phase, "sac1")
            # The statuses from the stop on: counted before the call, since the trainer may report
            # "stopped" before the call returns here (on a loaded machine clearing the list after the
            # call lost it).
            with self.cv:
                since = len(self.statuses)
            self.assertTrue(self.call(name, "stop").success)
            stopped = self.wait_for(lambda m: m.state == "stopped", proc, since=since)
            self.assertIsNotNone(stopped, "the trainer did not stop:\n" + open(log_path).read())
            self.assertEqual(stopped.phase, "sac1", "stopped after the compensator phase ended: proves nothing")
            self.assertEqual(completed_phases(os.path.join(dir_, "checkpoint", "state.yaml")), 1)
            self.assertTrue(self.call(name, "start").success)
            proc.wait(100)
        finally:
            if proc.poll() is None:
                proc.kill()
            log.close()
        self.assertEqual(proc.returncode, 0, open(log_path).read())
        for f in ("episodes.csv", "cpg_params.yaml"):
            self.assertEqual(slurp(os.path.join(dir_, f)), slurp(os.path.join(ref, f)), f)
        self.assertTrue(slurp(os.path.join(dir_, "policy.bin")) == slurp(os.path.join(ref, "policy.bin")),
                        "the stopped attempt leaked into the policy")


if __name__ == "__main__":
    rospy.init_node("trainer_restart_test")
    rostest.rosrun("asc_fish", "trainer_restart", TrainerRestart)
