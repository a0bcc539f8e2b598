#!/usr/bin/python3
"""Kill test: the trainer is SIGKILLed after its first checkpoint, restarted with the same
results_dir, says it resumes, and ends with every planned episode; the rows it had checkpointed
are identical to an uninterrupted run's, and so is its whole episodes.csv (seeded, deterministic)."""
import csv
import os
import shutil
import signal
import tempfile
import time
import unittest

import rostest

import trainer_proc

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "trainer_kill.yaml")
PLANNED = 1 * 5 + 60 + 1 * 5


def rows(path):
    with open(path) as f:
        return list(csv.reader(f))


def completed_phases(state_path):
    try:
        with open(state_path) as f:
            for line in f:
                if line.startswith("completed_phases:"):
                    return int(line.split(":")[1])
    except (OSError, ValueError):
        pass
    return 0


class TrainerKill(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="trainer_kill_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def params(self, results):
        return dict(task=trainer_proc.TASK, train_config=CONFIG, results_dir=results, demo="false", threads=2)

    def test_killed_run_resumes_with_nothing_lost(self):
        ref = os.path.join(self.tmp, "ref")
        rc, out = trainer_proc.run(100, **self.params(ref))
        self.assertEqual(rc, 0, out)
        reference = rows(os.path.join(ref, "episodes.csv"))
        self.assertEqual(len(reference), PLANNED + 1)

        dir_ = os.path.join(self.tmp, "killed")
        log1 = os.path.join(self.tmp, "first.log")
        proc, log = trainer_proc.start(log1, **self.params(dir_))
        state = os.path.join(dir_, "checkpoint", "state.yaml")
        end = time.time() + 60
        while time.time() < end and completed_phases(state) < 1 and proc.poll() is None:
            time.sleep(0.01)
        self.assertIsNone(proc.poll(), "the run ended before it could be killed:\n" + open(log1).read())
        self.assertGreaterEqual(completed_phases(state), 1)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        log.close()
        done_before = completed_phases(state)
        self.assertLess(done_before, 3, "killed too late to prove anything")
        checkpointed = rows(os.path.join(dir_, "checkpoint", "episodes.csv"))
        self.assertGreater(len(checkpointed), 1)
        self.assertFalse(os.path.exists(os.path.join(dir_, "summary.json")))

        rc, out = trainer_proc.run(100, **self.params(dir_))
        self.assertEqual(rc, 0, out)
        self.assertIn("resuming after phase %d" % done_before, out)
        resumed = rows(os.path.join(dir_, "episodes.csv"))
        self.assertEqual(len(resumed), PLANNED + 1, "final episodes == planned")
        self.assertEqual([int(r[0]) for r in resumed[1:]], list(range(1, PLANNED + 1)))
        # What was checkpointed before the kill is kept as it was, and equals the uninterrupted run.
        self.assertEqual(resumed[: len(checkpointed)], checkpointed)
        self.assertEqual(checkpointed, reference[: len(checkpointed)])
        first_phase = [r for r in reference[1:] if r[1] == "es0"]
        self.assertEqual([r for r in resumed[1:] if r[1] == "es0"], first_phase)
        self.assertEqual(resumed, reference)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "trainer_kill", TrainerKill)
