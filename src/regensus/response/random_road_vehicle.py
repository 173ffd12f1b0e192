"""Any vehicle model on an ISO 8608 random road: the multi-input spectral solution.

The wheels' inputs have the cross-spectral matrix ``S_jk = G_z(f) gamma_jk e^{-j w (tau_j -
tau_k)}``: each wheel's delay behind the front ones and the left-right coherence ``gamma`` of the
isotropic road (:func:`regensus.roads.iso8608.track_coherence`). The transfer of the model comes
from the general solver (:func:`regensus.model.general.transfer`); every element's mean power,
the RMS accelerations, each tire's RMS load and lift-off probability follow by integration over
the road spectrum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.labelled import Labelled
from ..io.limits import GD0, SPEED, check_range
from ..model.general import static_wheel_load, transfer
from ..model.vehicles import VehicleModel
from ..roads.iso8608 import check_band, class_gd0, road_psd, track_coherence
from .iso2631 import wk_weighting

__all__ = ["random_road_general", "GeneralRandomResponse"]


@dataclass(repr=False)
class GeneralRandomResponse(Labelled):
    """Stationary response of a vehicle model to an ISO 8608 road; per element and in total."""

    model: VehicleModel
    power: dict  #: element -> mean power [W]
    p_in: float  #: mean power from the road [W]
    acceleration_rms: dict  #: DOF -> RMS acceleration [m/s^2 or rad/s^2]
    comfort_wk_rms: float  #: W_k-weighted RMS acceleration at the comfort DOF [m/s^2]
    tire_load_rms: dict  #: tire -> RMS dynamic load [N]
    tire_force_rms: dict  #: tire -> RMS dynamic force [N]
    lift_off_probability: dict  #: tire -> probability the force reaches the static load [1]
    stroke_rms: dict  #: suspension -> RMS stroke [m]
    speed: float
    gd0: float
    coherence: object
    band: tuple

    @property
    def p_motor(self):
        return sum(v for k, v in self.power.items() if k.startswith("motor"))

    @property
    def p_damper(self):
        return sum(v for k, v in self.power.items() if "damper" in k)

    @property
    def p_tire(self):
        return sum(v for k, v in self.power.items() if k.startswith("tire"))

    @property
    def eta(self):
        total = self.p_motor + self.p_damper + self.p_tire
        return self.p_motor / total if total > 0 else float("nan")

    ROWS = ()

    def to_xarray(self):
        """The response as an ``xarray.Dataset`` with ``element``, ``dof``, ``tire`` and
        ``suspension`` axes.

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``; speed, ``G_d(n0)``, band and
            coherence in the dataset's ``attrs``.
        """
        from ..io.labelled import dataset, stack, var

        coords, variables = {}, {}
        groups = {
            "power": ("element", self.power, "W", "mean power of the element"),
            "acceleration_rms": ("dof", self.acceleration_rms, "m/s^2 or rad/s^2",
                                 "RMS acceleration"),
            "tire_load_rms": ("tire", self.tire_load_rms, "N", "RMS tire dynamic load"),
            "tire_force_rms": ("tire", self.tire_force_rms, "N", "RMS dynamic tire force"),
            "lift_off_probability": ("tire", self.lift_off_probability, "1",
                                     "probability that the wheel leaves the road"),
            "stroke_rms": ("suspension", {k or "quarter": v for k, v in self.stroke_rms.items()},
                           "m", "RMS suspension stroke"),
        }
        for name, (axis, per, unit, long_name) in groups.items():
            labels, values = stack(per, ())
            coords.setdefault(axis, var((axis,), labels))
            variables[name] = var((axis,), values, unit, long_name)
        for name, unit, long_name in (
                ("p_motor", "W", "mean power of all motors"),
                ("p_damper", "W", "mean power of all hydraulic dampers"),
                ("p_tire", "W", "mean power of all tires' damping"),
                ("p_in", "W", "mean power from the road"),
                ("eta", "1", "energy efficiency: motors over all dissipation"),
                ("comfort_wk_rms", "m/s^2", "W_k-weighted RMS acceleration at the comfort DOF")):
            variables[name] = var((), getattr(self, name), unit, long_name)
        return dataset(variables, coords, {
            "title": f"regensus random-road response of the {self.model.name} model",
            "model": self.model.name, "speed_m_per_s": float(self.speed),
            "gd0_m3": float(self.gd0), "band_Hz": list(self.band),
            "coherence": str(self.coherence)})

    def headline(self) -> dict:
        return {"model": (self.model.name, ""), "speed": (float(self.speed), "m/s"),
                "p_motor": (float(self.p_motor), "W"), "eta": (float(self.eta), "1"),
                "comfort_wk_rms": (float(self.comfort_wk_rms), "m/s^2")}

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in ("power", "p_in", "acceleration_rms", "comfort_wk_rms",
                                           "tire_load_rms", "tire_force_rms",
                                           "lift_off_probability", "stroke_rms", "speed",
                                           "gd0")}
        d.update(model=self.model.name, band=list(self.band), p_motor=self.p_motor,
                 p_damper=self.p_damper, p_tire=self.p_tire, eta=self.eta,
                 coherence=self.coherence)
        d["units"] = {"power": "W", "p_in": "W", "acceleration_rms": "m/s^2 or rad/s^2",
                      "comfort_wk_rms": "m/s^2", "tire_load_rms": "N", "tire_force_rms": "N",
                      "lift_off_probability": "1", "stroke_rms": "m", "speed": "m/s",
                      "gd0": "m^3", "band": "Hz", "p_motor": "W", "p_damper": "W",
                      "p_tire": "W", "eta": "1"}
        return d


def random_road_general(model: VehicleModel, road_class: str | None = "C", speed=20.0,
                        band=(0.5, 15.0), lines: int = 10000, gd0=None, waviness=2.0,
                        coherence="isotropic", policy: str = "warn") -> GeneralRandomResponse:
    """Mean powers and RMS figures of any vehicle model on an ISO 8608 road, multi-input.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    road_class : str or None
        ISO 8608 class A-H (or ``gd0``).
    speed : float
        Vehicle speed [m/s].
    band : (low, high)
        Temporal band [Hz].
    lines : int
        Nodes of the spectral grid (refined around each mode, as for the quarter car).
    gd0 : float, optional
        ``G_d(n0)`` [m^3].
    waviness : float
        ISO 8608 exponent [1].
    coherence : "isotropic", float or "independent"
        Coherence of the left and right tracks (:func:`track_coherence`); the front and rear
        wheels of a track see the same road, delayed. ``"independent"`` makes every wheel's
        input independent of every other's, the front and rear too: not a road, but the case
        of Zuo and Zhang's result, which then holds for any vehicle (tested).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    GeneralRandomResponse

    Notes
    -----
    ``S_jk = G_z(f) gamma_jk e^{-j w (tau_j - tau_k)}``; the response of a linear functional
    ``y = t X - h U`` has spectral density ``(tT - h) S (tT - h)^H``. The mean power of an
    element is ``integral c w^2 S_delta df``; of the road, independently, from the tire forces.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    .. [2] K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface
       modelling", J. Sound Vib. 57 (1978) 89-100.
    .. [3] D. E. Newland, An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis, 3rd ed., Longman (1993), ch. 7.
    """
    from scipy.special import erfc

    from . import random_road as rr

    v = float(check_range(speed, "speed", "m/s", SPEED))
    g0 = class_gd0(road_class) if gd0 is None else float(check_range(gd0, "gd0", "m^3", GD0))
    fn, zeta = model.modes(rtol=1e-6)  # only where to refine the grid: 1e-6 is plenty
    f, wts = rr.spectral_grid(band, lines, fn, zeta)
    w = 2 * np.pi * f
    n_in = len(model.inputs)
    tau = model.input_delays(v) if n_in > 1 else np.zeros(1)
    lat = (np.stack(np.broadcast_arrays(*[np.asarray(x, float) for x in
                                          model.input_lateral(model.values)]))
           if model.input_lateral is not None else np.zeros(n_in))
    Gz = road_psd(f, v, g0, waviness)
    # cross-spectral matrix of the inputs (n_f, n_in, n_in)
    sep = np.abs(lat[:, None] - lat[None, :])
    track = 0.0 if coherence == "independent" else coherence
    coh = np.ones(f.shape + sep.shape)
    for s_ in np.unique(sep[sep > 0]):  # one coherence per distinct track spacing
        coh[:, sep == s_] = track_coherence(f, v, s_, waviness, track)[:, None]
    if isinstance(coherence, str) and coherence == "independent":
        coh = np.broadcast_to(np.eye(n_in), coh.shape)  # a check of theory, not a road
    e = np.exp(-1j * w[:, None] * tau)  # each wheel's delay, then every pair's from it
    phase = e[:, :, None] * np.conj(e[:, None, :])
    S = Gz[:, None, None] * coh * phase  # (n_f, n_in, n_in)
    T = transfer(model, f, policy)  # (n_f, n_dof, n_in)
    G, H = model.stacked()
    k, c = model.coefficients(f, policy)
    k, c = (np.broadcast_to(x, f.shape + (len(model.elements),)) for x in (k, c))  # (n_f, E)
    # the spring, damper and motor of a suspension share one relative coordinate: its
    # spectrum is computed once per distinct (G, H) row
    rows, which = np.unique(np.hstack([G, H]), axis=0, return_inverse=True)
    which = np.ravel(which)
    nd = G.shape[1]  # rows T as one 2-D product (a broadcast batched one is slower)
    Tt = np.ascontiguousarray(np.swapaxes(T, 0, 1)).reshape(nd, -1)
    Au = np.swapaxes((rows[:, :nd] @ Tt).reshape(rows.shape[0], f.size, n_in), 0, 1) \
        - rows[:, nd:]  # (n_f, rows, n_in)
    ASu = Au @ S
    S_delta = np.einsum("fri,fri->fr", ASu, np.conj(Au)).real[:, which]  # (n_f, E)
    AS = ASu[:, which]
    S_q = np.einsum("fdi,fdi->fd", T @ S, np.conj(T)).real  # each DOF's density (n_f, n_dof)

    def integral(x):
        return float(np.sum(wts * x))

    power, tire_load, tire_force, lift, stroke = {}, {}, {}, {}, {}
    p_in = 0.0
    for i, e in enumerate(model.elements):
        Sd = S_delta[:, i]
        power[e.name] = integral(c[:, i] * w ** 2 * Sd)
        if e.kind == "tire":
            kf, cf = k[:, i], c[:, i]
            tire_load[e.name] = float(np.sqrt(integral(kf ** 2 * Sd)))
            force = float(np.sqrt(integral((kf ** 2 + (w * cf) ** 2) * Sd)))
            tire_force[e.name] = force
            static = static_wheel_load(model, e)
            lift[e.name] = float(0.5 * erfc(static / (np.sqrt(2) * force)))
            # road power at this wheel: E[F_road u'] with F_road = -(k + j w c) delta
            j = int(np.argmax(H[i]))
            p_in += integral(np.real(-(kf + 1j * w * cf) * AS[:, i, j] * np.conj(1j * w)))
        if e.kind == "spring" and e.suspension != "seat":
            stroke[e.suspension] = float(np.sqrt(integral(Sd)))
    acc, comfort_wk = {}, 0.0
    wk = wk_weighting(f)
    for i, dof in enumerate(model.dofs):
        acc[dof] = float(np.sqrt(integral(w ** 4 * S_q[:, i])))
        if dof == model.comfort_dof:
            comfort_wk = float(np.sqrt(integral((wk * w ** 2) ** 2 * S_q[:, i])))
    return GeneralRandomResponse(model=model, power=power, p_in=p_in, acceleration_rms=acc,
                                 comfort_wk_rms=comfort_wk, tire_load_rms=tire_load,
                                 tire_force_rms=tire_force, lift_off_probability=lift,
                                 stroke_rms=stroke, speed=v, gd0=g0, coherence=coherence,
                                 band=tuple(check_band(band)))
