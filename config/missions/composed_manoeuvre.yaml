# Experiment 3 (docs/theory.md section 9): a composed shear + rotation + scale
# manoeuvre of the paper's team (config/five_agent.yaml conditions: global followers,
# the calibrated indoor air), then back to the reference.
#   build/bin/continuum-plan design config/missions/composed_manoeuvre.yaml -o /tmp/team.yaml
# Schema: docs/config.md, "Mission files".
team:
  dimension: 2
  epsilon: 0.28
  altitude: 1.5
  follower_mode: global

agents:
  - {id: 1, role: leader, position: [-2.36, -1.3625]}
  - {id: 2, role: leader, position: [2.36, -1.3625]}
  - {id: 3, role: leader, position: [0.0, 2.7251]}
  - {id: 4, role: follower, position: [-0.8638, -0.4987], neighbors: [1, 3, 5]}
  - {id: 5, role: follower, position: [0.8638, -0.4987], neighbors: [2, 3, 4]}

mission:
  objective: min_time
  reference_scale: 1.0
  # characterisation: absent, so the default Table 1 sweep (docs/theory.md 9.4)
  steps:
    # Q = R(40 deg) H(0.3) S(0.75): sigma_min = 0.75 (sqrt(4.09) - 0.3) / 2 = 0.6459
    - {scale: 0.75, shear: 0.3, rotate: 40, translate: [0.5, 0.5], hold: 1.0}
    - {scale: 1.0}

simulation: {}
control: {}
