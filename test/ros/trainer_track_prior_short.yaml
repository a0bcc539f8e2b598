# config/train_track_prior.yaml (task 1's shipped training config: track observation, mirror,
# course prior, randomised) with a short schedule for the graph-vs-in-process rostest
# (trainer_graph_shipped.test): only rounds, es0_generations, es_generations and
# compensator_episodes differ, and the randomisation file's path (relative to this folder).
rounds: 1
es0_generations: 4         # the fewest es0_search scan allows (3 scan generations, then ES)
es0_search: scan
es_generations: 1
compensator_episodes: 2
verify_worlds: 8           # each phase verified in the nominal world and 8 drawn from the randomisation
                           # file (here 3 x 9 = 27 episodes)
updates_per_tick: 1
seed: 1
threads: 2
randomisation: ../../config/randomisation_compensator.yaml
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
