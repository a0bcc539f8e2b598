# Baseline of config/finetune.yaml: ES alone on the CPG, the compensator frozen as it came from the
# results folder (acting on its mean when that training's final controller used it), the same 99
# training episodes (9 generations of 11). docs/experiments.md, "Fine-tuning on fish it was not
# trained on: which module does the compensating".
#   train_asc --task config/task1.yaml --init RESULTS_DIR --config config/experiments/finetune_es.yaml \
#             --model models/tank/joint1_zero_plus005.xml --results results/task1_finetune_es
base: ../finetune.yaml
rounds: 0
es0_generations: 9         # 9 x 11 = 99 episodes
