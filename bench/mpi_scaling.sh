#!/bin/bash
# ES episodes per second with MPI ranks against threads, back to back on the same machine:
# `mpirun -np N train_asc --threads 1` vs `train_asc --threads N` on the same ES-only schedule
# (phase es0 alone, the paper's ES, population 16: 17 task-1 episodes per generation), REPS times
# alternating, with the load average before each pair. Also prints, from the MPI runs, each
# rank's share of the candidates, the per-generation exchange and claim times in the run and one
# generation's communication alone (docs/mpi.md's model uses them).
#
# --baseline-train-asc PATH adds a third run to every repetition: mpirun of another train_asc (an
# older build, e.g. the static round-robin split before dynamic claims), with its own ratio, so the
# two are compared under the same load.
#
# mpirun's own arguments are --oversubscribe and MPIRUN_ARGS (default `--bind-to none`: OpenMPI
# binds 2 ranks to one core each, and on a machine shared with other work a bound rank cannot
# leave a core that another process is using, while the threads of the other run can; docs/mpi.md).
#
# usage: bench/mpi_scaling.sh [--train-asc PATH] [--ranks N] [--reps R] [--generations G]
#                             [--mpirun-args "ARGS"] [--baseline-train-asc PATH]
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TRAIN_ASC=""
BASELINE=""
RANKS=2
REPS=3
GENERATIONS=12
MPIRUN_ARGS="--bind-to none"
while [ $# -gt 0 ]; do
  case "$1" in
    --train-asc) TRAIN_ASC="$2"; shift 2 ;;
    --ranks) RANKS="$2"; shift 2 ;;
    --reps) REPS="$2"; shift 2 ;;
    --generations) GENERATIONS="$2"; shift 2 ;;
    --mpirun-args) MPIRUN_ARGS="$2"; shift 2 ;;
    --baseline-train-asc) BASELINE="$2"; shift 2 ;;
    *) echo "mpi_scaling.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$TRAIN_ASC" ]; then
  for c in "${ASC_FISH_WS:-$HERE/.ws}/devel/lib/asc_fish/train_asc" "$HERE/build-core/train_asc" "$HERE/build/train_asc"; do
    if [ -x "$c" ]; then TRAIN_ASC="$c"; break; fi
  done
fi
[ -x "$TRAIN_ASC" ] || { echo "mpi_scaling.sh: no train_asc found; give --train-asc PATH" >&2; exit 2; }
[ -z "$BASELINE" ] || [ -x "$BASELINE" ] || { echo "mpi_scaling.sh: --baseline-train-asc '$BASELINE' is not executable" >&2; exit 2; }
command -v mpirun > /dev/null || { echo "mpi_scaling.sh: mpirun not found (bin/install_deps installs openmpi-bin)" >&2; exit 2; }

WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
cat > "$WORK/train.yaml" <<YAML
rounds: 0
es0_generations: $GENERATIONS
es0_search: es
seed: 1
es: {population: 16}
YAML
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rate() {  # episodes per second of training wall-clock, from a results folder
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print('%.1f' % (s['episodes'] / s['wall_clock_s']))" "$1/summary.json"
}
echo "train_asc: $TRAIN_ASC; $GENERATIONS generations of 17 episodes; $RANKS ranks x 1 thread vs $RANKS threads; mpirun $MPIRUN_ARGS"
ratio() { /usr/bin/python3 -c "import sys; print('%.3f' % (float(sys.argv[1]) / float(sys.argv[2])))" "$1" "$2"; }
mpi_run() {  # train_asc, results folder: one MPI training, its log beside the folder
  ASC_FISH_MPI_TIMING=1 mpirun --oversubscribe $MPIRUN_ARGS -np "$RANKS" "$1" --config "$WORK/train.yaml" --threads 1 \
    --quiet --results "$2" > "$2.log"
}
same() { cmp -s "$WORK/threads_$1/episodes.csv" "$2/episodes.csv" && echo identical || echo DIFFERENT; }
[ -z "$BASELINE" ] || echo "baseline: $BASELINE"
for r in $(seq "$REPS"); do
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  "$TRAIN_ASC" --config "$WORK/train.yaml" --threads "$RANKS" --quiet --results "$WORK/threads_$r" > /dev/null
  # The two MPI runs swap places every repetition, so neither always runs later than the threads.
  if [ -n "$BASELINE" ] && [ $((r % 2)) -eq 0 ]; then mpi_run "$BASELINE" "$WORK/base_$r"; fi
  mpi_run "$TRAIN_ASC" "$WORK/mpi_$r"
  if [ -n "$BASELINE" ] && [ $((r % 2)) -eq 1 ]; then mpi_run "$BASELINE" "$WORK/base_$r"; fi
  t="$(rate "$WORK/threads_$r")"
  m="$(rate "$WORK/mpi_$r")"
  line="rep $r (load $load): threads $t episodes/s, mpirun $m episodes/s, ratio $(ratio "$m" "$t"); episodes.csv $(same "$r" "$WORK/mpi_$r")"
  if [ -n "$BASELINE" ]; then
    b="$(rate "$WORK/base_$r")"
    line="$line; baseline mpirun $b episodes/s, ratio $(ratio "$b" "$t"); episodes.csv $(same "$r" "$WORK/base_$r")"
  fi
  echo "$line"
  grep -oh "train_asc: MPI timing.*" "$WORK/mpi_$r.log" || true
done
