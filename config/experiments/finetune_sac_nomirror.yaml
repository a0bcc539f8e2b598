# The compensator alone fine-tuned (finetune_sac.yaml) from a training of
# train_track_nomirror.yaml: its policy has no mirror, so this fine-tune has none either.
base: finetune_sac.yaml
compensator:
  mirror: false
