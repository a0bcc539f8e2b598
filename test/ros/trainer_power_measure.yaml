# For measuring the metered energy on a whole task (trainer_power.test train_config:=..., episodes:=7):
# es0 (1 x 3: the hand gait first), sac1 (1), es1 (1 x 3).
rounds: 1
es0_generations: 1
es_generations: 1
compensator_episodes: 1
seed: 1
threads: 2
es: {population: 2}
compensator: {update_after: 64, batch_size: 32}
