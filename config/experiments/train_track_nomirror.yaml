# The shipped task-1 training (train_track_prior.yaml) with an actor that is not odd under the
# fish's left-right mirror: on course its mean may be a constant, which a fish with a miscalibrated
# servo needs (docs/experiments.md, 2026-12-24, "a compensator that may hold a constant").
base: ../train_track_prior.yaml
compensator:
  mirror: false
