# The schedule that makes the compensator steer (docs/robustness.md, "A compensator that can steer"):
# the course observation, a learning reward that pays for a small course error, twice the
# compensator episodes of config/train.yaml and a faster learner, within 834 training episodes, and
# each phase verified in 8 randomised worlds as well as the nominal one. Its randomisation file
# draws only the compensator episodes (phases: compensator: the ES phases stay nominal):
#   train_asc --task config/task1.yaml --config config/train_course.yaml --results results/task1_course
#   roslaunch asc_fish train.launch task:=task1 train_config:=$(rospack find asc_fish)/config/train_course.yaml
rounds: 3
es0_generations: 30        # 30 x 17 = 510 episodes
es0_search: scan
es_generations: 4          # 4 x 17 = 68 episodes per round
compensator_episodes: 40   # per round
verify_worlds: 8           # each phase verified in the nominal world and 8 drawn from the randomisation
                           # file (7 x 9 = 63 episodes beside the 834 of training): the best verified
                           # controller is the one that reaches the target most often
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
  k_l: 0.02                # rad; paper: 0.01 - 0.03
  hidden: [32, 32]
  lr: 0.001
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  update_after: 1000
  observation: course
  course_weight: 0.5
