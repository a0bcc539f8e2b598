# config/randomisation.yaml with only the compensator episodes randomised (phases: compensator).
# Randomised worlds (include/asc_fish/core/sim/world_randomiser.h describes every key).
# Each episode k of a run seeded S gets its own world, drawn uniformly in these ranges from a random
# stream seeded by (S, k) alone. The ranges are those of the robustness goal (docs/robustness.md).
enabled: true                # false: every episode runs in the nominal world
fluid_scale:                 # multiplies all five fluidcoef of the geom class
  body: [0.8, 1.2]
  fin: [0.8, 1.2]
kp_scale: [0.75, 1.25]       # servo K_p (nominal 4 N m/rad)
mass_scale: [0.9, 1.1]       # every link's mass
inertia_scale: [0.9, 1.1]    # every link's inertia
current:                     # steady water velocity, MuJoCo's <option wind>
  speed: [0.0, 0.03]         # m/s (the fish swims about 0.18 m/s)
  direction_deg: [-180, 180] # direction the water flows to, from the world x axis: any
start:                       # offset of the task's start pose
  x: [-0.05, 0.05]           # m
  y: [-0.05, 0.05]           # m
  yaw_deg: [-10, 10]
observation_noise:           # std of Gaussian noise on what the compensator observes, every tick
  position: 0.005            # m (a tracker's error)
  heading: 0.02              # rad (about 1 deg, an IMU's)
  speed: 0.01                # m/s
  yaw_rate: 0.05             # rad/s
  joint_angle: 0.005         # rad (servo feedback)
  joint_velocity: 0.1        # rad/s
delay_ticks: [0, 2]          # servo command delay, whole control ticks (20 ms each)
phases: compensator                  # the training episodes drawn: all | es (the ES generations only) |
                             # compensator (its episodes only); the others run in the nominal world
