# The servo energy the simulator accounts (paper eq. 7: the integral of P = sum_j |tau_j * dtheta_j|,
# summed at every physics step), so a bag reproduces the trainer's energy exactly.
Header header
float64 energy   # J since the last reset
float64 power    # W, mean over the last control period
