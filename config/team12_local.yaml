# 12-agent 2-D team written by
#   continuum-team generate --agents 12 --dimension 2 --layout hex --spacing 2.000 --epsilon 0.280 --delta 0.400 --follower-mode local --min-weight 0.050 --plan contract --altitude 1.500
# (schema: docs/config.md; generator: docs/theory.md "Generated teams").
# Check it with:  continuum-plan check <this file>
team:
  dimension: 2
  epsilon: 0.280        # m: radius of the ball enclosing one vehicle
  delta: 0.400          # m: bound on each vehicle's deviation from its global desired position
  altitude: 1.500       # m
  follower_mode: local

# Leaders 1..3: a regular triangle clearing every follower by 2.00 m. Followers: hexagonal layout, 2.00 m apart.
# Each follower's 3 in-neighbours contain it; the weights are computed, never written:
# the comment after each follower gives them (min 0.3022), lambda_min = 0.6800, delta_max = 0.7200 m,
# local-communication amplification up to 5.155 (longest in-neighbour chain 2, longest link 5.82 m).
agents:
  - {id: 1, role: leader, position: [-6.4642, -3.7321]}
  - {id: 2, role: leader, position: [6.4642, -3.7321]}
  - {id: 3, role: leader, position: [0.0000, 7.4642]}
  - {id: 4, role: follower, position: [0.0000, 0.0000], neighbors: [6, 9, 11]}  # w 0.333 0.333 0.333
  - {id: 5, role: follower, position: [0.0000, 3.4641], neighbors: [3, 8, 9]}  # w 0.302 0.349 0.349
  - {id: 6, role: follower, position: [-2.0000, 0.0000], neighbors: [1, 8, 9]}  # w 0.317 0.317 0.366
  - {id: 7, role: follower, position: [2.0000, 0.0000], neighbors: [2, 8, 9]}  # w 0.317 0.366 0.317
  - {id: 8, role: follower, position: [-1.0000, 1.7321], neighbors: [3, 6, 10]}  # w 0.317 0.317 0.366
  - {id: 9, role: follower, position: [1.0000, 1.7321], neighbors: [3, 7, 11]}  # w 0.317 0.317 0.366
  - {id: 10, role: follower, position: [-1.0000, -1.7321], neighbors: [1, 7, 11]}  # w 0.317 0.366 0.317
  - {id: 11, role: follower, position: [1.0000, -1.7321], neighbors: [2, 6, 10]}  # w 0.317 0.366 0.317
  - {id: 12, role: follower, position: [-3.0000, -1.7321], neighbors: [1, 6, 10]}  # w 0.302 0.349 0.349

# The paper's flight scaled to this team: contract to the lambda_min limit, fly a
# square of side 2.74 m (the paper's 1 m for a 4.72 m leading edge), expand.
# Segments last 10.50 s: the longest leader leg at a 0.5 m/s peak speed.
plan:
  segment_duration: 10.50   # s
  waypoints:
    - {scale: 1.000}  # the reference
    - {scale: 0.681}  # contracted to the lambda_min limit
    - {scale: 0.681, translate: [2.74, 0.00]}  # first side of the square
    - {scale: 0.681, translate: [2.74, 2.74]}  # second side
    - {scale: 0.681, translate: [0.00, 2.74]}  # third side
    - {scale: 0.681}  # closes the square
    - {scale: 1.000}  # expand back to the reference

simulation: {}
control: {}
