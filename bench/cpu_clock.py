#!/usr/bin/python3
"""Runs a Python benchmark with time.perf_counter replaced by this process's CPU time, so that a
peer that reports work per wall-clock second reports work per CPU second instead: comparable with
Google Benchmark's CPU-time figures on a shared machine, where wall time depends on the load.
Only for single-threaded peers (the CPU time of every thread of the process is counted).
usage: bench/cpu_clock.py SCRIPT [ARGS...]
   e.g. bench/cpu_clock.py /work/shared/peers/sac_torch_update.py 18 4 256 5"""
import runpy
import sys
import time

if len(sys.argv) < 2:
    sys.exit(__doc__)
time.perf_counter = time.process_time
sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name="__main__")
