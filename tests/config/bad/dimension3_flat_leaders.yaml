team: {dimension: 3, epsilon: 0.28, delta: 0.40}
agents:
  - {id: 1, role: leader, position: [0.0, 0.0, 1.5]}
  - {id: 2, role: leader, position: [4.0, 0.0, 1.5]}
  - {id: 3, role: leader, position: [0.0, 4.0, 1.5]}
  - {id: 4, role: leader, position: [4.0, 4.0, 1.5]}
plan:
  waypoints:
    - {scale: 1.0}
