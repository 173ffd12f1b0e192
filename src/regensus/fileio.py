"""Atomic output: every file is written to a temporary name beside it, then renamed.

A run that fails part-way therefore never leaves a half-written result behind.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return write_bytes(path, text.encode("utf-8"))


def _jsonable(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def to_json(obj, indent: int | None = 2) -> str:
    """JSON text of ``obj``; NumPy arrays and scalars become lists and numbers."""
    return json.dumps(obj, indent=indent, default=_jsonable, allow_nan=True)


def write_json(path: str | os.PathLike, obj) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically."""
    return write_text(path, to_json(obj) + "\n")


def csv_text(columns: Mapping[str, Sequence], header_comment: Sequence[str] = ()) -> str:
    """CSV text of equal-length columns; ``header_comment`` lines are prefixed with ``#``."""
    names = list(columns)
    data = [np.asarray(columns[n]).ravel() for n in names]
    n = {len(d) for d in data}
    if len(n) > 1:
        raise ValueError(f"columns of unequal length: {dict(zip(names, map(len, data)))}")
    buf = io.StringIO()
    for line in header_comment:
        buf.write(f"# {line}\n")
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(names)
    for row in zip(*data):
        writer.writerow([_fmt(v) for v in row])
    return buf.getvalue()


def _fmt(v) -> str:
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (np.integer,)):
        return str(int(v))
    return str(v)


def write_csv(path: str | os.PathLike, columns: Mapping[str, Sequence],
              header_comment: Sequence[str] = ()) -> Path:
    """Write equal-length ``columns`` as CSV to ``path`` atomically."""
    return write_text(path, csv_text(columns, header_comment))


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike) -> Iterator[Path]:
    """Build a directory under a temporary name and swap it in only when complete.

    On failure the previous contents of ``path`` are left untouched.
    """
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    try:
        yield tmp
        old = None
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=path.parent))
            old.rmdir()
            os.replace(path, old)
        os.replace(tmp, path)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


@contextlib.contextmanager
def staged_directory(path: str | os.PathLike) -> Iterator[Path]:
    """Write a command's several output files into a temporary folder beside ``path``, then move
    each into ``path`` (created if needed) only when all were written.

    Unlike :func:`atomic_directory` this leaves other files already in ``path`` alone.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        from .errors import RegensusInputError

        raise RegensusInputError(f"output folder {str(path)!r} exists and is not a folder")
    parent = path.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent))
    try:
        yield tmp
        path.mkdir(parents=True, exist_ok=True)
        for f in sorted(tmp.iterdir()):
            os.replace(f, path / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def read_text(path: str | os.PathLike, what: str) -> str:
    """The UTF-8 text of an input file; a missing or unreadable file is a one-line input error
    naming ``what`` it is (e.g. "route file")."""
    from .errors import RegensusInputError

    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RegensusInputError(f"{what} {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise RegensusInputError(f"{what} {str(path)!r} cannot be read: {exc}") from None


def read_toml(path: str | os.PathLike, what: str) -> dict:
    """A TOML input file as a dict (see :func:`read_text` for the errors)."""
    import tomllib

    from .errors import RegensusInputError

    text = read_text(path, what)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RegensusInputError(f"{what} {str(path)!r} is not valid TOML: {exc}") from None


def read_csv_table(path: str | os.PathLike, what: str):
    """A CSV input file as ``(header_line_number, header, rows)``, rows as ``(line_number,
    cells)``; blank lines and lines starting with ``#`` are skipped."""
    from .errors import RegensusInputError

    lines = read_text(path, what).splitlines()
    body = [(i + 1, line) for i, line in enumerate(lines)
            if line.strip() and not line.lstrip().startswith("#")]
    if not body:
        raise RegensusInputError(f"{what} {str(path)!r} has no header and no data")
    header_no, header_line = body[0]
    header = [h.strip() for h in next(csv.reader([header_line]))]
    rows = [(no, next(csv.reader([line]))) for no, line in body[1:]]
    return header_no, header, rows


def read_numeric_columns(path: str | os.PathLike, what: str, columns) -> dict:
    """The named columns of a CSV input file as float arrays; a missing column or a cell that is
    not a number is an error naming the file and the line."""
    from .errors import RegensusInputError

    header_no, header, rows = read_csv_table(path, what)
    missing = [c for c in columns if c not in header]
    if missing:
        raise RegensusInputError(f"{path}:{header_no}: the header must name the columns "
                                 f"{', '.join(columns)} (found {', '.join(header)})")
    index = [header.index(c) for c in columns]
    out = {c: [] for c in columns}
    for lineno, cells in rows:
        try:
            for c, i in zip(columns, index):
                out[c].append(float(cells[i]))
        except (ValueError, IndexError):
            raise RegensusInputError(f"{path}:{lineno}: expected numbers in "
                                     f"{', '.join(columns)}, got {','.join(cells)!r}") from None
    return {c: np.array(v) for c, v in out.items()}
