"""Atomic output: every file is written to a temporary name beside it, then renamed.

A run that fails part-way therefore never leaves a half-written result behind.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np

#: the longest output file name [bytes]: the temporary name beside it adds up to 40 more, and
#: most file systems stop at 255
MAX_NAME_BYTES = 200
_TMP = ".tmp"
_OLD = ".old"


def _umask() -> int:
    old = os.umask(0)
    os.umask(old)
    return old


def _file_mode(target: Path) -> int:
    """The mode a new output file gets: an existing file's own, else 0666 less the umask."""
    try:
        st = target.stat()
        if stat.S_ISREG(st.st_mode):
            return stat.S_IMODE(st.st_mode)
    except OSError:
        pass
    return 0o666 & ~_umask()


def _resolve_output(path) -> Path:
    """The path an output really goes to: through a symbolic link to its target, so that an
    ``--out`` that is a link updates what it points to instead of replacing the link."""
    path = Path(path)
    if path.is_symlink():
        return Path(os.path.realpath(path))
    return path


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - another user's process
        return True
    return True


def _temp_prefix(path: Path) -> str:
    # the pid lets a later run tell a dead run's leftovers from a live run's work
    return f".{path.name[:MAX_NAME_BYTES]}.{os.getpid()}."


def _leftovers(path: Path, suffix: str) -> list[Path]:
    """Temporary files or folders beside ``path`` that a run which has since died left behind."""
    out = []
    try:
        entries = list(path.parent.iterdir())
    except OSError:
        return out
    head = f".{path.name[:MAX_NAME_BYTES]}."
    for e in entries:
        name = e.name
        if not (name.startswith(head) and name.endswith(suffix)):
            continue
        pid = name[len(head):].split(".", 1)[0]
        if pid.isdigit() and not _pid_alive(int(pid)):
            out.append(e)
    return out


def _remove(p: Path) -> None:
    if p.is_dir() and not p.is_symlink():
        shutil.rmtree(p, ignore_errors=True)
    else:
        with contextlib.suppress(OSError):
            p.unlink()


def clean_leftovers(path: str | os.PathLike) -> list[str]:
    """Tidy what killed runs left beside ``path``; return one message per thing done.

    - temporary files and folders (``.NAME.PID.*.tmp``) of runs that are no longer alive are
      removed;
    - a folder swap interrupted between its two renames left ``path`` missing and the previous
      contents in ``.NAME.PID.*.old``: that copy is put back;
    - an ``.old`` copy beside a ``path`` that exists is a swap that completed: it is removed.
    """
    path = Path(path)
    notes = []
    for e in _leftovers(path, _TMP):
        _remove(e)
        notes.append(f"removed {e.name}, left beside {path.name} by an interrupted run")
    for e in sorted(_leftovers(path, _OLD)):
        if not path.exists() and not path.is_symlink():
            os.replace(e, path)
            notes.append(f"restored {path} from {e.name}: an earlier run was interrupted while "
                         "replacing it")
        else:
            _remove(e)
            notes.append(f"removed {e.name}, the previous copy of {path.name} left by an "
                         "interrupted run")
    return notes


def _warn_leftovers(path: Path) -> None:
    import warnings

    for note in clean_leftovers(path):
        warnings.warn(note, UserWarning, stacklevel=4)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success.

    The file gets the mode of the file it replaces, or ``0666`` less the umask; an output that is
    a symbolic link is written through to the link's target.
    """
    path = _resolve_output(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _warn_leftovers(path)
    mode = _file_mode(path)
    fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(path), suffix=_TMP, dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.chmod(tmp, mode)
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


#: why a number is written as ``null`` when the code that made it gave no reason of its own
UNDEFINED_REASON = "undefined: the quantity has no finite value here (e.g. a ratio of zeros)"


def strict(obj, nulls: dict | None = None, where: str = "", reason: str = UNDEFINED_REASON):
    """``obj`` with NumPy values as plain ones and every NaN or Inf replaced by ``None``.

    Each replacement is recorded in ``nulls`` (a path such as ``segments[2].eta`` -> reason);
    the null elements of one list are recorded once, as ``path[]``. A dict may say why its own
    entries can be null in a ``"null_reasons"`` entry (key -> reason): that reason is used.
    """
    if isinstance(obj, dict):
        given = obj.get("null_reasons") if isinstance(obj.get("null_reasons"), dict) else {}
        return {k: strict(v, nulls, f"{where}.{k}" if where else str(k), given.get(k, reason))
                for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "biu" or (obj.dtype.kind == "f" and np.isfinite(obj).all()):
            return obj.tolist()  # nothing to replace: the plain values as they are
        obj = obj.tolist()
    if isinstance(obj, (list, tuple)):
        inner: dict = {}
        out = [strict(v, inner, f"{where}[{i}]", reason) for i, v in enumerate(obj)]
        if nulls is not None:
            plain = [k for k in inner if k.startswith(f"{where}[") and k[len(where) + 1:-1]
                     .isdigit()]
            if len(plain) > 1:
                nulls[f"{where}[]"] = f"{len(plain)} of {len(obj)} entries: {reason}"
                inner = {k: v for k, v in inner.items() if k not in plain}
            nulls.update(inner)
        return out
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        if nulls is not None:
            nulls[where] = reason
        return None
    return obj


def to_json(obj, indent: int | None = 2) -> str:
    """Strict JSON text of ``obj`` (RFC 8259: no NaN or Infinity literals).

    NumPy arrays and scalars become lists and numbers. A NaN or Inf becomes ``null``; when
    ``obj`` is a dict, the paths of such values are listed with their reasons under
    ``"null_reasons"`` (merged with the reasons ``obj`` gives there itself).
    """
    nulls: dict = {}
    clean = strict(obj, nulls)
    if nulls and isinstance(clean, dict):
        given = clean.get("null_reasons") or {}
        clean["null_reasons"] = {**{k: v for k, v in nulls.items()
                                    if not k.startswith("null_reasons")}, **given}
    return json.dumps(clean, indent=indent, default=_jsonable, allow_nan=False,
                      ensure_ascii=False)


def write_json(path: str | os.PathLike, obj) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically (a document with units gets its ``units``
    map from :func:`regensus.output.units.with_units_map` before it comes here)."""
    return write_text(path, to_json(obj) + "\n")


def csv_text(columns: Mapping[str, Sequence]) -> str:
    """CSV text of equal-length columns: one header row, then the rows (no comment lines, so
    that ``pandas.read_csv(path)`` reads it as it is)."""
    names = list(columns)
    data = [np.asarray(columns[n]).ravel() for n in names]
    n = {len(d) for d in data}
    if len(n) > 1:
        raise ValueError(f"columns of unequal length: {dict(zip(names, map(len, data)))}")
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(names)
    for row in zip(*data):
        writer.writerow([_fmt(v) for v in row])
    return buf.getvalue()


_UNIT_IN_NAME = re.compile(r"^(?P<name>.*?) \[(?P<unit>[^\[\]]*)\]$")


def sidecar_path(path: str | os.PathLike) -> Path:
    """The metadata sidecar of a CSV file: ``name.csv.json`` beside it."""
    path = Path(path)
    return path.with_name(path.name + ".json")


def csv_metadata(path: str | os.PathLike, names: Sequence[str], notes: Sequence[str] = (),
                 meta: Mapping | None = None) -> dict:
    """The sidecar document of a CSV: its columns, their units (from the ``name [unit]``
    headers), notes, the regensus version and what the caller adds (``meta``: parameters,
    model, seed, ...)."""
    from .version import __version__

    units = {}
    for n in names:
        m = _UNIT_IN_NAME.match(n)
        units[n] = m.group("unit") if m else ""
    return {"file": Path(path).name, "format": "CSV: one header row, no comment lines",
            "columns": list(names), "units": units, "notes": list(notes),
            "regensus_version": __version__, **(dict(meta) if meta else {})}


def _fmt(v) -> str:
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (np.integer,)):
        return str(int(v))
    return str(v)


def with_units(columns: Mapping[str, Sequence], units: Mapping[str, str]) -> dict:
    """``columns`` with each name that ``units`` knows written as ``name [unit]`` (the form of
    every CSV header regensus writes); a unit of ``""`` leaves the name as it is."""
    return {(f"{k} [{units[k]}]" if units.get(k) else k): v for k, v in columns.items()}


def rows_to_columns(rows: Sequence[Mapping]) -> dict:
    """A list of equal-keyed dicts as columns (lists), in the first row's key order."""
    return {k: [r[k] for r in rows] for k in rows[0]}


def write_csv(path: str | os.PathLike, columns: Mapping[str, Sequence],
              notes: Sequence[str] = (), meta: Mapping | None = None) -> Path:
    """Write equal-length ``columns`` as CSV to ``path`` atomically, and its metadata (units,
    ``notes``, ``meta``, version) to the JSON sidecar ``path.json``."""
    out = write_text(path, csv_text(columns))
    write_json(sidecar_path(path), csv_metadata(path, list(columns), notes, meta))
    return out


def _dir_mode() -> int:
    return 0o777 & ~_umask()


def write_csv_chunks(path: str | os.PathLike, names: Sequence[str], chunks,
                     notes: Sequence[str] = (), meta: Mapping | None = None) -> Path:
    """Write CSV to ``path`` atomically from an iterable of column chunks (each a list of
    equal-length arrays in the order of ``names``): memory stays that of one chunk. The
    metadata goes to the JSON sidecar ``path.json``, as with :func:`write_csv`."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(list(names))
        for cols in chunks:
            data = [np.asarray(c).ravel() for c in cols]
            writer.writerows([_fmt(v) for v in row] for row in zip(*data))
    write_json(sidecar_path(path), csv_metadata(path, list(names), notes, meta))
    return Path(path)


def write_netcdf(path: str | os.PathLike, ds) -> Path:
    """Write the ``xarray.Dataset`` ``ds`` as NetCDF-4 (h5netcdf) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    return Path(path)


def write_parquet(path: str | os.PathLike, frame) -> Path:
    """Write the ``pandas.DataFrame`` ``frame`` as Parquet (pyarrow) to ``path`` atomically;
    ``frame.attrs`` (units, metadata) are kept in the file's metadata."""
    with atomic_path(path) as tmp:
        frame.to_parquet(tmp, engine="pyarrow", index=False)
    return Path(path)


def write_npz(path: str | os.PathLike, arrays: Mapping[str, np.ndarray]) -> Path:
    """Write ``arrays`` as an uncompressed ``.npz`` to ``path`` atomically."""
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
    return Path(path)


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike) -> Iterator[Path]:
    """Build a directory under a temporary name and swap it in only when complete.

    On failure the previous contents of ``path`` are left untouched. The swap is two renames
    (the old folder aside to ``.NAME.PID.*.old``, the new one in); a run killed between them is
    recovered by the next one (:func:`clean_leftovers`), which says what it did.
    """
    path = _resolve_output(Path(path).absolute())
    path.parent.mkdir(parents=True, exist_ok=True)
    _warn_leftovers(path)
    tmp = Path(tempfile.mkdtemp(prefix=_temp_prefix(path), suffix=_TMP, dir=path.parent))
    os.chmod(tmp, _dir_mode())
    try:
        yield tmp
        old = None
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=_temp_prefix(path), suffix=_OLD, dir=path.parent))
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

    Unlike :func:`atomic_directory` this leaves other files already in ``path`` alone. Before
    anything is moved, every destination is checked: a name that is taken by a folder is an
    error, and nothing is moved.
    """
    from .errors import RegensusInputError

    path = _resolve_output(path)
    if path.exists() and not path.is_dir():
        raise RegensusInputError(f"output folder {str(path)!r} exists and is not a folder")
    parent = path.absolute().parent
    parent.mkdir(parents=True, exist_ok=True)
    _warn_leftovers(path)
    tmp = Path(tempfile.mkdtemp(prefix=_temp_prefix(path), suffix=_TMP, dir=parent))
    try:
        yield tmp
        files = sorted(tmp.iterdir())
        for f in files:
            dest = path / f.name
            if dest.is_dir() and not dest.is_symlink():
                raise RegensusInputError(
                    f"output {str(dest)!r} is a folder; a file of that name cannot be written "
                    "there (nothing was written)")
        created = not path.exists()
        path.mkdir(parents=True, exist_ok=True)
        if created:
            os.chmod(path, _dir_mode())
        for f in files:
            dest = _resolve_output(path / f.name)
            os.chmod(f, _file_mode(dest))
            os.replace(f, dest)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def check_output(path: str | os.PathLike, kind: str = "file") -> Path:
    """Check, before any work, that an output ``path`` (a ``"file"`` or a ``"folder"``) can be
    written: its name is not too long, it is not a folder where a file is wanted (or the other
    way round), and the nearest existing parent is a folder in which a file can be created.

    Raises
    ------
    RegensusInputError
        One line naming the path and the reason.
    """
    from .errors import RegensusInputError

    text = str(path)
    if not text.strip():
        raise RegensusInputError("output path is empty")
    p = _resolve_output(Path(path))
    if len(os.fsencode(p.name)) > MAX_NAME_BYTES:
        raise RegensusInputError(
            f"output name {p.name[:40]!r}... is {len(os.fsencode(p.name))} bytes long; at most "
            f"{MAX_NAME_BYTES} are allowed (the temporary name beside it needs the rest)")
    if p.exists():
        if kind == "file" and p.is_dir():
            raise RegensusInputError(f"output file {text!r} is a folder")
        if kind == "file" and not p.is_file():
            raise RegensusInputError(f"output file {text!r} exists and is not a regular file")
        if kind == "folder" and not p.is_dir():
            raise RegensusInputError(f"output folder {text!r} exists and is not a folder")
    base = p.absolute().parent
    while not base.exists():
        base = base.parent
    if not base.is_dir():
        raise RegensusInputError(f"output {text!r}: {str(base)!r} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".regensus-probe.", dir=base)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise RegensusInputError(
            f"output {text!r}: cannot write in {str(base)!r} ({exc.strerror or exc})") from None
    return p
