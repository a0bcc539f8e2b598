"""Runs this package's executables as child processes: the trainer (for the kill, restart and
bad-parameter rostests) and any node with private parameters (the bad-parameter rostests)."""
import os
import subprocess
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TASK = os.path.join(HERE, "trainer_task.yaml")


def find_node(name):
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        cand = os.path.join(d, "lib", "asc_fish", name)
        if os.path.exists(cand):
            return cand
    raise RuntimeError("cannot find node executable " + name)


_runs = [0]


def trainer_args(**params):
    # A fresh node name each time: private parameters given as _name:=value stay on the server.
    _runs[0] += 1
    args = [find_node("trainer"), "__name:=" + last_name()]
    return args + ["_%s:=%s" % (k, v) for k, v in params.items()]


def last_name():
    """The node name of the last trainer started (its services are /<name>/start, /<name>/stop)."""
    return "trainer_%d_%d" % (os.getpid(), _runs[0])


def run_node(node, *params, timeout=30):
    """Runs `node` under a fresh name with private parameters ("name:=value"); returns (rc, output)."""
    _runs[0] += 1
    args = [find_node(node), "__name:=bad_%s_%d_%d" % (node, os.getpid(), _runs[0])] + ["_" + p for p in params]
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr


class NodeRefusals(unittest.TestCase):
    """The bad-parameter tests of one node (NODE): assert_refused runs it with private parameters and
    expects it to fail printing `needle`."""
    NODE = None

    def assert_refused(self, needle, *params):
        rc, out = run_node(self.NODE, *params)
        self.assertNotEqual(rc, 0, out)
        self.assertIn(needle, out)


def start(log_path, **params):
    log = open(log_path, "w")
    return subprocess.Popen(trainer_args(**params), stdout=log, stderr=subprocess.STDOUT), log


def run(timeout, **params):
    p = subprocess.run(trainer_args(**params), capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr
