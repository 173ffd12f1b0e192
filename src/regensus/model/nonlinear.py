"""The nonlinear elements of a vehicle, as piecewise-linear laws: stated once, for every model.

Each element acts on one relative coordinate ``delta = G q - H u`` of the model (a
suspension's stroke, extension positive; a tire's ``z_t - z_g``) with a force ``psi`` that
opposes it (the model's generalised force is ``-G^T psi``, as for the linear elements of
:mod:`regensus.model.vehicles`). ``psi`` is piecewise linear: on each segment of the element's
*switching variable* it is ``k delta + c delta' + f0``, and the force is continuous where the
segments meet (the stops' damping excepted, which acts while a stop is engaged only).

- **Tire with unilateral contact** (``tire_contact="unilateral"``): the road pushes with
  ``f = max(0, F0 - k_t delta - c_t delta')``, ``F0`` the wheel's static load from the model's
  own statics (``K q = -M g``, :func:`regensus.model.solve.static_wheel_load`). The switching
  variable is ``F0 - k_t delta - c_t delta'``: in contact ``psi = k_t delta + c_t delta'`` (the
  linear tire), in the air ``psi = F0`` (the road pushes no more: the wheel flies).
- **Bump and rebound stops** (``stop_gap``, ``stop_gap_rebound``, ``k_stop``, ``c_stop``):
  free play from the static ride height, then ``psi = k_stop (delta + stop_gap)`` in jounce
  (``delta < -stop_gap``) and ``k_stop (delta - stop_gap_rebound)`` in rebound, each with
  ``c_stop delta'`` while engaged.
- **Asymmetric, bilinear and digressive dampers** (``c_s_rebound``, ``v_knee``,
  ``knee_slope``): ``c_s`` in jounce (``delta' < 0``), ``c_s_rebound`` in rebound, and above
  the knee velocity ``|delta'| > v_knee`` the slope times ``knee_slope`` (< 1: digressive).
- **A tabulated damper** (``damper_table``, :class:`DamperTable`, ``regensus formats
  damper``): a measured force-velocity curve, linear between its points and beyond its ends
  (the end segments' slopes); it replaces ``c_s`` and the curve's parameters.

A parameter of these elements is given as any other (``--set stop_gap=0.06``, a vehicle file's
``[parameters]``), per corner on the vehicles (``stop_gap_fl``; ``stop_gap`` sets every corner).
A model without them is the linear model. The analyses that are linear by nature (harmonic,
spectral, sensitivity on them) use the linear model and say so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from .fields import NONLINEAR_FIELDS

__all__ = ["NONLINEAR_FIELDS", "TIRE_CONTACTS", "Segment", "PiecewiseLaw", "DamperTable",
           "read_damper_table", "TABLE", "nonlinear_keys",
           "check_nonlinear", "piecewise_laws", "linearised_note",
           "warn_linearised"]

#: the base name of a damper's force-velocity table (a DamperTable, or a CSV file's path)
TABLE = "damper_table"
#: the most points a damper table may have (each is a break of the damper's law)
MAX_TABLE_POINTS = 200


@dataclass(frozen=True, eq=False)
class DamperTable:
    """A damper's force-velocity curve: ``force`` [N] at each stroke ``velocity`` [m/s]
    (extension, i.e. rebound, positive; the force resists the motion, so it has the velocity's
    sign), linear between the points and beyond the ends. The velocities increase strictly and
    span 0, where the force is 0; the force never falls as the velocity rises (a passive
    damper).
    """

    velocity: tuple
    force: tuple
    source: str = ""  #: the file it was read from

    def __post_init__(self):
        where = f"damper table {self.source}".rstrip()
        try:
            v = np.asarray(self.velocity, dtype=float).ravel()
            f = np.asarray(self.force, dtype=float).ravel()
        except (TypeError, ValueError):
            raise RegensusInputError(f"{where}: velocity [m/s] and force [N] must be "
                                     "numbers") from None
        if v.size != f.size or v.size < 2:
            raise RegensusInputError(f"{where}: needs at least 2 points of velocity [m/s] and "
                                     "force [N], as many of each")
        if v.size > MAX_TABLE_POINTS:
            raise RegensusInputError(f"{where}: {v.size} points; at most {MAX_TABLE_POINTS} "
                                     "(each is a switch of the damper's law)")
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(f))):
            raise RegensusInputError(f"{where}: velocity [m/s] and force [N] must be finite "
                                     "(no NaN or inf)")
        if np.any(np.diff(v) <= 0):
            i = int(np.argmax(np.diff(v) <= 0))
            raise RegensusInputError(f"{where}: the velocities must increase strictly; "
                                     f"{v[i + 1]:g} m/s follows {v[i]:g} m/s")
        if not v[0] <= 0.0 <= v[-1]:
            raise RegensusInputError(f"{where}: the velocities {v[0]:g} to {v[-1]:g} m/s must "
                                     "include 0 (jounce below, rebound above)")
        if np.any(np.diff(f) < 0):
            i = int(np.argmax(np.diff(f) < 0))
            raise RegensusInputError(f"{where}: the force must not fall as the velocity rises "
                                     f"(a passive damper): {f[i + 1]:g} N at {v[i + 1]:g} m/s "
                                     f"after {f[i]:g} N at {v[i]:g} m/s")
        at_zero = float(np.interp(0.0, v, f))
        if abs(at_zero) > 1e-9 * max(float(np.max(np.abs(f))), 1.0):
            raise RegensusInputError(f"{where}: the force at 0 m/s is {at_zero:g} N; a "
                                     "damper's curve passes through (0, 0)")
        object.__setattr__(self, "velocity", tuple(float(x) for x in v))
        object.__setattr__(self, "force", tuple(float(x) for x in f))

    def __eq__(self, other):
        return (isinstance(other, DamperTable) and self.velocity == other.velocity
                and self.force == other.force)

    def __hash__(self):
        return hash((self.velocity, self.force))

    def describe(self) -> str:
        return (f"table of {len(self.velocity)} points" + (f" ({self.source})" if self.source
                                                            else ""))

    def segments(self, c_lin: float) -> tuple:
        """The curve as ``(breaks, segments)`` of the stroke velocity, collinear neighbours
        merged."""
        v, f = np.array(self.velocity), np.array(self.force)
        pieces = []
        for i in range(v.size - 1):
            c = (f[i + 1] - f[i]) / (v[i + 1] - v[i])
            f0 = f[i] - c * v[i]
            label = "rebound" if v[i] >= 0 else "jounce"
            pieces.append((v[i], Segment(0.0, float(c), float(f0), f"table {label} "
                                         f"{v[i]:g} to {v[i + 1]:g} m/s",
                                         abs(f0) < 1e-12 * max(abs(f).max(), 1.0)
                                         and c == c_lin)))
        merged = [pieces[0]]
        for b, seg in pieces[1:]:
            last = merged[-1][1]
            if np.isclose(seg.c, last.c, rtol=1e-12, atol=0) and np.isclose(
                    seg.f0, last.f0, rtol=0, atol=1e-9 * max(abs(f).max(), 1.0)):
                continue
            merged.append((b, seg))
        return tuple(b for b, _ in merged[1:]), tuple(s for _, s in merged)


def read_damper_table(path) -> DamperTable:
    """A damper's force-velocity table from CSV (``regensus formats damper``).

    Parameters
    ----------
    path : str or path-like
        Columns ``velocity_mps`` [m/s] (extension positive) and ``force_n`` [N].

    Returns
    -------
    DamperTable

    References
    ----------
    .. [1] MSC Software, Adams/Car: damper property files (a force-velocity curve, rebound
       positive).
    """
    from pathlib import Path

    from ..io.reading import read_numeric_columns

    cols = read_numeric_columns(path, "damper table", ("velocity_mps", "force_n"))
    return DamperTable(cols["velocity_mps"], cols["force_n"], source=Path(path).name)


def as_table(value, where: str = "", folder=None) -> DamperTable:
    """A DamperTable as it is, or read from a CSV file's path (relative to ``folder``)."""
    from pathlib import Path

    if isinstance(value, DamperTable):
        return value
    if isinstance(value, (str, Path)):
        path = Path(value)
        if folder is not None and not path.is_absolute():
            path = Path(folder) / path
        return read_damper_table(path)
    raise RegensusInputError(f"{where or TABLE}: a DamperTable or a CSV file's path "
                             "(regensus formats damper)")


#: the tire contact laws of the time-domain commands
TIRE_CONTACTS = ("linear", "unilateral")


@dataclass(frozen=True)
class Segment:
    """``psi = k delta + c delta' + f0`` on one segment of an element's switching variable."""

    k: float  #: [N/m]
    c: float  #: [N·s/m]
    f0: float  #: [N]
    label: str  #: e.g. ``contact``, ``flight``, ``free``, ``jounce``
    linear: bool  #: the linear model's own law on this segment


@dataclass(frozen=True)
class PiecewiseLaw:
    """One element of a model as a piecewise-linear law (see the module docstring)."""

    name: str  #: e.g. ``damper_fl``, ``stop_fl``, ``tire_fl``
    kind: str  #: spring, damper, motor, tire or stop
    suspension: str
    G: np.ndarray  #: coefficients on the DOFs (n_dof,)
    H: np.ndarray  #: coefficients on the road inputs (n_in,)
    variable: str  #: ``none``, ``coordinate`` (delta), ``rate`` (delta') or ``contact``
    breaks: tuple  #: ascending values of the variable where the segments meet
    segments: tuple  #: ``len(breaks) + 1`` Segments
    static: float = 0.0  #: a tire's static load F0 [N]

    def variable_row(self, delta_row, rate_row) -> np.ndarray:
        """The switching variable as a row over a state ``y`` given the rows of ``delta`` and
        ``delta'`` (and the constant 1 as the last entry of ``y``)."""
        if self.variable == "coordinate":
            return np.array(delta_row, float)
        if self.variable == "rate":
            return np.array(rate_row, float)
        contact = self.segments[-1]
        row = -contact.k * np.asarray(delta_row) - contact.c * np.asarray(rate_row)
        row[-1] += self.static
        return row


def nonlinear_keys(model) -> tuple:
    """The nonlinear elements' parameters a model takes: each base name at each of its
    suspensions (the seat's cushion has none)."""
    places = [e.suspension for e in model.suspension_dampers()]
    return tuple(f"{base}{'_' + p if p else ''}" for p in places for base in NONLINEAR_FIELDS)


def _place(key: str, model) -> tuple:
    """``(base, suspension)`` of a nonlinear parameter of ``model``."""
    for e in model.suspension_dampers():
        s = e.suspension
        for base in NONLINEAR_FIELDS:
            if key == f"{base}{'_' + s if s else ''}":
                return base, s
    raise KeyError(key)


def check_nonlinear(model, values: dict) -> None:
    """The checks across a suspension's nonlinear parameters: a stop needs its stiffness and
    a gap, a knee its slope and velocity, each other."""
    by: dict = {}
    for k, v in values.items():
        base, s = _place(k, model)
        if isinstance(v, DamperTable):
            by.setdefault(s, {})[base] = v
            continue
        if np.ndim(v):
            raise RegensusInputError(f"{k}: the nonlinear elements take one value, not an array")
        by.setdefault(s, {})[base] = v
    for s, p in by.items():
        tail = f"_{s}" if s else ""
        gaps = [g for g in ("stop_gap", "stop_gap_rebound") if g in p]
        if gaps and "k_stop" not in p:
            raise RegensusInputError(f"{gaps[0]}{tail}: a stop needs its stiffness k_stop{tail} "
                                     "[N/m] (> 0)")
        if not gaps and ("k_stop" in p or "c_stop" in p):
            which = "k_stop" if "k_stop" in p else "c_stop"
            raise RegensusInputError(f"{which}{tail}: give the stop's free play, stop_gap{tail} "
                                     f"or stop_gap_rebound{tail} [m] (> 0)")
        curve = [b for b in ("c_s_rebound", "v_knee", "knee_slope") if b in p]
        if TABLE in p and curve:
            raise RegensusInputError(f"{TABLE}{tail} and {curve[0]}{tail}: the table replaces "
                                     "the damper's c_s and its curve's parameters; give one")
        if ("v_knee" in p) != ("knee_slope" in p):
            given, need = ("v_knee", "knee_slope") if "v_knee" in p else ("knee_slope",
                                                                          "v_knee")
            raise RegensusInputError(f"{given}{tail}: a damper's knee needs {need}{tail} too "
                                     "(the knee velocity [m/s] and the slope above it [1])")


def _damper_segments(c_j: float, c_r: float, v_k, ratio, c_lin: float) -> tuple:
    """The damper's curve in the stroke velocity as (breaks, segments), neighbours with the
    same law merged."""
    pieces = []  # (break below, Segment)
    if v_k is not None:
        pieces.append((-np.inf, Segment(0.0, c_j * ratio, -c_j * v_k * (1 - ratio),
                                        "jounce above the knee", False)))
        pieces.append((-v_k, Segment(0.0, c_j, 0.0, "jounce", c_j == c_lin)))
    else:
        pieces.append((-np.inf, Segment(0.0, c_j, 0.0, "jounce", c_j == c_lin)))
    pieces.append((0.0, Segment(0.0, c_r, 0.0, "rebound", c_r == c_lin)))
    if v_k is not None:
        pieces.append((v_k, Segment(0.0, c_r * ratio, c_r * v_k * (1 - ratio),
                                    "rebound above the knee", False)))
    merged = [pieces[0]]
    for b, seg in pieces[1:]:
        last = merged[-1][1]
        if (seg.k, seg.c, seg.f0) == (last.k, last.c, last.f0):
            continue
        merged.append((b, seg))
    return tuple(b for b, _ in merged[1:]), tuple(s for _, s in merged)


def piecewise_laws(model, tire_contact: str = "linear", c_t: float | None = None) -> list:
    """Every element of ``model`` as a :class:`PiecewiseLaw`, the stops added: the linear
    elements with one segment, the nonlinear ones with their segments.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters; its ``nonlinear`` parameters set the stops and the dampers' curves.
    tire_contact : {"linear", "unilateral"}
        The tires' contact with the road.
    c_t : float, optional
        The tires' damping [N·s/m] (held by the time domain's rule); default the law at the
        model's highest mode.

    Returns
    -------
    list of PiecewiseLaw
        In the order of ``model.elements``, then the stops.

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 2 (static
       loads) and ch. 6 (dampers: jounce and rebound, digressive valving).
    .. [2] MSC Software, Adams/Car: bump-stop and damper property files (free play, then a
       force-deflection curve; a force-velocity curve per direction).
    """
    from ..io.limits import check_choice
    from .solve import static_wheel_load

    check_choice(tire_contact, "tire contact", TIRE_CONTACTS)
    v = model.values
    nl = model.nonlinear
    if c_t is None:
        f, _ = model.modes(policy="clamp")
        c_t = float(model.coefficient(model.tires()[0], float(np.max(f)), "clamp")[1])
    G, H = model.stacked()
    out = []
    for i, e in enumerate(model.elements):
        g, h = np.asarray(G[i], float), np.asarray(H[i], float)
        s = e.suspension
        tail = f"_{s}" if s else ""
        if e.kind == "tire":
            k_t = float(v[e.keys["k"]])
            contact = Segment(k_t, float(c_t), 0.0, "contact", True)
            if tire_contact == "linear":
                out.append(PiecewiseLaw(e.name, "tire", s, g, h, "none", (), (contact,)))
                continue
            F0 = float(static_wheel_load(model, e))
            flight = Segment(0.0, 0.0, F0, "flight", False)
            out.append(PiecewiseLaw(e.name, "tire", s, g, h, "contact", (0.0,),
                                    (flight, contact), static=F0))
            continue
        k, c = (float(x) for x in model.coefficient(e, None, "clamp"))
        if e.kind == "damper" and f"{TABLE}{tail}" in nl:
            breaks, segs = nl[f"{TABLE}{tail}"].segments(c)
            out.append(PiecewiseLaw(e.name, "damper", s, g, h, "rate" if breaks else "none",
                                    breaks, segs))
            continue
        if e.kind == "damper" and e.suspension != "seat" and any(
                f"{b}{tail}" in nl for b in ("c_s_rebound", "v_knee")):
            c_r = float(nl.get(f"c_s_rebound{tail}", c))
            v_k = nl.get(f"v_knee{tail}")
            breaks, segs = _damper_segments(c, c_r, None if v_k is None else float(v_k),
                                            float(nl.get(f"knee_slope{tail}", 1.0)), c)
            out.append(PiecewiseLaw(e.name, "damper", s, g, h, "rate" if breaks else "none",
                                    breaks, segs))
            continue
        out.append(PiecewiseLaw(e.name, e.kind, s, g, h, "none", (),
                                (Segment(k, c, 0.0, e.kind, True),)))
    for i, e in enumerate(model.elements):  # the stops, on the suspensions' strokes
        if e.kind != "spring" or e.suspension == "seat":
            continue
        tail = f"_{e.suspension}" if e.suspension else ""
        gj, gr = nl.get(f"stop_gap{tail}"), nl.get(f"stop_gap_rebound{tail}")
        if gj is None and gr is None:
            continue
        k_s, c_s = float(nl[f"k_stop{tail}"]), float(nl.get(f"c_stop{tail}", 0.0))
        breaks, segs = [], []
        if gj is not None:
            breaks.append(-float(gj))
            segs.append(Segment(k_s, c_s, k_s * float(gj), "bump stop", False))
        segs.append(Segment(0.0, 0.0, 0.0, "free", True))
        if gr is not None:
            breaks.append(float(gr))
            segs.append(Segment(k_s, c_s, -k_s * float(gr), "rebound stop", False))
        out.append(PiecewiseLaw(f"stop{tail}", "stop", e.suspension, np.asarray(G[i], float),
                                np.asarray(H[i], float), "coordinate", tuple(breaks),
                                tuple(segs)))
    return out


def warn_linearised(model) -> None:
    """Say, as a :class:`~regensus.io.errors.LinearisedWarning`, that a linear analysis uses
    the linearised model (nothing for a model without nonlinear elements)."""
    note = linearised_note(model)
    if note:
        import warnings

        from ..io.errors import LinearisedWarning

        warnings.warn(note, LinearisedWarning, stacklevel=3)


def linearised_note(model) -> str | None:
    """The note a linear analysis gives for a model with nonlinear elements (None without)."""
    if not model.nonlinear:
        return None
    names = sorted({_place(k, model)[0] for k in model.nonlinear})
    return ("this analysis is linear: it uses the linearised model, without the model's "
            f"nonlinear elements ({', '.join(names)}); the time-domain commands take them")
