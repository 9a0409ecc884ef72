"""Shared helpers of the module's tests: the project's paths and its programs."""
import os
import pathlib
import subprocess

import pytest

import continuum

SOURCE = pathlib.Path(continuum.source_dir)
BIN = pathlib.Path(continuum.bin_dir())


def run_cli(*argv, check_status=None):
    """Runs one of the project's programs; (exit status, stdout, stderr)."""
    p = subprocess.run([str(BIN / argv[0]), *map(str, argv[1:])], cwd=SOURCE,
                       capture_output=True, text=True, timeout=600)
    if check_status is not None:
        assert p.returncode == check_status, p.stderr
    return p.returncode, p.stdout, p.stderr


def processes_with(config):
    """Command lines of the running processes started with --config `config`."""
    needle = f"--config {config} "
    out = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            cmd = pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if needle in cmd:
            out.append(cmd)
    return out


@pytest.fixture(autouse=True)
def _at_source(monkeypatch):
    """Relative config paths resolve as in the CLI's examples: from the project's root."""
    monkeypatch.chdir(SOURCE)
