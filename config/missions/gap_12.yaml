# Experiment 2 (docs/theory.md section 9.5): a 12-agent team contracts, rotates 45 deg,
# passes a gap 60 % of its reference width (the leaders' edge, 22.853 m: gap 13.712 m),
# and expands; local followers, in the paper's outdoor wind.
#   build/bin/continuum-plan design config/missions/gap_12.yaml -o /tmp/team.yaml
# Team: three leaders and nine followers on a triangular lattice (4.5 m spacing, 2.7 m
# from the leaders' edges), each listening to the three leaders (amplification 2). The
# same lattice at 3 m spacing designs a 2004 s plan at 0.025 m/s (docs/theory.md 9.5).
team:
  dimension: 2
  epsilon: 0.28
  altitude: 1.5
  follower_mode: local

agents:
  - {id: 1, role: leader, position: [-11.4266, -6.5972]}
  - {id: 2, role: leader, position: [11.4266, -6.5972]}
  - {id: 3, role: leader, position: [0.0000, 13.1943]}
  - {id: 4, role: follower, position: [-6.7500, -3.8971], neighbors: [1, 2, 3]}
  - {id: 5, role: follower, position: [-2.2500, -3.8971], neighbors: [1, 2, 3]}
  - {id: 6, role: follower, position: [2.2500, -3.8971], neighbors: [1, 2, 3]}
  - {id: 7, role: follower, position: [6.7500, -3.8971], neighbors: [1, 2, 3]}
  - {id: 8, role: follower, position: [-4.5000, 0.0000], neighbors: [1, 2, 3]}
  - {id: 9, role: follower, position: [0.0000, 0.0000], neighbors: [1, 2, 3]}
  - {id: 10, role: follower, position: [4.5000, 0.0000], neighbors: [1, 2, 3]}
  - {id: 11, role: follower, position: [-2.2500, 3.8971], neighbors: [1, 2, 3]}
  - {id: 12, role: follower, position: [2.2500, 3.8971], neighbors: [1, 2, 3]}

obstacles:   # the gap: |x| >= 6.856 m for 9 <= y <= 10.5
  - {name: left wall, box: {min: [-45.0000, 9.0000], max: [-6.8565, 10.5000]}}
  - {name: right wall, box: {min: [6.8565, 9.0000], max: [45.0000, 10.5000]}}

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
    - {scale: 0.4, rotate: 45, translate: [0.0000, 18.0000]}
    - {scale: 1.0, translate: [0.0000, 18.0000]}

simulation:
  wind: {speed_m_s: 0.939, direction_deg: 75}
  turbulence: {sigma_m_s: [0.186, 0.186, 0.094]}
control: {}
