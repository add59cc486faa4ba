"""Shared fixtures of the Python tests.

CTest sets PYTHONPATH (the build tree's python/ dir), SWAN_CLI (the `swan` binary) and
SWAN_SOURCE_DIR. Run by hand, the defaults are the release build of the source tree:
    PYTHONPATH=build/release/python /usr/bin/python3 -m pytest -q tests/python
"""
import csv
import io
import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("SWAN_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")

try:  # PYTHONPATH not set: fall back to the default build tree
    import swan  # noqa: F401
except ImportError:
    sys.path.insert(0, os.path.join(SOURCE_DIR, "build", "release", "python"))
    import swan  # noqa: F401


# Every timeout in this suite is a hang guard, never a measurement: it only ends a test that would
# otherwise never return, and it is set at 10x or more of what the step takes on a slow machine.
# SWAN_TEST_TIMEOUT_SCALE multiplies them all (scripts/test_timing.sh raises it for its slowed run).
TIMEOUT_SCALE = float(os.environ.get("SWAN_TEST_TIMEOUT_SCALE", "1"))


def hang_guard(seconds: float) -> float:
    """A hang guard of `seconds` on this machine, scaled by SWAN_TEST_TIMEOUT_SCALE."""
    return seconds * TIMEOUT_SCALE


def cli_path() -> str:
    return os.environ.get("SWAN_CLI") or os.path.join(SOURCE_DIR, "build", "release", "apps", "swan", "swan")


@pytest.fixture(scope="session")
def swan_cli():
    path = cli_path()
    if not os.access(path, os.X_OK):
        pytest.fail(f"the swan CLI is not built at {path} (set SWAN_CLI)")
    return path


@pytest.fixture(scope="session")
def run_cli(swan_cli):
    """Runs the CLI with arguments; returns the CompletedProcess (text mode)."""
    def _run(*args, cwd=None):
        return subprocess.run([swan_cli, *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=hang_guard(600))
    return _run


@pytest.fixture(scope="session")
def open_loop_yaml():
    return os.path.join(DATA_DIR, "open_loop_short.yaml")


def python_env():
    """Environment for `python3 -m swan...` subprocesses: the same package as this process."""
    env = dict(os.environ)
    pkg_parent = os.path.dirname(os.path.dirname(os.path.abspath(swan.__file__)))
    env["PYTHONPATH"] = pkg_parent + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env["MPLBACKEND"] = "Agg"
    return env


def png_size(path):
    """(width, height) from a PNG file's IHDR chunk; asserts the signature."""
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG file"
    assert head[12:16] == b"IHDR"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def png_is_not_blank(path):
    """True when the image has more than one colour (decoded with matplotlib)."""
    import matplotlib.image as mpimg
    img = mpimg.imread(path)
    return float(img[..., :3].std()) > 0.01


def run_on_a_terminal(args, env=None, cwd=None):
    """Runs a command with stderr on a pseudo-terminal (as a user at a terminal sees it);
    (CompletedProcess with stdout bytes, stderr text with CR LF as LF)."""
    import pty
    master, slave = pty.openpty()
    try:
        p = subprocess.run(args, stdout=subprocess.PIPE, stderr=slave, env=env, cwd=cwd, timeout=hang_guard(300))
        os.close(slave)
        slave = None
        seen = b""
        while True:
            try:
                chunk = os.read(master, 65536)
            except OSError:   # the other end is closed and everything was read
                break
            if not chunk:
                break
            seen += chunk
    finally:
        if slave is not None:
            os.close(slave)
        os.close(master)
    return p, seen.decode("utf-8", "replace").replace("\r\n", "\n")


def strip_wall_time(csv_text):
    """rows.csv text without its last column (wall_time, the one non-deterministic column)."""
    rows = list(csv.reader(io.StringIO(csv_text)))
    assert rows[0][-1] == "wall_time"
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(r[:-1] for r in rows)
    return out.getvalue()



def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()
