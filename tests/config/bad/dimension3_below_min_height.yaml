team: {dimension: 3, epsilon: 0.28, delta: 0.40, min_height: 0.5}
agents:
  - {id: 1, role: leader, position: [0.0, 0.0, 1.5]}
  - {id: 2, role: leader, position: [4.0, 0.0, 1.5]}
  - {id: 3, role: leader, position: [0.0, 4.0, 1.5]}
  - {id: 4, role: leader, position: [4.0, 4.0, 5.0]}
  - {id: 5, role: follower, position: [2.0, 2.0, 2.375], neighbors: [1, 2, 3, 4]}
plan:
  waypoints:
    - {scale: 1.0}
    - {scale: 1.0, translate: [0.0, 0.0, -0.5]}
