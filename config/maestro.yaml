# servo_driver parameters for a Pololu Maestro (see docs/servo.md). Calibrate per fish.
baud: 115200               # ignored by the Maestro's USB virtual port, used on its TTL serial pins
rate: 50.0                 # Hz: Set Target for every joint, then Get Position, each tick
command_timeout: 0.2       # s without a fresh /fish/servo_command -> timeout_action
timeout_action: safe_pose  # safe_pose | hold
safe_pose: [0.0, 0.0, 0.0, 0.0]
lower_limits: [-0.8726646, -0.8726646, -0.8726646, -0.8726646]
upper_limits: [0.8726646, 0.8726646, 0.8726646, 0.8726646]
max_speed: [6.0, 6.0, 6.0, 6.0]
max_dt: 0.1
# Calibration, joint1..joint4: pulse_us = centre_us + direction * us_per_rad * angle
channels: [0, 1, 2, 3]
centre_us: [1500.0, 1500.0, 1500.0, 1500.0]
us_per_rad: [636.62, 636.62, 636.62, 636.62]  # 1000 us per 90 deg, a typical hobby servo
direction: [1, 1, 1, 1]
min_us: [900.0, 900.0, 900.0, 900.0]    # the servo's pulse range: never sent outside it
max_us: [2100.0, 2100.0, 2100.0, 2100.0]
reply_timeout: 0.05        # s, each read/write on the port
reconnect_min: 0.2         # s, first reopen delay after a failure; doubles up to reconnect_max
reconnect_max: 5.0
board_speed_limit: true    # Set Speed from max_speed at connect (the board limits the rate too)
board_acceleration: 0      # 0..255, 0 = unlimited
errors_period: 1.0         # s between Get Errors
diagnostics_period: 1.0
