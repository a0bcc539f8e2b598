#!/usr/bin/python3
"""Every command-line tool reads its flags the same way (core util/tool_args.h, ToolArgs).

For each tool: --help prints a usage on stdout and exits 0; an unknown flag exits 2 naming it, before
any work is done; a flag without its value exits 2 naming the flag. For the tools whose values are
checked here, a bad value exits 2 naming the flag and the value. Nothing here swims or trains: every
call is refused (or helped) before the tool reads a file.
"""
import subprocess
import unittest

import rostest

from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

TOOLS = ["train_asc", "swim_gait", "evaluate_gait", "render_episode", "optimize_cpg", "fit_model", "sysid_synthetic",
         "simulate_fish_bag", "evaluate_robustness", "train_path", "evaluate_paths", "evaluate_family", "train_family", "swim_back_spread"]

# tool, arguments, what the refusal must say (after "<tool>: ")
BAD_VALUES = [
    ("render_episode", ["--trajectory", "t.csv", "--out", "o", "--width", "8"], "--width needs a whole number in [16, 4096], got '8'"),
    ("render_episode", ["--trajectory", "t.csv", "--out", "o", "--target", "1;2"], "--target needs X,Y"),
    ("render_episode", ["--out", "o"], "--trajectory is required"),
    ("optimize_cpg", ["--task", "t.yaml", "--out", "o.yaml", "--population", "15"], "--population = 15 must be even"),
    ("optimize_cpg", ["--task", "t.yaml", "--out", "o.yaml", "--sigma", "0"], "--sigma needs a number in [1e-09, 1], got '0'"),
    ("optimize_cpg", ["--out", "o.yaml"], "--task is required"),
    ("fit_model", ["--threads", "x", "a.bag"], "--threads needs a whole number in [1, 256], got 'x'"),
    ("fit_model", ["--delays", "1,-1", "a.bag"], "--delays needs whole numbers in [0, 100], got '-1'"),
    ("fit_model", [], "no recordings given"),
    ("simulate_fish_bag", ["--out", "b.bag", "--seconds", "nan"], "--seconds needs a number in [0.1, 3600], got 'nan'"),
    ("simulate_fish_bag", ["--out", "b.bag", "--gait", "slow"], "--gait must be hand, fast or unseen, got 'slow'"),
    ("simulate_fish_bag", ["--gait", "hand"], "--out BAG is required"),
    ("swim_gait", ["--amp", "0.1,0.2"], "--amp needs 4 numbers, got '0.1,0.2'"),
    ("swim_gait", ["--freq", "fast"], "--freq needs a number, got 'fast'"),
    ("sysid_synthetic", ["--horizons", "5,x"], "--horizons needs seconds > 0 or 'none', got 'x'"),
    ("swim_back_spread", ["--results", "d", "--start-tolerance", "0"], "--start-tolerance needs a number in [1e-06, 100], got '0'"),
    ("swim_back_spread", ["--results", "d", "--tracker-seed", "-1"], "--tracker-seed needs a whole number in [0, 1000000], got '-1'"),
    ("swim_back_spread", ["--tracker"], "--results DIR is required"),
]


def call(tool, args):
    p = subprocess.run([find_node(tool)] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=30)
    return p.returncode, p.stdout, p.stderr


class ToolFlags(unittest.TestCase):
    def test_help_is_a_usage_on_stdout(self):
        for tool in TOOLS:
            rc, out, err = call(tool, ["--help"])
            self.assertEqual(rc, 0, "%s --help: %s" % (tool, err))
            self.assertTrue(out.startswith("usage: %s" % tool), "%s --help printed: %r" % (tool, out[:200]))
            self.assertIn("--", out, tool)

    def test_an_unknown_flag_is_named(self):
        for tool in TOOLS:
            rc, out, err = call(tool, ["--no-such-flag", "1"])
            self.assertEqual(rc, 2, "%s: %s%s" % (tool, out, err))
            self.assertIn("%s: unknown argument '--no-such-flag'" % tool, err, tool)
            self.assertIn("usage: %s" % tool, err, tool)

    def test_a_flag_without_its_value_is_named(self):
        for tool, flag in [("render_episode", "--out"), ("optimize_cpg", "--task"), ("fit_model", "--model"),
                           ("simulate_fish_bag", "--out"), ("swim_gait", "--seconds"), ("sysid_synthetic", "--threads")]:
            rc, _, err = call(tool, [flag])
            self.assertEqual(rc, 2, "%s %s: %s" % (tool, flag, err))
            self.assertIn("%s: %s needs a value" % (tool, flag), err)

    def test_a_bad_value_is_named_with_its_flag(self):
        for tool, args, why in BAD_VALUES:
            rc, out, err = call(tool, args)
            self.assertEqual(rc, 2, "%s %s: %s%s" % (tool, args, out, err))
            self.assertIn("%s: %s" % (tool, why), err, "%s %s" % (tool, args))


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "tool_flags", ToolFlags)
