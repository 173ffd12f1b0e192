"""OpenCRG road files: read through pycrg (the binding of the official OpenCRG C library) after
regensus has checked them, and written by pycrg's writer.

The C library loads what it can of a damaged file and reports the rest as messages, or not at
all: it reads a truncated file as a shorter road, ignores trailing bytes, and takes a header
value it cannot parse as zero. So a file is checked here first, in the format's own terms
(ASAM OpenCRG 1.2: the ``$ROAD_CRG`` header, the ``$KD_DEFINITION`` channels and the data
section, fixed-width text of 10 or 20 characters a value, or big-endian binary in 80-byte
blocks), and then the library's own verdict is read: any warning it gives while loading is a
refusal, in one line of ours, and its messages are kept off the user's terminal.
"""

from __future__ import annotations

import logging
import math
import warnings
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError, short
from ..io.limits import check_count, check_range
from .profiles import MAX_PROFILE_SAMPLES, SPACING, RoadProfile, _profile

__all__ = ["read_crg", "write_crg", "CRG_FORMATS", "MAX_LATERAL"]

#: the OpenCRG data formats pycrg reads and writes
CRG_FORMATS = ("KRBI", "KDBI", "LRFI", "LDFI")
#: width of the road written beyond the outer tracks of a profile [m]
CRG_MARGIN = 0.5
#: longest comment line of an OpenCRG header (the format's 72 characters)
CRG_LINE = 72
#: the most wheel paths read from one surface (a vehicle has two tracks; a survey a few more)
MAX_WHEEL_PATHS = 64
#: largest lateral offset of a long section [m]: a surface 200 m wide is no longer a road
MAX_LATERAL = 100.0
#: longest reference line [m]: a thousand kilometres
MAX_LENGTH = 1e6
#: the formatted data formats: characters of one value, values on one line
_TEXT = {"LRFI": (10, 8), "LDFI": (20, 4)}
#: the binary data formats: bytes of one value (big-endian), in blocks of 80 bytes
_BINARY = {"KRBI": 4, "KDBI": 8}
_BLOCK = 80
#: the header's numbers in metres (the rest, angles and the like, need only be finite)
_LENGTHS = ("reference_line_start_u", "reference_line_end_u", "reference_line_increment",
            "long_section_v_right", "long_section_v_left", "long_section_v_increment")


def _pycrg():
    import pycrg

    return pycrg


class _Messages(logging.Handler):
    """The OpenCRG library's messages at warning level and above, kept from the terminal."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.lines = []

    def emit(self, record):
        self.lines.append(record.getMessage().strip())


@contextmanager
def _opencrg_messages():
    # pycrg routes the C library's messages to the "pycrg" logger (unless its user set a
    # callback); they are collected here instead of reaching the root logger's stderr
    logger = logging.getLogger("pycrg")
    handler, propagate = _Messages(), logger.propagate
    logger.addHandler(handler)
    logger.propagate = False
    try:
        yield handler.lines
    finally:
        logger.removeHandler(handler)
        logger.propagate = propagate


def _refuse(path, what):
    raise RegensusInputError(f"OpenCRG file {str(path)!r}: {what}")


def _check_header(path, header):
    """The header's data format, numbers and channels; returns the format, the number of data
    channels, the number of cross sections and the increment [m] (None where not given)."""
    fmt = header.data_format
    if fmt not in CRG_FORMATS:
        _refuse(path, "no data format line (#:) in $KD_DEFINITION" if fmt is None else
                f"data format #:{fmt} is not one of {', '.join(CRG_FORMATS)}")
    road = header.road
    for key, value in road.items():
        if isinstance(value, str):
            _refuse(path, f"{key} = {value!r} is not a number")
        if not math.isfinite(value):
            _refuse(path, f"{key} = {value:g} is not finite")
    for key in _LENGTHS:
        if key in road and abs(road[key]) > (MAX_LATERAL if "_v_" in key else MAX_LENGTH):
            _refuse(path, f"{key} = {road[key]:g} m is outside ±"
                          f"{MAX_LATERAL if '_v_' in key else MAX_LENGTH:g} m")
    u_channel = [c for c in header.channels if c.kind == "U"]
    increments = [("reference_line_increment", road["reference_line_increment"])] \
        if "reference_line_increment" in road else []
    if u_channel and len(u_channel[0].extra) >= 2:
        try:
            increments.append(("the U channel's increment", float(u_channel[0].extra[1])))
        except ValueError:
            _refuse(path, f"the U channel's increment {u_channel[0].extra[1]!r} is not a number")
    for name, inc in increments:
        check_range(inc, f"OpenCRG file {str(path)!r}: {name}", "m", SPACING)
    if {"long_section_v_right", "long_section_v_left"} <= set(road) and \
            not road["long_section_v_right"] < road["long_section_v_left"]:
        _refuse(path, f"long_section_v_right = {road['long_section_v_right']:g} m is not to the "
                      f"right of long_section_v_left = {road['long_section_v_left']:g} m")
    if road.get("long_section_v_increment", 1.0) <= 0:
        _refuse(path, f"long_section_v_increment = {road['long_section_v_increment']:g} m is "
                      "not positive")
    channels = sum(1 for c in header.channels if c.kind == "D")
    if header.long_section_count < 1:
        _refuse(path, "no long section (D:long section ...) in $KD_DEFINITION")
    at_v = [c.name.split("=", 1)[1].strip() for c in header.channels
            if c.kind == "D" and c.name.lower().startswith("long section at v")]
    try:
        v = np.array([float(x) for x in at_v])
    except ValueError:
        v = np.array([np.nan])
    if at_v and not (np.all(np.isfinite(v)) and np.all(np.abs(v) <= MAX_LATERAL)
                     and np.all(np.diff(v) > 0)):
        _refuse(path, f"its long sections at v = {', '.join(at_v)} m are not finite, within "
                      f"±{MAX_LATERAL:g} m and increasing (right to left)")
    sections = None
    if {"reference_line_start_u", "reference_line_end_u"} <= set(road) and increments:
        span = (road["reference_line_end_u"] - road["reference_line_start_u"]) / increments[0][1]
        if span < 1 or abs(span - round(span)) > 1e-6 * max(1.0, span):
            _refuse(path, f"reference_line_end_u - reference_line_start_u = "
                          f"{span * increments[0][1]:g} m is not a positive whole number of "
                          f"increments ({increments[0][1]:g} m)")
        sections = int(round(span)) + 1
        check_count(sections, f"OpenCRG file {str(path)!r}: cross sections", 2,
                    MAX_PROFILE_SAMPLES)
    return fmt, channels, sections, increments[0][1] if increments else None


def _data(path):
    """The bytes of the data section: after the ``$$$$`` line (and the line breaks the loader
    skips)."""
    raw = Path(path).read_bytes()
    at = raw.find(b"\n$$$$")
    at = 0 if raw.startswith(b"$$$$") else at + 1 if at >= 0 else -1
    if at < 0:
        _refuse(path, "no data section (a $$$$ line)")
    end = raw.find(b"\n", at)
    return b"" if end < 0 else raw[end + 1:].lstrip(b"\r\n")


def _check_data(path, fmt, channels, sections):
    """The data section holds ``sections`` cross sections of ``channels`` values, no more and
    no fewer, each a number (or the format's NaN); returns the number of cross sections."""
    data = _data(path)
    if fmt in _BINARY:
        size = _BINARY[fmt]
        values = len(data) // size
        n = sections if sections is not None else values // channels
        need = n * channels * size
        padded = -(-need // _BLOCK) * _BLOCK
        if len(data) < need:
            _refuse(path, f"the data end after {len(data) // (channels * size)} of the {n} "
                          f"cross sections the header gives ({channels} values of {size} bytes "
                          "each): the file is truncated")
        if len(data) not in (need, padded):
            _refuse(path, f"{len(data) - need} bytes follow the data of the {n} cross sections "
                          f"the header gives (the format pads to {_BLOCK}-byte blocks)")
        tail = np.frombuffer(data[need:], dtype=f">f{size}")
        if tail.size and not np.all(np.isnan(tail)):
            _refuse(path, f"the padding after the {n} cross sections holds numbers: the header "
                          "and the data disagree on their size")
        return n
    width, per_line = _TEXT[fmt]
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as exc:
        _refuse(path, f"byte {exc.start} of the data section is not text; #:{fmt} is formatted "
                      "ASCII")
    lines = text.split("\n")
    while lines and not lines[-1].strip():
        lines.pop()
    per_section = -(-channels // per_line)
    counts = [per_line] * (per_section - 1) + [channels - per_line * (per_section - 1)]
    n = sections if sections is not None else len(lines) // per_section
    if len(lines) < n * per_section:
        _refuse(path, f"the data end after {len(lines) // per_section} of the {n} cross sections "
                      f"the header gives: the file is truncated")
    if len(lines) > n * per_section:
        _refuse(path, f"{len(lines) - n * per_section} lines follow the data of the {n} cross "
                      f"sections the header gives")
    for i, line in enumerate(lines):
        line = line.rstrip("\r ")
        count = counts[i % per_section]
        fields = -(-len(line) // width)
        if fields != count:
            _refuse(path, f"data line {i + 1} has {fields} values of {width} characters; the "
                          f"header's {channels} channels give {count} on that line")
        for k in range(count):
            cell = line[k * width:(k + 1) * width].strip()
            if cell and set(cell) == {"*"}:
                continue  # the format's NaN: no road there
            try:
                ok = math.isfinite(float(cell))
            except ValueError:
                ok = False
            if not ok:
                _refuse(path, f"data line {i + 1}, value {k + 1}: {cell!r} is not a number "
                              "(the format's NaN is written as asterisks)")
    return n


def read_crg(path, lateral=(0.0,), tracks=None, spacing=None) -> RoadProfile:
    """Sample an OpenCRG surface along wheel paths.

    The file is checked first (its header's numbers, its channels and the size of its data
    section against the header) and refused, in one line, where it is damaged; a warning of
    the OpenCRG library while loading it is a refusal too.

    Parameters
    ----------
    path : str or path-like
        A ``.crg`` file in any of the four data formats.
    lateral : sequence of float
        Lateral offset ``v`` of each wheel path [m], positive to the left.
    tracks : sequence of str, optional
        Names of the paths (default ``centre``, or ``left`` and ``right`` for two).
    spacing : float, optional
        Sample spacing along ``u`` [m]; default the file's own increment.

    Returns
    -------
    RoadProfile
        Heights at ``u`` from the start to the end of the reference line, on each path,
        after the file's modifiers (OpenCRG's defaults where the file gives none).

    Raises
    ------
    RegensusInputError
        A damaged file, or heights that are not finite on a wheel path.

    References
    ----------
    .. [1] ASAM OpenCRG 1.2, https://www.asam.net/standards/detail/opencrg/.
    """
    from ..io.limits import as_float_array
    from ..io.reading import check_input_file

    if np.ndim(lateral) > 1 or np.size(lateral) > MAX_WHEEL_PATHS:  # before any copy
        raise RegensusInputError(f"wheel path v = {short(lateral)}: a value or a list of at "
                                 f"most {MAX_WHEEL_PATHS} [m]")
    path = check_input_file(path, "OpenCRG file")
    lateral = tuple(float(v) for v in np.atleast_1d(as_float_array(lateral, "wheel path v", "m")))
    check_range(lateral, "wheel path v", "m", (-MAX_LATERAL, MAX_LATERAL))
    if tracks is None:
        tracks = ("centre",) if len(lateral) == 1 else ("left", "right") if len(lateral) == 2 \
            else tuple(f"v={v:g}" for v in lateral)
    if spacing is not None:
        check_range(spacing, "profile spacing", "m", SPACING)
    pycrg = _pycrg()
    try:
        header = pycrg.read_header(str(path))
    except OSError as exc:
        _refuse(path, f"cannot be read: {exc.strerror or exc}")
    fmt, channels, sections, increment = _check_header(path, header)
    sections = _check_data(path, fmt, channels, sections)
    with _opencrg_messages() as said:
        try:
            rs = pycrg.RoadSurface.open(str(path))
        except pycrg.OpenCRGError as exc:
            _refuse(path, f"cannot be read: {str(exc).splitlines()[0] if str(exc) else 'invalid'}")
        with rs:
            grid = rs.dataset.grid()  # a copy of every array of the data set: taken once
            grid_shape, v_long = grid.z.shape, grid.v
            u0, u1 = (float(x) for x in rs.u_range())
            v0, v1 = (float(x) for x in rs.v_range())
            if not said and (grid_shape[0] != sections or not np.all(np.isfinite(v_long))
                             or np.any(np.diff(v_long) <= 0)):
                what = (f"OpenCRG read {grid_shape[0]} of its {sections} cross sections"
                        if grid_shape[0] != sections else
                        "its long sections' v = " + ", ".join(f"{v:g}" for v in v_long)
                        + " m do not increase")
                _refuse(path, what)
            h = float(spacing if spacing is not None else increment if increment is not None
                      else rs.increments()[0])
            n = int(np.floor((u1 - u0) / h + 1e-9)) + 1 if not said else 0
            if not said:
                check_count(int(n), "profile samples", 3, MAX_PROFILE_SAMPLES)
                u = u0 + h * np.arange(n)
                z = np.stack([np.asarray(rs.uv_to_z_many(u, np.full(n, v)), float)
                              for v in lateral], axis=1)
    if said:
        _refuse(path, f"OpenCRG refuses it: {said[0]}")
    bad = ~np.isfinite(z)
    if bad.any():
        i, j = np.unravel_index(int(np.argmax(bad)), bad.shape)
        _refuse(path, f"no road height at u = {u[i]:g} m on the wheel path v = {lateral[j]:g} m "
                      "(NaN in the file there)")
    off = [v for v in lateral if not v0 <= v <= v1]
    if off:
        warnings.warn(f"OpenCRG file {path.name}: wheel paths at v = "
                      f"{', '.join(f'{v:g}' for v in off)} m are off the surface (v = "
                      f"{v0:g} to {v1:g} m); OpenCRG's border mode gives their heights",
                      UserWarning, stacklevel=2)
    comment = header.comment or ""
    notes = (f"OpenCRG {fmt}: u {u0:g} to {u1:g} m at {h:g} m, v = "
             f"{', '.join(f'{v:g}' for v in lateral)} m"
             + (f"; comment: {comment.splitlines()[0]}" if comment else ""),)
    return _profile(u, z, tracks, lateral, str(path), notes)


def write_crg(profile: RoadProfile, path, fmt: str = "KRBI", comment=()) -> Path:
    """Write ``profile`` as an OpenCRG file (pycrg's writer), atomically.

    Each track becomes a long section at its lateral offset, on a straight, level reference
    line; an empty modifiers section keeps the heights where they are when read back.

    Parameters
    ----------
    profile : RoadProfile
    path : str or path-like
    fmt : {"KRBI", "KDBI", "LRFI", "LDFI"}
        The data format.
    comment : str or sequence of str
        Lines of the file's ``$CT`` comment.

    Returns
    -------
    pathlib.Path

    References
    ----------
    .. [1] ASAM OpenCRG 1.2, https://www.asam.net/standards/detail/opencrg/.
    """
    from ..io.fileio import atomic_path

    if fmt not in CRG_FORMATS:
        raise RegensusInputError(f"CRG data format {fmt!r}: use one of {', '.join(CRG_FORMATS)}")
    order = np.argsort(profile.lateral)  # OpenCRG's long sections run right to left
    v = np.asarray(profile.lateral, float)[order]
    z = profile.z[:, order]
    # a margin beyond the outer tracks, at their heights, so that wheels a little wider apart
    # than the tracks stay on the surface
    v = np.concatenate([[v[0] - CRG_MARGIN], v, [v[-1] + CRG_MARGIN]])
    z = np.concatenate([z[:, :1], z, z[:, -1:]], axis=1)
    import textwrap

    lines = [comment] if isinstance(comment, str) else list(comment)
    lines += [f"regensus profile: {profile.source}"] + list(profile.notes)
    wrapped = [w for line in lines for w in (textwrap.wrap(line, CRG_LINE) or [""])]
    with atomic_path(path) as tmp:
        try:
            _pycrg().write(str(tmp), z, profile.spacing, v, fmt=fmt, comment=wrapped, mods={})
        except ValueError as exc:
            raise RegensusInputError(f"OpenCRG file {str(path)!r} cannot be written: "
                                     f"{exc}") from None
    return Path(path)
