# The smallest schedule with every kind of phase: es0 (2 x 5 episodes), sac1 (2), es1 (1 x 5): 17.
rounds: 1
es0_generations: 2
es_generations: 1
compensator_episodes: 2
seed: 1
threads: 2
es: {population: 4}
compensator: {update_after: 64, batch_size: 32}
