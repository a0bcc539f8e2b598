#!/usr/bin/env python3
"""run.launch before any training: one line names the missing results folder and how to make it.

`roslaunch asc_fish run.launch driver:=sim` on a fresh checkout has no trained controller. The
launch must stop by itself (fish_goal is required), print one FATAL line that names the folder, the
train.launch command that fills it and controller:=hand, and no other node's error.
"""
import os
import subprocess
import sys
import tempfile
import unittest

import rostest


class RunWithoutResults(unittest.TestCase):
    def test_missing_results_folder_is_one_clear_line(self):
        missing = os.path.join(tempfile.mkdtemp(prefix="asc_fish_"), "task1_seed1")
        p = subprocess.run(["roslaunch", "asc_fish", "run.launch", "driver:=sim", "results_dir:=" + missing],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
        fatal = [l for l in p.stdout.splitlines() if "[FATAL]" in l]
        self.assertEqual(len(fatal), 1, "expected one FATAL line, got:\n" + p.stdout)
        line = fatal[0]
        for want in (missing, "roslaunch asc_fish train.launch task:=task1", "controller:=hand"):
            self.assertIn(want, line)
        self.assertNotIn("[ERROR]", p.stdout.replace("REQUIRED process", ""))
        print(line)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "run_without_results", RunWithoutResults, sys.argv)
