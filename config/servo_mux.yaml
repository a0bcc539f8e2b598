# servo_mux parameters (see docs/servo.md for types, defaults and ranges).
trigger: cpg                 # cpg: one output per CPG command, stamped like it (lockstep); timer: fixed rate
rate: 50.0                   # Hz, the control rate (sim.yaml's control_period 0.02 s): trigger timer's ticks;
                             # trigger cpg: the mux's own ticks while the CPG is silent. No command moves
                             # more than max_speed / rate from the previous one.
wait_for_compensation: true  # trigger cpg: hold the tick until the compensation of the same stamp arrives
compensation_wait: 0.05      # s (wall clock) to hold it at most; then the CPG alone (counted)
compensation_limit: 0.03     # K_l, rad: the paper's 0.01..0.03
cpg_timeout: 0.1             # s: older CPG command -> safe pose
compensation_timeout: 0.1    # s: older compensation -> zero
cpg_timeout_action: safe_pose
safe_pose: [0.0, 0.0, 0.0, 0.0]
lower_limits: [-0.8726646, -0.8726646, -0.8726646, -0.8726646]  # +-50 deg
upper_limits: [0.8726646, 0.8726646, 0.8726646, 0.8726646]
max_speed: [6.0, 6.0, 6.0, 6.0]  # rad/s, rated servo speed (about 0.17 s / 60 deg)
max_dt: 0.1
start_estopped: false         # graph_episode.launch sets true on a real fish: held until the trainer releases it
restart_on_clock_jump: false # run.launch sets true in simulation (time going back = a reset)
diagnostics_period: 1.0
