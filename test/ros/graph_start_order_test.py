#!/usr/bin/python3
"""The lockstep graph started in any order: the simulator, cpg_global, sac_compensator, servo_mux and
a graph trainer (autostart) are launched with a delay each (random, or given), under CPU load, and
every run must train the schedule of test/ros/trainer_start_order.yaml (three lockstep episodes, each
begun by a simulator reset) to the same episodes.csv as every other run: no stall, and no episode
that lost its first state.

Each run is its own roslaunch on its own master port (a fresh graph, as on a lab PC), bounded in
wall time; a run that overruns is a stall and its log's last lockstep warnings are printed.

  rostest asc_fish graph_start_order.test            # 20 runs (ASC_FISH_LONG=1: 100)
  graph_start_order_test.py --runs 5 --delays sim=8,mux=8   # by hand: a chosen order
  graph_start_order_test.py --runs 20 --max-delay 4 --load 2
"""
import argparse
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

NODES = ("sim", "cpg", "sac", "mux", "trainer")
TRAIN_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "trainer_start_order.yaml")

# The launch file of one run; {delay_X} is a launch-prefix that sleeps before the node starts.
LAUNCH = """<launch>
  <param name="/use_sim_time" value="true"/>
  <node pkg="asc_fish" type="mujoco_fish_sim" name="mujoco_fish_sim" required="true" {delay_sim}>
    <rosparam command="load" file="$(find asc_fish)/config/sim.yaml"/>
    <param name="mode" value="lockstep"/>
  </node>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global" required="true" {delay_cpg}>
    <rosparam command="load" file="$(find asc_fish)/config/cpg_global.yaml"/>
    <param name="params_file" value="$(find asc_fish)/config/cpg_hand_gait.yaml"/>
  </node>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" required="true" {delay_sac}>
    <rosparam command="load" file="$(find asc_fish)/config/sac.yaml"/>
    <param name="wait_for_state" value="true"/>
  </node>
  <node pkg="asc_fish" type="servo_mux" name="servo_mux" required="true" {delay_mux}>
    <rosparam command="load" file="$(find asc_fish)/config/servo_mux.yaml"/>
    <param name="compensation_wait" value="1.0"/>
    <param name="restart_on_clock_jump" value="true"/>
  </node>
  <node pkg="asc_fish" type="trainer" name="trainer" required="true" output="screen" {delay_trainer}>
    <param name="task" value="$(find asc_fish)/test/ros/trainer_task.yaml"/>
    <param name="train_config" value="{train_config}"/>
    <param name="results_dir" value="{results}"/>
    <param name="demo" value="false"/>
    <param name="backend" value="graph"/>
    <param name="episode_timeout" value="{episode_timeout}"/>
    <param name="service_wait" value="60.0"/>
  </node>
</launch>
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def prefix(delay):
    if delay <= 0.0:
        return ""
    return "launch-prefix=\"bash -c 'sleep %.2f; $0 $@'\"" % delay


def stop(proc):
    """Ends the run's roslaunch and everything it started (its own process group)."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, 15), (signal.SIGTERM, 5), (signal.SIGKILL, 5)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(wait)
            return
        except subprocess.TimeoutExpired:
            pass


def run_once(delays, workdir, run_limit, episode_timeout):
    """One launch with these delays (s per node). Returns (outcome, episodes.csv text, log tail)."""
    results = os.path.join(workdir, "results")
    launch = os.path.join(workdir, "graph.launch")
    with open(launch, "w") as f:
        f.write(LAUNCH.format(results=results, episode_timeout=episode_timeout, train_config=TRAIN_CONFIG,
                              **{"delay_" + n: prefix(delays[n]) for n in NODES}))
    port = free_port()
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    env["ROS_LOG_DIR"] = os.path.join(workdir, "log")
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    log_path = os.path.join(workdir, "roslaunch.out")
    with open(log_path, "w") as log:
        proc = subprocess.Popen(["roslaunch", "-p", str(port), launch], stdout=log, stderr=subprocess.STDOUT,
                                env=env, start_new_session=True)
        try:
            proc.wait(run_limit)
            overran = False
        except subprocess.TimeoutExpired:
            overran = True
            with open(os.path.join(workdir, "graph_at_stall.txt"), "w") as d:
                for node in ("/mujoco_fish_sim", "/cpg_global", "/sac_compensator", "/servo_mux", "/trainer"):
                    subprocess.run(["rosnode", "info", node], stdout=d, stderr=subprocess.STDOUT, env=env, timeout=30)
        stop(proc)
    with open(log_path, errors="replace") as f:
        text = f.read()
    csv_path = os.path.join(results, "episodes.csv")
    done = os.path.exists(os.path.join(results, "summary.json")) and os.path.exists(csv_path)
    csv = open(csv_path).read() if os.path.exists(csv_path) else ""
    if done:
        outcome = "done"
    elif overran or "timed out" in text:
        outcome = "stall"
    else:
        outcome = "failed"
    interesting = [l for l in text.splitlines()
                   if "lockstep" in l or "timed out" in l or "failed" in l or "same stamp" in l or "died" in l]
    return outcome, csv, "\n".join(interesting[-8:])


def start_load(cpus):
    """stress-ng on `cpus` workers for as long as the runs take (every core busy, as a loaded lab PC)."""
    if cpus <= 0:
        return None
    if not shutil.which("stress-ng"):
        print("graph_start_order: stress-ng not installed (bin/install_deps): running without load", flush=True)
        return None
    return subprocess.Popen(["stress-ng", "--cpu", str(cpus), "--quiet"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def run_all(runs, seed, max_delay, fixed, load, run_limit, episode_timeout, keep=False):
    """Returns a list of (delays, outcome, same_as_first, log_tail)."""
    rng = random.Random(seed)
    stress = start_load(load)
    out = []
    reference = None
    try:
        for i in range(runs):
            delays = {n: round(rng.uniform(0.0, max_delay), 2) for n in NODES}
            delays.update(fixed)
            order = " < ".join("%s %.1f" % (n, delays[n]) for n in sorted(NODES, key=lambda n: delays[n]))
            workdir = tempfile.mkdtemp(prefix="asc_start_order_")
            t0 = time.time()
            outcome, csv, tail = run_once(delays, workdir, run_limit, episode_timeout)
            same = None
            if outcome == "done":
                if reference is None:
                    reference = csv
                same = csv == reference
            print("run %2d: %-6s %s in %5.1f s (wall): %s" %
                  (i + 1, outcome, "" if same is None else ("same episodes" if same else "EPISODES DIFFER"),
                   time.time() - t0, order), flush=True)
            if outcome != "done" or same is False:
                print("  " + tail.replace("\n", "\n  "), flush=True)
                print("  kept: " + workdir, flush=True)
            elif not keep:
                shutil.rmtree(workdir, ignore_errors=True)
            out.append((delays, outcome, same, tail))
    finally:
        if stress:
            stop(stress)
    return out


def parse_delays(text):
    fixed = {}
    for item in filter(None, text.split(",")):
        name, value = item.split("=")
        if name not in NODES:
            raise SystemExit("--delays: unknown node '%s' (one of %s)" % (name, ", ".join(NODES)))
        fixed[name] = float(value)
    return fixed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-delay", type=float, default=4.0, help="wall s: each node starts after U(0, this)")
    ap.add_argument("--delays", default="", help="fixed delays, e.g. sim=8,mux=8 (the others random)")
    ap.add_argument("--load", type=int, default=2, help="stress-ng --cpu workers during the runs (0: none)")
    ap.add_argument("--run-limit", type=float, default=150.0, help="wall s per run before it counts as a stall")
    ap.add_argument("--keep", action="store_true", help="keep every run's folder")
    a = ap.parse_args()
    res = run_all(a.runs, a.seed, a.max_delay, parse_delays(a.delays), a.load, a.run_limit, 60.0, a.keep)
    bad = [r for r in res if r[1] != "done" or r[2] is False]
    print("%d runs: %d done, %d stalled, %d failed, %d with other episodes" %
          (len(res), sum(r[1] == "done" for r in res), sum(r[1] == "stall" for r in res),
           sum(r[1] == "failed" for r in res), sum(r[2] is False for r in res)))
    return 1 if bad else 0


class GraphStartOrderTest(unittest.TestCase):
    """Under rostest: ~runs random orders (ASC_FISH_LONG=1: ~long_runs), every one must train to the
    same episodes as the first."""

    def test_every_start_order_trains_the_same_episodes(self):
        long_mode = os.environ.get("ASC_FISH_LONG", "") == "1"
        runs = rospy.get_param("~long_runs" if long_mode else "~runs")
        res = run_all(runs, rospy.get_param("~seed", 1), rospy.get_param("~max_delay", 4.0), {},
                      rospy.get_param("~load", 2), rospy.get_param("~run_limit", 90.0), 60.0)
        stalled = [r[0] for r in res if r[1] == "stall"]
        failed = [r[0] for r in res if r[1] == "failed"]
        differ = [r[0] for r in res if r[2] is False]
        self.assertEqual(len(res), runs)
        self.assertEqual(stalled, [], "runs that stalled (node: start delay in s)")
        self.assertEqual(failed, [], "runs whose training failed")
        self.assertEqual(differ, [], "runs that trained other episodes than the first run")


if __name__ == "__main__":
    if any(a.startswith("__name:=") for a in sys.argv):
        import rospy
        import rostest
        rospy.init_node("graph_start_order_test")
        rostest.rosrun("asc_fish", "graph_start_order", GraphStartOrderTest)
    else:
        sys.exit(main())
