# A plain hand-tuned travelling-wave gait (the "before optimisation" gait of task 1):
# 1.5 Hz, 0.8 rad lag per joint from head to tail, amplitude growing towards the tail.
# Vector order, units and bounds: docs/cpg_es.md.
amplitude: [0.2, 0.3, 0.4, 0.5]  # rad
frequency: [1.5, 1.5, 1.5, 1.5]  # Hz
phase: [0.0, 0.8, 0.8, 0.8]      # rad (joint1: against the CPG clock; others: lag behind the previous joint)
offset: [0.0, 0.0, 0.0, 0.0]     # rad
