#!/usr/bin/env python3
"""Notebook-style: generate a 3-D team, check it against Theorem 1, fly it in lockstep and
look at its trajectories (docs/python.md).

  PYTHONPATH=build/python python3 examples/team3d.py [--agents 8]
"""
import argparse

import numpy as np

import continuum

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--agents", type=int, default=8)
args = ap.parse_args()

# %% Generate: four leaders and their followers on a face-centred cubic layout.
team = continuum.Team.generate(agents=args.agents, dimension=3, spacing=2.0)
print(team, "leaders", team.leaders, "followers", team.followers)
print("in-neighbours", {f: list(n) for f, n in team.in_neighbours.items()})

# %% Check: Theorem 1 along the plan.
check = team.check()
print(f"lambda_min {check.lambda_min:.4f} <= sigma_min {check.sigma_min:.4f}: {check.satisfied}")

# %% Fly in lockstep and compare with the desired positions.
flight = team.fly()
# Only where the monitor judges (the plan's flight, not the take-off and landing).
err = np.linalg.norm(flight.positions - flight.desired, axis=-1)  # (T, N)
err[flight.log.columns["judged"] != 1] = np.nan
print(flight)
print("held", flight.held, "worst margins", flight.worst_margins())
print("largest deviation from r_HT per agent while judged (m):",
      dict(zip(flight.agents.tolist(), np.nanmax(err, axis=0).round(3).tolist())))
