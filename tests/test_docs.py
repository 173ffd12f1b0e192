"""The README and the guide cannot rot: every command and every Python block in them runs.

Each page's ``bash`` and ``python`` blocks run in the page's order in one empty folder
beside ``examples/`` (a link to the repository's): every ``regensus`` line through ``main(argv)``
in-process (``> FILE`` writes its output there), every Python block in one namespace per page.
``regensus reproduce`` is parsed, not run: ``tests/test_reproduce.py`` runs the study through
the same command.
"""

from __future__ import annotations

import contextlib
import os
import re
import shlex
from pathlib import Path

import pytest

from conftest import _in_process

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs" / "guide").glob("*.md"))
FENCE = re.compile(r"^```(\w+)\s*\n(.*?)^```", re.S | re.M)


def blocks(path: Path) -> list[tuple[str, str]]:
    """The page's fenced blocks as (language, text), in order."""
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(path.read_text("utf-8"))]


def commands(text: str) -> list[str]:
    out = []
    for line in text.splitlines():
        line = re.split(r"\s+#\s", line, maxsplit=1)[0].strip()
        if line.startswith("regensus "):
            out.append(line)
    return out


def test_the_pages_have_code():
    found = {p.name: [lang for lang, _ in blocks(p)] for p in PAGES}
    assert "python" in found["README.md"] and "bash" in found["README.md"]
    total = sum(len(commands(t)) for p in PAGES for lang, t in blocks(p) if lang == "bash")
    assert total > 60, total
    for p in PAGES:  # a block in another language would go unrun
        assert set(found[p.name]) <= {"python", "bash", "text", "toml"}, (p, found[p.name])


@contextlib.contextmanager
def _inside(folder: Path):
    here = os.getcwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(here)


def _run(line: str, folder: Path) -> str | None:
    args = shlex.split(line)[1:]
    target = None
    if ">" in args:
        i = args.index(">")
        args, target = args[:i], args[i + 1]
    if args[0] == "reproduce":
        from regensus.cli import build_parser

        build_parser().parse_args(args)  # the study itself runs in test_reproduce
        return None
    status, out, err = _in_process(args, cwd=folder)
    if status != 0:
        return f"{line}\n  -> exit {status}: {(err.strip().splitlines() or [''])[-1]}"
    if target is not None:
        (folder / target).write_text(out)
    return None


@pytest.mark.slow
@pytest.mark.parametrize("doc", PAGES, ids=lambda p: p.name)
def test_every_block_of_the_page_runs(doc, tmp_path):
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    namespace: dict = {"__name__": "__docs__"}
    failures = []
    for lang, text in blocks(doc):
        if lang == "bash":
            failures += [f for f in (_run(line, tmp_path) for line in commands(text)) if f]
        elif lang == "python":
            with _inside(tmp_path):
                exec(compile(text, f"{doc.name}:python", "exec"), namespace)  # noqa: S102
    assert not failures, f"{doc.name}: commands failed:\n" + "\n".join(failures)
    assert not (ROOT / "examples" / "results").exists()


def test_the_api_reference_has_every_verb_and_the_model_layer():
    """``regensus.model`` is also the function ``model()``, so autosummary cannot recurse into
    the model layer: docs/api.rst lists its modules one by one, and the verbs. A module or a
    verb added without a line there would be missing from the reference."""
    import importlib
    import pkgutil

    import regensus

    layer = importlib.import_module("regensus.model")  # the package, not the function

    text = (ROOT / "docs" / "api.rst").read_text("utf-8")
    listed = set(re.findall(r"^   (regensus\.[\w.]+)$", text, re.M))
    compiled = {"closed_form_compiled", "compiled"}  # Numba kernels of documented functions
    modules = {f"regensus.model.{m.name}" for m in pkgutil.iter_modules(layer.__path__)
               if not m.name.startswith("_") and m.name not in compiled}
    assert modules <= listed, sorted(modules - listed)
    verbs = {"harmonic", "sweep", "random_road", "route", "simulate", "drive", "bench",
             "compare", "optimize", "schedule", "pareto_front", "one_at_a_time",
             "elasticities", "sobol", "explore", "read_road", "classify", "to_statespace",
             "control"}
    assert verbs <= set(regensus.__all__)
    assert {f"regensus.{v}" for v in verbs} <= listed, sorted({f"regensus.{v}" for v in verbs}
                                                              - listed)
