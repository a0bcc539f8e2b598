#!/usr/bin/python3
"""The chaos soak's short mode: bin/soak for 30 s (2 minutes in the long suite, ASC_FISH_LONG=1):
run.launch driver:=sim swims while its controllers are killed, all four nodes stalled and junk
commands arrive on fish/cpg_command and fish/compensation (zero and far-future stamps too), and every
servo command must keep the mux's contract (docs/reliability.md)."""
import os
import subprocess
import sys
import unittest

SOAK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bin", "soak")


class SoakShort(unittest.TestCase):
    def test_chaos_keeps_every_servo_command_in_contract(self):
        # The suite: 30 s of chaos (about 8 actions) after 5 s of swimming; the long suite: 2 minutes.
        minutes, warmup = ("2", "20") if os.environ.get("ASC_FISH_LONG", "") == "1" else ("0.5", "5")
        out = subprocess.run(["/usr/bin/python3", SOAK, "--minutes", minutes, "--warmup", warmup, "--seed", "2"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
        print(out.stdout)
        self.assertIn("servo commands checked", out.stdout)
        self.assertEqual(out.returncode, 0, out.stdout[-3000:])


if __name__ == "__main__":
    import rostest
    rostest.rosrun("asc_fish", "soak", SoakShort, sys.argv)
