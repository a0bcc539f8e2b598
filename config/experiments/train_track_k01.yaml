# Experiment (2026-12-18): train_track.yaml for task 2: K_l = 0.1 rad and a course weight of 1.
# Task 2: 58 [22, 92] % of the grid (seeds 1-3) at +14 to +67 % nominal energy. Written up in
# docs/experiments.md, "The track observation".
#   train_asc --task config/task2.yaml --config config/experiments/train_track_k01.yaml --results results/task2_track
base: train_track.yaml
compensator:
  k_l: 0.1                 # rad: above the paper's 0.01 - 0.03, measured necessary for task 2
  course_weight: 1.0       # the 2.5 cm radius pays for precision
