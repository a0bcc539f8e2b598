# Experiment (2026-12-16): train_steer.yaml for task 2, whose arc gait turns 4.5 deg/s where 0.02 rad
# corrects only 2.25 deg/s: K_l = 0.1 rad and a course weight of 1. Task 2: 69 [64, 78] % of the grid
# (seeds 1-3; 47 % at course weight 0.5). Written up in docs/experiments.md, "The steer observation".
#   train_asc --task config/task2.yaml --config config/experiments/train_steer_k01.yaml --results results/task2_steer
base: train_steer.yaml
compensator:
  k_l: 0.1                 # rad: above the paper's 0.01 - 0.03, measured necessary for task 2
  course_weight: 1.0       # task 2's 2.5 cm radius pays for precision
