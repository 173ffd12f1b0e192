"""A vehicle driven along a road profile: at a constant speed or along a speed trace.

Each wheel sees the profile at its own position (the front-rear delay of the half and full
cars) and on its own track (the left and right tracks of the full car). The vehicle model's
state space is discretised exactly for road heights linear within each step
(:func:`regensus.response.timedomain.hold.hold`, with energy books exact for the held road), and
the trip's figures follow: energy per element and harvested, mean and peak motor
power, RMS and ``W_k``-weighted comfort acceleration, VDV and crest factor (ISO 2631-1),
tire-load extremes and the time the wheels are off the road, stroke extremes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..io.errors import RegensusInputError, short
from ..io.labelled import Labelled
from ..io.threads import one_blas_thread
from ..model.fields import unit_table
from .trip_road import as_trace, timeline, wheel_roads

__all__ = ["Trip", "drive", "SAMPLES_PER_SPACING", "CT_RULES"]

#: time samples per profile sample at the highest speed: at a constant speed the front
#: wheels' road is then linear between the samples, as the profile is, and the first-order
#: hold exact (a wheel behind meets the knots between samples: its road is the profile's
#: linear interpolation sampled again, within the profile's own resolution)
SAMPLES_PER_SPACING = 1
#: the longest time step [s]: the W_k weighting reaches 100 Hz
MAX_STEP = 1.0 / 400


@dataclass(repr=False)
class Trip(Labelled):
    """A vehicle's drive along a road profile: histories and the trip's figures."""

    model: object  #: the VehicleModel
    t: np.ndarray  #: [s]
    position: np.ndarray  #: distance of the front wheels along the road [m]
    speed: np.ndarray  #: [m/s]
    road: np.ndarray  #: road height under each wheel (n_t, n_inputs) [m]
    power: dict  #: element -> instantaneous power (n_t,) [W]
    body_acc: np.ndarray  #: acceleration at the comfort DOF (equations of motion) [m/s^2]
    body_acc_wk: np.ndarray  #: its W_k-weighted value [m/s^2]
    tire_load: dict  #: tire -> spring load k_t (z_t - z_g) (n_t,) [N]
    tire_force: dict  #: tire -> dynamic force, spring and damping (n_t,) [N]
    stroke: dict  #: suspension -> stroke (n_t,) [m]
    energy: dict  #: element -> energy [J]; e_in, stored_change, residual (exact books)
    harvested: dict  #: motor -> energy to its load R_L [J]
    static_load: dict  #: tire -> static wheel load [N]
    c_t: float  #: the tires' damping, held [N·s/m]
    c_t_frequency: float  #: the frequency of the law it was held at [Hz]
    source: str = ""
    notes: tuple = field(default_factory=tuple)
    profile: object = None  #: the RoadProfile driven, events included
    control: dict | None = None  #: under control: the law, converter and exact figures
    #: under control: each motor's power to the storage (n_t, n_motor) [W]
    storage_power: np.ndarray | None = None
    #: with a unilateral tire or nonlinear elements: the events, each tire's time in the air,
    #: the stops and the linear model's figures (:mod:`regensus.response.nonlinear`)
    nonlinear: dict | None = None

    ROWS = ("time",)

    @property
    def duration(self) -> float:
        """[s]"""
        return float(self.t[-1] - self.t[0])

    def motor_power(self) -> np.ndarray:
        """Instantaneous mechanical power of all motors [W]."""
        parts = [self.power[m.name] for m in self.model.motors()]
        return np.sum(parts, axis=0) if parts else np.zeros_like(self.t)

    def harvested_power(self) -> np.ndarray:
        """Instantaneous power to all motors' loads [W] (under control: to the storage, each
        control step's mean)."""
        if self.storage_power is not None:
            return self.storage_power.sum(axis=1)
        out = np.zeros_like(self.t)
        for name, share in self.model.load_shares().items():
            out += self.power[name] * float(share)
        return out

    def summary(self) -> dict:
        """The trip's figures, JSON-ready, with units.

        Returns
        -------
        dict
        """
        from .iso2631 import CREST_FACTOR_VDV, crest_factor, vdv

        fs = 1.0 / float(self.t[1] - self.t[0])
        pm = self.motor_power()
        e_motor = sum(self.energy[m.name] for m in self.model.motors())
        e_load = float(sum(self.harvested.values()))
        cf = crest_factor(self.body_acc_wk)
        dt = float(self.t[1] - self.t[0])
        tires = {}
        for name, force in self.tire_force.items():
            static = self.static_load[name]
            off = force >= static
            tires[name] = {"load_min": float(self.tire_load[name].min()),
                           "load_max": float(self.tire_load[name].max()),
                           "force_max": float(force.max()), "static_load": static,
                           "lift_off_time": float(np.sum(off) * dt),
                           "lift_off": bool(off.any())}
        balance = self.energy["balance_residual"] / max(abs(self.energy["e_in"]), 1e-300)
        extra = {} if self.control is None else {"control": dict(self.control)}
        if self.nonlinear is not None:  # the switches' log is in the Trip, not the summary
            extra["nonlinear"] = {k: v for k, v in self.nonlinear.items() if k != "switches"}
        return {**extra,
            "model": self.model.name, "source": self.source, "notes": list(self.notes),
            "duration": self.duration, "distance": float(self.position[-1] - self.position[0]),
            "mean_speed": float(np.mean(self.speed)),
            "energy": {k: float(v) for k, v in self.energy.items()},
            "energy_motor": float(e_motor), "energy_motor_wh": float(e_motor) / 3600,
            "harvested": {k: float(v) for k, v in self.harvested.items()},
            "energy_load": e_load, "energy_load_wh": e_load / 3600,
            "mean_motor_power": float(e_motor) / self.duration,
            "peak_motor_power": float(pm.max()),
            "mean_load_power": e_load / self.duration,
            "comfort_dof": self.model.comfort_dof,
            "body_acc_rms": float(np.sqrt(np.mean(self.body_acc ** 2))),
            "body_acc_wk_rms": float(np.sqrt(np.mean(self.body_acc_wk ** 2))),
            "vdv": vdv(self.body_acc_wk, fs), "crest_factor": cf,
            "vdv_recommended": bool(np.isfinite(cf) and cf > CREST_FACTOR_VDV),
            "tires": tires,
            "strokes": {k: {"min": float(v.min()), "max": float(v.max())}
                        for k, v in self.stroke.items()},
            "c_t": self.c_t, "c_t_frequency": self.c_t_frequency,
            "energy_balance": float(balance),
            "units": unit_table("energy_motor", "energy_load", "peak_motor_power", "body_acc_rms",
                           "body_acc_wk_rms", "vdv", "crest_factor", "lift_off_time", "c_t",
                           "energy_balance", duration="s", distance="m", mean_speed="m/s",
                           energy="J", energy_motor_wh="Wh", harvested="J",
                           energy_load_wh="Wh", mean_motor_power="W", mean_load_power="W",
                           load_min="N", load_max="N", force_max="N", static_load="N",
                           strokes="m", c_t_frequency="Hz"),
        }

    def to_dict(self) -> dict:
        """The trip's figures (:meth:`summary`)."""
        return self.summary()

    def means(self) -> dict:
        """The trip in a random road's figures (the glossary's names): the mean powers over it
        [W] (the totals of the paper's symbols), ``eta``, the RMS and W_k-weighted comfort
        acceleration [m/s^2], the worst tire's RMS load and force [N] and their ratio to its
        static load, the share of the time a wheel is off the road (as
        ``lift_off_probability``), the largest RMS stroke [m] and the VDV [m/s^1.75].

        Returns
        -------
        dict
        """
        from ..model.motor import electric_share, load_share

        T = self.duration
        e = self.energy
        v = self.model.values

        def rms(y):
            return float(np.sqrt(np.mean(np.asarray(y) ** 2)))

        motors = self.model.motors()
        el = [e[m.name] * float(electric_share(v[m.keys["k_e"]], v[m.keys["k_f"]]))
              for m in motors]
        ld = [x * float(load_share(v[m.keys["R_m"]], v[m.keys["R_L"]]))
              for x, m in zip(el, motors)]
        s = self.summary()
        total = (e["e_cs"] + e["e_ct"] + e["e_out"] + e.get("e_stop", 0.0)
                 + e.get("e_contact", 0.0))
        return {"p_cs": e["e_cs"] / T, "p_ct": e["e_ct"] / T, "p_out": e["e_out"] / T,
                "p_electric": sum(el) / T, "p_load": sum(ld) / T,
                "p_coil": (sum(el) - sum(ld)) / T, "p_in": e["e_in"] / T,
                "eta": e["e_out"] / total if total > 0 else float("nan"),
                "body_acc_rms": s["body_acc_rms"], "body_acc_wk_rms": s["body_acc_wk_rms"],
                "tire_load_rms": max(rms(x) for x in self.tire_load.values()),
                "tire_load_ratio": max(rms(x) / self.static_load[k]
                                       for k, x in self.tire_load.items()),
                "tire_force_rms": max(rms(x) for x in self.tire_force.values()),
                "lift_off_probability": max(t["lift_off_time"] for t in s["tires"].values()) / T,
                "stroke_rms": max(rms(x) for x in self.stroke.values()), "vdv": s["vdv"]}

    def to_xarray(self):
        """The trip's histories as an ``xarray.Dataset`` along ``time``.

        Returns
        -------
        xarray.Dataset
            The figures of :meth:`summary` in the dataset's ``attrs``.
        """
        from ..io.labelled import dataset, output, stack, var

        m = self.model
        d = ("time",)
        elems, power = stack(self.power, self.t.shape)
        tires, load = stack(self.tire_load, self.t.shape)
        _, force = stack(self.tire_force, self.t.shape)
        susp, stroke = stack(self.stroke, self.t.shape)
        s = self.summary()
        return dataset({
            "position": var(d, self.position, "m", "distance of the front wheels"),
            "speed": output(d, self.speed, "speed"),
            "road": var(d + ("wheel",), self.road, "m", "road height under the wheel"),
            "power": output(d + ("element",), power, "power", "instantaneous power of the "
                            "element"),
            "motor_power": var(d, self.motor_power(), "W", "power of all motors"),
            "harvested_power": var(d, self.harvested_power(), "W", "power to the loads"),
            "body_acc": var(d, self.body_acc, "m/s^2",
                                        f"acceleration at {m.comfort_dof}"),
            "body_acc_wk": var(d, self.body_acc_wk, "m/s^2",
                                    "W_k-weighted acceleration (ISO 2631-1)"),
            "tire_load": output(d + ("tire",), load, "tire_load"),
            "tire_force": output(d + ("tire",), force, "tire_force"),
            "stroke": output(d + ("suspension",), stroke, "stroke"),
        }, {"time": var(d, self.t, "s", "time"), "wheel": var(("wheel",), list(m.inputs)),
            "element": var(("element",), elems), "tire": var(("tire",), tires),
            "suspension": var(("suspension",), susp)},
            {"title": f"regensus trip of the {m.name} model", "model": m.name,
             "source": self.source, "summary": {k: v for k, v in s.items() if k != "units"}})

    def headline(self) -> dict:
        s = self.summary()
        return {"model": (self.model.name, ""), "distance": (s["distance"], "m"),
                "duration": (s["duration"], "s"), "energy_load": (s["energy_load"], "J"),
                "energy_motor": (s["energy_motor"], "J"), "vdv": (s["vdv"], "m/s^1.75")}

    def plot(self, ax=None):
        """Road, power over time and cumulative energy (see
        :func:`regensus.output.plots.trip_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import trip_figure

        return trip_figure(self, ax=ax)


#: the rules of :func:`drive`'s ``ct_at``
CT_RULES = ("wheel-hop", "dominant")


def _check_events(events) -> list:
    """The events as Bumps: each a Bump or its spec ``SHAPE:H:L[:P]@X``."""
    from ..roads.events import Bump, parse_event

    if events is None or isinstance(events, (str, Bump)):
        events = () if events is None else (events,)
    if not isinstance(events, (list, tuple)):
        raise RegensusInputError(f"events = {short(events)}: a list of Bumps or of specs "
                                 "SHAPE:H:L[:P]@X, e.g. ['round:0.08:0.5@120']")
    return [e if isinstance(e, Bump) else parse_event(e) for e in events]


def _ct_frequency(model, rule, t, z_front, policy):
    """The frequency [Hz] at which the tire law is held for a trip."""
    from ..io.limits import FREQUENCY, check_scalar
    from ..roads.signals import SampledRoad

    if not isinstance(rule, str):
        return check_scalar(rule, "c_t frequency", "Hz", FREQUENCY)
    if rule == "wheel-hop":
        f, _ = model.modes(policy="clamp")
        return float(np.max(f))
    if rule == "dominant":
        return SampledRoad(t, z_front, "road").dominant_frequency() or 1.0
    raise RegensusInputError(f"c_t at {rule!r:.40}: use {', '.join(CT_RULES)} or a frequency "
                             "[Hz]")


@one_blas_thread
def drive(model, profile, *, speed=None, speed_trace=None, events=(), ct_at="wheel-hop",
          tire_contact: str = "linear", control=None, control_rate: float = 1000.0,
          converter=None, controller=None, unstable: str = "refuse",
          policy: str = "warn") -> Trip:
    """Drive a vehicle model along a road profile.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters).
    profile : RoadProfile or path
        The road (or its OpenCRG or CSV file, :func:`regensus.roads.profiles.read_road`); each
        wheel is on the track nearest its lateral position.
    speed : float, optional
        Constant speed [m/s].
    speed_trace : str, path-like or (time, speed), optional
        Times [s] and speeds [m/s], or their file
        (:func:`regensus.response.trip_road.load_speed_trace`), instead of ``speed``; the trip
        ends when the trace ends or the front wheels reach the end of the road.
    events : sequence of Bump
        Bumps and potholes placed on the road (:mod:`regensus.roads.events`).
    ct_at : "wheel-hop", "dominant" or float
        Where the tires' damping law ``c_t = alpha f^beta`` is held: at the model's wheel-hop
        frequency (its highest mode, where the tires' relative motion and dissipation
        concentrate on a rough road; the default), at the dominant frequency of the road
        under the front wheels (a sine profile's own frequency), or at a frequency [Hz].
    tire_contact : {"linear", "unilateral"}
        ``unilateral``: the road only pushes and a wheel may leave it. With it, or with the
        model's nonlinear elements (stops, a damper's curve), the trip is run as switched
        exact regimes with located events (:mod:`regensus.response.nonlinear`); its figures
        (each tire's time in the air and lift-offs, the stops, the books, the difference from
        the linear model) are in ``Trip.nonlinear``.
    control : str or Law, optional
        A control law of the motors' currents (``LAW[:GAIN=VALUE,...]``,
        :mod:`regensus.response.control`): the trip is then sampled at ``control_rate``, the
        currents held between samples and the road linear between them, exact between samples.
    control_rate : float
        Samples per second of the controller [Hz].
    converter : Converter, optional
        The converter's limits under control (default semi-active, lossless, unlimited).
    controller : (control.StateSpace or TransferFunction, measurement names), optional
        A controller of your own, added to the law's currents.
    unstable : {"refuse", "run"}
        Under control: an unstable linear closed loop is refused unless ``run``.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Trip

    Notes
    -----
    The time step is the profile spacing over ``SAMPLES_PER_SPACING`` times the highest
    speed (at most ``MAX_STEP``): the road under the wheels is the profile's linear
    interpolation, so the first-order hold follows it (exactly, at a constant speed, for the
    front wheels), whatever the profile's roughness. Before the start the road is flat at its
    first height; a wheel behind the front meets it later.

    References
    ----------
    .. [1] ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to
       whole-body vibration - Part 1 (``W_k``, VDV, crest factor).
    .. [2] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    """
    from ..io.limits import SPEED, check_scalar
    from ..model.catalogue import as_model
    from ..model.loaded import loaded_mechanics
    from ..roads.events import place_events
    from ..roads.profiles import as_profile
    from .control.run import check_run_options
    from .nonlinear import is_nonlinear
    from .timedomain.hold import hold

    model = as_model(model)
    rate, converter = check_run_options(control_rate, unstable, converter)
    nonlinear = is_nonlinear(model, tire_contact)
    if nonlinear and controller is not None:
        raise RegensusInputError("a controller of your own with a unilateral tire or nonlinear "
                                 "elements: not yet (a control law is taken)")
    profile = as_profile(profile)
    if (speed is None) == (speed_trace is None):
        raise RegensusInputError("drive: give a constant speed or a speed trace, one of them")
    notes = list(profile.notes)
    events = _check_events(events)
    if events:
        from ..io.limits import check_count
        from ..roads.events import event_spacing
        from ..roads.profiles import MAX_PROFILE_SAMPLES, RoadProfile

        h, error = event_spacing(events, profile.spacing,
                                          MAX_PROFILE_SAMPLES / profile.distance.size)
        if h < profile.spacing:
            check_count(int(profile.length / h) + 1, "profile samples at the events' "
                        f"resolution ({h:g} m)", 3, MAX_PROFILE_SAMPLES)
            grid = np.arange(0.0, profile.length + 0.5 * h, h)
            z = np.stack([np.interp(grid, profile.distance, profile.z[:, j])
                          for j in range(profile.z.shape[1])], axis=1)
            profile = RoadProfile(grid, z, profile.tracks, profile.lateral, profile.source,
                                  profile.notes + (f"resampled to {h:.4g} m for the events",))
        profile = place_events(profile, events)
        notes = list(profile.notes) + [
            f"events on a {h:.3g} m grid, each from a node: their slope energy within "
            f"{error:.1e} of the exact shapes'"]
    if speed is not None:
        v = check_scalar(speed, "speed", "m/s", SPEED)
        if v <= 0:
            raise RegensusInputError("speed 0 m/s: the vehicle must move")
        trace_t, trace_v = np.array([0.0, profile.length / v]), np.array([v, v])
    else:
        trace_t, trace_v = as_trace(speed_trace)
    v_max = float(np.max(trace_v))
    dt = min(profile.spacing / (SAMPLES_PER_SPACING * v_max), MAX_STEP)
    if control is not None:  # the controller's grid: the road sampled at the control rate
        from .control.laws import parse_law
        from .control.run import check_rate

        the_law = parse_law(control)
        check_rate(model, rate)
        if 1.0 / rate > 2 * dt:
            notes.append(f"the road is sampled at the control rate, every "
                         f"{v_max / rate:.3g} m at {v_max:g} m/s: waves shorter than "
                         f"{2 * v_max / rate:.3g} m of the {profile.spacing:g} m profile are "
                         "not resolved")
        dt = 1.0 / rate
    why = (f"the control rate {1.0 / dt:g} Hz); lower the rate or drive a shorter part"
           if control is not None else None)  # None: the road's spacing at the top speed
    t, v_t, x = timeline(profile, trace_t, trace_v, dt, why)
    u = wheel_roads(model, profile, x)
    c_t_frequency = _ct_frequency(model, ct_at, t, u[:, 0], policy)
    if nonlinear:
        law = None
        if control is not None:
            from .nonlinear.run import control_of

            c_t = float(model.coefficient(model.tires()[0], c_t_frequency, policy)[1])
            law = control_of(model, the_law, rate, converter, c_t_frequency, c_t, unstable,
                             policy)
        return _switched_trip(model, t, x, v_t, u, c_t_frequency, tire_contact, policy,
                              profile, notes, law)
    if control is not None:
        return _controlled_trip(model, t, x, v_t, u, c_t_frequency, the_law, rate, converter,
                                controller, unstable, policy, profile, notes)
    sim = hold(model, t, u, ct_frequency=c_t_frequency, policy=policy)
    # the histories from the hold's samples directly: a Simulation's cached properties give
    # the same numbers to rounding, but made glibc trim the heap and fault it in again on
    # every call (the quarter car's 1 km drive 39 ms instead of 30 ms, measured)
    G, H = model.stacked()
    k, c = model.coefficients(c_t_frequency, policy)
    k = np.broadcast_to(k, (len(model.elements),))
    c = np.broadcast_to(c, (len(model.elements),))
    u_dot = sim.u_dot
    delta = sim.q @ G.T - u @ H.T
    rate = sim.q_dot @ G.T - u_dot @ H.T
    power, tire_load, tire_force, stroke = {}, {}, {}, {}
    for i, e in enumerate(model.elements):
        if e.kind != "spring":
            power[e.name] = c[i] * rate[:, i] ** 2
        if e.kind == "tire":
            tire_load[e.name] = k[i] * delta[:, i]
            tire_force[e.name] = k[i] * delta[:, i] + c[i] * rate[:, i]
        if e.kind == "spring" and e.suspension != "seat":
            stroke[e.suspension or "quarter"] = delta[:, i]
    # the comfort acceleration from the equations of motion, the motors as their c_eq
    mech = loaded_mechanics(model, frequency=c_t_frequency, policy=policy)
    v_m = np.einsum("mn,tn->tm", mech.G_m[0], sim.q_dot)
    ceq = np.array([model.coefficient(e)[1] for e in model.motors()], float)
    acc = mech.acceleration(sim.q[None], sim.q_dot[None], u[None], u_dot[None],
                            (v_m * ceq)[None])[0]
    return _trip(sim, x, v_t, u, power, acc[:, model.dofs.index(model.comfort_dof)],
                 tire_load, tire_force, stroke, sim.c_t, c_t_frequency, profile, notes)


def _trip(sim, x, v_t, u, power, body_acc, tire_load, tire_force, stroke, c_t, c_t_frequency,
          profile, notes) -> Trip:
    """A run of the road under the wheels as a Trip: to the motors' loads their shares of the
    motors' energy, or under control what each converter put into its storage."""
    from ..model.solve import static_wheel_load
    from .iso2631 import weighted_acceleration

    model, t = sim.model, sim.t
    dt = float(t[1] - t[0])
    storage = getattr(sim, "storage_power", None)
    if storage is None:
        harvested = {k: sim.energy[k] * float(share) for k, share in model.load_shares().items()}
    else:  # to the storage, through each motor's converter
        harvested = {e.name: float(storage[:-1, j].sum() * dt)
                     for j, e in enumerate(model.motors())}
    nonlinear = getattr(sim, "nonlinear", None)
    return Trip(model=model, t=t, position=x, speed=v_t, road=u, power=power,
                body_acc=body_acc, body_acc_wk=weighted_acceleration(body_acc, 1.0 / dt),
                tire_load=tire_load, tire_force=tire_force, stroke=stroke, energy=sim.energy,
                harvested=harvested, static_load={tn.name: float(static_wheel_load(model, tn))
                                                  for tn in model.tires()},
                c_t=float(c_t), c_t_frequency=float(c_t_frequency), source=profile.source,
                notes=tuple(notes) + ((sim.method,) if nonlinear is not None else ()),
                profile=profile, nonlinear=nonlinear, control=getattr(sim, "control", None),
                storage_power=storage)


def _simulation_trip(sim, x, v_t, c_t, c_t_frequency, profile, notes) -> Trip:
    """A controlled or switched run (a :class:`~regensus.response.timedomain.Simulation`) as a
    Trip."""
    return _trip(sim, x, v_t, sim.u, dict(sim.power), sim.body_acc,
                 {n: sim.tire_load[:, j] for j, n in enumerate(sim.tires)},
                 {n: sim.tire_force[:, j] for j, n in enumerate(sim.tires)},
                 {(s or "quarter"): sim.stroke[:, j] for j, s in enumerate(sim.suspensions)},
                 c_t, c_t_frequency, profile, notes)


def _controlled_trip(model, t, x, v_t, u, c_t_frequency, the_law, rate, converter, controller,
                     unstable, policy, profile, notes) -> Trip:
    """A trip under control: the controlled run (:mod:`regensus.response.control.run`) of the
    road under the wheels on the control grid, as a Trip."""
    from .control.run import ControlPlant, run

    plant = ControlPlant(model, the_law, rate, converter, c_t_frequency, None, policy,
                         controller, unstable)
    return _simulation_trip(run(plant, t, u), x, v_t, plant.ss.c_t, c_t_frequency,
                            profile, notes)


def _switched_trip(model, t, x, v_t, u, c_t_frequency, tire_contact, policy, profile,
                   notes, control=None) -> Trip:
    """A trip with a unilateral tire or nonlinear elements: the switched run
    (:mod:`regensus.response.nonlinear.run`) of the road under the wheels, as a Trip."""
    from .nonlinear import run_switched

    c_t = float(model.coefficient(model.tires()[0], c_t_frequency, policy)[1])
    sim = run_switched(model, t, u, tire_contact=tire_contact, c_t=c_t,
                       ct_how=f"law at {c_t_frequency:.4g} Hz", control=control)
    return _simulation_trip(sim, x, v_t, c_t, c_t_frequency, profile, notes)
