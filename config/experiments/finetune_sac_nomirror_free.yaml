# finetune_sac_nomirror.yaml with nothing pulling the actor's mean towards the course law
# (prior_weight 0): on course the law is 0, and its pull keeps a learnt constant away.
base: finetune_sac_nomirror.yaml
compensator:
  prior_weight: 0
