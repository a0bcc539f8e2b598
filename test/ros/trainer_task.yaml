# A short task for the trainer's rostests: half a metre straight ahead (the hand gait needs ~3 s).
name: trainer_test
start: {x: 0.0, y: 0.0, yaw: 0.0}
targets: [[0.5, 0.0]]
reach_radius: 0.1
time_limit: 5.0
reward: {v_cap: 0.22, beta: 0.02}
