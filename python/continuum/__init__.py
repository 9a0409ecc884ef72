"""Continuum from Python: design, check, fly and analyse teams of simulated quadrotors.

    import continuum
    team = continuum.Team.load("config/five_agent.yaml")
    print(team.check().lambda_min)
    flight = team.fly()              # lockstep: the figures of continuum-launch --json
    print(flight.held, flight.worst_margins())

The C++ libraries do the work (pybind11, continuum._continuum): the config
loader, the generator, the designer, the plan check and the launcher, which
starts the real simulator, agents and monitor over DDS. docs/python.md.
"""
from .errors import (ConfigError, ContinuumError, GenerateError, LaunchError, NoSafePlanError,
                     UnfitError)
from .results import CheckResult, Constraint, Flight, LiveRun, Log, McapLog, Sample, read_log
from ._continuum import Team, bin_dir, config_dir, source_dir

__all__ = ["Team", "CheckResult", "Flight", "Constraint", "Log", "McapLog", "LiveRun", "Sample", "read_log", "design", "config",
           "bin_dir", "config_dir", "ContinuumError", "ConfigError", "GenerateError",
           "UnfitError", "NoSafePlanError", "LaunchError"]


def config(name):
    """The path of a shipped config, e.g. config("five_agent.yaml")."""
    import os
    return os.path.join(config_dir(), name)


def design(mission, overrides=None, output=None, max_margin=False):
    """Designs a safe plan for a mission (`continuum-plan design`) and returns the Team.

    `mission` is a mission file or a dict of its sections (docs/config.md);
    the team configuration goes to `output`, or to a temporary file kept while
    the team lives; team.design holds the `continuum-plan design --json` object.
    Raises ConfigError for a bad mission, NoSafePlanError when none is safe.
    """
    import json
    import os
    import tempfile
    from . import _continuum
    if isinstance(mission, dict):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", prefix="continuum-mission-",
                                         delete=False) as f:
            json.dump(mission, f)  # JSON is YAML
        try:
            team, report = _continuum._design(f.name, overrides, output or "", max_margin)
        finally:
            os.unlink(f.name)
    else:
        team, report = _continuum._design(os.fspath(mission), overrides, output or "", max_margin)
    team.design = report
    return team


def _fly(self, interface=None, realtime=False, seed=None, record=None, timeout=None, log=None,
         domain=None, startup_timeout=None, overrides=None, verbose=False):
    """Flies the team: continuum-launch's library starts the simulator, the agents and
    the monitor over DDS, sends the mission and waits for the verdict.

    interface: 'motors' or 'setpoint' (vehicle.interface); realtime: fly in real
    time instead of lockstep; seed: simulation.seed; record: an MCAP recording
    to write; timeout: wall-clock limit (s, default 600); log: where the CSV log
    goes (default a temporary file); domain: the DDS domain (default any free
    one, as the launcher picks); startup_timeout (s); overrides: more --set
    values; verbose: the team's output on stderr instead of flight.output.
    Returns a Flight (held or not); raises LaunchError when the team does not
    start or the run fails, naming the agents; Ctrl-C tears the team down and
    raises KeyboardInterrupt.
    """
    from . import _continuum
    return _continuum._Run(self, interface, realtime, seed, os_fspath(record), timeout,
                           os_fspath(log), domain, startup_timeout, _sets(overrides),
                           verbose).finish()


def _launch(self, interface=None, realtime=False, seed=None, record=None, timeout=None,
            log=None, domain=None, startup_timeout=None, overrides=None, verbose=False,
            poll_s=0.05):
    """Starts the team as fly() does and returns a LiveRun at once: use it as
    `with team.launch(...) as run:` and iterate over it for the monitor's samples
    while the team flies (continuum.Sample: time, positions, margins, ...);
    run.stop() tears the team down, run.flight is the Flight once it has ended.
    Leaving the with block stops a team still flying.
    """
    from . import _continuum
    from .results import LiveRun
    run = _continuum._Run(self, interface, realtime, seed, os_fspath(record), timeout,
                          os_fspath(log), domain, startup_timeout, _sets(overrides), verbose)
    return LiveRun(run, poll_s)


def os_fspath(p):
    import os
    return "" if p is None else os.fspath(p)


def _sets(overrides):
    """{key: value} or ['key=value'] as --set arguments (values other than strings as JSON)."""
    import json
    if not overrides:
        return []
    if isinstance(overrides, str):
        return [overrides]
    if isinstance(overrides, dict):
        return [f"{k}={v if isinstance(v, str) else json.dumps(v)}" for k, v in overrides.items()]
    return [str(s) for s in overrides]


Team.fly = _fly
Team.launch = _launch
