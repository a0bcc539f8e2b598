# Experiment (2026-12-18): train_track.yaml with an actor odd under the fish's left-right mirror
# (docs/sac.md): its mean action is 0 on course. Task 1: the final's CPG alone goes straight in all 5
# runs, 4.91 [4.69, 5.04] J/m nominal, 94 [61, 100] % of the grid (seeds 1-5). Written up in
# docs/experiments.md, "An actor odd under the mirror".
#   train_asc --task config/task1.yaml --config config/experiments/train_track_mirror.yaml --results results/task1_mirror
base: train_track.yaml
compensator:
  mirror: true             # the actor is odd under the fish's left-right mirror: no action on course
