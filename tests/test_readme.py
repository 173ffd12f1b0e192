"""The README cannot rot: every command line of its command block runs, from a clean folder.

Each line of the block under "## Command line" that starts with ``regensus`` is run (its
``# comment`` cut off), in order, in a temporary folder, with ``examples/`` pointing at the
repository's: every ``--out`` lands in that folder. A line that exits non-zero fails the test.
"""

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Command line", 1)[1]
    block = section.split("```", 2)[1]
    out = []
    for line in block.splitlines():
        line = line.split(" # ", 1)[0].split("  #", 1)[0].strip()
        if line.startswith("regensus "):
            out.append(line)
    return out


def test_the_block_is_found():
    cmds = readme_commands()
    assert len(cmds) > 40, cmds
    assert any(c.startswith("regensus reproduce") for c in cmds)


def _argv(line: str) -> list[str]:
    args = shlex.split(line)[1:]
    return [str(ROOT / a) if a.startswith("examples/") else a for a in args]


def _chains(lines):
    """Commands grouped by the file or folder they share (``mine.toml``, a store, an
    ``--out``): each
    group runs in order, the groups two at a time (this machine has two cores)."""
    chains: dict = {}
    for line in lines:
        args = shlex.split(line)
        key = next((a.rstrip("/") for a in args if a.endswith(("mine.toml", ".zarr"))), None)
        if key is None and "--out" in args:
            key = args[args.index("--out") + 1].rstrip("/")
        chains.setdefault(key or line, []).append(line)
    return list(chains.values())


def _run_chain(chain, cwd, env):
    failures = []
    for line in chain:
        proc = subprocess.run([sys.executable, "-m", "regensus", *_argv(line)], cwd=cwd,
                              env=env, capture_output=True, text=True, timeout=300)
        if proc.returncode != 0:
            failures.append(f"{line}\n  -> exit {proc.returncode}: "
                            f"{(proc.stderr.strip().splitlines() or [''])[-1]}")
    return failures


@pytest.mark.slow
def test_every_readme_command_runs(tmp_path):
    from concurrent.futures import ThreadPoolExecutor

    env = {**os.environ, "MPLBACKEND": "Agg"}
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = pool.map(lambda c: _run_chain(c, tmp_path, env), _chains(readme_commands()))
        failures = [f for r in results for f in r]
    assert not failures, "README commands failed:\n" + "\n".join(failures)
    # the outputs went to the temporary folder
    assert (tmp_path / "results" / "summary.json").is_file()
    assert (tmp_path / "grid.nc").is_file() and (tmp_path / "sens").is_dir()
    assert not re.search(r"\bresults\b", " ".join(os.listdir(ROOT / "examples")))
