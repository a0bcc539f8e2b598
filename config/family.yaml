# The controller family (docs/family.md): train_family trains one CPG set per entry,
# each the task of reaching `target` from rest at the origin heading +x (set i > 0's ES starting from
# set i - 1's gait), and writes a family file in
# which set i runs alone at bearing_deg (between two sets the blend is linear, beyond the last the
# last alone; the right side is the left one mirrored). A gait that reaches a target at bearing b and
# distance d from rest swims about the arc of radius d / (2 sin b): the sets turn ever harder.
name: family
sets:
  - {bearing_deg: 0, target: [2.5, 0.0]}        # straight
  - {bearing_deg: 5, target: [1.4142, 1.4142]}  # 45 deg at 2 m: radius about 1.4 m
  - {bearing_deg: 15, target: [0.4446, 1.2216]}  # 70 deg at 1.3 m: radius about 0.69 m
  - {bearing_deg: 30, target: [0.0, 1.2]}         # 90 deg at 1.2 m: radius about 0.6 m
reach_radius: 0.1                   # m
time_limit: 40.0                    # s
reward: {v_cap: 0.22, beta: 0.05}   # eq. 7-8, as config/task1.yaml
rounds: 0                           # ES alone: the family blends CPG sets (no compensator in it)
retries: 2                          # a set whose best CPG misses its target: trained again, seed + 1, + 2
