# The regular tetrahedron turned 170 degrees about the vertical in one segment:
# the leaders fly straight chords, so mid-segment Q = (I + R_z(170))/2, whose
# smallest singular value is cos(85 deg) = 0.0872 < lambda_min = 0.5889.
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
    - {rotate: 170}
