# Parameters of the cpg_global node (private namespace). See docs/cpg_es.md.
control_rate: 50.0       # Hz, (0, 1000]; the timer rate when trigger is timer
trigger: state           # state: one command per /fish/joint_states message (lockstep); timer: ros::Timer
exploration_sigma: 0.05  # ES perturbation when ~set_exploration is on (fraction of each half range)
exploration_seed: 1      # seed of the perturbation draws
# params_file is set by the launch file; without it, ~amplitude ~frequency ~phase ~offset (4 numbers
# each) are read from the parameter server.
