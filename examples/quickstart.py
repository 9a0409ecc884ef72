import continuum

team = continuum.Team.load("config/five_agent.yaml")
print(team, team.leaders, team.followers)
print(team.weights.round(4)[3:])

check = team.check()
print(f"lambda_min {check.lambda_min:.4f}, sigma_min {check.sigma_min:.4f} at "
      f"{check.sigma_min_time:.2f} s, Theorem 1 {check.satisfied}")

flight = team.fly()
print(flight.held, flight.sim_time_s, flight.positions.shape)
for name, margin in sorted(flight.worst_margins().items()):
    c = flight.constraints[name]
    print(f"  {name:17s} held {c.held}  worst margin {margin:.4f} m at {c.time} s, agent {c.agent}")
print("agent 4 global deviation max", round(flight.deviations[4]["global_deviation"]["max"], 4))

tight = team.with_overrides({"team.delta": 0.6})
print("delta 0.6:", tight.check().satisfied, round(tight.check().lambda_min, 4))
