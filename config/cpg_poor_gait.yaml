# A poor initial gait for task 1, the paper's protocol ("poor CPGs parameters resulting in incorrect
# swimming posture ... a lot of unnecessary energy loss"): the hand gait's travelling wave with
#  - amplitudes 0.55/0.55/0.5/0.45 rad instead of 0.2/0.3/0.4/0.5: the front of the body swings as
#    far as the tail (the hand gait grows towards the tail), pushing water sideways;
#  - a lag of 0.3 rad per joint instead of 0.8: the body swings nearly in phase, little wave;
#  - 0.95 Hz instead of 1.1 Hz.
# Measured (evaluate_gait --task config/task1.yaml --params config/cpg_poor_gait.yaml): 0.189 m/s,
# 103.0 J, 26.4 J/m (3.9x the hand gait's 6.69 J/m), reaches the target (2.4 % deviation).
amplitude: [0.55, 0.55, 0.5, 0.45]              # rad
frequency: [0.95, 0.95, 0.95, 0.95]             # Hz
phase: [-1.5707963267948966, 0.3, 0.3, 0.3]     # rad
offset: [0.0, 0.0, 0.0, 0.0]                    # rad
