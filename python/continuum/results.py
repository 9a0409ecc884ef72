"""What a check and a flight return, and read_log (pure Python over numpy)."""
import copy
import csv
import re

from .errors import LaunchError

__all__ = ["CheckResult", "Flight", "Log", "McapLog", "LiveRun", "Sample", "read_log"]


class CheckResult:
    """The pre-flight check of a team (`continuum-plan check`).

    Attributes are the check's figures (None where Theorem 1 does not apply, a
    single vehicle): D_s, D_b, D_l, delta_max, lambda_min (m, m, m, m, -),
    sigma_min and sigma_min_time (the smallest singular value of Q along the
    plan and when, s), satisfied (the Theorem 1 verdict, obstacles and local
    mode included), applicable, weights, local_comm_amplification and
    local_comm_bound (the local-communication bound on global deviation, m).
    to_dict() is `continuum-plan check --json`; str() is its text.
    """

    def __init__(self, report, text):
        self._d = report
        self.text = text
        g = report.get
        self.applicable = g("theorem1_applicable")
        self.D_s, self.D_b, self.D_l = g("D_s"), g("D_b"), g("D_l")
        self.delta_max, self.lambda_min = g("delta_max"), g("lambda_min")
        self.sigma_min, self.sigma_min_time = g("min_singular_value"), g("min_singular_value_time")
        self.satisfied = g("plan_safe", g("theorem1_satisfied")) if self.applicable else True
        self.theorem1_satisfied = g("theorem1_satisfied")
        self.weights = {int(f): {int(n): w for n, w in row.items()}
                        for f, row in g("weights", {}).items()}
        self.local_comm_amplification = g("local_comm_amplification")
        self.local_comm_bound = g("local_comm_global_deviation_bound")
        self.plan_duration_s = g("plan_duration_s")
        self.leaders, self.followers = g("leaders"), g("followers")

    def to_dict(self):
        """The object `continuum-plan check --json` prints, key for key."""
        return copy.deepcopy(self._d)

    def __bool__(self):
        return bool(self.satisfied)

    def __str__(self):
        return self.text

    def __repr__(self):
        return (f"<CheckResult satisfied={self.satisfied} lambda_min={self.lambda_min} "
                f"sigma_min={self.sigma_min}>")


class Constraint:
    """One constraint of a flight: applicable (obstacle: only with obstacles), held, its
    worst margin (m), when (s, sim time) and which agent; raw is the monitor's object."""

    def __init__(self, name, d):
        self.name = name
        self.applicable = d.get("applicable", True)
        self.held = d.get("held")
        self.worst_margin = d.get("worst_margin_m")
        self.time = d.get("worst_time_s", d.get("time_s"))
        self.agent = d.get("worst_agent", d.get("agent"))
        self.raw = d

    def __repr__(self):
        return (f"<Constraint {self.name} applicable={self.applicable} held={self.held} worst_margin={self.worst_margin} "
                f"time={self.time} agent={self.agent}>")


class Log:
    """A monitor CSV log as arrays: times (T,), agents (N,), and per agent and time
    positions, estimated, desired (global r_HT), local_desired (T, N, 3), and
    every numeric column in columns[name] (T, N); NaN where an agent has no row."""

    def __init__(self, path):
        import numpy as np
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        self.path = path
        self.times = np.array(sorted({float(r["time_s"]) for r in rows}))
        self.agents = np.array(sorted({int(r["agent"]) for r in rows}))
        t_index = {t: i for i, t in enumerate(self.times)}
        a_index = {a: i for i, a in enumerate(self.agents)}
        shape = (len(self.times), len(self.agents))
        names = [k for k in (rows[0].keys() if rows else [])
                 if k not in ("time_s", "agent", "phase", "mode_name")]
        self.columns = {k: np.full(shape, np.nan) for k in names}
        self.phase = np.full(shape, "", dtype=object)
        self.mode_name = np.full(shape, "", dtype=object)
        for r in rows:
            i, j = t_index[float(r["time_s"])], a_index[int(r["agent"])]
            for k in names:
                self.columns[k][i, j] = float(r[k])
            self.phase[i, j] = r["phase"]
            self.mode_name[i, j] = r["mode_name"]

        def xyz(prefix):
            return np.stack([self.columns[f"{prefix}_{c}_m"] for c in "xyz"], axis=-1)
        self.positions = xyz("true")
        self.estimated = xyz("est")
        self.desired = xyz("global_desired")
        self.local_desired = xyz("local_desired")


class McapLog:
    """An MCAP recording (continuum-launch --record, Team.fly(record=...)) as arrays, from
    its JSON channels: times (T,) from /monitor/margins, margins {containment_m,
    collision_m, local_deviation_m, global_deviation_m, obstacle_m, sigma_min_q,
    plan_time_s, judged: (T,)}, agents (N,), positions (T, N, 3) from /tf (the monitor's
    ground truth), per-agent columns[name] (T, N) from /monitor/agent/<id>, events
    [(time_s, message)] from /monitor/log, and topics (every JSON channel's
    [(log_time_ns, JSON text)])."""

    def __init__(self, path):
        import json
        import numpy as np
        from . import _continuum
        self.path = path
        self.topics = _continuum._read_mcap(path)
        margins = [json.loads(d) for _, d in self.topics.get("/monitor/margins", [])]
        self.times = np.array([m["time_s"] for m in margins])
        keys = sorted({k for m in margins for k in m if k != "time_s"})
        self.margins = {k: np.array([np.nan if m.get(k) is None else float(m[k])
                                     for m in margins]) for k in keys}
        t_index = {t: i for i, t in enumerate(self.times)}
        ids = sorted(int(t.rsplit("/", 1)[1]) for t in self.topics
                     if t.startswith("/monitor/agent/"))
        self.agents = np.array(ids)
        a_index = {a: i for i, a in enumerate(ids)}
        shape = (len(self.times), len(ids))
        self.columns = {}
        for a in ids:
            for log_time, d in self.topics[f"/monitor/agent/{a}"]:
                row = json.loads(d)
                i = t_index.get(log_time / 1e9, None)
                if i is None:
                    i = int(np.argmin(np.abs(self.times - log_time / 1e9)))
                for k, v in row.items():
                    if isinstance(v, bool) or isinstance(v, (int, float)) or v is None:
                        col = self.columns.setdefault(k, np.full(shape, np.nan))
                        col[i, a_index[a]] = np.nan if v is None else float(v)
        self.positions = np.full(shape + (3,), np.nan)
        for log_time, d in self.topics.get("/tf", []):
            i = int(np.argmin(np.abs(self.times - log_time / 1e9))) if len(self.times) else 0
            for tf in json.loads(d)["transforms"]:
                a = int(tf["child_frame_id"].split("_", 1)[1])
                if a in a_index:
                    p = tf["translation"]
                    self.positions[i, a_index[a]] = (p["x"], p["y"], p["z"])
        self.events = [(t / 1e9, json.loads(d)["message"])
                       for t, d in self.topics.get("/monitor/log", [])]


def read_log(path):
    """Reads a monitor CSV log (continuum-launch --log, Team.fly) into a Log, or an MCAP
    recording (a path ending in .mcap: --record) into an McapLog, of numpy arrays."""
    import os
    if os.fspath(path).endswith(".mcap"):
        return McapLog(os.fspath(path))
    return Log(path)


def _deviation(d):
    return {k: d.get(k) for k in ("mean", "std", "max", "samples")}


class Flight:
    """A flight of a team (`continuum-launch`): held, constraints, per-agent
    deviation statistics (m), real_time_factor, to_dict() (`continuum-launch
    --json`), and the trajectories of its CSV log: times (T,), positions and
    desired (T, N, 3), agents (N,), with log the whole Log."""

    def __init__(self, result, log_path, tmp=None):
        self._d = result
        self._tmp = tmp
        self.log_path = log_path
        mon = result.get("monitor") or {}
        self.held = mon.get("held")
        self.exit_status = result.get("exit_status")
        self.outcome = result.get("outcome")
        self.sim_time_s = result.get("sim_time_s")
        self.wall_time_s = result.get("wall_time_s")
        self.real_time_factor = result.get("real_time_factor")
        self.domain = result.get("domain")
        self.min_singular_value = mon.get("min_singular_value")
        self.constraints = {n: Constraint(n, c) for n, c in (mon.get("constraints") or {}).items()}
        self.deviations = {int(a): {k: _deviation(v.get(k, {}))
                                    for k in ("local_deviation", "global_deviation")}
                           for a, v in (result.get("agents") or {}).items()}
        self._log = None

    @property
    def log(self):
        """The flight's CSV log as a Log (read on first use)."""
        if self._log is None:
            self._log = read_log(self.log_path)
        return self._log

    @property
    def times(self):
        return self.log.times

    @property
    def positions(self):
        return self.log.positions

    @property
    def desired(self):
        return self.log.desired

    @property
    def agents(self):
        return self.log.agents

    def worst_margins(self):
        """{constraint: worst margin (m)} of the applicable constraints."""
        return {n: c.worst_margin for n, c in self.constraints.items() if c.applicable}

    def to_dict(self):
        """The object `continuum-launch --json` prints, key for key."""
        return copy.deepcopy(self._d)

    def __repr__(self):
        return (f"<Flight held={self.held} outcome={self.outcome} sim_time_s={self.sim_time_s} "
                f"real_time_factor={self.real_time_factor}>")


_GROUP = re.compile(r"((?:\d+ )*\d+)(?: \.\.\. and \d+ more)? \(([^)]+)\)")


def _agents_named(lines):
    """Agent ids a startup line names ("...; missing 3 4 (not matched), 5 (not started)")."""
    for line in reversed(lines):
        if "agents up," in line and ";" in line:
            tail = line.split(";", 1)[1]
            return sorted({int(i) for ids, _ in _GROUP.findall(tail) for i in ids.split()})
    return []


def _flight_or_raise(exit_status, refusal, result, log_path, output_path, tmp):
    """The module's end of Team.fly: a Flight, or LaunchError with the launcher's words."""
    output = ""
    if output_path:
        with open(output_path, errors="replace") as f:
            output = f.read()
    if refusal:
        raise LaunchError("continuum-launch: " + refusal, exit_status, None, (), None, output)
    outcome = result.get("outcome") if result else None
    if outcome in ("flight_ended", "agent_failed"):
        return Flight(result, log_path, tmp)
    lines = [l for l in output.splitlines() if l.startswith("continuum-launch: ")]
    agents = _agents_named(lines)
    message = "\n".join(lines[-6:]) if lines else f"continuum-launch: {outcome}"
    raise LaunchError(message, exit_status, outcome, agents, result, output)


class Sample:
    """One state tick of the monitor's log while the team flies: time (s), plan_time
    (s), phase, agents (N,), positions, desired (global r_HT) and local_desired
    (N, 3, m), and margins: {containment, collision, local_deviation,
    global_deviation: the smallest over the judged agents (m), None before judging}."""

    _MARGINS = {"containment": "containment_margin_m", "collision": "collision_margin_m",
                "local_deviation": "local_margin_m", "global_deviation": "global_margin_m"}

    def __init__(self, rows):
        import numpy as np
        self.time = float(rows[0]["time_s"])
        self.plan_time = float(rows[0]["plan_time_s"])
        self.phase = rows[0]["phase"]
        self.agents = np.array([int(r["agent"]) for r in rows])
        self.modes = [r["mode_name"] for r in rows]

        def xyz(prefix):
            return np.array([[float(r[f"{prefix}_{c}_m"]) for c in "xyz"] for r in rows])
        self.positions = xyz("true")
        self.desired = xyz("global_desired")
        self.local_desired = xyz("local_desired")
        judged = [r for r in rows if r["judged"] == "1"]
        self.margins = {}
        for name, col in self._MARGINS.items():
            vals = [float(r[col]) for r in judged]
            vals = [v for v in vals if v == v]
            self.margins[name] = min(vals) if vals else None

    def __repr__(self):
        return f"<Sample t={self.time:.3f} s phase={self.phase} margins={self.margins}>"


class LiveRun:
    """A team flying (Team.launch): iterate for its Samples, stop() to tear it down;
    flight is the Flight once the run has ended (None before). A context manager:
    leaving the with block stops the team if it still flies and waits for the end."""

    def __init__(self, run, poll_s=0.05):
        self._run = run
        self._poll_s = poll_s
        self.flight = None
        self._error = None

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if self.flight is None and self._error is None:
            self._run.stop()
            try:
                self._end()
            except LaunchError as e:
                # Stopped here: the launcher's interrupted outcome is what was asked for.
                self._error = e
                if kind is None and e.outcome != "interrupted":
                    raise
        return False

    def stop(self):
        """Tears the team down (the launcher's Ctrl-C) and waits for the end; the Flight,
        or None when the flight did not end (the launcher's interrupted outcome)."""
        self._run.stop()
        try:
            return self._end()
        except LaunchError as e:
            self._error = e
            return None

    def _end(self):
        if self.flight is None:
            self.flight = self._run.finish()
        return self.flight

    def __iter__(self):
        """The log's samples as the monitor writes them, one per state tick, until the end."""
        import os
        path = self._run.log
        buf, header, rows, tick = "", None, [], None
        f = None
        try:
            while True:
                ended = self._run.wait(self._poll_s)
                if f is None and os.path.exists(path):
                    f = open(path, newline="")
                chunk = f.read() if f else ""
                buf += chunk
                *lines, buf = buf.split("\n")
                for line in lines:
                    if header is None:
                        header = line.split(",")
                        continue
                    r = dict(zip(header, next(csv.reader([line]))))
                    if tick is not None and r["tick"] != tick and rows:
                        yield Sample(rows)
                        rows = []
                    tick = r["tick"]
                    rows.append(r)
                if ended and not chunk:
                    break
            if rows:
                yield Sample(rows)
        finally:
            if f:
                f.close()
        self._end()
