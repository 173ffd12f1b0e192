import os
import subprocess
import sys
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def paper():
    import regensus

    return regensus.preset("paper")


@pytest.fixture
def run_cli():
    """Run ``regensus ARGS`` in a subprocess: (status, stdout, stderr)."""

    def run(*args, cwd=None):
        proc = subprocess.run([sys.executable, "-m", "regensus", *map(str, args)],
                              capture_output=True, text=True, cwd=cwd,
                              env={**os.environ, "PYTHONWARNINGS": "default"})
        return proc.returncode, proc.stdout, proc.stderr

    return run


def assert_bad_input(status, out, err, *fragments):
    """Bad input: exit status 2, one line on stderr naming the problem, no traceback."""
    assert status == 2, (status, out, err)
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("regensus: error:")
    for frag in fragments:
        assert frag in lines[0], (frag, lines[0])
