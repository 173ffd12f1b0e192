"""Time histories of any model on a road: ``simulate``.

- **Sine segments** (``sine:F:Z:T,...``): each with the tire law at its own frequency, the
  state carried across the joins. A model with one road input (the quarter car, with or
  without a seat) solves them exactly: steady harmonic plus free response, no discretisation
  at all (:mod:`~regensus.response.timedomain.exact`, the model's fast path); the others, or
  ``solver="general"``, by the first-order hold of the sampled road, whose error against the
  sine is of order ``(2 pi f dt)^2 / 12``.
- **A sampled road** (a sweep, a bump, a CSV): the first-order hold, exact for the road linear
  between its samples (:mod:`~regensus.response.timedomain.hold`), the tires' damping held by a
  stated rule.
- **A road made of sines** (an ISO 8608 realisation): every line's steady response summed
  (:mod:`~regensus.response.timedomain.multisine`), exact at every sample.
- **A supercapacitor** behind every motor's rectifier: the nonlinear circuit integrated with
  the model's mechanics (:mod:`regensus.response.harvester`).

The motors work into their loads ``R_L`` (as their ``c_eq``, or through their coil currents
with an inductance). Each wheel meets the road after its delay at the vehicle's speed. Every
run keeps energy books: exact for the linear paths, to the solver's tolerance for the
supercapacitor's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...io.errors import RegensusInputError, short
from ...io.limits import TIME_STEP, check_inductance, check_range, check_scalar
from ...io.threads import one_blas_thread
from ...model.catalogue import as_model
from ...roads.iso8608 import Realisation
from ...roads.signals import SampledRoad, SineSegment, load_road_csv, parse_road
from .result import Simulation
from .roads import WheelRoads, check_ct_rule, ct_rule
from .summary import segment_figures

__all__ = ["simulate", "Simulation", "check_ct_rule", "parse_load"]


def _road(road, dt, speed, duration):
    if isinstance(road, (SampledRoad, Realisation)):
        return road
    if isinstance(road, Path) or (isinstance(road, str)
                                  and road.strip().lower().endswith(".csv")):
        return load_road_csv(Path(road))
    if isinstance(road, str):
        return parse_road(road, dt, speed=speed, duration=duration)
    if isinstance(road, SineSegment):
        return [road]
    if isinstance(road, (list, tuple)) and road and all(isinstance(s, SineSegment)
                                                         for s in road):
        return list(road)
    raise RegensusInputError(f"road {road!r:.60}: give a road spec (sine:F:Z:T,...), a list "
                             "of SineSegment, a SampledRoad, a Realisation or a CSV file")


def parse_load(text: str, name: str = "load"):
    """The motors' load as the command line writes it: ``short`` (``R_L = 0``, the coil closed
    on itself), ``resistor:R`` [Ω] (every motor's ``R_L``) or
    ``supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]]`` (F, Ω, V, V, Ω, V).

    Parameters
    ----------
    text : str
        The load.
    name : str
        How the error names it (``"--load"``).

    Returns
    -------
    R_L : float or None
        Every motor's load resistance [Ω], or None for a supercapacitor.
    supercap : Supercap or None

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Appendix (the motor on its load ``R_L``) and Sec. 5
       (the supercapacitor behind a rectifier).
    """
    from ...io.limits import parse_number
    from ..harvester import Supercap

    kind, _, rest = text.partition(":")
    if kind == "short" and not rest:
        return 0.0, None
    if kind == "resistor":
        r = parse_number(rest, f"{name} resistor", "Ω")
        if r < 0:
            raise RegensusInputError(f"{name} {text!r}: expected resistor:R with R >= 0 Ω")
        return r, None
    if kind == "supercap":
        return None, Supercap.parse(rest)
    raise RegensusInputError(f"{name} {text[:60]!r}: use short, resistor:R or "
                             "supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]]")


@one_blas_thread
def simulate(model, road, *, load=None, inductance: float = 0.0, speed=None,
             duration=None, dt: float = 1e-3, ct_at="dominant", tire_contact: str = "linear",
             window: float = 0.5,
             control=None, control_rate: float = 1000.0, converter=None, controller=None,
             unstable: str = "refuse", rtol: float = 1e-7, solver: str = "auto",
             policy: str = "warn", progress: bool = False) -> Simulation:
    """A model's time history on a road, with exact energy books.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters).
    road : str, list of SineSegment, SampledRoad, Realisation or Path
        The road under the front wheels: a spec (``sine:F:Z:T,...``, ``sweep:F0:F1:Z:T``,
        ``bump:SHAPE:H:L[:P]@X``; :func:`regensus.roads.signals.parse_road`), segments, a
        sampled road, an ISO 8608 realisation (:func:`regensus.roads.iso8608.realise`) or a
        CSV file (``regensus formats road``).
    load : Supercap or str, optional
        A rectifier and supercapacitor behind every motor (default: the motors work into their
        ``R_L``), or the load as ``--load`` writes it (:func:`parse_load`: ``short``,
        ``resistor:R``, ``supercap:C,ESR,V0[,...]``).
    inductance : float
        Every motor's coil inductance [H] (0: the motor as its ``c_eq``).
    speed : float, optional
        Vehicle speed [m/s]: each wheel's delay (half and full cars), and the speed a bump is
        driven over at.
    duration : float, optional
        How long a bump road lasts [s] (default: until 3 s after the bump).
    dt : float
        Sample step of sine segments, sweeps and bumps [s].
    ct_at : str or float
        The tires' damping held on a sampled road: ``dominant`` (the law at the road's
        dominant frequency; on a bump, which has none, at the wheel hop), ``wheel-hop``, a
        frequency [Hz] (``frequency:F``) or ``value:C`` [N·s/m]. Sine segments hold the law
        at each one's frequency.
    tire_contact : {"linear", "unilateral"}
        ``unilateral``: the road only pushes, ``max(0, F0 + k_t (z_g - z_t) + c_t (z_g' -
        z_t'))`` with ``F0`` the static load, and a wheel may leave the road. With it, or
        with the model's nonlinear elements (stops, a damper's curve:
        :mod:`regensus.model.nonlinear`), the run is one of switched exact regimes with
        located events (:mod:`regensus.response.nonlinear`), its figures in
        ``Simulation.nonlinear``.
    window : float
        With a supercapacitor, the share of each segment's end its figures are taken over
        [1].
    control : str or Law, optional
        A control law of the motors' currents, ``LAW[:GAIN=VALUE,...]`` (e.g.
        ``skyhook:c_sky=2500``; :mod:`regensus.response.control`): the run is then sampled at
        ``control_rate`` with the currents held between samples, exact between them, and its
        figures are in ``Simulation.control``.
    control_rate : float
        Samples per second of the controller [Hz].
    converter : Converter, optional
        The converter's limits under control (default semi-active, lossless, unlimited).
    controller : (control.StateSpace or TransferFunction, measurement names), optional
        A controller of your own, added to the law's currents.
    unstable : {"refuse", "run"}
        Under control: an unstable linear closed loop is refused unless ``run``.
    rtol : float
        Relative tolerance of the supercapacitor's integration [1].
    solver : {"auto", "general"}
        The model's fast path (the exact sine segments of a one-input model), or the
        first-order hold for every road.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    progress : bool
        A progress bar of a supercapacitor's run on stderr.

    Returns
    -------
    Simulation
        The histories, the books (``energy``) and each segment's steady figures.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.2) and Fig. 5 (see docs/model.md, reading 3).
    .. [2] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.

    Examples
    --------
    >>> import regensus
    >>> sim = regensus.simulate("quarter", "sine:1:0.015:10")
    >>> abs(sim.energy["balance_residual"]) < 1e-9 * sim.energy["e_in"]
    True
    """
    from ...model import quarter
    from ..nonlinear import is_nonlinear

    m = as_model(model)
    if any(np.ndim(v) for v in m.values.values()):
        raise RegensusInputError("a time-domain simulation takes scalar parameters")
    quarter.check_solver(solver)
    inductance = check_inductance(inductance)
    from ...io.limits import DURATION
    from ..control.run import check_run_options

    check_run_options(control_rate, unstable, converter, rtol)
    check_scalar(window, "window", "1", (1e-3, 1.0))
    given_load = load is not None  # a resistor too: a control law sets the currents
    if isinstance(load, str):
        r_l, load = parse_load(load)
        m = m if r_l is None else m.replace(R_L=r_l)
    if duration is not None:
        check_scalar(duration, "duration", "s", DURATION)
    if is_nonlinear(m, tire_contact):
        what = ("a unilateral tire" if tire_contact == "unilateral" else
                "the model's nonlinear elements")
        if controller is not None or load is not None or inductance:
            raise RegensusInputError(
                f"{what}: the switched run takes the motors into their R_L or under a "
                "control law; not yet with a controller of your own, a supercapacitor or a "
                "coil inductance")
        from ..nonlinear import switched

        return switched(m, road, speed=speed, duration=duration, dt=dt, ct_at=ct_at,
                        tire_contact=tire_contact, control=control, control_rate=control_rate,
                        converter=converter, unstable=unstable, policy=policy)
    if control is not None:
        if given_load or inductance:
            raise RegensusInputError("control: the converter sets the motors' currents, so "
                                     "there is no load or coil inductance to give with it")
        from ..control import controlled

        return controlled(m, road, control, speed=speed, duration=duration,
                          control_rate=control_rate, converter=converter, ct_at=ct_at,
                          controller=controller, unstable=unstable, policy=policy)
    if converter is not None or controller is not None:
        raise RegensusInputError("converter and controller go with control=LAW")
    L = check_inductance(inductance)
    check_ct_rule(ct_at)
    check_range(window, "window", "1", (1e-3, 1.0))
    dt = check_scalar(dt, "dt", "s", TIME_STEP)
    road = _road(road, dt, speed, duration)
    if isinstance(road, Realisation):
        if load is not None or L > 0:
            raise RegensusInputError("a road made of sines is solved as its lines' steady "
                                     "responses: with the motors into their R_L, no "
                                     "supercapacitor and no coil inductance")
        from .multisine import multisine

        return multisine(m, road, speed=speed, policy=policy)
    roads = WheelRoads(m, road, speed, dt)
    if load is not None:
        from ..harvester import Supercap, harvest

        if not isinstance(load, Supercap):
            raise RegensusInputError(f"load = {short(load)}: a Supercap, or short, resistor:R or "
                                     "supercap:C,ESR,V0 as --load takes it (None: the "
                                     "motors' R_L)")
        return harvest(m, roads, load, inductance=L, ct_at=ct_at, window=window, rtol=rtol,
                       policy=policy, progress=progress)
    if roads.kind == "segments" and len(m.inputs) == 1 and solver == "auto":
        return _exact(m, roads, L, policy)
    return _hold(m, roads, L, ct_at, policy)


def _exact(m, roads, L, policy) -> Simulation:
    from .exact import exact_segments

    t, x, u, ud, ct, exact, info = exact_segments(m, roads.segments, roads.dt, L, policy)
    n = len(m.dofs)
    sim = Simulation(model=m, t=t, q=x[:, :n], q_dot=x[:, n:2 * n], u=u, u_dot=ud, c_t=ct,
                     energy={}, method="exact (harmonic + free response per segment)",
                     current=x[:, 2 * n:] if L > 0 else None, inductance=L,
                     speed=roads.speed, exact=exact)
    sim.energy = _exact_books(sim)
    sim.segments = [_with_harmonic(m, {**s, "inductance": L, **segment_figures(
        sim, s["t_start"], s["t_end"], s["frequency"], s.pop("decay"), ex)}, None, policy)
        for s, ex in zip(info, exact)]
    return sim


def _exact_books(sim) -> dict:
    """The books of a run of exact segments: every element's energy, each an exact integral
    of its power (a height jump between segments adds its work on the tire spring to ``e_in``,
    booked in ``e_in_jumps``); the stored energies from the states at the ends."""
    from ...model.loaded import loaded_mechanics
    from .hold import finish_books

    exact, m = sim.exact, sim.model

    def total(key):
        return sum(seg.integral(key, 0.0, seg.duration) for seg in exact)

    energy = {e.name: total(f"power:{e.name}") for e in m.elements if e.kind != "spring"}
    jumps = sum(seg.jump_work for seg in exact)
    energy["e_in"] = total("p_in") + jumps
    energy["e_in_jumps"] = jumps
    mech = loaded_mechanics(m, c_t=0.0)  # the stored energy: masses and springs only
    ends = [0, -1]
    stored = mech.stored(sim.q[None, ends], sim.q_dot[None, ends], sim.u[None, ends])[0]
    energy["stored_change"] = float(stored[1] - stored[0])
    energy["magnetic_change"] = 0.0 if sim.current is None else 0.5 * sim.inductance * float(
        np.sum(sim.current[-1] ** 2) - np.sum(sim.current[0] ** 2))
    coils = {e.name: (total(f"electric:{e.name}"), total(f"joule:{e.name}"))
             for e in m.motors()}
    finish_books(energy, m, coils)
    return energy


def _with_harmonic(m, s, speed, policy) -> dict:
    """A sine segment's figures beside the harmonic response's at its frequency and
    amplitude."""
    from ..harmonic import harmonic

    h = harmonic(m, s["frequency"], amplitude=s["amplitude"], speed=speed, policy=policy)
    s["harmonic_body_acc_rms"] = float(h.body_acc_rms)
    s["harmonic_tire_load_rms"] = float(h.tire_load_rms)
    s["harmonic_eta"] = float(h.eta)
    return s


def _hold(m, roads, L, ct_at, policy) -> Simulation:
    from ...model.statespace import statespace_matrices
    from .hold import hold

    pieces, energy = [], {}
    if roads.kind == "sampled":
        f, c_t, how = ct_rule(m, roads, ct_at, policy)
        spans = [(0, roads.t.size - 1, f, c_t, how)]
    else:
        spans = [(int(roads.edges[i]), int(roads.edges[i + 1]), s.frequency, None,
                  "law at the segment") for i, s in enumerate(roads.segments)]
    state = None
    for lo, hi, f, c_t, how in spans:
        run = hold(m, roads.t[lo:hi + 1] - roads.t[lo], roads.u[lo:hi + 1], ct_frequency=f,
                   c_t=c_t, inductance=L, initial=state, policy=policy)
        state = (run.q[-1], run.q_dot[-1], None if run.current is None else run.current[-1])
        pieces.append((lo, hi, f, how, run))
        for k, v in run.energy.items():
            energy[k] = energy.get(k, 0.0) + v

    def joined(attr):
        parts = [getattr(p[4], attr) for p in pieces]
        return np.concatenate([a[:-1] for a in parts[:-1]] + [parts[-1]])

    ct = np.concatenate([np.full(p[1] - p[0] + (1 if i == len(pieces) - 1 else 0), p[4].c_t)
                         for i, p in enumerate(pieces)])
    sim = Simulation(model=m, t=roads.t, q=joined("q"), q_dot=joined("q_dot"), u=roads.u,
                     u_dot=joined("u_dot"), c_t=ct, energy=energy,
                     method="first-order hold" + (f", c_t {pieces[0][3]}" if roads.kind ==
                                                  "sampled" else ", c_t per segment"),
                     current=joined("current") if L > 0 else None, inductance=L,
                     speed=roads.speed)
    segs = []
    for i, (lo, hi, f, how, run) in enumerate(pieces):
        ss = statespace_matrices(m, f, policy, c_t=run.c_t if roads.kind == "sampled" else None,
                                 inductance=L)
        decay = float(-np.max(np.linalg.eigvals(ss.A).real))
        t0, t1 = float(roads.t[lo]), float(roads.t[hi])
        s = {"index": i, "t_start": t0, "t_end": t1, "duration": t1 - t0, "c_t": run.c_t,
             "inductance": L, "ct_rule": how}
        if roads.kind == "segments":
            seg = roads.segments[i]
            s.update(frequency=seg.frequency, amplitude=seg.amplitude)
            s.update(segment_figures(sim, t0, t1, seg.frequency, decay))
            segs.append(_with_harmonic(m, s, roads.speed, policy))
        else:
            s.update(frequency=roads.dominant_frequency(),
                     amplitude=float(np.max(np.abs(roads.u[:, 0]))))
            s.update(segment_figures(sim, t0, t1, None, decay))
            segs.append(s)
    sim.segments = segs
    return sim
