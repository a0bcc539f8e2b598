# Fine-tuning a finished training on a fish it was not trained on (docs/training.md, "Fine-tuning"):
#   train_asc --task config/task1.yaml --init RESULTS_DIR --config config/finetune.yaml \
#             --model models/tank/kp_minus20.xml --results results/task1_finetune
# 99 training episodes (at most 100: a tank's budget), ES and compensator in turns: es0 3 generations
# of 11 (33), sac1 33 episodes, es1 3 generations (33). The start is RESULTS_DIR's controller, verified
# as phase "init" before any training, so the result is never worse than it. Based on the shipped
# task-1 config so that the compensator's observation, K_l, mirror and prior are those of the policy
# it loads (a policy of other sizes is refused when it loads); task 2's is the same over
# train_track_k01_prior.yaml (config/experiments/finetune_k01.yaml).
# What differs from the full training:
# - the one world there is: no randomisation, no verification worlds (a fine-tune learns this fish);
# - on a fish, each phase verified over 3 episodes (verify_repeats), the best the one that reached
#   the target in most: one tank episode cannot say it for task 2's 2.5 cm target (the same
#   controller's episodes fall on both sides of it); in process, where the episode is the same every
#   time, one runs. 4 verifications x 3 tank episodes beside the 99 training ones;
# - ES from the trained point (es0_search es: no scan), 10 directions a generation and a larger step,
#   so that 9 generations can move an offset by a few hundredths of a radian;
# - the exploring noise correlated from tick to tick (exploration_correlation 0.97, about 0.7 s):
#   drawn fresh every 20 ms it dithers the servos; in process on the joint-zero tank, seeds 1-3, a
#   learning episode then costs 201 [193, 202] J for task 2 (K_l 0.1) and 23 J for task 1, against
#   34 [33, 35] and 20 J with it, an ES episode's 20 J; the finals are the same (docs/sac.md).
# Its baselines with the same 99 episodes: config/experiments/finetune_es.yaml (ES alone) and
# finetune_sac.yaml (the compensator alone); the ablation: docs/experiments.md.
base: train_track_prior.yaml
rounds: 1
es0_generations: 3         # 3 x 11 = 33 episodes
es0_search: es
es_generations: 3          # 3 x 11 = 33 episodes
compensator_episodes: 33
verify_worlds: 0
verify_repeats: 3          # on the fish: each phase's controller verified over 3 tank episodes (1 in process)
randomisation: ""
es:
  population: 10           # mirrored pairs: 5 directions (+ the mean: 11 episodes a generation)
  learning_rate: 0.04
compensator:
  exploration_correlation: 0.97
