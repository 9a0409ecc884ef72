"""Teams, checks and design through the module, against the CLI's --json (no flight)."""
import json
import pathlib

import numpy as np
import pytest

import continuum
from conftest import SOURCE, run_cli

CONFIGS = sorted(p.name for p in (SOURCE / "config").glob("*.yaml"))


@pytest.mark.parametrize("name", CONFIGS)
def test_load_every_config(name):
    team = continuum.Team.load(f"config/{name}")
    n = len(team.agents)
    assert n >= 1 and len(team.roles) == n
    assert team.positions.shape == (n, team.dimension)
    assert team.weights.shape == (n, n) and team.adjacency.shape == (n, n)
    assert team.waypoints.shape[1:] == (len(team.leaders), team.dimension)
    assert team.waypoints.shape[0] == len(team.waypoint_times)
    for f, nbs in team.in_neighbours.items():
        i = list(team.agents).index(f)
        assert sorted(team.agents[team.adjacency[i]]) == sorted(nbs)
        if not team.check().applicable:
            continue
        assert team.weights[i].sum() == pytest.approx(1.0)


def check_equals_cli(team, *cli_args):
    status, out, _ = run_cli("continuum-plan", "check", *cli_args, "--json")
    r = team.check()
    assert r.to_dict() == json.loads(out)
    assert status == (0 if r.satisfied else 1)
    return r


def test_check_equals_cli_on_the_paper_team():
    r = check_equals_cli(continuum.Team.load("config/five_agent.yaml"), "config/five_agent.yaml")
    d = r.to_dict()
    assert (r.D_s, r.D_b, r.delta_max, r.lambda_min) == (d["D_s"], d["D_b"], d["delta_max"],
                                                          d["lambda_min"])
    assert r.sigma_min == d["min_singular_value"] and r.satisfied is True
    assert r.local_comm_bound == d["local_comm_global_deviation_bound"]
    assert "Theorem 1   satisfied" in str(r)


@pytest.mark.parametrize("kwargs", [dict(agents=9, dimension=2, layout="grid"),
                                    dict(agents=8, dimension=3, follower_mode="local",
                                         spacing=3.0),
                                    dict(agents=50, follower_mode="local")])  # widened
def test_check_equals_cli_on_generated_teams(tmp_path, kwargs):
    team = continuum.Team.generate(**kwargs)
    check_equals_cli(team, team.file)
    # The same team from continuum-team, byte for byte.
    args = [f"--{k.replace('_', '-')}={v}" for k, v in kwargs.items()]
    run_cli("continuum-team", "generate", *args, "-o", tmp_path / "t.yaml", check_status=0)
    assert (tmp_path / "t.yaml").read_text() == pathlib.Path(team.file).read_text()


def test_overrides_are_the_clis_set(tmp_path):
    team = continuum.Team.load("config/five_agent.yaml").with_overrides({"team.delta": 0.3})
    assert team.delta == 0.3 and team.overrides == ["team.delta=0.3"]
    check_equals_cli(team, "config/five_agent.yaml", "--set", "team.delta=0.3")
    team.save(tmp_path / "saved.yaml")
    again = continuum.Team.load(str(tmp_path / "saved.yaml"))
    assert again.delta == 0.3
    assert np.array_equal(again.positions, team.positions)
    assert again.check().lambda_min == team.check().lambda_min


def test_a_bad_config_raises_with_file_line_and_column():
    status, _, err = run_cli("continuum-plan", "check", "tests/config/bad/altitude_negative.yaml")
    with pytest.raises(continuum.ConfigError) as e:
        continuum.Team.load("tests/config/bad/altitude_negative.yaml")
    assert status == 2 and err.strip() == "continuum-plan: " + str(e.value)
    assert (e.value.file, e.value.line) == ("tests/config/bad/altitude_negative.yaml", 5)
    assert e.value.column is not None
    with pytest.raises(continuum.ConfigError, match="team.delta"):
        continuum.Team.load("config/five_agent.yaml", {"team.delta": "many"})


def test_generate_refuses_as_the_cli():
    with pytest.raises(continuum.GenerateError):
        continuum.Team.generate(agents=2)


def test_design_equals_the_cli(tmp_path):
    mission = sorted((SOURCE / "config" / "missions").glob("*.yaml"))[0]
    out = tmp_path / "designed.yaml"
    status, stdout, _ = run_cli("continuum-plan", "design", mission.relative_to(SOURCE), "-o", out,
                                "--json")
    if status != 0:
        with pytest.raises(continuum.NoSafePlanError):
            continuum.design(str(mission.relative_to(SOURCE)))
        return
    team = continuum.design(str(mission.relative_to(SOURCE)), output=str(tmp_path / "py.yaml"))
    cli = json.loads(stdout)
    cli.pop("output")
    mine = dict(team.design)
    mine.pop("output")
    assert mine == cli
    assert (tmp_path / "py.yaml").read_text().replace(str(tmp_path / "py.yaml"), "X") == \
        out.read_text().replace(str(out), "X")
    assert team.check().satisfied
