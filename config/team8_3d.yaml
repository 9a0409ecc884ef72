# 8-agent 3-D team written by
#   continuum-team generate --agents 8 --dimension 3 --layout hex --spacing 2.000 --epsilon 0.280 --delta 0.400 --follower-mode global --min-weight 0.050 --plan contract --min-height 0.500
# (schema: docs/config.md; generator: docs/theory.md "Generated teams").
# Check it with:  continuum-plan check <this file>
team:
  dimension: 3
  epsilon: 0.280        # m: radius of the ball enclosing one vehicle
  delta: 0.400          # m: bound on each vehicle's deviation from its global desired position
  min_height: 0.500     # m: lowest point of every vehicle's ball (grown by delta) above the ground
  follower_mode: global

# Leaders 1..4: a regular tetrahedron clearing every follower by 2.00 m. Followers: face-centred cubic layout, 2.00 m apart.
# Each follower's 4 in-neighbours contain it; the weights are computed, never written:
# the comment after each follower gives them (min 0.0767), lambda_min = 0.6800, delta_max = 0.7200 m,
# local-communication amplification up to 4.057 (longest in-neighbour chain 1, longest link 9.60 m).
agents:
  - {id: 1, role: leader, position: [5.1928, -4.7962, 1.5168]}
  - {id: 2, role: leader, position: [-4.7512, 5.1478, 1.5168]}
  - {id: 3, role: leader, position: [5.1928, 5.1478, 11.4608]}
  - {id: 4, role: leader, position: [-4.7512, -4.7962, 11.4608]}
  - {id: 5, role: follower, position: [0.0000, 0.0000, 6.5000], neighbors: [2, 4, 7, 8]}  # w 0.099 0.134 0.275 0.492
  - {id: 6, role: follower, position: [-1.0547, -1.2350, 7.6672], neighbors: [1, 2, 4, 7]}  # w 0.121 0.077 0.363 0.439
  - {id: 7, role: follower, position: [0.9282, 1.5814, 7.2985], neighbors: [2, 3, 6, 8]}  # w 0.139 0.274 0.305 0.281
  - {id: 8, role: follower, position: [1.7287, -0.6115, 5.7015], neighbors: [1, 5, 6, 7]}  # w 0.265 0.130 0.106 0.500

# The paper's flight scaled to this team: contract to the lambda_min limit, fly a
# square of side 2.98 m (the paper's 1 m for a 4.72 m leading edge), expand.
# Segments last 11.25 s: the longest leader leg at a 0.5 m/s peak speed.
plan:
  segment_duration: 11.25   # s
  waypoints:
    - {scale: 1.000}  # the reference
    - {scale: 0.681}  # contracted to the lambda_min limit
    - {scale: 0.681, translate: [2.98, 0.00, 0.00]}  # first side of the square
    - {scale: 0.681, translate: [2.98, 2.98, 0.00]}  # second side
    - {scale: 0.681, translate: [0.00, 2.98, 0.00]}  # third side
    - {scale: 0.681}  # closes the square
    - {scale: 1.000}  # expand back to the reference

simulation: {}
control: {}
