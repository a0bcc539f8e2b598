# For the kill test: a quick es0 (1 x 5), then a compensator phase long enough (60 episodes with an
# update every tick) that the run can be killed after the first checkpoint and before the end.
rounds: 1
es0_generations: 1
es_generations: 1
compensator_episodes: 60
seed: 3
threads: 2
es: {population: 4}
compensator: {update_after: 64, batch_size: 64}
