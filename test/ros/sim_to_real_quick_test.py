#!/usr/bin/python3
"""bin/run_sim_to_real --quick on models/tank/kp_minus20.xml, stage d left out (--skip d): every
other stage writes its folder (the trainings' summary.json, the tank's bags, the fitted model, each
deploy's metrics) and its row of the table (results.json, results.md), each tank row two deploys
(--deploy-episodes 2) scored with the rail meter's energy; run again on the same folder, every finished stage is read back, not run;
a missing tank model and an unknown stage are refused before anything runs. The numbers of a
smoke-test training are not checked: they are not a controller to judge."""
import json
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "bin", "run_sim_to_real")
MODEL = os.path.join(ROOT, "models", "tank", "kp_minus20.xml")


def run(*args, timeout=840):
    p = subprocess.run([SCRIPT] + list(args), capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr


class SimToRealQuick(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="sim_to_real_quick_")
        t0 = time.time()
        cls.rc, cls.out = run(MODEL, cls.dir, "--quick", "--skip", "d", "--time-scale", "4", "--deploy-episodes", "2")
        print("run_sim_to_real --quick: %.0f s wall-clock" % (time.time() - t0))
        cls.results = None
        path = os.path.join(cls.dir, "results.json")
        if os.path.isfile(path):
            with open(path) as f:
                cls.results = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def rows(self):
        self.assertIsNotNone(self.results, self.out)
        return {r["stage"]: r for r in self.results["stages"]}

    def test_every_stage_ran_and_the_command_says_so(self):
        self.assertEqual(self.rc, 0, self.out[-4000:])
        rows = self.rows()
        self.assertEqual(sorted(rows), ["a", "b", "c", "d", "e"])
        for st in "abce":
            self.assertEqual(rows[st]["status"], "done", rows[st])
        self.assertEqual(rows["d"]["status"], "skipped")
        with open(os.path.join(self.dir, "results.md")) as f:
            table = f.read()
        for folder in ("a_nominal", "b_zero_shot", "c_fitted", "d_finetune", "e_oracle"):
            self.assertIn("| %s |" % folder, table)
        self.assertIn("J/m vs oracle", table)

    def test_each_stage_wrote_its_folder(self):
        d = self.dir
        for st, folder in (("a", "a_nominal"), ("b", "b_zero_shot"), ("c", "c_fitted"), ("e", "e_oracle")):
            self.assertTrue(os.path.isfile(os.path.join(d, folder, "stage.json")), folder)
        for folder in ("a_nominal", "c_fitted", "e_oracle"):  # the trainings
            for f in ("summary.json", "cpg_params.yaml", "policy.bin"):
                self.assertTrue(os.path.isfile(os.path.join(d, folder, f)), (folder, f))
        for folder in ("b_zero_shot", "c_fitted", "e_oracle"):  # two deploys each in the tank
            for deploy in ("deploy", "deploy_2"):
                for f in ("deploy.bag", "metrics.json"):
                    self.assertTrue(os.path.isfile(os.path.join(d, folder, deploy, f)), (folder, deploy, f))
            self.assertFalse(os.path.isdir(os.path.join(d, folder, "deploy_3")))
        for f in ("bags/hand.bag", "bags/controller.bag", "fitted.xml"):
            self.assertTrue(os.path.isfile(os.path.join(d, "c_fitted", f)), f)
        self.assertFalse(os.path.isdir(os.path.join(d, "d_finetune")))  # skipped: nothing written

    def test_tank_rows_are_scored_with_the_meter(self):
        rows = self.rows()
        for st in "bce":
            self.assertEqual(rows[st]["where"], "tank")
            self.assertEqual(rows[st]["energy_source"], "/fish/power_meter", rows[st])
            with open(os.path.join(self.dir, rows[st]["folder"], "deploy", "metrics.json")) as f:
                m = json.load(f)
            # The fish swam: the meter saw energy, and the episode has a duration.
            self.assertGreater(m["energy_j"], 0.0)
            self.assertGreater(m["duration_s"], 1.0)
            # The row is its two deploys: most of them reached, the mean J/m.
            self.assertEqual(rows[st]["deploy_episodes"], 2)
            each = rows[st]["energy_per_m_each"]
            self.assertEqual(len(each), 2)
            self.assertAlmostEqual(each[0], m["energy_per_m"])
            self.assertAlmostEqual(rows[st]["energy_per_m"], (each[0] + each[1]) / 2)
            self.assertEqual(rows[st]["success"], rows[st]["deploy_successes"] == 2)
        self.assertEqual(rows["a"]["tank_episodes"], 0)
        self.assertEqual(rows["b"]["tank_episodes"], 2)
        self.assertEqual(rows["c"]["tank_episodes"], 4)  # two bags, two deploys
        self.assertGreater(rows["a"]["sim_episodes"], 0)

    def test_a_second_run_reads_the_finished_stages_back(self):
        self.assertEqual(self.rc, 0, self.out[-4000:])
        t0 = time.time()
        rc, out = run(MODEL, self.dir, "--quick", "--skip", "d", timeout=120)
        self.assertEqual(rc, 0, out)
        for st in "abce":
            self.assertIn("stage %s (" % st, out)
            self.assertIn("done before, read back", out)
        self.assertNotIn("roslaunch", out)
        print("second run: %.1f s" % (time.time() - t0))

    def test_stage_d_alone_fails_naming_what_it_needs(self):
        # Without the fine-tuning pieces (train.launch reset:=, the fine-tuning schedule) it names
        # them; with them, it names stage c's missing controller. Either way: exit 1, row failed.
        d = tempfile.mkdtemp(prefix="sim_to_real_d_")
        try:
            rc, out = run(MODEL, d, "--quick", "--skip", "a,b,c,e", timeout=60)
            self.assertEqual(rc, 1, out)
            with open(os.path.join(d, "results.json")) as f:
                rows = {r["stage"]: r for r in json.load(f)["stages"]}
            self.assertEqual(rows["d"]["status"], "failed")
            with open(os.path.join(ROOT, "launch", "train.launch")) as f:
                has_reset = '<arg name="reset"' in f.read()
            if has_reset and os.path.isfile(os.path.join(ROOT, "config", "finetune.yaml")):
                self.assertIn("needs stage c's controller", rows["d"]["message"])
            else:
                self.assertIn("stage d needs", rows["d"]["message"])
                self.assertIn("--skip d", rows["d"]["message"])
            with open(os.path.join(d, "results.md")) as f:
                self.assertIn("Stage d failed", f.read())
        finally:
            shutil.rmtree(d, ignore_errors=True)

    def test_a_fine_tune_that_fails_fails_stage_d_naming_its_log(self):
        # A trainer that dies (here it refuses stage c's controller, a CPG file that is not one)
        # leaves roslaunch ending with 0; the stage must fail, not deploy a training that is not there.
        d = tempfile.mkdtemp(prefix="sim_to_real_dfail_")
        try:
            c = os.path.join(d, "c_fitted")
            os.makedirs(c)
            with open(os.path.join(c, "summary.json"), "w") as f:
                f.write("{}")
            with open(os.path.join(c, "cpg_params.yaml"), "w") as f:
                f.write("not: [a, cpg\n")
            rc, out = run(MODEL, d, "--quick", "--skip", "a,b,c,e", "--time-scale", "4", timeout=300)
            self.assertEqual(rc, 1, out)
            self.assertNotIn("Traceback", out)
            with open(os.path.join(d, "results.json")) as f:
                rows = {r["stage"]: r for r in json.load(f)["stages"]}
            self.assertEqual(rows["d"]["status"], "failed")
            self.assertIn("ended without its results", rows["d"]["message"])
            self.assertIn("finetune_lab.log", rows["d"]["message"])
            self.assertIn("c_fitted", rows["d"]["message"])  # the trainer's own refusal, from its log
            self.assertFalse(os.path.isdir(os.path.join(d, "d_finetune", "deploy")))
        finally:
            shutil.rmtree(d, ignore_errors=True)

    def test_bad_arguments_are_refused_before_anything_runs(self):
        d = tempfile.mkdtemp(prefix="sim_to_real_bad_")
        try:
            rc, out = run(os.path.join(d, "no_such_model.xml"), d, "--quick", timeout=60)
            self.assertEqual(rc, 2, out)
            self.assertIn("no_such_model.xml does not exist", out)
            rc, out = run(MODEL, d, "--skip", "z", timeout=60)
            self.assertEqual(rc, 2, out)
            self.assertIn("--skip: no stage z", out)
            rc, out = run(MODEL, d, "--deploy-episodes", "0", timeout=60)
            self.assertEqual(rc, 2, out)
            self.assertIn("--deploy-episodes 0 must be in [1, 20]", out)
            rc, out = run(MODEL, d, "--train-config", os.path.join(d, "none.yaml"), timeout=60)
            self.assertEqual(rc, 2, out)
            self.assertIn("none.yaml does not exist", out)
            rc, out = run(MODEL, d, "--quick", "--train-config", MODEL, timeout=60)
            self.assertEqual(rc, 2, out)
            self.assertIn("--train-config and --quick", out)
            self.assertEqual(os.listdir(d), [])
        finally:
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "sim_to_real_quick", SimToRealQuick)
