# A path as a list of targets reached in turn (the paper's "finite target points" idea).
name: waypoints
start: {x: 0.0, y: 0.0, yaw: 0.0}
targets: [[1.5, 0.0], [2.5, 1.0], [2.5, 2.5], [1.5, 3.5]]
reach_radius: 0.2
time_limit: 80.0
reward: {v_cap: 0.22, beta: 0.05}   # eq. 7-8: v_o (m/s), beta (m/s per W): docs/training.md
