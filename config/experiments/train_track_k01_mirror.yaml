# Experiment (2026-12-18): train_track_k01.yaml (task 2, K_l 0.1) with an actor odd under the mirror.
# Task 2: 39 [25, 94] % of the grid (seeds 1-3), +9 to +76 % nominal energy against es0. Written up in
# docs/experiments.md, "An actor odd under the mirror".
#   train_asc --task config/task2.yaml --config config/experiments/train_track_k01_mirror.yaml --results results/task2_mirror
base: train_track_k01.yaml
compensator:
  mirror: true             # the actor is odd under the fish's left-right mirror: no action on course
