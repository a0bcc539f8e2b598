# bin/run_sim_to_real --quick (test/ros/sim_to_real_quick.test): the shipped task-1 schedule
# (config/train_track_prior.yaml) cut to a smoke test of the loop's plumbing: es0 (2 x 5 episodes),
# sac1 (3), es1 (1 x 5), verified in the nominal world only. What it trains is not a controller to
# judge: the loop's numbers come from the shipped schedules.
rounds: 1
es0_generations: 2
es0_search: es
es_generations: 1
compensator_episodes: 3
verify_worlds: 0
updates_per_tick: 1
seed: 1
threads: 2
es:
  population: 4
  sigma: 0.03
  learning_rate: 0.02
  mirrored: true
  rank_shaping: true
compensator:
  algorithm: sac
  k_l: 0.02
  hidden: [32, 32]
  lr: 0.001
  batch_size: 32
  update_after: 64
  observation: track
  course_weight: 0.5
  initial_alpha: 0.01
  initial_log_std: -3
  mirror: true
  course_prior: 0.1
  prior_weight: 10
