# Task 1's default training (train.launch task:=task1 in process): the compensator's actor starts
# from the hand course law and learns a residual pulled towards it. It sees the track observation
# (distance, course error), is odd under the fish's left-right mirror, and its 40 episodes per round
# are drawn in randomised worlds; each phase is verified in 8 of them as well as the nominal one.
# The mean is K_l * tanh(net(o) - (G / K_l) sin(course error)) with G = 0.1 (docs/sac.md). Task 1,
# seeds 1-5: 100 % of the 36-world robustness grid, nominal 4.85 [4.65, 5.22] J/m (README, "What it achieves";
# how it was found: docs/experiments.md).
#   train_asc --task config/task1.yaml --config config/train_track_prior.yaml --results results/task1_prior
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
  course_prior: 0.1        # rad per rad: the actor's mean starts as the course law -0.1 * course error
  prior_weight: 10         # the pull of the mean towards the law (without it the SAC learns to cancel it)
