# Task 2's shipped training (train_track_k01_prior.yaml) with every training episode steered on what
# the rehearsal tank's tracker sees (tracker: true; docs/trainer.md, "Training on the tracker's view").
base: ../train_track_k01_prior.yaml
tracker: true
