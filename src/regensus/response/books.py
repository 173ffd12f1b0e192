"""The power books every response keeps: each element's mean power, and the totals of the
paper's symbols built from them, whatever the model.

``p_cs`` is the hydraulic dampers' (a seat's included), ``p_ct`` the tires' damping, ``p_out``
the motors' mechanical power (Eq. 3.5), ``p_electric`` its ``k_e / k_f`` share, ``p_load`` what
of that reaches the loads ``R_L`` and ``p_coil`` what heats the coils ``R_m``
(:mod:`regensus.model.motor`); ``eta = p_out / (p_cs + p_ct + p_out)`` (Eq. 3.6).
"""

from __future__ import annotations

import numpy as np

from ..model.motor import electric_share, load_share

__all__ = ["PowerBooks"]


def scalar(x):
    """``x`` as an array, or its value where it has no axis (a 0-d result reads as a number)."""
    x = np.asarray(x)
    return x[()] if x.ndim == 0 else x


class PowerBooks:
    """Totals of ``self.power`` (dissipative element -> mean power [W]) on ``self.model``.

    The results mix it in and set both themselves; ``PowerBooks(model, power)`` keeps the books
    of a power dict on its own (a design's figures on a measured road, say)."""

    def __init__(self, model, power: dict):
        self.model, self.power = model, power

    def _total(self, kind):
        kinds = {e.name: e.kind for e in self.model.elements}
        parts = [p for name, p in self.power.items() if kinds.get(name) == kind]
        return scalar(sum(parts)) if parts else scalar(0.0 * next(iter(self.power.values())))

    @property
    def p_cs(self):
        """Mean power of the hydraulic dampers [W] (a seat's included)."""
        return self._total("damper")

    @property
    def p_ct(self):
        """Mean power of the tires' damping [W]."""
        return self._total("tire")

    @property
    def p_out(self):
        """Mean mechanical power the motors take [W], Eq. (3.5)."""
        return self._total("motor")

    @property
    def eta(self):
        """Energy efficiency ``p_out / (p_cs + p_ct + p_out)`` [1], Eq. (3.6); NaN where
        nothing dissipates."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return scalar(self.p_out / (self.p_cs + self.p_ct + self.p_out))

    def _motor_share(self, share):
        v = self.model.values
        parts = [self.power[m.name] * share(v, m.keys) for m in self.model.motors()]
        return scalar(sum(parts)) if parts else scalar(0.0 * self.p_cs)

    @property
    def p_electric(self):
        """Mean electrical power the motors generate, ``k_e / k_f`` of their mechanical power
        [W] (the motor's force is ``k_f i``, its EMF ``k_e v``)."""
        return self._motor_share(lambda v, k: electric_share(v[k["k_e"]], v[k["k_f"]]))

    @property
    def p_load(self):
        """Mean power delivered to the motors' loads ``R_L`` [W]: of the electrical power, the
        share ``R_L / (R_m + R_L)``."""
        return self._motor_share(lambda v, k: electric_share(v[k["k_e"]], v[k["k_f"]])
                                 * load_share(v[k["R_m"]], v[k["R_L"]]))

    @property
    def p_coil(self):
        """Mean Joule heat in the motors' coils ``R_m`` [W]."""
        return self._motor_share(lambda v, k: electric_share(v[k["k_e"]], v[k["k_f"]])
                                 * (1 - load_share(v[k["R_m"]], v[k["R_L"]])))

    @property
    def p_conversion(self):
        """``p_out - p_electric``: power lost in the electromechanical conversion [W]."""
        return scalar(self.p_out - self.p_electric)

    @property
    def eta_load(self):
        """Share of the dissipation reaching the loads, ``p_load / (p_cs + p_ct + p_out)``
        [1]."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return scalar(self.p_load / (self.p_cs + self.p_ct + self.p_out))
