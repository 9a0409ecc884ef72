"""continuum-plot on fabricated logs: the 3-D views, the large-team legend and its choice of the
worst agents, and its refusals (exit 2). ctest runs it as `monitor.plot_views` with the built
script in CONTINUUM_PLOT; the logs carry the columns continuum-monitor --log writes
(docs/monitor.md), the figures are checked to exist, the selection through --json."""

import contextlib
import importlib.machinery
import importlib.util
import io
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

PLOT = os.environ.get("CONTINUUM_PLOT", "continuum-plot")

# The monitor's log columns, in its order (monitor/src/csv_log.cpp).
COLUMNS = [
    "time_s", "tick", "plan_time_s", "phase", "judged", "agent", "is_leader", "mode",
    "true_x_m", "true_y_m", "true_z_m", "est_x_m", "est_y_m", "est_z_m",
    "local_desired_x_m", "local_desired_y_m", "local_desired_z_m",
    "global_desired_x_m", "global_desired_y_m", "global_desired_z_m",
    "containment_distance_m", "containment_margin_m", "nearest_agent", "nearest_distance_m",
    "collision_margin_m", "local_deviation_m", "local_margin_m", "global_deviation_m",
    "global_margin_m", "min_singular_value", "mode_name",
]
EPS, DELTA = 0.28, 0.4
PLAN_S = 6.0
STEPS = 31  # samples over the plan, 0.2 s apart


def load_plot():
    loader = importlib.machinery.SourceFileLoader("continuum_plot", PLOT)
    spec = importlib.util.spec_from_loader("continuum_plot", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


class Team:
    """Reference positions, roles and the homogeneous transformation r(tau) = A(tau) r + d(tau)
    of a fabricated flight; deviation(id, tau) and containment(id, tau) give each agent's
    figures, so a test decides who is worst."""

    def __init__(self, dim, leaders, followers, transform):
        self.dim = dim
        self.ref = dict(leaders)
        self.ref.update(followers)
        self.leaders = set(leaders)
        self.transform = transform
        self.deviation = lambda a, tau: 0.05 * (1 + math.sin(3 * tau + a)) / 2
        self.containment = lambda a, tau: 1.0 + 0.01 * a

    def desired(self, a, tau):
        A, d = self.transform(tau / PLAN_S)
        r = self.ref[a] + [0.0] * (3 - len(self.ref[a]))
        return [sum(A[i][k] * r[k] for k in range(3)) + d[i] for i in range(3)]

    def simplex(self, s, grow):
        ids = sorted(self.leaders)
        A, d = self.transform(s)
        pts = []
        for a in ids:
            r = self.ref[a] + [0.0] * (3 - len(self.ref[a]))
            pts.append([sum(A[i][k] * r[k] for k in range(3)) + d[i] for i in range(3)])
        c = [sum(p[i] for p in pts) / len(pts) for i in range(3)]
        return [[c[i] + grow * (p[i] - c[i]) for i in range(self.dim)] for p in pts]

    def write(self, directory, name, dimension_key=True):
        log = os.path.join(directory, name + ".csv")
        rows = [",".join(COLUMNS)]
        ids = sorted(self.ref)
        for k in range(-3, STEPS):  # three samples before the mission: not judged
            tau = k * PLAN_S / (STEPS - 1)
            judged = 1 if k >= 0 else 0
            pos = {}
            for a in ids:
                r_d = self.desired(a, max(tau, 0.0))
                dev = self.deviation(a, tau)
                pos[a] = (r_d, [r_d[0] + dev, r_d[1], r_d[2]], dev)
            for a in ids:
                r_d, r, dev = pos[a]
                others = [(math.dist(r, pos[b][1]), b) for b in ids if b != a]
                near, nb = min(others)
                dist = self.containment(a, tau)
                lead = a in self.leaders
                vals = [tau + 10.0, 4000 + k, tau, 1, judged, a, 1 if lead else 0, 2] + r + r
                vals += r_d + r_d
                vals += [dist, dist if lead else dist - EPS, nb, near, near - 2 * EPS]
                vals += [0.8 * dev, DELTA - 0.8 * dev, dev, DELTA - dev, 0.9]
                rows.append(",".join(f"{v:.6f}" if isinstance(v, float) else str(v)
                                     for v in vals) + ",mission")
        with open(log, "w") as f:
            f.write("\n".join(rows) + "\n")
        meta = {
            "format": "continuum-monitor-log", "version": 1, "config": name + ".yaml",
            "epsilon_m": EPS, "delta_m": DELTA, "waypoint_times_s": [0.0, PLAN_S / 2, PLAN_S],
            "applicable": {"containment": True, "collision": True, "local_deviation": True,
                           "global_deviation": True},
            "waypoints": [{"index": i, "plan_time_s": s * PLAN_S,
                           "leading": self.simplex(s, 1.0), "bounding": self.simplex(s, 1.3)}
                          for i, s in enumerate((0.0, 0.5, 1.0))],
        }
        if dimension_key:
            meta["dimension"] = self.dim
        with open(os.path.join(directory, name + ".meta.json"), "w") as f:
            json.dump(meta, f)
        return log


def team_3d():
    """Four leaders on a regular tetrahedron, four followers inside; the team shrinks by 30 %
    vertically and climbs 1 m, so z varies with the deformation."""
    leaders = {1: [3.0, 3.0, 8.0], 2: [3.0, -3.0, 2.0], 3: [-3.0, 3.0, 2.0], 4: [-3.0, -3.0, 8.0]}
    followers = {5: [0.8, 0.0, 5.0], 6: [-0.8, 0.0, 5.0], 7: [0.0, 0.8, 4.2], 8: [0.0, -0.8, 5.8]}
    return Team(3, leaders, followers,
                lambda s: ([[1, 0, 0], [0, 1, 0], [0, 0, 1 - 0.3 * s]], [0.0, 0.0, 1.0 * s]))


def team_40():
    """A 2-D team: three leaders on a triangle and 37 followers on a grid inside it, translated
    2 m in x. Follower 31 violates the global deviation (margin -0.05 m), follower 17 comes
    within 0.02 m, leader 2's containment margin dips to 0.03 m and follower 23's deviation
    margin to 0.05 m; every other margin stays above 0.3 m."""
    leaders = {1: [-12.0, -7.0], 2: [12.0, -7.0], 3: [0.0, 14.0]}
    followers, a = {}, 4
    for row in range(7):
        for col in range(-row, row + 1):
            if a <= 40:
                followers[a] = [1.3 * col, 6.0 - 1.6 * row]
                a += 1
    assert len(followers) == 37
    team = Team(2, leaders, followers,
                lambda s: ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [2.0 * s, 0.0, 1.5]))
    peak = {31: 0.45, 17: 0.38, 23: 0.35}
    team.deviation = lambda a, tau: (peak[a] if a in peak and abs(tau - 3.0) < 0.1
                                     else 0.05)
    team.containment = lambda a, tau: 0.03 if a == 2 and abs(tau - 4.0) < 0.1 else 1.0
    return team


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 10000


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="continuum_plot_views_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def plot(self, *args):
        return subprocess.run([PLOT, *args], capture_output=True, text=True, timeout=60)

    def plot_json(self, *args):
        r = self.plot(*args, "--json", "--dpi", "40")
        self.assertEqual(r.returncode, 0, r.stderr)
        out = json.loads(r.stdout)
        for f in out["files"]:
            self.assertTrue(is_png(f), f)
        return out

    def test_3d_team_gets_top_side_and_3d_views(self):
        log = team_3d().write(self.dir, "team3d")
        out = self.plot_json(log, "-o", os.path.join(self.dir, "figs3d"), "--legend-max", "8")
        self.assertEqual(out["dimension"], 3)
        self.assertEqual(out["views"], ["top", "side", "3d"])
        self.assertEqual([os.path.basename(f) for f in out["files"]],
                         ["constraints.png", "paths.png"])
        self.assertEqual(out["agents"], 8)
        self.assertEqual(out["samples"], 8 * STEPS)  # the judged ones only
        self.assertEqual(out["leaders"], [1, 2, 3, 4])
        # Eight agents with --legend-max 8: one entry each, in id order.
        self.assertEqual(out["legend"], "every_agent")
        self.assertEqual(out["legend_entries"],
                         [f"leader {a}" for a in range(1, 5)] +
                         [f"follower {a}" for a in range(5, 9)])

    def test_40_agents_legend_shows_roles_and_the_worst(self):
        log = team_40().write(self.dir, "team40")
        out = self.plot_json(log, "-o", os.path.join(self.dir, "figs40"))
        self.assertEqual(out["dimension"], 2)
        self.assertEqual(out["views"], ["top"])
        self.assertEqual(out["agents"], 40)
        self.assertEqual(out["legend"], "roles_and_worst")
        worst = out["worst"]
        self.assertEqual([w["agent"] for w in worst], [31, 17, 2])
        self.assertEqual([w["constraint"] for w in worst],
                         ["global_deviation", "global_deviation", "containment"])
        self.assertEqual([w["role"] for w in worst], ["follower", "follower", "leader"])
        for w, m in zip(worst, (-0.05, 0.02, 0.03)):
            self.assertAlmostEqual(w["margin_m"], m, places=6)
        self.assertAlmostEqual(worst[0]["plan_time_s"], 3.0, places=6)
        self.assertAlmostEqual(worst[2]["plan_time_s"], 4.0, places=6)
        self.assertEqual(out["legend_entries"][:2], ["leaders (3)", "followers (37)"])
        self.assertEqual(out["legend_entries"][2:],
                         ["follower 31: -0.050 m global deviation",
                          "follower 17: +0.020 m global deviation",
                          "leader 2: +0.030 m containment"])


class SelectionTest(unittest.TestCase):
    """The selection functions themselves (no matplotlib needed)."""

    @classmethod
    def setUpClass(cls):
        cls.plot = load_plot()

    def cols(self, rows):
        """rows: (agent, leader, judged, containment, collision, local, global margins)."""
        keys = ["agent", "is_leader", "judged", "containment_margin_m", "collision_margin_m",
                "local_margin_m", "global_margin_m"]
        cols = {k: [float(r[i]) for r in rows] for i, k in enumerate(keys)}
        cols["plan_time_s"] = [0.1 * i for i in range(len(rows))]
        cols["time_s"] = cols["plan_time_s"]
        return cols

    def test_worst_ranks_the_smallest_margin_over_judged_applicable_constraints(self):
        nan = float("nan")
        cols = self.cols([
            (1, 1, 1, 0.50, 0.90, 0.30, 0.30),
            (2, 0, 1, 0.40, -1.0, 0.25, 0.20),  # collision: not applicable below
            (3, 0, 1, 0.10, 0.90, 0.35, 0.35),
            (4, 0, 0, -2.0, 0.90, 0.35, 0.35),  # not judged
            (4, 0, 1, 0.60, 0.90, 0.31, 0.31),
            (5, 0, 1, nan, nan, nan, nan),  # nothing to rank
            (3, 0, 1, 0.12, 0.90, 0.33, 0.05),
        ])
        applicable = {"containment": True, "collision": False, "local_deviation": True,
                      "global_deviation": True}
        rows = self.plot.select(cols, False)
        worst = self.plot.worst_agents(cols, rows, applicable, 10)
        self.assertEqual([w["agent"] for w in worst], [3, 2, 1, 4])
        self.assertEqual(worst[0]["constraint"], "global_deviation")
        self.assertAlmostEqual(worst[0]["margin_m"], 0.05)
        self.assertAlmostEqual(worst[0]["plan_time_s"], 0.6)
        self.assertEqual(worst[1]["margin_m"], 0.20)
        self.assertEqual(worst[2]["role"], "leader")
        self.assertEqual(len(self.plot.worst_agents(cols, rows, applicable, 2)), 2)
        # With collision applicable, agent 2's -1.0 ranks first.
        applicable["collision"] = True
        self.assertEqual(self.plot.worst_agents(cols, rows, applicable, 1)[0]["agent"], 2)

    def test_dimension_from_the_sidecar_else_the_leading_simplex(self):
        tri = {"leading": [[0, 0, 1], [1, 0, 1], [0, 1, 1]]}
        tet = {"leading": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]}
        self.assertEqual(self.plot.team_dimension({"dimension": 3, "waypoints": [tri]}), 3)
        self.assertEqual(self.plot.team_dimension({"dimension": 2, "waypoints": [tet]}), 2)
        self.assertEqual(self.plot.team_dimension({"waypoints": [tet]}), 3)
        self.assertEqual(self.plot.team_dimension({"waypoints": [tri]}), 2)


class RefusalTest(unittest.TestCase):
    """Bad input: exit 2 and a message naming the problem, never a traceback. In-process
    (main(argv) is what the script exits with), one process for the lot."""

    @classmethod
    def setUpClass(cls):
        cls.plot = load_plot()

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="continuum_plot_refuse_")
        self.log = team_3d().write(self.dir, "good")
        self.meta = os.path.join(self.dir, "good.meta.json")
        with open(self.meta) as f:
            self.sidecar = json.load(f)
        self.out = os.path.join(self.dir, "figs")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def refuse(self, args, needle):
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            status = self.plot.main(args)
        self.assertEqual(status, 2, f"{args}: {err.getvalue()}")
        # The last line names the problem (argparse prints its usage first).
        self.assertIn(needle, err.getvalue().strip().splitlines()[-1])
        self.assertNotIn("Traceback", err.getvalue())
        self.assertFalse(os.path.exists(os.path.join(self.out, "constraints.png")))

    def spoiled_meta(self, **change):
        path = os.path.join(self.dir, "spoiled.meta.json")
        with open(path, "w") as f:
            json.dump(dict(self.sidecar, **change), f)
        return path

    def test_bad_logs_sidecars_and_options_exit_two(self):
        self.refuse([os.path.join(self.dir, "none.csv"), "-o", self.out], "cannot read")
        self.refuse([self.dir, "-o", self.out], "cannot read")  # a directory
        self.refuse([self.log, "-o", self.log], self.log)  # DIR is a file
        for change, needle in (({"format": "something-else"}, "format"),
                               ({"version": 7}, "version 7"),
                               ({"epsilon_m": "wide"}, "epsilon_m"),
                               ({"dimension": 4}, "dimension 4"),
                               ({"waypoints": [{"leading": [[0, "x"]]}]}, "waypoints[0]"),
                               ({"applicable": []}, "applicable")):
            self.refuse([self.log, "-o", self.out, "--meta", self.spoiled_meta(**change)], needle)
        far = [[0.0, 0.0, 2e6]] * 4
        self.refuse([self.log, "-o", self.out, "--meta",
                     self.spoiled_meta(waypoints=[{"leading": far}])], "beyond")
        with open(self.log) as f:
            lines = f.read().splitlines()
        cells = lines[5].split(",")
        cells[COLUMNS.index("true_z_m")] = "3e7"
        lines[5] = ",".join(cells)
        spoiled = os.path.join(self.dir, "far.csv")
        with open(spoiled, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.refuse([spoiled, "-o", self.out, "--meta", self.meta], "far.csv:6: column true_z_m")
        for opt, value in (("--worst", "-1"), ("--legend-max", "0"), ("--dpi", "0")):
            self.refuse([self.log, "-o", self.out, opt, value], opt)
        self.refuse([self.log, "-o", self.out, "--view", "4d"], "--view")
        # The real program, once: its exit status and message.
        r = subprocess.run([PLOT, os.path.join(self.dir, "none.csv"), "-o", self.out],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("none.csv: cannot read", r.stderr)

    def test_help_documents_every_option(self):
        r = subprocess.run([PLOT, "--help"], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0)
        for opt in ("--output-dir", "--meta", "--all", "--dpi", "--view", "--legend-max",
                    "--worst", "--json", "Exit status"):
            self.assertIn(opt, r.stdout)


if __name__ == "__main__":
    unittest.main()
