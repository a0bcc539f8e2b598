# config/finetune.yaml for a controller trained with config/train_track_k01_prior.yaml (task 2's
# shipped config): its compensator's K_l 0.1 and course law, so that the policy it loads fits.
#   train_asc --task config/task2.yaml --init RESULTS_DIR --config config/experiments/finetune_k01.yaml \
#             --model models/tank/kp_minus20.xml --results results/task2_finetune
base: ../finetune.yaml
compensator:
  k_l: 0.1
  course_weight: 1.0
  course_prior: 1.0
  prior_weight: 100
