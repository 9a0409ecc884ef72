team: {dimension: 2, epsilon: 0.28, delta: 0.40, altitude: 1.5, min_height: 0.5}
agents:
  - {id: 1, role: leader, position: [-2.36, -1.3625]}
  - {id: 2, role: leader, position: [2.36, -1.3625]}
  - {id: 3, role: leader, position: [0.0, 2.7251]}
plan:
  waypoints:
    - {scale: 1.0}
