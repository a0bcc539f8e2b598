# Experiment (2026-12-16): the steer observation (the fish's motion over ground and its course error,
# no joint states: no loop through the servos) with a small first spread and temperature, otherwise
# train_course.yaml. Task 1: 89 [86, 92] % of the grid (seeds 1-3), +7 to +10 % nominal energy.
# Written up in docs/experiments.md, "The steer observation".
#   train_asc --task config/task1.yaml --config config/experiments/train_steer.yaml --results results/task1_steer
base: train_course.yaml
compensator:
  observation: steer       # 8 entries: distance, heading error, speeds, yaw rate, course error
  initial_alpha: 0.01      # the reward is about 0.1 per tick: a temperature of 1 drowns it
  initial_log_std: -3      # the first exploring actions spread by 5 % of K_l, not the whole box
