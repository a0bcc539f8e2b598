#!/bin/bash
# ES episodes per second with MPI ranks against threads, back to back on the same machine:
# `mpirun -np N train_asc --threads 1` vs `train_asc --threads N` on the same ES-only schedule
# (phase es0 alone, the paper's ES, population 16: 17 task-1 episodes per generation), REPS times
# alternating, with the load average before each pair. Also prints, from the MPI runs, the
# per-generation exchange time in the run and the exchange alone (docs/mpi.md's model uses both).
#
# mpirun's own arguments are --oversubscribe and MPIRUN_ARGS (default `--bind-to none`: OpenMPI
# binds 2 ranks to one core each, and on a machine shared with other work a bound rank cannot
# leave a core that another process is using, while the threads of the other run can; docs/mpi.md).
#
# usage: bench/mpi_scaling.sh [--train-asc PATH] [--ranks N] [--reps R] [--generations G]
#                             [--mpirun-args "ARGS"]
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TRAIN_ASC=""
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
    *) echo "mpi_scaling.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$TRAIN_ASC" ]; then
  for c in "${ASC_FISH_WS:-$HERE/.ws}/devel/lib/asc_fish/train_asc" "$HERE/build-core/train_asc" "$HERE/build/train_asc"; do
    if [ -x "$c" ]; then TRAIN_ASC="$c"; break; fi
  done
fi
[ -x "$TRAIN_ASC" ] || { echo "mpi_scaling.sh: no train_asc found; give --train-asc PATH" >&2; exit 2; }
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
for r in $(seq "$REPS"); do
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  "$TRAIN_ASC" --config "$WORK/train.yaml" --threads "$RANKS" --quiet --results "$WORK/threads_$r" > /dev/null
  ASC_FISH_MPI_TIMING=1 mpirun --oversubscribe $MPIRUN_ARGS -np "$RANKS" "$TRAIN_ASC" --config "$WORK/train.yaml" --threads 1 \
    --quiet --results "$WORK/mpi_$r" > "$WORK/mpi_$r.log"
  t="$(rate "$WORK/threads_$r")"
  m="$(rate "$WORK/mpi_$r")"
  same="$(cmp -s "$WORK/threads_$r/episodes.csv" "$WORK/mpi_$r/episodes.csv" && echo identical || echo DIFFERENT)"
  echo "rep $r (load $load): threads $t episodes/s, mpirun $m episodes/s, ratio $(/usr/bin/python3 -c "print('%.3f' % ($m / $t))"); episodes.csv $same"
  grep "MPI timing" "$WORK/mpi_$r.log" || true
done
