# config/train_track_mirror.yaml with the hand course law as the actor's prior (docs/robustness.md,
# "The course law as the actor's prior"; docs/sac.md): the mean is K_l * tanh(net(o) - (G / K_l)
# sin(course error)) with G = 0.1, and the residual net(o) is pulled towards 0 (prior_weight).
# train.launch task:=task1's default in process. Task 1, seeds 1-5: 100 % of the 36-world grid in
# every run (ES alone randomised: 11-19 %), nominal 4.85 [4.65, 5.22] J/m (-3.4 to +4.3 % against
# es0). The law alone on the same CPGs does as well: the pull holds the learnt residual at nothing.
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
