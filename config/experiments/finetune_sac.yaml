# Baseline of config/finetune.yaml: the compensator alone, the CPG frozen at the results folder's,
# the same 99 training episodes in one compensator phase (mode compensator_only with the folder's
# CPG, not train_asc --baseline sac's CPG at rest). docs/experiments.md, "Fine-tuning on fish it
# was not trained on: which module does the compensating".
#   train_asc --task config/task1.yaml --init RESULTS_DIR --config config/experiments/finetune_sac.yaml \
#             --model models/tank/joint1_zero_plus005.xml --results results/task1_finetune_sac
base: ../finetune.yaml
mode: compensator_only
compensator_episodes: 99
