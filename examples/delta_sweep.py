#!/usr/bin/env python3
"""Sweeps team.delta over five values on the paper's five-agent team, flies each in
lockstep, prints a table of the worst margins and saves a figure (docs/python.md).

  PYTHONPATH=build/python python3 examples/delta_sweep.py [-o delta_sweep.png]
      [--values 0.2,0.25,0.3,0.35,0.4] [--config config/five_agent.yaml]
"""
import argparse

import continuum


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=continuum.config("five_agent.yaml"))
    ap.add_argument("--values", default="0.2,0.25,0.3,0.35,0.4", help="team.delta values (m)")
    ap.add_argument("-o", "--output", default="delta_sweep.png", help="the figure (PNG)")
    args = ap.parse_args()
    deltas = [float(v) for v in args.values.split(",")]

    base = continuum.Team.load(args.config)
    rows = []
    print(f"{'delta (m)':>9} {'lambda_min':>10} {'T1':>5} {'held':>5} "
          f"{'containment':>11} {'collision':>9} {'global dev':>10}  worst margins (m)")
    for delta in deltas:
        team = base.with_overrides({"team.delta": delta})
        check = team.check()
        flight = team.fly()
        m = flight.worst_margins()
        rows.append((delta, check, flight, m))
        print(f"{delta:9.3f} {check.lambda_min:10.4f} {str(check.satisfied):>5} "
              f"{str(flight.held):>5} {m['containment']:11.4f} {m['collision']:9.4f} "
              f"{m['global_deviation']:10.4f}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in ("containment", "collision", "global_deviation"):
        ax.plot([r[0] for r in rows], [r[3][name] for r in rows], "o-", label=name)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("team.delta (m)")
    ax.set_ylabel("worst margin (m)")
    ax.set_title("Paper team, lockstep: worst margins over team.delta")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"figure: {args.output}")


if __name__ == "__main__":
    main()
