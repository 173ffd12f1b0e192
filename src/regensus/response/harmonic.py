"""Steady-state response of the 2-DOF hybrid suspension to a harmonic road, Eq. (3.2)-(3.6).

For a road ``z_g = Z sin(2 pi f t)`` the complex amplitudes of ``z_s`` and ``z_t`` follow by
Cramer's rule (Eq. 3.3-3.4); from them the mean powers dissipated in the damper (``P_cs``),
in the tire (``P_ct``) and taken by the motor (``P_out``), Eq. (3.5), and the energy efficiency
``eta = P_out / (P_cs + P_ct + P_out)``, Eq. (3.6).

The closed form itself is the model layer's (:mod:`regensus.model.closed_form`); here are the
result object and its sweeps.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.limits import AMPLITUDE, check_range

# the closed form's names, also reachable here as in earlier releases
from ..model.closed_form import (  # noqa: F401
    KERNEL_KEYS,
    SQRT2,
    closed_form,
    complex_amplitudes,
    evaluate,
)
from ..model.params import Params
from ..model.tire import check_frequency

__all__ = [
    "harmonic_response",
    "sweep",
    "HarmonicResponse",
    "ETA_UNDEFINED",
]


@dataclass(frozen=True, repr=False)
class HarmonicResponse(Labelled):
    """Steady-state response to ``z_g = Z sin(2 pi f t)``; every field broadcasts.

    Peaks are amplitudes of the harmonic; RMS values are peak / sqrt(2) (reading 3 of docs/model.md)
    and, like the split of the motor's power, are derived on access rather than stored.
    """

    frequency: Any  #: excitation frequency [Hz]
    amplitude: Any  #: road amplitude Z [m]
    c_t: Any  #: tire damping at this frequency [N·s/m]
    c_eq: Any  #: equivalent motor damping [N·s/m]
    eta: Any  #: energy efficiency P_out / (P_cs + P_ct + P_out) [1], Eq. (3.6)
    p_cs: Any  #: mean power dissipated in the hydraulic damper [W]
    p_ct: Any  #: mean power dissipated in the tire damping [W]
    p_out: Any  #: mean mechanical power taken by the motor [W], Eq. (3.5)
    p_in: Any  #: mean power the road delivers through the tire [W]
    body_acc_peak: Any  #: body acceleration amplitude [m/s^2]
    tire_load_peak: Any  #: tire dynamic load k_t (z_t - z_g) amplitude [N]
    tire_force_peak: Any  #: total dynamic tire force (spring + damping) amplitude [N]
    stroke_peak: Any  #: suspension stroke z_s - z_t amplitude [m]
    params: Params  #: the parameter set used

    #: the keys of :meth:`to_dict` (and of the CLI's JSON)
    KEYS = (
        "frequency", "amplitude", "eta", "p_cs", "p_ct", "p_out", "p_electric", "p_load",
        "p_coil", "p_conversion", "p_in", "c_t", "c_eq", "body_acc_peak", "body_acc_rms",
        "tire_load_peak", "tire_load_rms", "tire_force_peak", "tire_force_rms", "stroke_peak",
        "stroke_rms", "stroke_velocity_rms",
    )
    UNITS = dict(
        frequency="Hz", amplitude="m", eta="1", p_cs="W", p_ct="W", p_out="W",
        p_electric="W", p_load="W", p_coil="W", p_conversion="W", p_in="W", c_t="N·s/m",
        c_eq="N·s/m", body_acc_peak="m/s^2", body_acc_rms="m/s^2", tire_load_peak="N",
        tire_load_rms="N", tire_force_peak="N", tire_force_rms="N", stroke_peak="m",
        stroke_rms="m", stroke_velocity_rms="m/s",
    )

    #: what each key is, for the labelled outputs
    LONG_NAMES = dict(
        frequency="excitation frequency", amplitude="road amplitude Z",
        eta="energy efficiency P_out / (P_cs + P_ct + P_out)",
        p_cs="mean power of the hydraulic damper", p_ct="mean power of the tire damping",
        p_out="mean mechanical power of the motor", p_electric="mean electrical power",
        p_load="mean power to the load R_L", p_coil="mean Joule heat in the coil R_m",
        p_conversion="mean electromechanical conversion loss",
        p_in="mean power from the road", c_t="tire damping",
        c_eq="equivalent motor damping k_e k_f / (R_m + R_L)",
        body_acc_peak="body acceleration amplitude", body_acc_rms="RMS body acceleration",
        tire_load_peak="tire dynamic load amplitude", tire_load_rms="RMS tire dynamic load",
        tire_force_peak="dynamic tire force amplitude (spring and damping)",
        tire_force_rms="RMS dynamic tire force", stroke_peak="suspension stroke amplitude",
        stroke_rms="RMS suspension stroke",
        stroke_velocity_rms="RMS suspension relative velocity",
    )

    def to_xarray(self):
        """The response as an ``xarray.Dataset``: one variable per key of :attr:`KEYS`.

        The axes are named after the inputs that vary along them: ``frequency``, ``amplitude``
        and any parameter given as an array (a sweep over ``c_s`` gives a ``c_s`` axis).

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``; the parameter set and the
            lift-off threshold in the dataset's ``attrs``.
        """
        from ..io.labelled import broadcast_axes, dataset, var
        from ..model.params import FIELD_BY_NAME

        values = {k: np.asarray(getattr(self, k)) for k in self.KEYS}
        shape = np.broadcast_shapes(*(v.shape for v in values.values()))
        inputs = {"frequency": (self.frequency, "Hz", self.LONG_NAMES["frequency"]),
                  "amplitude": (self.amplitude, "m", self.LONG_NAMES["amplitude"])}
        for name, v in self.params.values().items():
            if np.ndim(v):
                inputs[name] = (v, FIELD_BY_NAME[name].unit, FIELD_BY_NAME[name].description)
        dims, coords = broadcast_axes(shape, inputs)
        variables = {k: var(dims, np.broadcast_to(values[k], shape), self.UNITS[k],
                            self.LONG_NAMES[k])
                     for k in self.KEYS if k not in ("frequency", "amplitude")}
        variables["lift_off"] = var(dims, np.broadcast_to(self.lift_off, shape), "1",
                                    "the dynamic tire force reaches the static wheel load")
        return dataset(variables, coords, {
            "title": "regensus harmonic response of the quarter car",
            "parameter_set": self.params.name,
            "parameters": {k: v for k, v in self.params.to_dict().items()},
            "static_wheel_load_N": _plain(self.static_wheel_load)})

    def headline(self) -> dict:
        return {"frequency": (np.asarray(self.frequency), "Hz"),
                "eta": (np.asarray(self.eta), "1"), "p_out": (np.asarray(self.p_out), "W"),
                "body_acc_rms": (np.asarray(self.body_acc_rms), "m/s^2"),
                "tire_load_rms": (np.asarray(self.tire_load_rms), "N")}

    def plot(self, ax=None):
        """``eta`` and the motor's power against frequency (see
        :func:`regensus.output.plots.harmonic_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import harmonic_figure

        return harmonic_figure(self, ax=ax)

    @property
    def omega(self):
        """Angular frequency [rad/s]."""
        return 2 * np.pi * np.asarray(self.frequency)

    # --- derived metrics ---------------------------------------------------------------
    @property
    def body_acc_rms(self):
        """Body acceleration RMS [m/s^2]."""
        return self.body_acc_peak / SQRT2

    @property
    def tire_load_rms(self):
        """Tire dynamic load RMS [N]."""
        return self.tire_load_peak / SQRT2

    @property
    def tire_force_rms(self):
        """Total dynamic tire force RMS [N]."""
        return self.tire_force_peak / SQRT2

    @property
    def stroke_rms(self):
        """Suspension stroke RMS [m]."""
        return self.stroke_peak / SQRT2

    @property
    def stroke_velocity_rms(self):
        """Relative velocity ``dz_s - dz_t`` RMS [m/s]."""
        return self.omega * self.stroke_peak / SQRT2

    @property
    def static_wheel_load(self):
        """Static load of the wheel on the road, ``(m_s + m_t) g`` [N]."""
        return self.params.static_wheel_load

    @property
    def lift_off(self):
        """True where the wheel leaves the road: the peak of the dynamic tire force (spring and
        damping, ``tire_force_peak``) reaches the static wheel load [bool]."""
        return _scalar(np.asarray(self.tire_force_peak >= self.static_wheel_load))

    @property
    def eta_defined(self):
        """False where ``eta`` is undefined: no element dissipates (``c_s = c_eq = c_t = 0``)."""
        return _scalar(np.isfinite(np.asarray(self.eta)))

    # --- where the motor's power goes ----------------------------------------------------
    @property
    def p_electric(self):
        """Mean electrical power generated, ``P_out k_e / k_f`` [W].

        The motor's force is ``k_f i`` and its EMF ``k_e v``, so of the mechanical power
        ``k_f i v`` it takes, ``k_e i v`` becomes electrical (all of it when ``k_e = k_f``).
        """
        return _scalar(self.p_out * self.params.electric_share)

    @property
    def p_load(self):
        """Mean power delivered to the external load ``R_L`` [W]."""
        return self.p_electric * self.params.load_share

    @property
    def p_coil(self):
        """Mean Joule heat in the coil resistance ``R_m`` [W]."""
        return self.p_electric * (1 - self.params.load_share)

    @property
    def p_conversion(self):
        """``P_out - p_electric``: power lost in the electromechanical conversion [W]."""
        return self.p_out - self.p_electric

    def complex_amplitudes(self):
        """Complex amplitudes ``(z_s, z_t)`` [m] relative to ``z_g = Z e^{j w t}``, Eq. (3.3)
        (:func:`regensus.model.closed_form.complex_amplitudes`)."""
        p = self.params
        return complex_amplitudes(p.m_s, p.m_t, p.k_s, p.k_t, p.c_s, self.c_eq, self.c_t,
                                  self.omega, self.amplitude)

    def to_dict(self) -> dict[str, Any]:
        """Named fields as floats (scalar case) or nested lists, the static wheel load and the
        lift-off flag; an undefined ``eta`` (NaN) is given with its reason."""
        out = {}
        for k in self.KEYS:
            v = getattr(self, k)
            out[k] = v.tolist() if isinstance(v, np.ndarray) else float(v)
        out["static_wheel_load"] = _plain(self.static_wheel_load)
        lift = self.lift_off
        out["lift_off"] = lift.tolist() if isinstance(lift, np.ndarray) else bool(lift)
        if not np.all(self.eta_defined):
            out["null_reasons"] = {"eta": ETA_UNDEFINED}
        return out


#: why eta has no value where nothing dissipates
ETA_UNDEFINED = ("eta undefined: no element dissipates power (c_s = 0, c_eq = 0 and c_t = 0), "
                 "so P_out / (P_cs + P_ct + P_out) is 0/0")


def _plain(x):
    return x.tolist() if isinstance(x, np.ndarray) else float(x)


def _scalar(x):
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x


def sweep(params: Params, frequency, *, amplitude=0.015, policy: str = "warn",
          **values) -> HarmonicResponse:
    """The response over the full grid of ``frequency`` and each of ``values``.

    Parameters
    ----------
    params : Params
        Base set (scalar).
    frequency : array_like
        Frequencies [Hz], the first axis of the grid.
    amplitude : float
        Road amplitude ``Z`` [m].
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside ``[f_min, f_max]``.
    **values : array_like
        Parameter name -> its values [its SI unit]; each is a further axis, in the order given.

    Returns
    -------
    HarmonicResponse
        On the open grid: ``to_xarray()`` names the axes ``frequency`` and the parameters.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6).

    Examples
    --------
    >>> import numpy as np, regensus
    >>> from regensus.response.harmonic import sweep
    >>> r = sweep(regensus.preset(), np.linspace(1, 10, 4), c_s=[500.0, 1000.0])
    >>> r.to_xarray()["eta"].dims
    ('frequency', 'c_s')
    """
    axes = [np.atleast_1d(np.asarray(frequency, float))]
    axes += [np.atleast_1d(np.asarray(v, float)) for v in values.values()]
    n = len(axes)
    grid = [a.reshape((-1,) + (1,) * (n - 1 - i)) for i, a in enumerate(axes)]
    p = params.replace(**dict(zip(values, grid[1:]))) if values else params
    return harmonic_response(p, grid[0], amplitude, policy=policy)


def harmonic_response(params: Params, frequency, amplitude=0.015,
                      policy: str = "warn", solver: str = "closed") -> HarmonicResponse:
    """Steady-state response of the hybrid suspension to a sine road.

    Parameters
    ----------
    params : Params
        Parameter set; any field may be an array (broadcast with ``frequency``).
    frequency : numeric
        Excitation frequency ``f`` [Hz], > 0.
    amplitude : numeric
        Road amplitude ``Z`` [m], > 0 (the paper uses 0.015).
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside ``[f_min, f_max]``.
    solver : {"closed", "general"}
        The closed form (the quarter car's fast path) or the general batched solver of the
        model layer (:func:`regensus.model.harmonic_general`), which it equals to 1e-10.

    Returns
    -------
    HarmonicResponse
        Energy flows, ``eta`` and the comfort/road-holding metrics, broadcast over all inputs.

    Notes
    -----
    Eq. (3.2)-(3.6) of the paper. ``P_in = P_cs + P_ct + P_out`` holds to rounding (tested).
    Of ``P_out`` the motor turns the share ``k_e / k_f`` into electrical power (all of it when
    ``k_e = k_f``, the SI identity of an ideal machine); of that, ``R_L / (R_m + R_L)`` reaches
    the load and the rest heats the coil.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.1)-(3.6) (see docs/model.md, readings 3 and 5).
    """
    f = check_frequency(frequency)
    Z = check_range(amplitude, "amplitude", "m", AMPLITUDE)
    p = params
    c_t = p.tire_damping(f, policy=policy)
    c_eq = p.c_eq
    if solver == "general":
        from ..model import harmonic_general, model

        g = harmonic_general(model("quarter", params=p), f, Z, policy=policy)
        k = {n: np.broadcast_to(v, np.broadcast_shapes(*(np.shape(x) for x in
                                                          g.quarter_metrics().values())))
             for n, v in g.quarter_metrics().items()}
    elif solver == "closed":
        k = evaluate((p.m_s, p.m_t, p.k_s, p.k_t, p.c_s, c_eq, c_t, 2 * np.pi * f, Z))
    else:
        raise RegensusInputError(f"solver {solver!r}: use 'closed' or 'general'")
    return HarmonicResponse(
        frequency=_scalar(f), amplitude=_scalar(Z), c_t=_scalar(np.asarray(c_t)),
        c_eq=_scalar(np.asarray(c_eq)), params=p, **{n: _scalar(k[n]) for n in KERNEL_KEYS},
    )
