# 40-agent 2-D team written by
#   continuum-team generate --agents 40 --dimension 2 --layout hex --spacing 2.000 --epsilon 0.280 --delta 0.400 --follower-mode global --min-weight 0.050 --plan contract --altitude 1.500
# (schema: docs/config.md; generator: docs/theory.md "Generated teams").
# Check it with:  continuum-plan check <this file>
team:
  dimension: 2
  epsilon: 0.280        # m: radius of the ball enclosing one vehicle
  delta: 0.400          # m: bound on each vehicle's deviation from its global desired position
  altitude: 1.500       # m
  follower_mode: global

# Leaders 1..3: a regular triangle clearing every follower by 2.00 m. Followers: hexagonal layout, 2.00 m apart.
# Each follower's 3 in-neighbours contain it; the weights are computed, never written:
# the comment after each follower gives them (min 0.2795), lambda_min = 0.6800, delta_max = 0.7200 m,
# local-communication amplification up to 14.702 (longest in-neighbour chain 3, longest link 11.64 m).
agents:
  - {id: 1, role: leader, position: [-11.4641, -5.4641]}
  - {id: 2, role: leader, position: [11.4641, -5.4641]}
  - {id: 3, role: leader, position: [0.0000, 14.3923]}
  - {id: 4, role: follower, position: [0.0000, 0.0000], neighbors: [6, 9, 11]}  # w 0.333 0.333 0.333
  - {id: 5, role: follower, position: [0.0000, 3.4641], neighbors: [8, 23, 28]}  # w 0.333 0.333 0.333
  - {id: 6, role: follower, position: [-2.0000, 0.0000], neighbors: [4, 12, 30]}  # w 0.333 0.333 0.333
  - {id: 7, role: follower, position: [2.0000, 0.0000], neighbors: [4, 13, 31]}  # w 0.333 0.333 0.333
  - {id: 8, role: follower, position: [-1.0000, 1.7321], neighbors: [4, 5, 30]}  # w 0.333 0.333 0.333
  - {id: 9, role: follower, position: [1.0000, 1.7321], neighbors: [4, 5, 31]}  # w 0.333 0.333 0.333
  - {id: 10, role: follower, position: [-1.0000, -1.7321], neighbors: [4, 12, 16]}  # w 0.333 0.333 0.333
  - {id: 11, role: follower, position: [1.0000, -1.7321], neighbors: [4, 13, 16]}  # w 0.333 0.333 0.333
  - {id: 12, role: follower, position: [-3.0000, -1.7321], neighbors: [6, 14, 17]}  # w 0.333 0.333 0.333
  - {id: 13, role: follower, position: [3.0000, -1.7321], neighbors: [7, 15, 18]}  # w 0.333 0.333 0.333
  - {id: 14, role: follower, position: [-5.0000, -1.7321], neighbors: [12, 26, 38]}  # w 0.333 0.333 0.333
  - {id: 15, role: follower, position: [5.0000, -1.7321], neighbors: [13, 27, 39]}  # w 0.333 0.333 0.333
  - {id: 16, role: follower, position: [0.0000, -3.4641], neighbors: [1, 2, 4]}  # w 0.317 0.317 0.366
  - {id: 17, role: follower, position: [-2.0000, -3.4641], neighbors: [1, 13, 18]}  # w 0.325 0.375 0.300
  - {id: 18, role: follower, position: [2.0000, -3.4641], neighbors: [2, 12, 17]}  # w 0.325 0.375 0.300
  - {id: 19, role: follower, position: [-4.0000, -3.4641], neighbors: [1, 10, 16]}  # w 0.317 0.366 0.317
  - {id: 20, role: follower, position: [4.0000, -3.4641], neighbors: [2, 11, 16]}  # w 0.317 0.366 0.317
  - {id: 21, role: follower, position: [0.0000, 6.9282], neighbors: [3, 22, 23]}  # w 0.317 0.342 0.342
  - {id: 22, role: follower, position: [-2.0000, 3.4641], neighbors: [8, 28, 36]}  # w 0.333 0.333 0.333
  - {id: 23, role: follower, position: [2.0000, 3.4641], neighbors: [9, 29, 37]}  # w 0.333 0.333 0.333
  - {id: 24, role: follower, position: [-4.0000, 0.0000], neighbors: [12, 30, 38]}  # w 0.333 0.333 0.333
  - {id: 25, role: follower, position: [4.0000, 0.0000], neighbors: [13, 31, 39]}  # w 0.333 0.333 0.333
  - {id: 26, role: follower, position: [-6.0000, -3.4641], neighbors: [1, 12, 19]}  # w 0.317 0.366 0.317
  - {id: 27, role: follower, position: [6.0000, -3.4641], neighbors: [2, 13, 20]}  # w 0.317 0.366 0.317
  - {id: 28, role: follower, position: [-1.0000, 5.1962], neighbors: [22, 29, 34]}  # w 0.333 0.333 0.333
  - {id: 29, role: follower, position: [1.0000, 5.1962], neighbors: [23, 28, 35]}  # w 0.333 0.333 0.333
  - {id: 30, role: follower, position: [-3.0000, 1.7321], neighbors: [8, 24, 36]}  # w 0.333 0.333 0.333
  - {id: 31, role: follower, position: [3.0000, 1.7321], neighbors: [9, 25, 37]}  # w 0.333 0.333 0.333
  - {id: 32, role: follower, position: [-7.0000, -1.7321], neighbors: [1, 24, 38]}  # w 0.317 0.366 0.317
  - {id: 33, role: follower, position: [7.0000, -1.7321], neighbors: [2, 25, 39]}  # w 0.317 0.366 0.317
  - {id: 34, role: follower, position: [-2.0000, 6.9282], neighbors: [3, 22, 36]}  # w 0.317 0.366 0.317
  - {id: 35, role: follower, position: [2.0000, 6.9282], neighbors: [3, 23, 37]}  # w 0.317 0.366 0.317
  - {id: 36, role: follower, position: [-4.0000, 3.4641], neighbors: [1, 21, 34]}  # w 0.280 0.323 0.398
  - {id: 37, role: follower, position: [4.0000, 3.4641], neighbors: [2, 21, 35]}  # w 0.280 0.323 0.398
  - {id: 38, role: follower, position: [-6.0000, 0.0000], neighbors: [1, 30, 36]}  # w 0.317 0.366 0.317
  - {id: 39, role: follower, position: [6.0000, 0.0000], neighbors: [2, 31, 37]}  # w 0.317 0.366 0.317
  - {id: 40, role: follower, position: [-8.0000, -3.4641], neighbors: [1, 26, 32]}  # w 0.302 0.349 0.349

# The paper's flight scaled to this team: contract to the lambda_min limit, fly a
# square of side 4.86 m (the paper's 1 m for a 4.72 m leading edge), expand.
# Segments last 18.25 s: the longest leader leg at a 0.5 m/s peak speed.
plan:
  segment_duration: 18.25   # s
  waypoints:
    - {scale: 1.000}  # the reference
    - {scale: 0.681}  # contracted to the lambda_min limit
    - {scale: 0.681, translate: [4.86, 0.00]}  # first side of the square
    - {scale: 0.681, translate: [4.86, 4.86]}  # second side
    - {scale: 0.681, translate: [0.00, 4.86]}  # third side
    - {scale: 0.681}  # closes the square
    - {scale: 1.000}  # expand back to the reference

simulation: {}
control: {}
