# A path with turns both ways: right, left, left, right, each waypoint reached in turn.
# Trained by sub-goals (train_path: one controller per segment); docs/paths.md.
name: zigzag
start: {x: 0.0, y: 0.0, yaw: 0.0}
targets: [[1.5, 0.0], [2.5, -1.0], [4.0, -1.0], [5.0, 0.2], [6.5, 0.2]]
reach_radius: 0.2
time_limit: 40.0                    # s per segment
reward: {v_cap: 0.22, beta: 0.05}   # eq. 7-8: v_o (m/s), beta (m/s per W): docs/training.md
