# mujoco_fish_sim parameters (docs/sim.md).
# model_path defaults to the package's models/fish.xml (set by sim.launch).
control_period: 0.02      # s, a whole multiple of the model timestep (0.004 s)
mode: paced               # paced | lockstep (lockstep needs /use_sim_time)
real_time_factor: 1.0     # paced mode: 1 = real time, 0 = as fast as possible
start_x: 0.0
start_y: 0.0
start_yaw: 0.0
lockstep_resend: 1.0      # wall s without a command before the state is sent again
world_frame: world
frame_prefix: fish/
