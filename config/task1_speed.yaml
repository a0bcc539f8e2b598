# Task 1 for the paper's speed protocol (README "What it achieves", the poor-gait row): the same route as
# config/task1.yaml, with the reward's speed cap v_o raised to 0.25 m/s and beta lowered to 0.03, so
# that swimming at the paper's 0.21 m/s pays (with task1.yaml's cap of 0.22 m/s and beta 0.05 the
# optimum is 0.188 m/s: bin/run_reward_sweep).
name: task1_speed
start: {x: 0.0, y: 0.0, yaw: 0.0}   # nose position (m) and heading (rad)
targets: [[4.0, 0.0]]               # m
reach_radius: 0.1                   # m, nose to target
time_limit: 40.0                    # s
reward: {v_cap: 0.25, beta: 0.03}   # eq. 7-8: v_o (m/s), beta (m/s per W)
