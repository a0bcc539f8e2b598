# The hand gait (docs/model.md, "before optimisation", core handGait()): a 1.1 Hz travelling wave,
# 0.8 rad lag per joint from head to tail, amplitude growing towards the tail. joint1's phase -pi/2
# makes the CPG's cos wave the sin wave of TravellingWave. Order, units and bounds: docs/cpg_es.md.
amplitude: [0.2, 0.3, 0.4, 0.5]                 # rad
frequency: [1.1, 1.1, 1.1, 1.1]                 # Hz
phase: [-1.5707963267948966, 0.8, 0.8, 0.8]     # rad (joint1: against the CPG clock; others: lag behind the previous joint)
offset: [0.0, 0.0, 0.0, 0.0]                    # rad
