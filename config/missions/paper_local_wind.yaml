# Experiment 1 (docs/theory.md section 9): the paper's local-communication flight in its
# wind (config/five_agent_local_wind.yaml conditions) with the plan continuum-plan designs
# for the same goal poses: contract to 0.788, the 1 m square, expand back.
#   build/bin/continuum-plan design config/missions/paper_local_wind.yaml -o /tmp/team.yaml
# Schema: docs/config.md, "Mission files".
team:
  dimension: 2
  epsilon: 0.28          # m
  altitude: 1.5          # m
  follower_mode: local   # followers track their in-neighbours' actual positions

agents:   # the paper's team (config/five_agent.yaml); the designer may scale it up
  - {id: 1, role: leader, position: [-2.36, -1.3625]}
  - {id: 2, role: leader, position: [2.36, -1.3625]}
  - {id: 3, role: leader, position: [0.0, 2.7251]}
  - {id: 4, role: follower, position: [-0.8638, -0.4987], neighbors: [1, 3, 5]}
  - {id: 5, role: follower, position: [0.8638, -0.4987], neighbors: [2, 3, 4]}

mission:
  objective: min_time
  # The smallest formation that still flies at the paper's 0.5 m/s.
  reference_scale: auto
  min_speed: 0.5         # m/s
  characterisation:
    # Measured: paper_table1 --estimator derivative_filter with this simulation section,
    # seeds 1-3, the max local deviation per v_max (docs/theory.md 9.4).
    source: "bench/paper_table1 in this wind, seeds 1-3, max local deviation"
    segment_duration: 3.75
    table: [[0.0, 0.1521], [0.25, 0.2164], [0.5, 0.2847], [0.75, 0.3558], [1.0, 0.4282]]
  steps:
    - {scale: 0.788}                          # pose 2
    - {scale: 0.788, translate: [1.0, 0.0]}   # pose 3
    - {scale: 0.788, translate: [1.0, 1.0]}   # pose 4
    - {scale: 0.788, translate: [0.0, 1.0]}   # pose 5
    - {scale: 0.788}                          # back to pose 2
    - {scale: 1.0}                            # pose 1

simulation:
  wind: {speed_m_s: 0.939, direction_deg: 75}
  turbulence: {sigma_m_s: [0.186, 0.186, 0.094]}
control: {}
