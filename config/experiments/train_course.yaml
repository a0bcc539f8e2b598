# Experiment (2026-12-15): a compensator that steers. The course observation (the heading
# observation plus the filtered course error), a learning reward that pays for a small course error,
# twice the compensator episodes of config/train.yaml drawn in randomised worlds and a faster
# learner, each phase verified in 8 randomised worlds as well as the nominal one. Task 1: 83 [61, 97] %
# of the robustness grid (seeds 1-5). Written up in docs/experiments.md, "The course observation".
#   train_asc --task config/task1.yaml --config config/experiments/train_course.yaml --results results/task1_course
base: ../train.yaml
es_generations: 4          # 4 x 17 = 68 episodes per round
compensator_episodes: 40   # per round
verify_worlds: 8           # each phase verified in the nominal world and 8 drawn from the randomisation
                           # file (7 x 9 = 63 episodes beside the 834 of training)
randomisation: ../randomisation_compensator.yaml   # only the compensator episodes are randomised
compensator:
  lr: 0.001
  observation: course
  course_weight: 0.5
