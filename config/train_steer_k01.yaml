# The schedule whose compensator steers without a loop through the servos (docs/robustness.md,
# "The steer observation"): as config/train_course.yaml (the course term of the learning reward,
# 40 compensator episodes per round drawn in randomised worlds, each phase verified in 8 of them as
# well as the nominal one), with the "steer" observation (the fish's motion over ground and its
# course error, no joint states) and an actor whose first exploring spread is small:
#   train_asc --task config/task2.yaml --config config/train_steer_k01.yaml --results results/task2_steer
#   roslaunch asc_fish train.launch task:=task2 train_config:=$(rospack find asc_fish)/config/train_steer_k01.yaml
# Task 2 (its arc gait turns 4.5 deg/s, 0.02 rad only 2.25 deg/s) needs K_l = 0.1 rad, which this
# file gives, and a course weight of 1; otherwise it is config/train_steer.yaml.
rounds: 3
es0_generations: 30        # 30 x 17 = 510 episodes
es0_search: scan
es_generations: 4          # 4 x 17 = 68 episodes per round
compensator_episodes: 40   # per round
verify_worlds: 8           # each phase verified in the nominal world and 8 drawn from the randomisation
                           # file (7 x 9 = 63 episodes beside the 834 of training)
updates_per_tick: 1
seed: 1
threads: 2
randomisation: randomisation_compensator.yaml   # relative to this file's folder
es:
  population: 16
  sigma: 0.03
  learning_rate: 0.02
  weight_decay: 0.0
  mirrored: true
  rank_shaping: true
compensator:
  algorithm: sac
  k_l: 0.1                 # rad: above the paper's 0.01 - 0.03, measured necessary for task 2
  hidden: [32, 32]
  lr: 0.001
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  update_after: 1000
  observation: steer       # 8 entries: distance, heading error, speeds, yaw rate, course error
  course_weight: 1.0       # task 2's 2.5 cm radius pays for precision: 69 % of the grid, 47 % at 0.5
  initial_alpha: 0.01      # the reward is about 0.1 per tick: a temperature of 1 drowns it
  initial_log_std: -3      # the first exploring actions spread by 5 % of K_l, not the whole box
