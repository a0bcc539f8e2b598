# For the restart test: a quick es0 (1 x 5), then a compensator phase of 4 episodes, long enough to
# call ~stop after its first one and before its end, then es1 (1 x 5): 14 episodes.
rounds: 1
es0_generations: 1
es_generations: 1
compensator_episodes: 4
seed: 2
threads: 2
es: {population: 4}
compensator: {update_after: 64, batch_size: 32}
