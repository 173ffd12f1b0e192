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

__all__ = ["NONLINEAR_FIELDS", "TIRE_CONTACTS", "Segment", "PiecewiseLaw", "nonlinear_keys",
           "check_nonlinear", "piecewise_laws", "has_nonlinear", "linearised_note",
           "warn_linearised"]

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

    def segment_of(self, w: float) -> int:
        """The segment that holds the variable's value ``w``."""
        return int(np.searchsorted(np.asarray(self.breaks), w, side="right"))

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


def has_nonlinear(model) -> bool:
    """Whether the model has a nonlinear element (a stop or a damper's curve)."""
    return bool(model.nonlinear)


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
    from ..io.limits import unknown
    from .solve import static_wheel_load

    if tire_contact not in TIRE_CONTACTS:
        raise unknown("tire contact", tire_contact, TIRE_CONTACTS)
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
