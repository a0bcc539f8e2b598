# The schedule that makes the compensator steer (docs/robustness.md, "A compensator that can steer"):
# the course observation, a learning reward that pays for a small course error, twice the
# compensator episodes of config/train.yaml and a faster learner, within 834 episodes. Use it with a
# randomisation file whose `phases` is `compensator` (the ES phases stay nominal):
#   train_asc --task config/task1.yaml --config config/train_course.yaml \
#       --randomisation config/randomisation_compensator.yaml --results results/task1_course
rounds: 3
es0_generations: 30        # 30 x 17 = 510 episodes
es0_search: scan
es_generations: 4          # 4 x 17 = 68 episodes per round
compensator_episodes: 40   # per round
updates_per_tick: 1
seed: 1
threads: 2
es:
  population: 16
  sigma: 0.03
  learning_rate: 0.02
  weight_decay: 0.0
  mirrored: true
  rank_shaping: true
compensator:
  algorithm: sac
  k_l: 0.02                # rad; paper: 0.01 - 0.03
  hidden: [32, 32]
  lr: 0.001
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  update_after: 1000
  observation: course
  course_weight: 0.5
