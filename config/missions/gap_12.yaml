# Experiment 2 (docs/theory.md section 9.5): a 12-agent team contracts, rotates 45 deg,
# passes a gap 60 % of its reference width (the leaders' edge, 15.235 m: gap 9.141 m),
# and expands; local followers, in the paper's outdoor wind.
#   build/bin/continuum-plan design config/missions/gap_12.yaml -o /tmp/team.yaml
# Team: three leaders and nine followers on a triangular lattice (3.0 m spacing, 1.8 m
# from the leaders' edges), each listening to the three leaders (amplification 2).
team:
  dimension: 2
  epsilon: 0.28
  altitude: 1.5
  follower_mode: local

agents:
  - {id: 1, role: leader, position: [-7.6177, -4.3981]}
  - {id: 2, role: leader, position: [7.6177, -4.3981]}
  - {id: 3, role: leader, position: [0.0000, 8.7962]}
  - {id: 4, role: follower, position: [-4.5000, -2.5981], neighbors: [1, 2, 3]}
  - {id: 5, role: follower, position: [-1.5000, -2.5981], neighbors: [1, 2, 3]}
  - {id: 6, role: follower, position: [1.5000, -2.5981], neighbors: [1, 2, 3]}
  - {id: 7, role: follower, position: [4.5000, -2.5981], neighbors: [1, 2, 3]}
  - {id: 8, role: follower, position: [-3.0000, 0.0000], neighbors: [1, 2, 3]}
  - {id: 9, role: follower, position: [0.0000, 0.0000], neighbors: [1, 2, 3]}
  - {id: 10, role: follower, position: [3.0000, 0.0000], neighbors: [1, 2, 3]}
  - {id: 11, role: follower, position: [-1.5000, 2.5981], neighbors: [1, 2, 3]}
  - {id: 12, role: follower, position: [1.5000, 2.5981], neighbors: [1, 2, 3]}

obstacles:   # the gap: |x| >= 4.571 m for 6 <= y <= 7
  - {name: left wall, box: {min: [-30.0, 6.0], max: [-4.571, 7.0]}}
  - {name: right wall, box: {min: [4.571, 6.0], max: [30.0, 7.0]}}

mission:
  objective: min_time
  reference_scale: 1.0
  characterisation:
    # The wind table of config/missions/paper_local_wind.yaml (docs/theory.md 9.4).
    source: "bench/paper_table1 in this wind, seeds 1-3, max local deviation"
    segment_duration: 3.75
    table: [[0.0, 0.1521], [0.25, 0.2164], [0.5, 0.2847], [0.75, 0.3558], [1.0, 0.4282]]
  steps:
    - {scale: 0.4}
    - {scale: 0.4, rotate: 45}
    - {scale: 0.4, rotate: 45, translate: [0.0, 12.0]}
    - {scale: 1.0, translate: [0.0, 12.0]}

simulation:
  wind: {speed_m_s: 0.939, direction_deg: 75}
  turbulence: {sigma_m_s: [0.186, 0.186, 0.094]}
control: {}
