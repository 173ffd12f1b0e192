import contextlib
import io
import os
import warnings
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
ROOT = Path(__file__).resolve().parents[1]


def pytest_collection_modifyitems(config, items):
    """The long tests first (those marked slow, and the groups that share an expensive module
    fixture), so that the two xdist workers do not end with one of them alone on a long tail."""
    def heavy(item):
        return any(item.iter_markers("slow")) or any(item.iter_markers("xdist_group"))

    items.sort(key=lambda item: not heavy(item))  # stable: the file order otherwise


@pytest.fixture
def paper():
    import regensus

    return regensus.preset("paper")


def _in_process(args, cwd=None):
    """``regensus ARGS`` through ``main(argv)`` in this process: (status, stdout, stderr)."""
    from regensus.cli import main

    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
                warnings.catch_warnings():
            try:
                status = main([str(a) for a in args])
            except SystemExit as exc:  # argparse's own exits: --help, --version, usage errors
                status = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    finally:
        os.chdir(here)
    return status, out.getvalue(), err.getvalue()


@pytest.fixture
def run_cli():
    """Run ``regensus ARGS`` in-process via ``main(argv)``: (status, stdout, stderr)."""

    def run(*args, cwd=None):
        return _in_process(args, cwd=cwd)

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
