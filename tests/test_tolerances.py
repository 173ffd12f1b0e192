"""Every tolerance of the suite below 1e-8 says where it comes from: a comment near it, or the
docstring of its test, names the error estimate it rests on (rounding scaled by a condition
number or by the size of the terms, a truncation error, a measured noise floor), so that a
reader can check its margin and a port to another CPU or BLAS knows what may move."""

import ast
import io
import re
import tokenize
from pathlib import Path

TESTS = Path(__file__).resolve().parent
#: below this a tolerance needs its estimate stated
TIGHT = 1e-8
#: words that name an error estimate
ESTIMATE = re.compile(r"round|truncat|estimat|condition|eps|ulp|machine|noise|exact|bit|"
                      r"error|digits|cancel|float|double|precision|margin|leaves", re.IGNORECASE)
#: how a line uses a number as a tolerance
TOLERANCE = re.compile(r"rtol|atol|tol\b|tolerance|abs=|rel=|approx|<|>|isclose|allclose")
#: lines above a tolerance whose comments count
REACH = 6


def _tight_numbers(source: str):
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.NUMBER:
            try:
                value = float(tok.string.replace("_", ""))
            except ValueError:
                continue
            if 0 < value < TIGHT:
                yield tok.start[0], tok.string


def _comments(source: str) -> dict:
    out = {}
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT:
            out[tok.start[0]] = tok.string
    return out


def _docstrings(source: str) -> list:
    """(first line, last line, docstring) of every function and of the module."""
    tree = ast.parse(source)
    out = [(1, len(source.splitlines()), ast.get_docstring(tree) or "")]
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.append((node.lineno, node.end_lineno, ast.get_docstring(node) or ""))
    return out


def uncited(path: Path) -> list:
    source = path.read_text()
    lines = source.splitlines()
    comments, docs = _comments(source), _docstrings(source)
    found = []
    for line, text in _tight_numbers(source):
        if not TOLERANCE.search(lines[line - 1]):
            continue  # a value, not a tolerance (e.g. an inductance of 1e-9 H)
        near = " ".join(comments.get(k, "") for k in range(line - REACH, line + 1))
        enclosing = [d for first, last, d in docs if first <= line <= last and first > 1]
        if ESTIMATE.search(near) or any(ESTIMATE.search(d) for d in enclosing):
            continue
        found.append(f"{path.name}:{line}: {text} in {lines[line - 1].strip()[:70]}")
    return found


def test_every_tight_tolerance_cites_its_error_estimate():
    missing = [entry for path in sorted(TESTS.glob("test_*.py")) if path.name != Path(__file__).name
               for entry in uncited(path)]
    assert not missing, "tolerances below 1e-8 without their estimate:\n" + "\n".join(missing)


def test_the_check_finds_an_uncited_tolerance(tmp_path):
    bare = tmp_path / "test_bare.py"
    bare.write_text("def test_x():\n    assert abs(1.0 - 1.0) < 1e-12\n")
    cited = tmp_path / "test_cited.py"
    cited.write_text("def test_x():\n    # rounding of two terms of size 1: 1e-12 is 4500 eps\n"
                     "    assert abs(1.0 - 1.0) < 1e-12\n")
    assert len(uncited(bare)) == 1 and uncited(cited) == []
