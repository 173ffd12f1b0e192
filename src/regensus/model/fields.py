"""The glossary of model parameters: each one's unit, meaning and allowed range, and their
validation. The quarter car's (Table 1 of the paper), then those of the vehicles; a corner's
parameter (``c_s_front``, ``k_t_rl``) is its base parameter's at that corner.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import FREQUENCY, as_float_array

__all__ = ["Field", "FIELDS", "FIELD_BY_NAME", "NAMES", "EXTRA_FIELDS", "NONLINEAR_FIELDS", "G",
           "check_field", "field_of", "unit_of", "unit_table"]


@dataclass(frozen=True)
class Field:
    """What one parameter means, its unit and which values are allowed."""

    name: str
    unit: str
    description: str
    rule: str  # "positive", "nonnegative" or "finite"
    #: the documented physical range [unit]; with rule "positive" the low end is excluded
    bounds: tuple = (0.0, 1e9)


#: The glossary of parameters, in the order they are stored and printed.
FIELDS: tuple[Field, ...] = (
    Field("m_s", "kg", "Sprung mass", "positive", (1e-3, 1e6)),
    Field("m_t", "kg", "Unsprung mass (wheel and axle)", "positive", (1e-3, 1e6)),
    Field("k_s", "N/m", "Suspension spring stiffness", "positive", (1e-3, 1e10)),
    Field("k_t", "N/m", "Tire stiffness", "positive", (1e-3, 1e10)),
    Field("c_s", "N·s/m", "Hydraulic damper damping coefficient", "nonnegative", (0.0, 1e7)),
    Field("k_e", "V·s/m", "Linear motor back-EMF coefficient", "nonnegative", (0.0, 1e4)),
    Field("k_f", "N/A", "Linear motor thrust coefficient", "nonnegative", (0.0, 1e4)),
    Field("R_m", "Ω", "Motor coil (internal) resistance", "positive", (1e-6, 1e6)),
    Field("R_L", "Ω", "External load resistance on the coil (0: coil closed on itself)",
          "nonnegative", (0.0, 1e15)),
    Field("alpha", "N·s/m·Hz^-beta", "Tire damping law coefficient, c_t = alpha f^beta",
          "nonnegative", (0.0, 1e7)),
    Field("beta", "1", "Tire damping law exponent, c_t = alpha f^beta", "finite", (-3.0, 3.0)),
    Field("f_min", "Hz", "Lower edge of the band where the tire law was fitted", "positive",
          FREQUENCY),
    Field("f_max", "Hz", "Upper edge of the band where the tire law was fitted", "positive",
          FREQUENCY),
)
FIELD_BY_NAME = {f.name: f for f in FIELDS}
#: standard gravity [m/s^2] (the static wheel load is (m_s + m_t) G)
G = 9.80665
NAMES = tuple(f.name for f in FIELDS)
_RULE_TEXT = {"positive": "> 0", "nonnegative": ">= 0", "finite": "finite"}


def check_field(field: Field, value: Any) -> Any:
    """Validate ``value`` (scalar or array) against ``field``'s rule and documented range;
    return it as a float or a float array."""
    name = field.name
    try:
        arr = as_float_array(value, name, field.unit)
    except RegensusInputError:
        shown = repr(value)
        shown = shown if len(shown) <= 40 else shown[:30] + f"... ({len(shown)} characters)"
        raise RegensusInputError(
            f"{name} = {shown} [{field.unit}] is not a number; "
            f"{name} must be {_RULE_TEXT[field.rule]}"
        ) from None
    if arr.size == 0:
        raise RegensusInputError(f"{name} = [] [{field.unit}]: an empty array; give a value or "
                                 "an array of values")
    bad = ~np.isfinite(arr)
    if field.rule == "positive":
        bad |= ~(arr > 0)
    elif field.rule == "nonnegative":
        bad |= ~(arr >= 0)
    if np.any(bad):
        first = arr[bad].ravel()[0] if arr.ndim else float(arr)
        raise RegensusInputError(
            f"{name} = {first:g} [{field.unit}] is not allowed: {field.description.lower()} "
            f"must be {_RULE_TEXT[field.rule]}"
        )
    lo, hi = field.bounds
    out = (arr < lo) | (arr > hi)
    if np.any(out):
        first = arr[out].ravel()[0] if arr.ndim else float(arr)
        raise RegensusInputError(
            f"{name} = {first:g} [{field.unit}] is outside the allowed range "
            f"[{lo:g}, {hi:g}] {field.unit} of the {field.description.lower()}"
        )
    return float(arr) if arr.ndim == 0 else arr


#: parameters of the vehicle models that the quarter car does not have
EXTRA_FIELDS = {f.name: f for f in (
    Field("I_pitch", "kg·m^2", "Body pitch moment of inertia", "positive", (1e-3, 1e7)),
    Field("I_roll", "kg·m^2", "Body roll moment of inertia", "positive", (1e-3, 1e7)),
    Field("a", "m", "Distance from the centre of mass to the front axle", "positive",
          (1e-3, 20.0)),
    Field("b", "m", "Distance from the centre of mass to the rear axle", "positive",
          (1e-3, 20.0)),
    Field("track_front", "m", "Front track width", "positive", (1e-2, 10.0)),
    Field("track_rear", "m", "Rear track width", "positive", (1e-2, 10.0)),
    Field("m_seat", "kg", "Seat and occupant mass", "positive", (1e-3, 1e4)),
    Field("k_seat", "N/m", "Seat cushion stiffness", "positive", (1e-3, 1e10)),
    Field("c_seat", "N·s/m", "Seat cushion damping", "nonnegative", (0.0, 1e7)),
    Field("x_seat", "m", "Seat position ahead of the centre of mass (behind: negative)",
          "finite", (-10.0, 10.0)),
)}

#: the parameters of the nonlinear elements (per suspension; a corner's is ``NAME_fl`` ...)
NONLINEAR_FIELDS = {f.name: f for f in (
    Field("c_s_rebound", "N·s/m", "Damper rebound (extension) coefficient; with it c_s is the "
          "jounce (compression) coefficient", "nonnegative", (0.0, 1e7)),
    Field("v_knee", "m/s", "Damper knee velocity, above which its slope is knee_slope times "
          "the slope below", "positive", (1e-4, 50.0)),
    Field("knee_slope", "1", "Damper slope above the knee velocity as a share of the slope "
          "below it (< 1: digressive)", "nonnegative", (0.0, 100.0)),
    Field("stop_gap", "m", "Free play from the static ride height to the bump stop (jounce)",
          "positive", (1e-4, 1.0)),
    Field("stop_gap_rebound", "m", "Free play from the static ride height to the rebound stop",
          "positive", (1e-4, 1.0)),
    Field("k_stop", "N/m", "Stiffness of the bump and rebound stops once engaged", "positive",
          (1.0, 1e10)),
    Field("c_stop", "N·s/m", "Damping of the bump and rebound stops while engaged",
          "nonnegative", (0.0, 1e7)),
    Field("damper_table", "m/s, N", "Damper force-velocity table (replaces c_s; regensus "
          "formats damper)", "table"),
)}


def field_of(name: str) -> Field:
    """The glossary entry of a model parameter: its own, or that of its base name (``c_s`` for
    ``c_s_front`` or ``c_s_fl``).

    Parameters
    ----------
    name : str
        A parameter of a vehicle model.

    Returns
    -------
    regensus.model.params.Field
        Its unit, description and allowed range.
    """
    if name in EXTRA_FIELDS:
        return EXTRA_FIELDS[name]
    if name in NONLINEAR_FIELDS:
        return NONLINEAR_FIELDS[name]
    base = name
    for suffix in ("_front", "_rear", "_fl", "_fr", "_rl", "_rr"):
        if name.endswith(suffix):
            base = name[: -len(suffix)]
            break
    f = FIELD_BY_NAME.get(base) or NONLINEAR_FIELDS.get(base)
    if f is None:
        raise KeyError(name)
    where = name[len(base) + 1:] if base != name else ""
    corner = {"front": "front", "rear": "rear", "fl": "front left", "fr": "front right",
              "rl": "rear left", "rr": "rear right"}.get(where, "")
    desc = f.description + (f", {corner}" if corner else "")
    return Field(name, f.unit, desc, f.rule, f.bounds)


def unit_of(name: str) -> str:
    """The SI unit of a parameter, a corner's (``c_s_fl``) or a shorthand's (``c_s``,
    ``c_s.front``); ``SI`` for a name no model has.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    for candidate in (name.split(".")[0], name.rsplit("_", 1)[0]):
        try:
            return field_of(candidate).unit
        except KeyError:
            continue
    return "SI"


def unit_table(*names: str, **own: str) -> dict:
    """Name -> unit for a table of results: each of ``names`` takes the output glossary's unit
    (:mod:`regensus.io.glossary`) or its parameter's (``c_s``, ``R_L``); ``own`` gives the
    names that neither knows. A name that one of them knows is refused in ``own``, so that a
    quantity has one unit, written once.

    Parameters
    ----------
    *names : str
        Output or parameter names.
    **own : str
        Other names and their units (a table's own columns, e.g. ``index=""``).

    Returns
    -------
    dict
        Name -> unit, in the order given.
    """
    from ..io.glossary import OUTPUTS

    def known(name):
        if name in OUTPUTS:
            return OUTPUTS[name][0]
        try:
            return field_of(name).unit
        except KeyError:
            return None

    twice = [k for k in own if known(k) is not None]
    if twice:
        raise ValueError(f"unit_table: {twice} have a unit already; pass them by name")
    missing = [k for k in names if known(k) is None]
    if missing:
        raise ValueError(f"unit_table: {missing} are neither outputs nor parameters; give them "
                         "with their units")
    return {**{k: known(k) for k in names}, **own}
