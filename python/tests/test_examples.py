"""The sweep example, shortened to two values of team.delta: it runs and writes its figure."""
import pathlib
import subprocess
import sys

from conftest import SOURCE


def test_the_delta_sweep_runs_and_saves_its_figure(tmp_path):
    fig = tmp_path / "sweep.png"
    p = subprocess.run([sys.executable, str(SOURCE / "examples/delta_sweep.py"),
                        "--values", "0.3,0.4", "-o", str(fig)],
                       cwd=SOURCE, capture_output=True, text=True, timeout=280)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].split()[:2] == ["delta", "(m)"]
    assert [l.split()[0] for l in lines[1:3]] == ["0.300", "0.400"]
    assert fig.stat().st_size > 0 and pathlib.Path(fig).read_bytes()[:4] == b"\x89PNG"
