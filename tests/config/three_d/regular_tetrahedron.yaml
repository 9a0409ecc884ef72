# A regular tetrahedron on alternate corners of a 4 m cube (edge 4 sqrt(2) m),
# one follower at its centroid; hand-computed figures in tests/core/test_theorem1_3d.cpp.
team: {dimension: 3, epsilon: 0.28, delta: 0.40, min_height: 0.5}
agents:
  - {id: 1, role: leader, position: [2.0, -2.0, 2.0]}
  - {id: 2, role: leader, position: [-2.0, 2.0, 2.0]}
  - {id: 3, role: leader, position: [2.0, 2.0, 6.0]}
  - {id: 4, role: leader, position: [-2.0, -2.0, 6.0]}
  - {id: 5, role: follower, position: [0.0, 0.0, 4.0], neighbors: [1, 2, 3, 4]}
plan:
  segment_duration: 3.75
  waypoints:
    - {scale: 1.0}
    - {scale: 0.6, translate: [1.0, 0.0, 0.5]}
    - {scale: 0.6, rotate: {axis: [1, 0, 0], angle: 10}, translate: [1.0, 0.0, 0.5]}
    - {scale: 1.0}
