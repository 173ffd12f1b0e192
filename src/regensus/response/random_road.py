"""Any model on an ISO 8608 random road, solved exactly in the frequency domain.

The paper (Sec. 3.1) sets random excitation aside because ``c_t`` depends on frequency. In the
frequency domain that is no obstacle (reading 7 of docs/model.md): each spectral line has its own
``c_t(f)``, and the mean response to a stationary random road is an integral over the road's
spectrum of the harmonic response. At speed ``v`` the temporal one-sided PSD of the road is
``G_z(f) = G_d(f / v) / v`` [m^2/Hz] (:mod:`regensus.roads.iso8608`).

- One road input (the quarter car, the quarter car with a seat): a band ``df`` carries
  ``Z^2 / 2 = G_z df``, so ``P = integral 2 G_z(f) P_1(f) df`` and ``RMS^2 = integral G_z(f)
  RMS_1(f)^2 2 df`` with ``P_1``, ``RMS_1`` the response to a unit sine. The quarter car's
  ``P_1`` is its closed form (:mod:`regensus.model.quarter`).
- Several inputs (half and full cars): the wheels' inputs have the cross-spectral matrix
  ``S_jk = G_z(f) gamma_jk e^{-j w (tau_j - tau_k)}``, each wheel's delay behind the front ones
  and the left-right coherence ``gamma`` of the isotropic road; a linear functional ``y = t X -
  h U`` has the density ``(tT - h) S (tT - h)^H`` with ``T`` the model's transfer
  (:func:`regensus.model.solve.transfer`), in :mod:`regensus.response.multi_input`.

The integral is a composite Gauss-Legendre rule on a geometric grid, refined around every
lightly damped mode (:mod:`regensus.response.spectral`). The default band is 0.5-15 Hz: where
the tire law was fitted (outside it ``c_t`` is extrapolated, diverging as ``f -> 0``) and the
band of the paper's study; a wider band is the user's choice, under the tire-law policy.
"""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError
from ..io.glossary import OUTPUTS
from ..io.labelled import Labelled
from ..io.limits import (
    GD0,
    MAX_LINES,
    MAX_VALUES,
    WAVINESS,
    check_budget,
    check_count,
    check_range,
    check_scalar,
)
from ..io.threads import one_blas_thread
from ..model import quarter
from ..model.catalogue import as_model
from ..model.solve import static_wheel_load
from ..model.vehicles import VehicleModel
from ..roads.iso8608 import (
    DEFAULT_BAND,
    N0,
    check_band,
    check_speed,
    class_gd0,
    need_speed,
)
from .books import PowerBooks, scalar
from .iso2631 import wk_weighting
from .multi_input import design_integrals, spectral_integrals
from .spectral import refinement_modes, spectral_grid

__all__ = ["random_road", "RandomRoadResponse", "zuo_zhang_power", "KEYS"]

#: the totals and worst-case figures of a random-road response, in the order they are reported
KEYS = ("p_cs", "p_ct", "p_out", "p_electric", "p_load", "p_coil", "p_in", "eta",
        "body_acc_rms", "body_acc_wk_rms", "tire_load_rms", "tire_load_ratio",
        "tire_force_rms", "lift_off_probability", "stroke_rms")


class RandomRoadResponse(PowerBooks, Labelled):
    """Stationary response of a model to an ISO 8608 road; every array broadcasts over the
    model's parameter grid, then the speeds and the roughnesses.

    The names are the glossary's (:mod:`regensus.io.glossary`): totals under the paper's
    symbols, ``power[element]`` per element, ``body_acc_*`` at the comfort coordinate, the
    ``tire_*`` figures and ``lift_off_probability`` of the worst tire and ``stroke_rms`` of the
    largest suspension stroke; :meth:`tire_load_rms_of` and the like give each one's own.
    """

    ROWS = "p_out"
    KEYS = KEYS

    def __init__(self, model, power, p_in, acceleration_rms, body_acc_wk_rms, tires, strokes,
                 speed, gd0, waviness, band, lines, coherence, method):
        self.model: VehicleModel = model
        self.power = power  #: dissipative element -> mean power [W]
        self._p_in = p_in
        self.acceleration_rms = acceleration_rms  #: coordinate -> RMS acceleration [SI]
        self._wk = body_acc_wk_rms
        self._tires = tires  #: quantity -> tire -> array
        self._strokes = strokes  #: suspension -> RMS stroke [m]
        self.speed = scalar(speed)  #: [m/s]
        self.gd0 = scalar(gd0)  #: [m^3]
        self.waviness = float(waviness)
        self.band = tuple(band)
        self.lines = int(lines)
        self.coherence = coherence
        self.method = method

    @property
    def p_in(self):
        """Mean power the road delivers [W] (from the tire forces, independently)."""
        return scalar(self._p_in)

    @property
    def body_acc_rms(self):
        """RMS acceleration at the comfort coordinate [m/s^2]."""
        return scalar(self.acceleration_rms[self.model.comfort_dof])

    @property
    def body_acc_wk_rms(self):
        """W_k-weighted RMS acceleration at the comfort coordinate [m/s^2] (ISO 2631-1)."""
        return scalar(self._wk)

    def _worst(self, quantity):
        return scalar(np.maximum.reduce([np.asarray(v) for v in
                                         self._tires[quantity].values()]))

    @property
    def tire_load_rms(self):
        """RMS dynamic load of the worst tire [N]."""
        return self._worst("tire_load_rms")

    @property
    def tire_force_rms(self):
        """RMS dynamic force of the worst tire, spring and damping [N]."""
        return self._worst("tire_force_rms")

    @property
    def tire_load_ratio(self):
        """The worst tire's RMS dynamic load over its static load [1]."""
        return self._worst("tire_load_ratio")

    @property
    def lift_off_probability(self):
        """Probability that the worst tire's dynamic force reaches its static load, the wheel
        leaving the road: ``erfc(W / (sqrt(2) F_rms)) / 2`` for the Gaussian force [1]."""
        return self._worst("lift_off_probability")

    @property
    def stroke_rms(self):
        """The largest RMS suspension stroke [m]."""
        return scalar(np.maximum.reduce([np.asarray(v) for v in self._strokes.values()]))

    def tire_load_rms_of(self, tire: str):
        """RMS dynamic load of one tire [N]."""
        return scalar(self._tires["tire_load_rms"][tire])

    def tire_force_rms_of(self, tire: str):
        """RMS dynamic force of one tire [N]."""
        return scalar(self._tires["tire_force_rms"][tire])

    def lift_off_probability_of(self, tire: str):
        """Lift-off probability of one tire's wheel [1]."""
        return scalar(self._tires["lift_off_probability"][tire])

    def stroke_rms_of(self, suspension: str = ""):
        """RMS stroke of one suspension [m] (``""``: the quarter car's)."""
        return scalar(self._strokes[suspension])

    # --- views -------------------------------------------------------------------------------
    def _shape(self):
        return np.shape(self.p_out)

    def to_xarray(self):
        """The response as an ``xarray.Dataset``: its axes named after the model's parameters
        that vary (a damper grid gives a ``c_s`` axis), ``speed`` and ``gd0``; per element,
        coordinate, tire and suspension an ``element``, ``dof``, ``tire`` or ``suspension``
        axis.

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``; waviness, band, spectral
            lines and coherence in the dataset's ``attrs``.
        """
        from ..io.labelled import broadcast_axes, dataset, output, spread, stack, var

        m = self.model
        shape = self._shape()
        lead = len(shape) - np.broadcast(self.speed, self.gd0).ndim
        inputs = {}
        fields = m.fields()
        for k, v in m.values.items():
            if np.ndim(v):
                a = np.asarray(v)
                inputs[k] = (a.reshape(a.shape + (1,) * (len(shape) - lead)), fields[k].unit,
                             fields[k].description)
        inputs["speed"] = (self.speed, "m/s", OUTPUTS["speed"][1])
        inputs["gd0"] = (self.gd0, "m^3", OUTPUTS["gd0"][1])
        dims, coords = broadcast_axes(shape, inputs)
        variables = {k: output(dims, spread(getattr(self, k), shape), k)
                     for k in KEYS}
        groups = {
            "power": ("element", self.power, "power"),
            "acceleration_rms": ("dof", self.acceleration_rms, "acceleration_rms"),
            "tire_load_rms_by_tire": ("tire", self._tires["tire_load_rms"], "tire_load"),
            "tire_force_rms_by_tire": ("tire", self._tires["tire_force_rms"], "tire_force"),
            "lift_off_probability_by_tire": ("tire", self._tires["lift_off_probability"],
                                             "lift_off_probability"),
            "stroke_rms_by_suspension": ("suspension", {k or "quarter": v for k, v in
                                                        self._strokes.items()}, "stroke"),
        }
        for name, (axis, per, glossary) in groups.items():
            labels, values = stack(per, shape)
            coords.setdefault(axis, var((axis,), labels))
            unit, long_name = OUTPUTS[glossary]
            rms = "" if "probability" in name or name.startswith(("power", "acc")) else "RMS "
            variables[name] = var(dims + (axis,), values, unit, rms + long_name)
        return dataset(variables, coords, {
            "title": f"regensus random-road response of the {m.name} model (ISO 8608)",
            "model": m.name, "preset": m.preset, "method": self.method,
            "waviness": self.waviness, "band_Hz": list(self.band), "lines": self.lines,
            "coherence": str(self.coherence)})

    def headline(self) -> dict:
        return {"model": (self.model.name, ""), "speed": (np.asarray(self.speed), "m/s"),
                "gd0": (np.asarray(self.gd0), "m^3"), "p_out": (np.asarray(self.p_out), "W"),
                "p_load": (np.asarray(self.p_load), "W"), "eta": (np.asarray(self.eta), "1"),
                "body_acc_wk_rms": (np.asarray(self.body_acc_wk_rms), "m/s^2")}

    def to_dict(self) -> dict:
        """The totals and worst-case figures of :data:`KEYS`, each element's power and each
        coordinate's, tire's and suspension's own figures, the road and the grid."""
        def plain(x):
            x = np.asarray(x)
            return x.item() if x.ndim == 0 else x.tolist()

        out = {"model": self.model.name, "preset": self.model.preset, "method": self.method}
        out.update({k: plain(getattr(self, k)) for k in KEYS})
        out["power"] = {k: plain(v) for k, v in self.power.items()}
        out["acceleration_rms"] = {k: plain(v) for k, v in self.acceleration_rms.items()}
        for q, per in self._tires.items():
            out[f"{q}_by_tire"] = {k: plain(v) for k, v in per.items()}
        out["stroke_rms_by_suspension"] = {k: plain(v) for k, v in self._strokes.items()}
        out.update(speed=plain(self.speed), gd0=plain(self.gd0), waviness=self.waviness,
                   band=list(self.band), lines=self.lines, coherence=self.coherence)
        if not np.all(np.isfinite(np.asarray(self.eta))):
            out["null_reasons"] = {"eta": "eta undefined: no element dissipates power"}
        out["units"] = {k: OUTPUTS[k][0] for k in KEYS + ("speed", "gd0", "waviness", "band",
                                                          "power", "acceleration_rms")}
        return out


def zuo_zhang_power(k_t, gd0, speed, n0=N0):
    """Total mean dissipated power without tire damping, ``pi^2 k_t G_d(n0) n0^2 v`` [W].

    Zuo & Zhang, J. Vib. Acoust. 135 (2013) 011002, for ``w = 2``: independent of ``c_s``,
    ``m_s``, ``k_s`` and ``m_t``.

    Parameters
    ----------
    k_t : numeric
        Tire stiffness [N/m].
    gd0 : numeric
        ``G_d(n0)`` [m^3].
    speed : numeric
        Vehicle speed [m/s].
    n0 : float
        Reference spatial frequency [cycles/m].

    Returns
    -------
    numeric
        Mean power the road delivers [W].

    References
    ----------
    .. [1] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    """
    return np.pi ** 2 * k_t * gd0 * n0 ** 2 * speed


#: speeds, or gd0 values, of one random-road call at the most
MAX_ROAD_POINTS = 1_000_000


@one_blas_thread
def random_road(model, road_class="C", *, speed=None, gd0=None, waviness=2.0,
                band=DEFAULT_BAND, lines: int = 10000, coherence="isotropic",
                solver: str = "auto", policy: str = "warn") -> RandomRoadResponse:
    """Mean powers, ``eta`` and RMS comfort and road-holding figures on an ISO 8608 road.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (a ``Params`` set is the quarter car); parameters given as arrays are a
        grid of designs, the result's leading axes.
    road_class : str or None
        ISO 8608 class A-H (None, or ignored, when ``gd0`` is given).
    speed : numeric
        Vehicle speed [m/s], required (the road is a spectrum over distance); an array
        broadcasts with ``gd0``.
    gd0 : numeric, optional
        ``G_d(n0)`` [m^3] instead of a class; an array broadcasts with ``speed``.
    waviness : float
        ISO 8608 exponent ``w`` [1].
    band : (low, high)
        Temporal frequency band of the integration [Hz].
    lines : int
        Nodes of the spectral grid (refined around each lightly damped mode).
    coherence : "isotropic", float or "independent"
        Coherence of the left and right tracks (:func:`~regensus.roads.iso8608.track_coherence`);
        the front and rear wheels of a track see the same road, delayed. ``"independent"``
        makes every wheel's input independent of every other's, the front and rear too: not a
        road, but the case of Zuo and Zhang's result, which then holds for any vehicle
        (tested).
    solver : {"auto", "general"}
        The model's fast path (the quarter car's closed form) or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    RandomRoadResponse
        Mean powers [W], ``eta`` [1], RMS and ``W_k``-weighted comfort acceleration [m/s^2],
        the worst tire's RMS load [N], its ratio to the static load and its lift-off
        probability, the largest RMS stroke [m]; over the design grid, the speeds and the
        roughnesses.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    .. [2] ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to
       whole-body vibration - Part 1, Annex A (``W_k``).
    .. [3] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    .. [4] K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface
       modelling", J. Sound Vib. 57 (1978) 89-100.

    Examples
    --------
    >>> import regensus
    >>> r = regensus.random_road("full", "C", speed=22.0, lines=2000)
    >>> r.p_load > 0
    True
    """
    m = as_model(model)
    quarter.check_solver(solver)
    wav = check_scalar(waviness, "waviness w", "1", WAVINESS)
    need_speed(speed, "random_road")
    for name, x in (("speeds", speed), ("gd0 values", gd0)):  # before any copy
        check_budget(np.size(x), MAX_ROAD_POINTS, f"{name} of a random road")
    if gd0 is None:
        if road_class is None:
            raise RegensusInputError("random road: give a road class (A-H) or gd0 [m^3]")
        g0 = np.asarray(class_gd0(road_class))
    else:
        g0 = check_range(gd0, "gd0", "m^3", GD0)
    v = check_speed(speed)
    try:
        road_shape = np.broadcast_shapes(np.shape(v), np.shape(g0))
    except ValueError:
        raise RegensusInputError(f"speed {np.shape(v)} and gd0 {np.shape(g0)} do not "
                                 "broadcast together") from None
    band = check_band(band)
    lines = check_count(lines, "lines", 10, MAX_LINES)
    _check_coherence(coherence)
    grid = _design_shape(m)
    designs = float(np.prod(grid)) if grid else 1.0
    check_budget(designs * float(np.prod(road_shape)), MAX_VALUES,
                 "designs x roads (speeds and gd0 values) of a random road")
    if quarter.fast(m, solver):
        check_budget(designs * lines, 2e8, "spectral lines x designs of a random road",
                     "fewer lines or designs")
        return _closed_form(m, v, g0, wav, band, lines, coherence, policy)
    speeds = float(np.prod(np.shape(v))) if np.ndim(v) else 1.0
    check_budget(designs * speeds * lines * len(m.dofs) ** 2, 5e8,
                 "spectral lines x designs x speeds of a random road, weighted by the model's "
                 "size", "fewer lines, designs or speeds")
    return _general(m, v, g0, wav, band, lines, coherence, policy, grid, road_shape)


def _check_coherence(coherence):
    if isinstance(coherence, str):
        if not isinstance(coherence, str) or coherence not in ("isotropic", "independent"):
            raise RegensusInputError(f"coherence {coherence!r:.40}: use 'isotropic', "
                                     "'independent' or a number in [0, 1]")
    else:
        c = check_scalar(coherence, "coherence", "1", (0.0, 1.0))
        if np.ndim(coherence):
            raise RegensusInputError("coherence: one number in [0, 1]")
        del c


def _per_design(x, road_dims: int):
    """A design grid's array (a static load) with the road's axes appended, to divide the
    figures of shape grid + road."""
    x = np.asarray(x, float)
    return x.reshape(x.shape + (1,) * road_dims) if x.ndim else x


def _design_shape(m):
    try:
        return np.broadcast_shapes(*(np.shape(v) for v in m.values.values()))
    except ValueError:
        raise RegensusInputError("the model's parameter arrays do not broadcast together"
                                 ) from None


def _closed_form(m, v, g0, wav, band, lines, coherence, policy) -> RandomRoadResponse:
    """The quarter car's closed form per spectral line, broadcast over the design grid (one
    spectral grid refined around every design's modes)."""
    from scipy.special import erfc

    fn, zeta = refinement_modes(m, band, lines)
    f, wts = spectral_grid(band, lines, fn, zeta)
    grid = _design_shape(m)
    designs = int(np.prod(grid)) if grid else 1
    if designs * f.size <= SPECTRAL_CHUNK:
        integ = _unit_integrals(m.values, f, wts, wav, policy)
    else:  # many designs, each refining the grid at its own modes: a few at a time
        integ = _chunked_integrals(m, grid, designs, fn, zeta, band, lines, wav, policy)
    # G_z(f) = G_d0 n0^w v^(w-1) f^-w: separable into a road factor and a spectral shape
    factor = g0 * N0 ** wav * v ** (wav - 1)

    def scaled(key, power=1.0):
        return (2 * np.multiply.outer(integ[key], factor)) ** power

    tire = m.tires()[0]
    static = _per_design(static_wheel_load(m, tire), np.ndim(factor))
    force = scaled("tire_force_sq", 0.5)
    load = scaled("tire_load_sq", 0.5)
    tires = {"tire_load_rms": {tire.name: load}, "tire_force_rms": {tire.name: force},
             "tire_load_ratio": {tire.name: load / static},
             "lift_off_probability": {tire.name: 0.5 * erfc(static / (np.sqrt(2.0) * force))}}
    return RandomRoadResponse(
        m, {"damper": scaled("p_cs"), "motor": scaled("p_out"), "tire": scaled("p_ct")},
        scaled("p_in"), {m.comfort_dof: scaled("body_acc_sq", 0.5)},
        scaled("body_acc_wk_sq", 0.5), tires, {"": scaled("stroke_sq", 0.5)}, v, g0, wav,
        band, lines, coherence, "closed form")


#: designs x spectral nodes evaluated at once by the closed form (memory: ~70 bytes each)
SPECTRAL_CHUNK = 2_000_000


def _unit_integrals(values, f, wts, wav, policy) -> dict:
    """The closed form's spectral integrals at unit ``G_d(n0)`` and speed, on one grid."""
    spec = quarter.unit_spectra(values, f, policy)
    spec["body_acc_wk_sq"] = (spec.pop("body_acc_amp") * wk_weighting(f)) ** 2 / 2
    shape = f ** (-wav) * wts
    return {k: np.sum(s * shape, axis=-1) for k, s in spec.items()}


def _chunked_integrals(m, grid, designs, fn, zeta, band, lines, wav, policy) -> dict:
    """:func:`_unit_integrals` over a large design grid, a block of designs at a time, each
    block on the base grid refined at its own designs' modes (so that no block's grid grows
    with the whole grid's spread of modes)."""
    flat = {k: (np.broadcast_to(x, grid).ravel() if np.ndim(x) else x)
            for k, x in m.values.items()}
    refined = np.size(fn) > 0  # no modes: every design on the base grid (refinement_modes)
    if refined:
        fn = np.broadcast_to(fn, grid + fn.shape[-1:]).reshape(designs, -1)
        zeta = np.broadcast_to(zeta, grid + zeta.shape[-1:]).reshape(designs, -1)

    def at(a, b):
        return (fn[a:b], zeta[a:b]) if refined else ((), ())

    base = spectral_grid(band, lines)[0].size
    block = max(1, SPECTRAL_CHUNK // (4 * base))
    parts, start = [], 0
    while start < designs:
        stop = min(designs, start + block)
        f, wts = spectral_grid(band, lines, *at(start, stop))
        while stop - start > 1 and (stop - start) * f.size > SPECTRAL_CHUNK:
            stop = start + max(1, (stop - start) // 2)
            f, wts = spectral_grid(band, lines, *at(start, stop))
        values = {k: (x[start:stop] if np.ndim(x) else x) for k, x in flat.items()}
        parts.append(_unit_integrals(values, f, wts, wav, policy))
        start = stop
    return {k: np.concatenate([np.broadcast_to(p[k], (np.size(p[k]),)) for p in parts]
                              ).reshape(grid) for k in parts[0]}


def _general(m, v, g0, wav, band, lines, coherence, policy, grid, road_shape):
    """Every design of the grid and every speed through the multi-input spectral solution;
    every output scales with ``G_d(n0)`` (powers as it, RMS values as its root)."""
    from scipy.special import erfc

    speeds = np.atleast_1d(np.asarray(v, float)).ravel()
    if not grid:
        rows = [spectral_integrals(m, float(s), wav, band, lines, coherence, policy)
                for s in speeds]
        integ = {key: np.array([r[key] for r in rows], float) for key in rows[0]}
    else:
        integ = design_integrals(m, grid, speeds, wav, band, lines, coherence, policy)
    r = len(road_shape)
    lead = (1,) * len(grid)
    g = np.reshape(np.asarray(g0, float), lead + (1,) * (r - np.ndim(g0)) + np.shape(g0))

    def scaled(key, power=1.0):  # grid + broadcast(speed, gd0)
        x = integ[key].reshape(tuple(grid) + (1,) * (r - np.ndim(v)) + np.shape(v))
        return (x * g) ** power

    power = {e.name: scaled(f"power:{e.name}") for e in m.elements if e.kind != "spring"}
    acc = {d: scaled(f"acc:{d}", 0.5) for d in m.dofs}
    tires = {"tire_load_rms": {}, "tire_force_rms": {}, "tire_load_ratio": {},
             "lift_off_probability": {}}
    for t in m.tires():
        static = _per_design(static_wheel_load(m, t), r)
        load, force = scaled(f"load:{t.name}", 0.5), scaled(f"force:{t.name}", 0.5)
        tires["tire_load_rms"][t.name] = load
        tires["tire_force_rms"][t.name] = force
        tires["tire_load_ratio"][t.name] = load / static
        tires["lift_off_probability"][t.name] = 0.5 * erfc(static / (np.sqrt(2) * force))
    strokes = {e.suspension: scaled(f"stroke:{e.suspension}", 0.5) for e in m.elements
               if e.kind == "spring" and e.suspension != "seat"}
    return RandomRoadResponse(m, power, scaled("p_in"), acc, scaled("wk", 0.5), tires, strokes,
                              v, g0, wav, band, lines, coherence, "general")
