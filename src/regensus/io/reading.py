"""Reading the user's input files, checked before they are parsed: a file that exists and is
not too large, text that decodes, TOML that does not nest too deep, CSV whose rows have the
header's fields and whose columns are the ones read. Every refusal is one line that names the
file (and the line)."""

from __future__ import annotations

import csv
import math
import os
import stat
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np


def check_input_file(path: str | os.PathLike, what: str) -> Path:
    """``path`` as an input file that exists, is a regular file (not a FIFO or a device) and
    is within the size limit; otherwise a one-line input error naming ``what`` it is."""
    from .errors import RegensusInputError, short
    from .limits import MAX_INPUT_BYTES

    if not isinstance(path, (str, os.PathLike)) or not str(path):
        raise RegensusInputError(f"{what} = {short(path)}: give the path of a file")
    path = Path(path)
    try:
        st = path.stat()
    except FileNotFoundError:
        raise RegensusInputError(f"{what} {str(path)!r} does not exist") from None
    except OSError as exc:
        raise RegensusInputError(f"{what} {str(path)!r} cannot be read: "
                                 f"{exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise RegensusInputError(f"{what} {str(path)!r} is {kind}; a regular file is needed")
    if st.st_size > MAX_INPUT_BYTES:
        raise RegensusInputError(f"{what} {str(path)!r} is {st.st_size} bytes; input files "
                                 f"are limited to {MAX_INPUT_BYTES} bytes")
    return path


def read_text(path: str | os.PathLike, what: str) -> str:
    """The UTF-8 text of an input file; a missing, unreadable, oversized or special file (a
    FIFO, a device) is a one-line input error naming ``what`` it is (e.g. "route file")."""
    from .errors import RegensusInputError
    from .limits import MAX_INPUT_BYTES

    path = check_input_file(path, what)
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise RegensusInputError(f"{what} {str(path)!r} cannot be read: "
                                 f"{exc.strerror or exc}") from None
    if len(data) > MAX_INPUT_BYTES:
        raise RegensusInputError(f"{what} {str(path)!r} is larger than the limit of "
                                 f"{MAX_INPUT_BYTES} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise RegensusInputError(f"{what} {str(path)!r} is not UTF-8 text (byte {exc.start})"
                                 ) from None


def _depth(obj, level: int = 0) -> int:
    if isinstance(obj, dict):
        return max([_depth(v, level + 1) for v in obj.values()] or [level + 1])
    if isinstance(obj, list):
        return max([_depth(v, level + 1) for v in obj] or [level + 1])
    return level


def read_toml(path: str | os.PathLike, what: str) -> dict:
    """A TOML input file as a dict (see :func:`read_text` for the errors); nesting deeper than
    ``limits.MAX_TOML_DEPTH`` is refused."""
    import tomllib

    from .errors import RegensusInputError
    from .limits import MAX_TOML_DEPTH

    text = read_text(path, what)
    # brackets and braces give an upper bound of the depth without parsing (the parser recurses)
    if max(text.count("["), text.count("{")) > MAX_TOML_DEPTH and _bracket_depth(text) > \
            MAX_TOML_DEPTH:
        raise RegensusInputError(f"{what} {str(path)!r} nests deeper than {MAX_TOML_DEPTH} "
                                 "levels")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RegensusInputError(f"{what} {str(path)!r} is not valid TOML: {exc}") from None
    except RecursionError:
        raise RegensusInputError(f"{what} {str(path)!r} nests too deeply") from None
    if _depth(doc) > MAX_TOML_DEPTH + 1:
        raise RegensusInputError(f"{what} {str(path)!r} nests deeper than {MAX_TOML_DEPTH} "
                                 "levels")
    return doc


def _bracket_depth(text: str) -> int:
    """The deepest nesting of ``[]`` and ``{}`` in ``text`` outside quoted strings (approx.)."""
    depth = best = 0
    quote = None
    for ch in text:
        if quote:
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
            best = max(best, depth)
        elif ch in "]}":
            depth = max(depth - 1, 0)
    return best


def read_csv_table(path: str | os.PathLike, what: str):
    """A CSV input file as ``(header_line_number, header, rows)``, rows as ``(line_number,
    cells)``; blank lines and lines starting with ``#`` are skipped. A column named twice, a
    row with more or fewer fields than the header, or a line that is not CSV is an error
    naming the file and the line."""
    from .errors import RegensusInputError

    lines = read_text(path, what).splitlines()
    body = [(i + 1, line) for i, line in enumerate(lines)
            if line.strip() and not line.lstrip().startswith("#")]
    if not body:
        raise RegensusInputError(f"{what} {str(path)!r} has no header and no data")
    rows = []
    for no, line in body:
        try:
            rows.append((no, next(csv.reader([line]))))
        except csv.Error as exc:
            raise RegensusInputError(f"{path}:{no}: not a CSV line ({exc})") from None
    (header_no, header), rows = rows[0], rows[1:]
    header = [h.strip() for h in header]
    twice = sorted({h for h in header if header.count(h) > 1})
    if twice:
        raise RegensusInputError(f"{path}:{header_no}: the column {twice[0]!r} is named twice")
    for no, cells in rows:
        if len(cells) != len(header):
            raise RegensusInputError(f"{path}:{no}: {len(cells)} fields, the header has "
                                     f"{len(header)}")
    return header_no, header, rows


def check_columns(path, header_no: int, header, allowed, what: str) -> None:
    """Refuse a column that is not read: ``allowed`` is the set of names the reader uses."""
    from .errors import RegensusInputError

    extra = [h for h in header if h not in allowed]
    if extra:
        raise RegensusInputError(f"{path}:{header_no}: the column {extra[0]!r} is not read; "
                                 f"a {what} has the columns {', '.join(sorted(allowed))}")


def read_numeric_columns(path: str | os.PathLike, what: str, columns,
                         aliases: Mapping[str, Sequence[str]] | None = None) -> dict:
    """The named columns of a CSV input file as float arrays; a missing column or a cell that is
    not a number is an error naming the file and the line. ``aliases`` lists other accepted
    names of a column (e.g. ``frequency [Hz]``, as regensus writes it, for ``frequency_hz``)."""
    from .errors import RegensusInputError

    header_no, header, rows = read_csv_table(path, what)
    aliases = aliases or {}
    index = []
    for c in columns:
        found = [h for h in (c, *aliases.get(c, ())) if h in header]
        if not found:
            also = "; ".join(f"{', '.join(v)} for {k}" for k, v in aliases.items())
            raise RegensusInputError(f"{path}:{header_no}: the header must name the columns "
                                     f"{', '.join(columns)} (found {', '.join(header)})"
                                     + (f"; also accepted: {also}" if also else ""))
        index.append(header.index(found[0]))
    check_columns(path, header_no, header,
                  {h for c in columns for h in (c, *aliases.get(c, ()))}, what)
    out = {c: [] for c in columns}
    for lineno, cells in rows:
        try:
            for c, i in zip(columns, index):
                v = float(cells[i])
                if not math.isfinite(v):
                    raise RegensusInputError(f"{path}:{lineno}: {c} = {cells[i].strip()} is not "
                                             "a finite number")
                out[c].append(v)
        except (ValueError, IndexError) as exc:
            if isinstance(exc, RegensusInputError):
                raise
            raise RegensusInputError(f"{path}:{lineno}: expected numbers in "
                                     f"{', '.join(columns)}, got {','.join(cells)!r}") from None
    return {c: np.array(v) for c, v in out.items()}
