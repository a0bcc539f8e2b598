# Adversarial Structured Control training schedule (docs/training.md); the base of the experiments in
# config/experiments/.
# Phase es0: ES on the CPG, compensator off; then `rounds` x (compensator phase, ES phase).
rounds: 3
es0_generations: 30        # 30 x 17 = 510 episodes
es0_search: scan           # es0's optimiser: scan = 3 generations of structured scan (frequency x lag,
                           # amplitude x offset, refinement), then the mirrored ES from the best point;
                           # es = the paper's mirrored ES alone (docs/cpg_es.md: why scan is the default)
es_generations: 6          # 6 x 17 = 102 episodes per round
compensator_episodes: 20   # per round
updates_per_tick: 1
seed: 1
threads: 2
es:
  population: 16           # mirrored pairs: 8 directions
  sigma: 0.03              # in units of each parameter's half range (docs/cpg_es.md: why)
  learning_rate: 0.02
  weight_decay: 0.0
  mirrored: true
  rank_shaping: true
compensator:
  algorithm: sac           # sac | ddpg
  k_l: 0.02                # rad; paper: 0.01 - 0.03
  hidden: [32, 32]
  lr: 0.0003
  batch_size: 256
  gamma: 0.99
  tau: 0.005
  update_after: 1000
  observation: heading     # heading (the paper's 18 entries) | course (+ the filtered course error:
                           # docs/experiments.md, "a compensator that can steer")
  course_weight: 0.0       # course only: learning reward = eq. 7 - course_weight * |course error| (rad)
