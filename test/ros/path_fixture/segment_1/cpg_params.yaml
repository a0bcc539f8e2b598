# path_run.test's segment 1: the hand gait at 1.3 Hz, swinging about a small left offset.
amplitude: [0.2, 0.3, 0.4, 0.5]
frequency: [1.3, 1.3, 1.3, 1.3]
phase: [-1.5707963267948966, 0.8, 0.8, 0.8]
offset: [0.02, 0.02, 0.02, 0.02]
