# Experiment (2026-12-18): the track observation (the distance and the filtered course error, what
# the hand course law reads; nothing that swings with the tail beat), otherwise train_steer.yaml.
# Task 1: 97 [67, 97] % of the grid (seeds 1-5) at 5.05 [4.60, 5.26] J/m nominal. Written up in
# docs/experiments.md, "The track observation".
#   train_asc --task config/task1.yaml --config config/experiments/train_track.yaml --results results/task1_track
base: train_steer.yaml
compensator:
  observation: track       # 3 entries: distance, course error (cos, sin)
