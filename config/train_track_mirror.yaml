# config/train_track.yaml with an actor odd under the fish's left-right mirror (docs/robustness.md,
# "An actor odd under the mirror"; docs/sac.md): the compensator's mean action is 0 on course, so
# the ES rounds cannot tune the CPG around a constant offset. Task 1, seeds 1-5: the final's CPG
# alone goes straight in every run (2.4-2.5 % nominal deviation; track: 13-16 % in 3 of 5), nominal
# 4.91 [4.69, 5.04] J/m (track: 5.05 [4.60, 5.26]); grid success 94.4 [61.1, 100] % (track: 97.2
# [66.7, 97.2] %), seed 5 reaching all 36 worlds. Not the default: the success spread is as wide.
#   train_asc --task config/task1.yaml --config config/train_track_mirror.yaml --results results/task1_mirror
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
  k_l: 0.02                # rad; paper: 0.01 - 0.03
  hidden: [32, 32]
  lr: 0.001
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  update_after: 1000
  observation: track       # 3 entries: distance, course error (cos, sin)
  course_weight: 0.5
  initial_alpha: 0.01      # the reward is about 0.1 per tick: a temperature of 1 drowns it
  initial_log_std: -3      # the first exploring actions spread by 5 % of K_l, not the whole box
  mirror: true             # the actor is odd under the fish's left-right mirror: no action on course
