# The smallest schedule through a real fish (rehearsal): es0 1 x (2 + mean), sac1 1, es1 1 x (2 + mean): 7.
rounds: 1
es0_generations: 1
es_generations: 1
compensator_episodes: 1
seed: 1
threads: 1
es: {population: 2}
compensator: {update_after: 64, batch_size: 32}
