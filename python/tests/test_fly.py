"""Flights through the module: the real processes over DDS, each on a free domain the
launcher locks (as tests/e2e's do). Run serially (ctest RUN_SERIAL)."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import continuum
from conftest import BIN, SOURCE, processes_with, run_cli  # noqa: F401


def figures(d):
    """What must not change between two lockstep flights of one config."""
    m = d["monitor"]
    return {"held": m["held"], "min_singular_value": m["min_singular_value"],
            "constraints": m["constraints"], "agents": d["agents"], "sim_time_s": d["sim_time_s"]}


def test_fly_the_paper_team_equals_continuum_launch(tmp_path):
    cli_log = tmp_path / "cli.csv"
    status, out, _ = run_cli("continuum-launch", "config/five_agent.yaml", "--json",
                             "--no-monitor-live", "--log", cli_log)
    assert status == 0
    cli = json.loads(out)
    # Recording changes nothing of the flight; its JSON channels are read back below.
    flight = continuum.Team.load("config/five_agent.yaml").fly(record=tmp_path / "f.mcap")
    d = flight.to_dict()
    assert set(d) == set(cli)
    assert figures(d) == figures(cli)  # exactly: lockstep is repeatable
    assert flight.held is True and flight.exit_status == 0
    assert flight.real_time_factor == d["real_time_factor"] > 0
    assert sorted(flight.worst_margins()) == ["collision", "containment", "global_deviation",
                                              "local_deviation"]
    for name, c in flight.constraints.items():
        assert c.applicable == (name != "obstacle")
        if not c.applicable:
            continue
        assert c.held and c.worst_margin == cli["monitor"]["constraints"][name]["worst_margin_m"]
    assert flight.deviations[4]["global_deviation"]["max"] == \
        cli["agents"]["4"]["global_deviation"]["max"]
    # The trajectories are the CSV log's, the same as the CLI's log.
    log = continuum.read_log(str(cli_log))
    t, n = len(flight.times), len(flight.agents)
    assert flight.positions.shape == flight.desired.shape == (t, n, 3)
    assert np.array_equal(flight.times, log.times)
    assert np.array_equal(flight.positions, log.positions, equal_nan=True)
    assert np.array_equal(flight.desired, log.desired, equal_nan=True)
    assert list(flight.agents) == [1, 2, 3, 4, 5]
    # The recording: the same samples, positions as the log's to its 6 decimals.
    rec = continuum.read_log(tmp_path / "f.mcap")
    assert np.array_equal(rec.times, log.times) and list(rec.agents) == [1, 2, 3, 4, 5]
    assert np.nanmax(np.abs(rec.positions - log.positions)) <= 5e-7
    assert np.nanmax(np.abs(rec.columns["global_margin_m"] -
                            log.columns["global_margin_m"])) <= 5e-7
    assert rec.events[-1][1].startswith("verdict: held")


def fake_bin(tmp_path):
    """A bin directory whose continuum-agent never matches its teammates."""
    b = tmp_path / "bin"
    b.mkdir()
    for p in ("continuum-sim", "continuum-monitor"):
        (b / p).symlink_to(BIN / p)
    agent = b / "continuum-agent"
    agent.write_text("#!/bin/sh\nwhile :; do sleep 1; done\n")
    agent.chmod(0o755)
    return b


def test_a_team_that_cannot_start_raises_naming_the_agents(tmp_path, monkeypatch):
    monkeypatch.setenv("CONTINUUM_BIN_DIR", str(fake_bin(tmp_path)))
    config = tmp_path / "never.yaml"
    config.write_text((SOURCE / "config/five_agent.yaml").read_text())
    with pytest.raises(continuum.LaunchError) as e:
        continuum.Team.load(str(config)).fly(startup_timeout=3)
    assert e.value.outcome == "startup_timeout" and e.value.exit_status == 4
    assert e.value.agents == [1, 2, 3, 4, 5]
    assert "did not match" in e.value.message
    assert processes_with(config) == []


INTERRUPTED = """
import continuum, sys
try:
    continuum.Team.load(sys.argv[1]).fly(realtime=False)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(3)
"""


def test_keyboard_interrupt_during_fly_tears_the_team_down(tmp_path):
    config = tmp_path / "interrupted.yaml"
    config.write_text((SOURCE / "config/five_agent.yaml").read_text())
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    p = subprocess.Popen([sys.executable, "-c", INTERRUPTED, str(config)], cwd=SOURCE, env=env,
                         stdout=subprocess.PIPE, text=True)
    # Until the team's processes are up (or the script ended early).
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and p.poll() is None and \
            len(processes_with(config)) < 7:
        time.sleep(0.2)
    time.sleep(4.0)  # matched (about 2 s) and flying
    assert p.poll() is None, "fly() ended before the interrupt"
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3 and "KeyboardInterrupt" in out
    assert processes_with(config) == []


def test_launch_iterates_over_the_monitors_samples_and_stops(tmp_path):
    config = tmp_path / "live.yaml"
    config.write_text((SOURCE / "config/five_agent.yaml").read_text())
    times = []
    with continuum.Team.load(str(config)).launch() as run:
        for sample in run:
            assert list(sample.agents) == [1, 2, 3, 4, 5]
            assert sample.positions.shape == sample.desired.shape == (5, 3)
            times.append(sample.time)
            if sample.time >= 2.0:
                break
        assert run.stop() is None  # stopped: no flight that ended
    assert len(times) >= 100 and times == sorted(times) and len(set(times)) == len(times)
    assert processes_with(config) == []
