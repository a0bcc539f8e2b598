"""Runs the trainer node as a child process (for the kill and bad-parameter rostests)."""
import os
import subprocess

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
    args = [find_node("trainer"), "__name:=trainer_%d_%d" % (os.getpid(), _runs[0])]
    return args + ["_%s:=%s" % (k, v) for k, v in params.items()]


def start(log_path, **params):
    log = open(log_path, "w")
    return subprocess.Popen(trainer_args(**params), stdout=log, stderr=subprocess.STDOUT), log


def run(timeout, **params):
    p = subprocess.run(trainer_args(**params), capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr
