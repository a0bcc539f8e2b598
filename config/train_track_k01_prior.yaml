# config/train_track_k01_mirror.yaml (task 2, K_l 0.1) with the hand course law as the actor's prior
# (docs/robustness.md, "The course law as the actor's prior"): G = 1 rad per rad, the law that
# reaches all 36 worlds of task 2's grid at K_l 0.1 (0 % at 0.02, 36 % at 0.05). train.launch
# task:=task2's default in process. Seeds 1-5: 100 [97.2, 100] % of the grid (ES alone
# randomised: 3-8 %), nominal 5.48 [5.08, 5.73] J/m (the nominal train.yaml: 5.59 [5.37, 5.81]).
# The law alone on the same CPGs reaches 100 % at 4.79-5.18 J/m: the learnt residual adds no
# robustness (it buys 9-10 % speed for 6-10 % more J/m, as eq. 7-8 pays it to).
#   train_asc --task config/task2.yaml --config config/train_track_k01_prior.yaml --results results/task2_prior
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
  observation: track       # 3 entries: distance, course error (cos, sin)
  course_weight: 1.0       # the 2.5 cm radius pays for precision (steer: 69 % of the grid at 1, 47 % at 0.5)
  initial_alpha: 0.01      # the reward is about 0.1 per tick: a temperature of 1 drowns it
  initial_log_std: -3      # the first exploring actions spread by 5 % of K_l, not the whole box
  mirror: true             # the actor is odd under the fish's left-right mirror: no action on course
  course_prior: 1.0        # rad per rad: the course law at K_l 0.1 that reaches every world of the grid
  prior_weight: 100        # the pull of the mean towards the law (10: 89-100 % of the grid; see docs/robustness.md)
