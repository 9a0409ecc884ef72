#!/usr/bin/env python3
"""Kills each agent of a team in turn at simulated times across its plan (continuum-launch
--fault kill@T:ID, lockstep) and prints, as one JSON object, what every run ended with: the
launcher's outcome and exit status, when the simulator took the vehicle for lost, the
vehicle-to-vehicle contacts and crashes the simulator counted, and the monitor's collision
constraint. The paper's team and a generated 12-agent team (rotating, continuum-team
generate --plan rotate) by default, both vehicle interfaces (docs/reliability.md).

  bench/fault_sweep/fault_sweep.py --bin-dir build/bin --json
  bench/fault_sweep/fault_sweep.py --team config/five_agent.yaml --every 4 --interface setpoint

Runs one flight at a time (a lockstep flight has the machine's cores to itself)."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def flight(launch, config, interface, fault, sets):
    argv = [launch, config, "--json", "--no-monitor-live", "--set",
            "vehicle.interface=" + interface]
    for s in sets:
        argv += ["--set", s]
    if fault:
        argv += ["--fault", fault]
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=900)
    try:
        j = json.loads(p.stdout)
    except json.JSONDecodeError:
        return {"fault": fault, "exit_status": p.returncode, "outcome": "no_json",
                "stderr_tail": p.stderr[-2000:]}
    sim, mon = j.get("sim") or {}, j.get("monitor") or {}
    plan = {"mission_start_s": (j.get("mission") or {}).get("mission_start_time_s"),
            "plan_duration_s": mon.get("plan_duration_s"),
            "agents": sorted(int(k) for k in (j.get("agents") or {}).keys())}
    coll = (mon.get("constraints") or {}).get("collision") or {}
    dead = [n for n, how in (j.get("processes") or {}).items()
            if n.startswith("agent ") and how == "killed by SIGKILL"]
    return {"fault": fault, "exit_status": p.returncode, "outcome": j.get("outcome"),
            "launcher_named": [n for n in dead if n + " killed by SIGKILL during the flight"
                               in p.stderr],
            "lost_agents": sim.get("lost_agents"), "contacts": sim.get("contacts"),
            "crashes": sim.get("crashes"), "flight_done": sim.get("flight_done"),
            "collision_held": coll.get("held"), "collision_worst_m": coll.get("worst_margin_m"),
            "held": mon.get("held"), "sim_time_s": j.get("sim_time_s"),
            "wall_time_s": j.get("wall_time_s"), "plan": plan}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "bin"))
    ap.add_argument("--team", action="append",
                    help="team config (repeatable; default: the paper's and a generated "
                         "12-agent rotating team)")
    ap.add_argument("--interface", action="append", choices=["motors", "setpoint"],
                    help="repeatable; default both")
    ap.add_argument("--every", type=float, default=2.0, help="s of plan time between kills")
    ap.add_argument("--agents", help="comma-separated ids to kill (default: every agent)")
    ap.add_argument("--json", action="store_true", help="print the JSON only (default too)")
    a = ap.parse_args()
    if a.every <= 0:
        ap.error("--every must be a positive time")
    launch = os.path.join(a.bin_dir, "continuum-launch")
    if not os.access(launch, os.X_OK):
        ap.error(launch + " is not built")
    tmp = tempfile.TemporaryDirectory(prefix="fault_sweep")
    teams = a.team
    if not teams:
        gen = os.path.join(tmp.name, "twelve_rotate.yaml")
        subprocess.run([os.path.join(a.bin_dir, "continuum-team"), "generate", "--agents", "12",
                        "--plan", "rotate", "-o", gen], check=True, stdout=subprocess.DEVNULL)
        teams = [os.path.join(ROOT, "config", "five_agent.yaml"), gen]
    out = {"every_s": a.every, "runs": []}
    for team in teams:
        for interface in a.interface or ["motors", "setpoint"]:
            # The undisturbed flight gives the plan's start, its length and the ids.
            base = flight(launch, team, interface, None, [])
            plan = base.get("plan") or {}
            start, plan_s = plan.get("mission_start_s"), plan.get("plan_duration_s") or 0.0
            ids = plan.get("agents") or []
            if a.agents:
                ids = [int(x) for x in a.agents.split(",")]
            out.setdefault("undisturbed", []).append(
                {"team": os.path.basename(team), "interface": interface,
                 **{k: v for k, v in base.items() if k != "plan"}})
            k = 0
            while start is not None and k * a.every <= plan_s:
                t = start + k * a.every
                for i in ids:
                    r = flight(launch, team, interface, "kill@%.4f:%d" % (t, i), [])
                    r.pop("plan", None)
                    r.update({"team": os.path.basename(team), "interface": interface,
                              "agent": i, "plan_time_s": k * a.every})
                    out["runs"].append(r)
                    print(json.dumps(r), file=sys.stderr)
                k += 1
    runs = out["runs"]
    out["summary"] = {
        "runs": len(runs),
        "ended": sum(1 for r in runs if r.get("outcome") not in (None, "timeout", "no_json")),
        "named": sum(1 for r in runs if r.get("launcher_named")),
        "collision_violated": sum(1 for r in runs if r.get("collision_held") is False),
        "other_crashes": sum(1 for r in runs
                             if any(c != r["agent"] for c in (r.get("crashes") or []))),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
