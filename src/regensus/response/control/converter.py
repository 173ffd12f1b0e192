"""The power converter behind every motor: which currents it can set, and what it loses.

- **Semi-active** operation: the motor may only take power. The converter emulates a load
  resistance ``R_L`` in ``[R_L_min, inf)``, so the current it can set lies between zero (an open
  circuit) and ``k_e v / (R_m + R_L_min)``, on the side of the stroke velocity ``v``; the
  terminal power ``k_e v i - R_m i^2 = R_L i^2`` is then never negative at a sample.
- **Active** operation: any current, drawn from or returned to the storage.

In both, ``|i| <= i_max``, and the terminal power at a sample is held to ``|p_e| <= power_max``
by scaling the current down. The converter's efficiency ``eta`` (a constant, or a curve of the
step's mean power) applies to each control step's terminal energy ``E_k``: the storage receives
``eta E_k`` when the motor generates and gives ``E_k / eta`` when it drives, so the loss is
never negative.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import check_choice

__all__ = ["Converter", "MODES", "CONVERTER_FIELDS"]

MODES = ("semi-active", "active")


@dataclass(frozen=True)
class Converter:
    """The converter's limits (SI). ``efficiency`` is a number in (0, 1] or a curve
    ``((power_W, efficiency), ...)`` over the step's mean absolute terminal power, interpolated
    linearly and held at its ends."""

    mode: str = "semi-active"
    i_max: float = float("inf")  #: current limit [A] (inf or None: none)
    R_L_min: float = 0.0  #: smallest load resistance of the semi-active set [Ω]
    efficiency: object = 1.0  #: [1], or a curve of [W] -> [1]
    power_max: float = float("inf")  #: terminal power limit [W] (inf or None: none)

    def __post_init__(self):
        check_choice(self.mode, "converter mode", MODES)
        for key in ("i_max", "power_max"):  # None: no limit (as to_dict writes it)
            if getattr(self, key) is None:
                object.__setattr__(self, key, float("inf"))
        i_max = _number(self.i_max, "i_max", "A")
        if not i_max > 0:
            raise RegensusInputError(f"i_max = {i_max:g} A: must be > 0")
        r = _number(self.R_L_min, "R_L_min", "Ω")
        if not (np.isfinite(r) and r >= 0):
            raise RegensusInputError(f"R_L_min = {r:g} Ω: a semi-active load resistance must "
                                     "be finite and >= 0 (an infinite one excludes every "
                                     "current but zero)")
        p = _number(self.power_max, "power_max", "W")
        if not p > 0:
            raise RegensusInputError(f"power_max = {p:g} W: must be > 0")
        curve = self.curve()
        if np.any(~np.isfinite(curve)) or np.any(curve[:, 1] <= 0) or np.any(curve[:, 1] > 1):
            raise RegensusInputError("converter efficiency: each value must lie in (0, 1] [1]")
        if np.any(curve[:, 0] < 0) or np.any(np.diff(curve[:, 0]) <= 0):
            raise RegensusInputError("converter efficiency curve: powers [W] must be >= 0 and "
                                     "increasing")
        object.__setattr__(self, "i_max", i_max)
        object.__setattr__(self, "R_L_min", r)
        object.__setattr__(self, "power_max", p)

    def curve(self) -> np.ndarray:
        """The efficiency as a table (n, 2) of power [W] and efficiency [1]."""
        e = self.efficiency
        try:
            if np.ndim(e) == 0:
                return np.array([[0.0, float(e)]])
            table = np.asarray(e, float)
        except (TypeError, ValueError):
            raise RegensusInputError(f"converter efficiency {e!r:.40}: a number in (0, 1] or "
                                     "pairs (power W, efficiency)") from None
        if table.ndim != 2 or table.shape[1] != 2 or table.shape[0] < 1:
            raise RegensusInputError("converter efficiency curve: pairs (power W, "
                                     "efficiency), one per row")
        return table

    def eta(self, power) -> np.ndarray:
        """The efficiency at each step's mean absolute terminal power [W]."""
        c = self.curve()
        if c.shape[0] == 1:
            return np.full(np.shape(power), c[0, 1])
        return np.interp(np.abs(power), c[:, 0], c[:, 1])

    def to_dict(self) -> dict:
        e = self.efficiency
        def limit(x):  # an absent limit is None ("none"), not an infinity
            return None if np.isinf(x) else x

        return {"mode": self.mode, "i_max": limit(self.i_max), "R_L_min": self.R_L_min,
                "efficiency": float(e) if np.ndim(e) == 0 else np.asarray(e).tolist(),
                "power_max": limit(self.power_max)}

    def storage(self, step_energy, dt: float):
        """The storage's share of each step's terminal energy ``E_k`` [J], and the loss."""
        E = np.asarray(step_energy, float)
        eta = self.eta(E / dt)
        stored = np.where(E >= 0, eta * E, E / eta)
        return stored, E - stored


def _number(value, name, unit) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise RegensusInputError(f"{name} = {value!r:.40}: a number [{unit}]") from None
    if np.isnan(v):
        raise RegensusInputError(f"{name} = nan {unit}: a number")
    return v


#: the converter's fields, the keys of a ``[converter]`` table in a case or exploration file
CONVERTER_FIELDS = tuple(f.name for f in fields(Converter))
