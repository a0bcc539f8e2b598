# Task 1 of the paper: swim straight from (0, 0) to (4, 0). Layout: docs/cpg_es.md.
name: task1
start: {x: 0.0, y: 0.0, yaw: 0.0}   # nose position (m) and heading (rad)
targets: [[4.0, 0.0]]               # m
reach_radius: 0.1                   # m, nose to target
time_limit: 40.0                    # s (the hand gait needs about 21 s)
reward: {v_cap: 0.22, beta: 0.05}   # eq. 7-8: v_o (m/s), beta (m/s per W): README "Training"
train_config: train_track_prior.yaml  # the shipped training config (every tool and both backends of train.launch)
