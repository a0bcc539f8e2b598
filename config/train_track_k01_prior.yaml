# Task 2's default training (train.launch task:=task2 in process): train_track_prior.yaml with
# K_l = 0.1 rad (task 2's arc gait turns faster than 0.02 rad can correct) and the course law of
# G = 1 rad per rad, which reaches all 36 worlds of task 2's grid at K_l 0.1. Seeds 1-5: 100 [97.2,
# 100] % of the grid, nominal 5.48 [5.08, 5.73] J/m (README, "What it achieves").
#   train_asc --task config/task2.yaml --config config/train_track_k01_prior.yaml --results results/task2_prior
base: train_track_prior.yaml
compensator:
  k_l: 0.1                 # rad: above the paper's 0.01 - 0.03, measured necessary for task 2
  course_weight: 1.0       # the 2.5 cm radius pays for precision
  course_prior: 1.0        # rad per rad: the course law at K_l 0.1 that reaches every world of the grid
  prior_weight: 100        # the pull of the mean towards the law (10: 89-100 % of the grid)
