# The start-order test's schedule (graph_start_order_test.py): es0 alone, one generation of
# population 2 plus the mean, so every run has three lockstep episodes, each begun by a simulator
# reset, and is short enough to run twenty times.
rounds: 0
es0_generations: 1
seed: 1
threads: 1
es: {population: 2}
