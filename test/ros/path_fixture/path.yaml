# path_run.test: two waypoints, the CPG alone in each segment (a hand-made path controller).
name: fixture
start: {x: 0.0, y: 0.0, yaw: 0.0}
targets: [[0.7, 0.0], [1.6, 0.3]]
reach_radius: 0.2
time_limit: 40.0
reward: {v_cap: 0.22, beta: 0.05}
