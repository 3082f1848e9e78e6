"""Shared fixtures: small tissues and the CLI binary to compare with.

The CLI is found as ``$VERTEXRHEO_BIN``, else ``target/debug/vertexrheo`` or
``target/release/vertexrheo`` of the workspace (``.ci/run`` sets the
variable after ``cargo test``; if it is set, the binary must exist).
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

import vertexrheo as vr

ROOT = Path(__file__).resolve().parents[3]


def _find_cli():
    env = os.environ.get("VERTEXRHEO_BIN")
    if env:
        if not Path(env).is_file():
            raise RuntimeError(f"VERTEXRHEO_BIN={env} does not exist")
        return env
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "vertexrheo"
        if p.is_file():
            return str(p)
    return None


CLI = _find_cli()


class Cli:
    """Runs the ``vertexrheo`` binary."""

    def __init__(self, path):
        self.path = path

    def run(self, *args, cwd=None):
        r = subprocess.run(
            [self.path, *map(str, args)], capture_output=True, text=True, cwd=cwd
        )
        if r.returncode != 0:
            raise AssertionError(f"vertexrheo {' '.join(map(str, args))} failed: {r.stderr}")
        return r.stdout

    def json(self, *args):
        return json.loads(self.run(*args))

    def error(self, *args):
        """The CLI's one-line error message (without ``error: ``)."""
        r = subprocess.run([self.path, *map(str, args)], capture_output=True, text=True)
        assert r.returncode != 0, f"vertexrheo {args} succeeded"
        line = r.stderr.strip().splitlines()[-1]
        return line.removeprefix("error: ")


@pytest.fixture(scope="session")
def cli():
    if CLI is None:
        pytest.skip("no vertexrheo binary (build it with cargo build -p vertexrheo-cli)")
    return Cli(CLI)


@pytest.fixture
def hex4():
    """The relaxed 24-cell hexagonal solid at p0 = 3.6."""
    return vr.hexagonal(nx=4, p0=3.6, relax=True)


def read_csv(path_or_text):
    """Columns of a CSV file (or text) as a dict of lists of strings."""
    text = Path(path_or_text).read_text() if isinstance(path_or_text, Path) else path_or_text
    lines = [l for l in text.splitlines() if l and not l.startswith("#")]
    header = lines[0].split(",")
    cols = {h: [] for h in header}
    for l in lines[1:]:
        for h, v in zip(header, l.split(",")):
            cols[h].append(v)
    return cols
