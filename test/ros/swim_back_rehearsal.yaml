# The smallest schedule for the swim back through the rehearsal tank: es0 alone, 1 x (2 + mean): 3
# training episodes, plus the verifications (es0's, the initial gait's, the final CPG alone's).
rounds: 0
es0_generations: 1
es_generations: 1
compensator_episodes: 1
seed: 1
threads: 1
es: {population: 2}
compensator: {update_after: 64, batch_size: 32}
