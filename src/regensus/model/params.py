"""Parameter sets of the hybrid suspension, as data.

A :class:`Params` holds the paper's symbols in SI units. Every field may be a float or a NumPy
array; the model functions broadcast over them, which is how sweeps are done. The equivalent motor
damping ``c_eq`` is derived from ``k_e``, ``k_f``, ``R_m`` and ``R_L`` and never stored.

The paper's Table 1 is the built-in preset ``"paper"``. Sets load from and save to TOML.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from ..io.errors import RegensusInputError
from ..io.fileio import write_text
from .fields import FIELD_BY_NAME, FIELDS, NAMES, Field, G, check_field

__all__ = [
    "Params",
    "Field",
    "FIELDS",
    "preset",
    "preset_names",
    "load",
    "from_mapping",
    "parse_assignment",
]



def _check(name: str, value: Any) -> Any:
    """Validate one parameter value (scalar or array); return it as float or float array."""
    return check_field(FIELD_BY_NAME[name], value)


@dataclass(frozen=True)
class Params:
    """One parameter set of the quarter-car hybrid suspension (SI units).

    Parameters
    ----------
    m_s : float or array
        Sprung mass [kg]
    m_t : float or array
        Unsprung mass [kg]
    k_s : float or array
        Suspension spring stiffness [N/m]
    k_t : float or array
        Tire stiffness [N/m]
    c_s : float or array
        Hydraulic damper coefficient [N·s/m]
    k_e : float or array
        Motor back-EMF coefficient [V·s/m]
    k_f : float or array
        Motor thrust coefficient [N/A]
    R_m : float or array
        Motor coil resistance [Ω]
    R_L : float or array
        External load resistance [Ω]; 0 is the paper's coil closed on itself.
    alpha, beta : float or array
        Tire damping law ``c_t = alpha * f**beta`` with ``f`` in [Hz], ``c_t`` in [N·s/m].
    f_min, f_max : float
        Band in which the tire law was fitted [Hz].
    name, source : str
        Label of the set and where its values come from.
    """

    m_s: Any
    m_t: Any
    k_s: Any
    k_t: Any
    c_s: Any
    k_e: Any
    k_f: Any
    R_m: Any
    R_L: Any = 0.0
    alpha: Any = 2283.0
    beta: Any = -0.9667
    f_min: Any = 0.5
    f_max: Any = 15.0
    name: str = "custom"
    source: str = ""

    def __post_init__(self):
        for n in NAMES:
            object.__setattr__(self, n, _check(n, getattr(self, n)))
        try:
            np.broadcast_shapes(*(np.shape(getattr(self, n)) for n in NAMES))
        except ValueError:
            shapes = ", ".join(f"{n} {np.shape(getattr(self, n))}" for n in NAMES
                               if np.ndim(getattr(self, n)))
            raise RegensusInputError(
                f"parameter arrays do not broadcast together: {shapes}") from None
        if np.any(np.asarray(self.f_min) >= np.asarray(self.f_max)):
            raise RegensusInputError(
                f"f_min = {np.min(self.f_min):g} Hz must be below f_max = {np.max(self.f_max):g} Hz"
            )

    # --- derived quantities -------------------------------------------------------------
    @property
    def c_eq(self):
        """Equivalent motor damping ``k_e k_f / (R_m + R_L)`` [N·s/m], Eq. (3.1)."""
        from .motor import c_eq

        return c_eq(self.k_e, self.k_f, self.R_m, self.R_L)

    @property
    def electric_share(self):
        """Share of the motor's mechanical power that becomes electrical, ``k_e / k_f`` [1]
        (1 for an ideal machine; 0 without a thrust constant)."""
        from .motor import electric_share

        return electric_share(self.k_e, self.k_f)

    def tire_damping(self, frequency, policy: str = "warn"):
        """The tire damping law of this set at ``frequency`` [Hz]: ``c_t = alpha f^beta``
        [N·s/m], Eq. (2.1), under the extrapolation ``policy`` (see :mod:`regensus.model.tire`)."""
        from .tire import tire_damping

        return tire_damping(frequency, self.alpha, self.beta, self.f_min, self.f_max,
                            policy=policy)

    @property
    def static_wheel_load(self):
        """Static load of the wheel on the road, ``(m_s + m_t) G`` [N]."""
        return (self.m_s + self.m_t) * G

    @property
    def load_share(self):
        """Share of the coil's electrical power that reaches the load, ``R_L / (R_m + R_L)`` [1]."""
        from .motor import load_share

        return load_share(self.R_m, self.R_L)

    # --- data handling ------------------------------------------------------------------
    def replace(self, **changes) -> Params:
        """Return a new set with some fields changed (any field may be given an array)."""
        from ..io.limits import unknown

        bad = sorted(set(changes) - set(NAMES) - {"name", "source"})
        if bad:
            raise unknown("parameter", bad[0], NAMES, "parameter set")
        return dataclasses.replace(self, **changes)

    def values(self) -> dict[str, Any]:
        """The parameter values keyed by name (floats or arrays), in glossary order."""
        return {n: getattr(self, n) for n in NAMES}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: name, source and every parameter (arrays become lists)."""
        out: dict[str, Any] = {"name": self.name, "source": self.source}
        for n, v in self.values().items():
            out[n] = v.tolist() if isinstance(v, np.ndarray) else v
        return out

    def is_scalar(self) -> bool:
        """True when no field is an array."""
        return all(not isinstance(v, np.ndarray) for v in self.values().values())

    def to_toml(self) -> str:
        """TOML text of this set (scalar sets only)."""
        if not self.is_scalar():
            raise RegensusInputError("only a set of scalar parameters can be saved as TOML")
        doc: dict[str, Any] = {"name": self.name}
        if self.source:
            doc["source"] = self.source
        doc.update(self.values())
        lines = ["# regensus parameter set; units: "
                 + ", ".join(f"{f.name} [{f.unit}]" for f in FIELDS)]
        return "\n".join(lines) + "\n" + tomli_w.dumps(doc)

    def save(self, path: str | os.PathLike) -> Path:
        """Write this set to ``path`` as TOML, atomically."""
        return write_text(path, self.to_toml())

    def diff(self, other: Params) -> dict[str, tuple[Any, Any]]:
        """Fields whose values differ between ``self`` and ``other``: name -> (self, other)."""
        out = {}
        for n in NAMES:
            a, b = getattr(self, n), getattr(other, n)
            if not np.array_equal(np.asarray(a), np.asarray(b)):
                out[n] = (a, b)
        return out

    def table(self) -> str:
        """A readable table of the set, with units and the derived ``c_eq``."""
        rows = [f"parameter set: {self.name}"]
        if self.source:
            rows.append(f"source: {self.source}")
        for f in FIELDS:
            rows.append(f"  {f.name:6s} = {_show(getattr(self, f.name)):>14s}  [{f.unit}]  "
                        f"{f.description}")
        rows.append(f"  {'c_eq':6s} = {_show(self.c_eq):>14s}  [N·s/m]  "
                    "Equivalent motor damping k_e k_f / (R_m + R_L) (derived)")
        return "\n".join(rows)


def _show(v) -> str:
    if isinstance(v, np.ndarray):
        return f"array{v.shape}"
    return f"{v:.6g}"


def preset_names() -> tuple[str, ...]:
    """Names of the quarter car's presets (package presets of the ``quarter`` model).

    Returns
    -------
    tuple of str
    """
    from .presets import preset_names as names

    return names("quarter")


def preset(name: str = "paper") -> Params:
    """A quarter car's preset as a parameter set (``"paper"``: the paper's Table 1, read from
    the package's ``presets/paper.toml``).

    Parameters
    ----------
    name : str
        One of :func:`preset_names`.

    Returns
    -------
    Params
        The set, with its name and source.
    """
    from .presets import load_preset

    doc = load_preset(name)
    if doc["model"] != "quarter":
        raise RegensusInputError(f"preset {name!r} is the {doc['model']} model's; a Params set "
                                 "is the quarter car's (regensus.model(...) takes any model)")
    return from_mapping(doc["values"], where=f"preset {name!r}", name=name,
                        source=doc["source"])


def from_mapping(doc: dict[str, Any], where: str = "parameter set", name: str = "custom",
                 source: str = "") -> Params:
    """Build a set from a mapping of parameter names to values (as read from TOML).

    Every parameter is required. Unknown keys are errors that name the valid ones.

    Parameters
    ----------
    doc : dict
        Parameter -> value [SI].
    where : str
        How error messages name the source.
    name, source : str
        The set's label and where its values come from.

    Returns
    -------
    Params
        The validated set.
    """
    from ..io.limits import check_keys, toml_number

    check_keys(doc, NAMES, where, "parameter")
    missing = [n for n in NAMES if n not in doc]
    if missing:
        raise RegensusInputError(
            f"{where}: missing {missing[0]!r} [{FIELD_BY_NAME[missing[0]].unit}]; a set needs "
            f"all of {', '.join(NAMES)} (or preset = \"paper\" to fill the rest)")
    values = {n: toml_number(doc[n], f"{where}: {n}", FIELD_BY_NAME[n].unit)
              if not isinstance(doc[n], np.ndarray) else doc[n] for n in NAMES}
    try:
        return Params(**values, name=name, source=source)
    except RegensusInputError as exc:
        raise RegensusInputError(f"{where}: {exc}") from None


def load(path: str | os.PathLike) -> Params:
    """A quarter car's parameter set from a TOML file (``regensus formats params``): every
    parameter, or ``preset = "paper"`` and the ones that differ.

    Parameters
    ----------
    path : str or path-like
        A TOML file.

    Returns
    -------
    Params
        The validated set.
    """
    from .presets import load_preset, read_vehicle_file

    doc = read_vehicle_file(path)
    base = load_preset(doc["preset"]) if doc["preset"] else {"model": "quarter", "values": {},
                                                                 "source": ""}
    model = doc["model"] or base["model"]
    if model != "quarter" or base["model"] != "quarter":
        raise RegensusInputError(f"{path}: a Params set is the quarter car's; this file is the "
                                 f"{model if model != 'quarter' else base['model']} model's "
                                 "(regensus.load_model reads any model)")
    return from_mapping({**base["values"], **doc["values"]}, where=str(path),
                        name=doc.get("name", "custom"),
                        source=doc["source"] or base.get("source", ""))


def parse_assignment(text: str) -> tuple[str, float]:
    """Parse ``KEY=VALUE`` (as given to ``--set``) into a quarter-car key and a float.

    Parameters
    ----------
    text : str
        ``KEY=VALUE``, the value in the key's SI unit.

    Returns
    -------
    key : str
    value : float
    """
    from ..io.limits import unknown
    from .presets import parse_set

    key, value = parse_set(text)
    if key not in FIELD_BY_NAME:
        raise unknown("parameter", key, NAMES, "--set")
    return key, value
