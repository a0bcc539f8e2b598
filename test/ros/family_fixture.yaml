# A small controller family for cpg_global's rostest (docs/formats.md "Family file"): the hand gait
# ...  and a harder one at 60 deg (hand-made, not trained).
sets:
  - bearing_deg: 0
    cpg:
      amplitude: [0.15, 0.2, 0.3, 0.45]
      frequency: [1.5, 1.5, 1.5, 1.5]
      phase: [0.0, 0.8, 0.8, 0.8]
      offset: [0.0, 0.0, 0.0, 0.0]
  - bearing_deg: 20
    trained_for: [1.5, 1.5]
    cpg:
      amplitude: [0.15, 0.2, 0.3, 0.45]
      frequency: [1.3, 1.3, 1.3, 1.3]
      phase: [0.0, 0.8, 0.8, 0.8]
      offset: [0.05, 0.08, 0.1, 0.1]
  - bearing_deg: 60
    cpg:
      amplitude: [0.1, 0.2, 0.3, 0.4]
      frequency: [1.2, 1.2, 1.2, 1.2]
      phase: [0.0, 0.7, 0.7, 0.7]
      offset: [0.1, 0.15, 0.2, 0.2]
