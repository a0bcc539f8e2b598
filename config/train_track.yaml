# The schedule whose compensator steers on the course alone (docs/robustness.md, "The track
# observation"): as config/train_steer.yaml (the course term of the learning reward, 40 compensator
# episodes per round drawn in randomised worlds, each phase verified in 8 of them as well as the
# nominal one, a small first spread and temperature), with the "track" observation: the distance and
# the filtered course error, what the hand course law reads. Nothing that swings with the tail beat
# (heading error, body-frame speeds, yaw rate) reaches the policy, so its output does not add to the
# wave. Task 1, seeds 1-3: 97.2 [66.7, 97.2] % of the grid at -5.7 to +3.4 % nominal energy per metre
# against the run's es0 CPG (steer: 88.9 [86.1, 91.7] % at +7 to +10 %).
#   train_asc --task config/task1.yaml --config config/train_track.yaml --results results/task1_track
#   roslaunch asc_fish train.launch task:=task1 train_config:=$(rospack find asc_fish)/config/train_track.yaml
# Task 2 needs K_l = 0.1 rad: config/train_track_k01.yaml.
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
