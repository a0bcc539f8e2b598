# sac_compensator parameters (docs/sac.md has the table with ranges).
algorithm: sac          # sac | ddpg
# k_l (rad, the bound of every compensation entry; paper 0.01-0.03) is the policy file's own scale,
# 0.02 without one. Set it to refuse a policy of another scale.
hidden_sizes: [32, 32]  # actor and critics, tanh
policy_file: ""         # loaded at start when set
input_timeout: 0.1      # s; an input stamped further from the tick gives zero compensation
deterministic: true     # with learning off, the policy's mean action
learning: false         # learning on at start
updates_per_tick: 1
lr: 0.0003
batch_size: 256
gamma: 0.99
tau: 0.005
buffer_capacity: 200000
update_after: 1000
initial_alpha: 1.0
exploration_noise: 0.1  # ddpg only, in units of k_l
exploration_correlation: 0.0  # [0, 1): the exploring noise's tick-to-tick correlation (0: fresh every tick)
v_cap: 0.22             # m/s, eq. 7's speed cap v_o (as config/task*.yaml)
reward_beta: 0.05       # eq. 7's energy weight
seed: 1
