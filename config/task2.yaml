# Task 2 of the paper: from (0, 0), heading along x, to (2.5, 2.5): the fish has to turn 45 deg.
name: task2
start: {x: 0.0, y: 0.0, yaw: 0.0}
targets: [[2.5, 2.5]]
reach_radius: 0.025               # m: within 2.5 cm, a final deviation <= 0.71 %
time_limit: 40.0
reward: {v_cap: 0.22, beta: 0.05}   # eq. 7-8: v_o (m/s), beta (m/s per W): README "Training"
train_config: train_track_k01_prior.yaml  # the shipped training config (every tool and both backends of train.launch)
