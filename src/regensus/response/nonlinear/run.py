"""A run of any model with its nonlinear elements on a road: switched exact regimes, located
events and exact energy books through every event.

Between two road samples the road under each wheel is linear in time (the first-order hold);
within a regime the model is linear (:mod:`regensus.response.nonlinear.plant`), so every piece
of a step is one matrix product. A switch (a wheel leaving the road or landing, a stop engaging
or letting go, a damper crossing zero velocity or its knee) is bracketed on the step's lattice
to ``dt / 2^LEVELS`` and the run goes on in the new regime from the state there: the state is
continuous across every switch.

The books are physical, from the static rest: the road's work ``sum int f z_g' dt`` with the
tire's whole contact force ``f``; every damper's, motor's, tire's and stop's dissipation; each
tire's **contact** energy (the elastic energy its spring held when the wheel left the road, less
what it took up on landing: the ``max(0, ...)`` law's loss at the switch); and the stored
energy, kinetic, elastic (springs, stops, tires in contact) and the weight's potential
``sum F0 z_t`` (the vehicle's weight carried by the tires' static loads ``F0``). They balance
to rounding, since every term is an exact integral of the same exact trajectory.
"""

from __future__ import annotations

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import MAX_SAMPLES, check_budget
from ...model.nonlinear import TIRE_CONTACTS
from .plant import LEVELS, SwitchedPlant

__all__ = ["switched", "run_switched", "MAX_EVENTS", "MAX_SWITCHES_PER_STEP"]

#: the switches a run may make (its work budget)
MAX_EVENTS = 200_000
#: samples times augmented states a run keeps (400 MB of float64)
MAX_STATE_VALUES = 50_000_000
#: the switches one step may hold before the run is called chattering
MAX_SWITCHES_PER_STEP = 64


def check_tire_contact(tire_contact) -> str:
    from ...io.limits import check_choice

    return check_choice(tire_contact, "tire contact", TIRE_CONTACTS)


def is_nonlinear(model, tire_contact: str) -> bool:
    """Whether a time-domain run of ``model`` takes the switched path."""
    return check_tire_contact(tire_contact) == "unilateral" or bool(model.nonlinear)


def _samples(model, road, dt, speed, duration):
    """The road under every wheel on a uniform grid: ``t``, ``u`` and the WheelRoads (None for
    a road of sines)."""
    from ...roads.iso8608 import Realisation
    from ..control.run import road_samples
    from ..timedomain import _road
    from ..timedomain.roads import WheelRoads

    road = _road(road, dt, speed, duration)
    if isinstance(road, Realisation):
        t, u, _ = road_samples(model, road, 1.0 / dt, speed, duration)
        return t, u, None
    roads = WheelRoads(model, road, speed, dt)
    return roads.t, roads.u, roads


def switched(model, road, *, speed=None, duration=None, dt: float = 1e-3, ct_at="dominant",
             tire_contact: str = "linear", initial=None, control=None,
             control_rate: float = 1000.0, converter=None, unstable: str = "refuse",
             policy: str = "warn"):
    """A model's run with its nonlinear elements (and the tires' contact law) on a road.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters); its ``nonlinear`` parameters are the stops and the
        dampers' curves (:mod:`regensus.model.nonlinear`).
    road : as :func:`regensus.simulate` takes
        A spec, segments, a sampled road, a CSV path or an ISO 8608 realisation.
    speed, duration, dt, ct_at, policy :
        As for :func:`regensus.simulate`; a sampled road keeps its own step.
    tire_contact : {"linear", "unilateral"}
        ``unilateral``: the road only pushes, ``max(0, F0 + k_t (z_g - z_t) + c_t (z_g' -
        z_t'))``, and a wheel may fly.
    initial : (q, q_dot), optional
        The state at the start [m or rad, per second] (default: at rest), e.g. the car held
        above the road and let go.
    control, control_rate, converter, unstable :
        A control law of the motors' currents (:mod:`regensus.response.control`): the road is
        then sampled at ``control_rate``, the law and the converter set the currents at each
        sample (designed on the linear model, applied to the nonlinear one) and hold them over
        the step; the run's figures are then in ``Simulation.control`` too.

    Returns
    -------
    Simulation
        Its ``nonlinear`` holds the events, the time each wheel spent in the air, the stops'
        engagements, the share of time outside the linear regime and the difference from the
        linear model's run on the same road.
    """
    from ...model.catalogue import as_model
    from ..timedomain.roads import check_ct_rule, ct_rule

    m = as_model(model)
    if any(np.ndim(v) for v in m.values.values()):
        raise RegensusInputError("a time-domain simulation takes scalar parameters")
    check_tire_contact(tire_contact)
    check_ct_rule(ct_at)
    from ...io.limits import TIME_STEP, check_scalar

    dt = check_scalar(dt, "dt", "s", TIME_STEP)
    if control is not None:  # the road on the controller's grid
        from ..control.run import check_rate, check_run_options, road_samples

        rate, _ = check_run_options(control_rate, unstable, converter)
        check_rate(m, rate)
        t, u, roads = road_samples(m, road, rate, speed, duration)
        dt = 1.0 / rate
    else:
        t, u, roads = _samples(m, road, dt, speed, duration)
    f, c_t, how = ct_rule(m, roads, ct_at, policy)
    if c_t is None:
        c_t = float(m.coefficient(m.tires()[0], f, policy)[1])
    law = None if control is None else control_of(m, control, 1.0 / dt, converter, f, c_t,
                                                  unstable, policy)
    return run_switched(m, t, u, tire_contact=tire_contact, c_t=c_t, speed=speed,
                        ct_how=how, initial=initial, control=law)


def control_of(model, control, rate, converter, frequency, c_t, unstable="refuse",
               policy="warn"):
    """A control law's plant on the linear model (its forms, the converter, the checks of the
    rate and the loop's stability), for a switched run."""
    from ..control.laws import parse_law
    from ..control.run import ControlPlant, check_run_options

    _, conv = check_run_options(rate, unstable, converter)
    return ControlPlant(model.linearised(), parse_law(control), rate, conv, frequency, c_t,
                        policy, None, unstable)


def _law_rows(plant: SwitchedPlant, ctl) -> dict:
    """The law's forms over ``z = [q, p, u]`` (``p = q' - M^-1 C_u u``, the linear plant's
    coordinates) as rows over the switched run's ``y``."""
    n, ni, m = plant.n, plant.ni, plant.m
    T = np.zeros((2 * n + ni, m))
    T[:n, :n] = np.eye(n)
    T[n:2 * n, n:2 * n] = np.eye(n)
    T[n:2 * n, plant.base:plant.base + ni] = -ctl.MCu
    T[2 * n:, plant.base:plant.base + ni] = np.eye(ni)
    fo = ctl.forms
    return {k: np.ascontiguousarray(getattr(fo, k) @ T) for k in ("K1", "K2", "a", "b", "V")}


def run_switched(model, t, u, *, tire_contact: str = "linear", c_t: float, speed=None,
                 ct_how: str = "", initial=None, control=None, compare: bool = True):
    """The switched run of ``model`` over road samples ``u`` (n_t, n_in) on the uniform grid
    ``t``, as a Simulation (see :func:`switched`); ``compare`` adds the linear model's run."""
    from ..timedomain.result import Simulation

    t = np.asarray(t, float)
    u = np.ascontiguousarray(u, dtype=float)
    check_budget(t.size, MAX_SAMPLES, "time samples of the run")
    dt = float(t[1] - t[0])
    plant = SwitchedPlant(model, dt, tire_contact, c_t, currents=control is not None)
    check_budget(float(t.size) * plant.m, MAX_STATE_VALUES, "samples x augmented states of "
                 "the switched run", "shorten the road or drive it in parts")
    if control is not None and abs(control.dt - dt) > 1e-12 * dt:
        raise RegensusInputError(f"the road's step {dt:g} s is not the control step "
                                 f"{control.dt:g} s")
    y0 = np.zeros(2 * plant.n)
    if initial is not None:
        from ...io.limits import as_float_array

        try:
            q0, v0 = initial
        except (TypeError, ValueError):
            raise RegensusInputError("initial: a pair (q, q_dot), each with one value per "
                                     "coordinate") from None
        y0 = np.concatenate([as_float_array(q0, "initial q", "m or rad").ravel(),
                             as_float_array(v0, "initial q_dot", "m/s or rad/s").ravel()])
        if y0.size != 2 * plant.n or not np.all(np.isfinite(y0)):
            raise RegensusInputError(f"initial: q and q_dot need {plant.n} finite values each "
                                     f"({', '.join(model.dofs)})")
    X, R, events, keys, currents = _step(plant, t, u, y0, control)
    energy, figures = _books(plant, t, u, X, R, events, keys)
    n = plant.n
    s = np.diff(u, axis=0) / dt
    u_dot = np.vstack([s[:1], s])
    sim = Simulation(model=model, t=t, q=X[:, :n], q_dot=X[:, n:2 * n], u=u, u_dot=u_dot,
                     c_t=np.full(t.size, c_t), energy=energy,
                     method=f"switched exact regimes ({tire_contact} tire contact, events "
                            f"bracketed to {dt / 2 ** LEVELS:.2g} s)"
                            + ("" if control is None else
                               f", controlled: {control.law.label()} at {control.rate:g} Hz, "
                               f"{control.converter.mode}")
                            + (f", c_t {ct_how}" if ct_how else ""),
                     speed=speed)
    _histories(sim, plant, X, R)
    if control is not None:
        _controlled_books(sim, plant, control, X, R, currents, energy, figures)
    if compare:
        figures["linear"] = _against_linear(sim, model, t, u, c_t, figures, control)
    sim.nonlinear = figures
    return sim


def _step(plant: SwitchedPlant, t, u, y0, control=None):
    """Every step of the run: the samples ``X`` (n_t, m), each sample's regime ``R``, the
    events ``(time, law, from, to, y, key before)``, the regimes' keys at the start and the
    end, and under control each step's currents (steps, n_motor)."""
    from .stepping import advance

    dt = plant.dt
    s = np.ascontiguousarray(np.diff(u, axis=0) / dt)
    n, ni, m = plant.n, plant.ni, plant.m
    y = np.zeros(m)
    y[:2 * n] = y0
    y[-1] = 1.0
    y[2 * n:2 * n + ni] = u[0]
    y[2 * n + ni:2 * n + 2 * ni] = s[0]
    X = np.empty((t.size, m))
    X[0] = y
    R = np.empty(t.size, int)
    key = plant.key_of(y)
    start_key = key
    r = plant.regime(key)
    R[0] = r
    events = []
    k = units = 0
    here, count = -1, 0
    nm = plant.nm
    currents = np.zeros((max(t.size - 1, 1), nm))
    if control is None:
        rows = {name: np.zeros((nm, m)) for name in ("K1", "K2", "a", "b", "V")}
        law = (rows, np.zeros(nm, bool), np.zeros(nm), np.zeros(nm), np.zeros(nm), False,
               np.inf, np.inf)
    else:
        conv = control.converter
        rows = _law_rows(plant, control)
        law = (rows, np.ascontiguousarray(control.forms.gated), control.k_e, control.R_m,
               control.k_e / (control.R_m + conv.R_L_min), conv.mode == "semi-active",
               float(conv.i_max), float(conv.power_max))
    rows, gated, ke, Rm, bound, semi, i_max, p_max = law
    while True:
        reg = plant.regimes[r]
        status, k2, units2 = advance(reg.Phi, plant.variables, reg.lo, reg.hi, u, s, y, reg.S,
                                     X, k, units, LEVELS, plant.base, control is not None,
                                     rows["K1"], rows["K2"], rows["a"], rows["b"], gated,
                                     rows["V"], ke, Rm, bound, semi, i_max, p_max, plant.ci,
                                     currents)
        R[k + 1:k2 + 1] = r
        k, units = k2, units2
        if status == 0:
            break
        new = plant.key_of(y)
        time = (k + units / 2 ** LEVELS) * dt
        changed = [i for i, (a, b) in enumerate(zip(key, new)) if a != b]
        if not changed:  # cannot happen: the kernel and key_of sum alike
            raise RuntimeError("a switch without a change of regime")
        if k == here:
            count += 1
            if count > MAX_SWITCHES_PER_STEP:
                names = ", ".join(sorted({plant.laws[i].name for _, i, *_ in
                                          events[-count:]}))
                raise RegensusInputError(
                    f"the run chatters at t = {time:.6g} s: more than {MAX_SWITCHES_PER_STEP} "
                    f"switches of {names} within one {dt:g} s step (its work budget); nothing "
                    "was written. Give the element damping, or a smaller dt")
        else:
            here, count = k, 1
        for i in changed:
            events.append((time, i, key[i], new[i], y.copy(), key))
        if len(events) > MAX_EVENTS:
            raise RegensusInputError(
                f"the run makes more than {MAX_EVENTS} switches by t = {time:.6g} s (its work "
                "budget); nothing was written. Shorten the road or run it in parts")
        key = new
        r = plant.regime(key)
        if units == 0:
            R[k] = r
    if not np.all(np.isfinite(X)):
        raise RegensusInputError("the controlled run diverged (the closed loop is unstable): "
                                 "lower the gains or use semi-active operation")
    return X, R, events, (start_key, key), currents


def _books(plant: SwitchedPlant, t, u, X, R, events, keys):
    """The run's exact books [J] and its figures."""
    from ...model.motor import electric_share, load_share

    laws = plant.laws
    dt = plant.dt
    n, ni = plant.n, plant.ni
    P = [reg.P(dt) for reg in plant.regimes]
    slope_col = 2 * n + ni

    energy = {}
    static = plant.static
    e_in = 0.0
    for i, law in enumerate(laws):
        if law.kind == "spring":
            continue
        rate = plant.rate[i]
        if law.kind in ("damper", "motor"):
            energy[law.name] = sum(reg.psi[i] @ Pr @ rate for reg, Pr in zip(plant.regimes, P))
            continue
        # a tire's and a stop's dissipation: its damping while in contact (engaged)
        energy[law.name] = sum(law.segments[reg.key[i]].c * (rate @ Pr @ rate)
                               for reg, Pr in zip(plant.regimes, P))
        if law.kind == "tire":  # the road's work on it, sum int (F0 - psi) z_g' dt
            j = int(np.argmax(law.H))
            e_in += static[i] * float(u[-1, j] - u[0, j]) - sum(
                reg.psi[i] @ Pr[:, slope_col + j] for reg, Pr in zip(plant.regimes, P))
    # the stored energies' jumps at the switches: a tire's spring let go at lift-off (less what
    # it takes up at landing) and a stop's energy at the lattice's overshoot
    released, taken = np.zeros(len(laws)), np.zeros(len(laws))
    for _, i, a, b, y, _ in events:
        if laws[i].kind not in ("tire", "stop"):  # a damper's curve stores nothing
            continue
        before, after = plant.elastic(i, y, a), plant.elastic(i, y, b)
        released[i] += max(before - after, 0.0)
        taken[i] += max(after - before, 0.0)
    for i, law in enumerate(laws):
        if law.kind == "tire" and law.variable == "contact":
            energy[f"contact_{law.name}"] = float(released[i] - taken[i])
        elif law.kind == "stop":
            energy[law.name] += float(released[i] - taken[i])
    start, end = plant.stored(X[0], keys[0]), plant.stored(X[-1], keys[1])
    stored_change = sum(end[k] - start[k] for k in start)
    energy["e_in"] = e_in
    kinds = {law.name: law.kind for law in laws}
    energy["e_cs"] = sum(v for k, v in energy.items() if kinds.get(k) == "damper")
    energy["e_ct"] = sum(v for k, v in energy.items() if kinds.get(k) == "tire")
    energy["e_out"] = sum(v for k, v in energy.items() if kinds.get(k) == "motor")
    energy["e_stop"] = sum(v for k, v in energy.items() if kinds.get(k) == "stop")
    energy["e_contact"] = sum(v for k, v in energy.items() if k.startswith("contact_"))
    energy["stored_change"] = float(stored_change)
    energy["gravity_change"] = float(sum(end[k] - start[k] for k in start
                                         if k.startswith("gravity_")))
    v = plant.model.values
    motors = plant.model.motors()
    shares = [(energy[e.name], float(electric_share(v[e.keys["k_e"]], v[e.keys["k_f"]])),
               float(load_share(v[e.keys["R_m"]], v[e.keys["R_L"]]))) for e in motors]
    energy["e_electric"] = energy["e_joule"] = sum(w * es for w, es, _ in shares)
    energy["e_load"] = sum(w * es * ls for w, es, ls in shares)
    energy["magnetic_change"] = 0.0
    energy["balance_residual"] = (e_in - energy["e_cs"] - energy["e_ct"] - energy["e_out"]
                                  - energy["e_stop"] - energy["e_contact"] - stored_change)
    energy["electrical_residual"] = 0.0
    energy = {k: float(v) for k, v in energy.items()}
    figures = _figures(plant, t, X, events, keys, energy)
    for i, law in enumerate(laws):
        if law.kind == "tire" and law.variable == "contact":
            figures["tires"][law.name].update(released_at_lift_off=float(released[i]),
                                              taken_at_landing=float(taken[i]))
    return energy, figures


def _figures(plant, t, X, events, keys, energy) -> dict:
    """The run's event figures: each tire's time in the air and lift-offs, each stop's time
    engaged, the share of time outside the linear regime."""
    T = float(t[-1] - t[0])
    laws = plant.laws
    out = {"tire_contact": "unilateral" if any(law.variable == "contact" for law in laws)
           else "linear",
           "events": len(events), "regimes": len(plant.regimes),
           "event_resolution": plant.dt / 2 ** LEVELS, "duration": T,
           "books_residual": energy["balance_residual"],
           "books_relative": abs(energy["balance_residual"]) / max(
               abs(energy["e_in"]) + abs(energy["stored_change"]), 1e-300)}
    # each law's segment over time, from the events
    timeline = {i: [(0.0, keys[0][i])] for i in plant.switching_index}
    for time, i, _, b, _, _ in events:
        timeline[i].append((time, b))
    nonlinear_spans = []
    tires, stops, dampers = {}, {}, {}
    for i, spans in timeline.items():
        law = laws[i]
        ends = [s[0] for s in spans[1:]] + [T]
        time_in = {}
        entries = {}
        for (t0, seg), t1 in zip(spans, ends):
            label = law.segments[seg].label
            time_in[label] = time_in.get(label, 0.0) + (t1 - t0)
            if not law.segments[seg].linear:
                nonlinear_spans.append((t0, t1))
        for (_, a), (_, b) in zip(spans, spans[1:]):
            if law.segments[b].linear is False and law.segments[a].linear:
                entries[law.segments[b].label] = entries.get(law.segments[b].label, 0) + 1
        if law.kind == "tire":
            tires[law.name] = {"time_in_air": time_in.get("flight", 0.0),
                               "lift_offs": entries.get("flight", 0),
                               "contact_energy": energy.get(f"contact_{law.name}", 0.0)}
        elif law.kind == "stop":
            stops[law.name] = {"time_engaged": time_in.get("bump stop", 0.0)
                               + time_in.get("rebound stop", 0.0),
                               "engagements": sum(entries.values()),
                               "energy": energy[law.name]}
        else:
            dampers[law.name] = {"time_in": time_in}
    out["tires"], out["stops"], out["dampers"] = tires, stops, dampers
    n = plant.n
    out["switches"] = {  # every switch: when, which element, between which segments
        "time": np.array([ev[0] for ev in events]),
        "element": [laws[ev[1]].name for ev in events],
        "from": [laws[ev[1]].segments[ev[2]].label for ev in events],
        "to": [laws[ev[1]].segments[ev[3]].label for ev in events],
        "q": np.array([ev[4][:n] for ev in events]).reshape(-1, n),
        "q_dot": np.array([ev[4][n:2 * n] for ev in events]).reshape(-1, n)}
    nonlinear_spans.sort()
    covered, reach = 0.0, 0.0
    for t0, t1 in nonlinear_spans:  # the union of the spans
        t0 = max(t0, reach)
        if t1 > t0:
            covered += t1 - t0
            reach = t1
    out["nonlinear_time_share"] = covered / T
    return out


def _histories(sim, plant: SwitchedPlant, X, R) -> None:
    """The run's histories at the samples, each from its regime's laws: the accelerations, each
    tire's contact force and load, every dissipative element's power and the road's."""
    n = plant.n
    laws = plant.laws
    nl = len(laws)
    # each sample's accelerations, laws' forces, rates and deflections: one product per regime
    # over its samples (the whole run when it stays in one, as a run with no event does)
    out = np.empty((X.shape[0], n + 3 * nl))
    regimes = np.unique(R)
    for r in regimes:
        reg = plant.regimes[r]
        W = np.vstack([reg.A[n:2 * n], reg.psi, plant.rate, plant.delta]).T
        if regimes.size == 1:
            np.matmul(X, W, out=out)
        else:
            idx = np.flatnonzero(R == r)
            out[idx] = X[idx] @ W
    acc = out[:, :n].copy()  # the histories kept hold copies, not views of the whole product
    psi, rates, deltas = (out[:, n + j * nl:n + (j + 1) * nl] for j in range(3))
    tires = [i for i, law in enumerate(laws) if law.kind == "tire"]
    # the laws' damping and stiffness in each sample's regime (one row for a single regime)
    rows = R if regimes.size > 1 else regimes[:1]
    damping = np.array([[law.segments[reg.key[i]].c for i, law in enumerate(laws)]
                        for reg in plant.regimes])[rows]
    power = {}
    for i, law in enumerate(laws):
        if law.kind == "spring":
            continue
        if law.kind in ("damper", "motor"):
            power[law.name] = psi[:, i] * rates[:, i]
        else:
            power[law.name] = damping[:, i] * rates[:, i] ** 2
    elastic = np.array([[law.segments[reg.key[i]].k for i, law in enumerate(laws)]
                        for reg in plant.regimes])[rows]
    static = plant.static
    flying = elastic[:, tires] == 0
    load = np.where(flying, static[tires], elastic[:, tires] * deltas[:, tires])
    slope = X[:, 2 * n + plant.ni:2 * n + 2 * plant.ni]
    wheel = [int(np.argmax(laws[i].H)) for i in tires]
    p_in = np.sum((static[tires] - psi[:, tires]) * slope[:, wheel], axis=1)
    sim.__dict__.update(_acc=acc, tire_force=psi[:, tires], tire_load=load, power=power,
                        p_in=p_in)
    sim.contact_force = static[tires] - psi[:, tires]
    sim.stop_force = {laws[i].name: psi[:, i].copy() for i, law in enumerate(laws)
                      if law.kind == "stop"}


def _against_linear(sim, model, t, u, c_t, figures, control=None) -> dict:
    """The linear model's run on the same road (no stops, symmetric dampers, linear tires;
    under the same control) and the differences of the energy harvested, the comfort and the
    peak tire load."""
    lin = run_switched(model.linearised(), t, u, tire_contact="linear", c_t=c_t,
                       speed=sim.speed, initial=(sim.q[0], sim.q_dot[0]), control=control,
                       compare=False)

    def figs(s):
        from ..iso2631 import weighted_acceleration

        force = s.contact_force
        harvested = s.energy["e_storage"] if control is not None else s.energy["e_load"]
        return {"e_load": float(harvested), "e_out": float(s.energy["e_out"]),
                "body_acc_rms": float(np.sqrt(np.mean(s.body_acc ** 2))),
                "body_acc_wk_rms": float(np.sqrt(np.mean(weighted_acceleration(
                    s.body_acc, 1.0 / float(t[1] - t[0])) ** 2))),
                "tire_force_peak": float(np.max(force)),
                "tire_force_min": float(np.min(force))}

    a, b = figs(sim), figs(lin)
    figures.update({k: v for k, v in a.items()})
    return {**{k: v for k, v in b.items()},
            **{f"difference_{k}": a[k] - b[k] for k in a},
            "pulls_the_road": bool(b["tire_force_min"] < 0)}


def _controlled_books(sim, plant: SwitchedPlant, ctl, X, R, currents, energy, figures) -> None:
    """A controlled switched run's electrical books and its control figures, as the
    controlled run keeps them (:mod:`regensus.response.control.run`). With each current held
    over a step, a motor's energies over the step are exact from its stroke's change
    ``d_delta``: mechanical ``k_f i d_delta``, terminal ``k_e i d_delta - R_m i^2 dt``, coil
    ``R_m i^2 dt``, conversion ``(k_f - k_e) i d_delta``."""
    from ..control.run import electric_figures
    from ..iso2631 import weighted_acceleration

    dt = plant.dt
    laws = plant.laws
    motors = [i for i, law in enumerate(laws) if law.kind == "motor"]
    stroke = X @ plant.delta[motors].T  # each motor's stroke at the samples
    d_delta = np.diff(stroke, axis=0)
    i = currents
    k_e, k_f, R_m = ctl.k_e, ctl.k_f, ctl.R_m
    step_e = k_e * i * d_delta - R_m * i * i * dt  # each step's terminal energy [J]
    storage, loss = ctl.converter.storage(step_e, dt)
    e_coil = float(np.sum(R_m * i * i) * dt)
    e_conversion = float(np.sum((k_f - k_e) * i * d_delta))
    mechanical = float(np.sum(k_f * i * d_delta))
    for key in ("e_joule", "e_load"):
        energy.pop(key, None)
    energy.update(e_coil=e_coil, e_conversion=e_conversion, e_electric=float(step_e.sum()),
                  e_converter=float(loss.sum()), e_storage=float(storage.sum()),
                  magnetic_change=0.0, e_motor_steps=mechanical)
    energy["electrical_residual"] = energy["e_out"] - e_coil - e_conversion - energy[
        "e_electric"]
    energy["books_residual"] = (energy["e_in"] - energy["e_cs"] - energy["e_ct"]
                                - energy["e_stop"] - energy["e_contact"] - e_coil
                                - e_conversion - energy["e_converter"] - energy["e_storage"]
                                - energy["stored_change"])
    T = float(sim.t[-1] - sim.t[0])
    v = (X @ plant.rate[motors].T)  # stroke velocities at the samples
    pe0 = k_e * v[:-1] * i - R_m * i * i
    pe1 = k_e * v[1:] * i - R_m * i * i
    wk = weighted_acceleration(sim.body_acc, 1.0 / dt)
    held = np.vstack([i, i[-1:]])
    sim.current = held
    sim.motor_force = held * k_f
    to_storage = storage / dt
    sim.storage_power = np.vstack([to_storage, to_storage[-1:]])
    strokes = [j for j, law in enumerate(laws) if law.kind == "spring"
               and law.suspension != "seat"]
    stroke_all = X @ plant.delta[strokes].T
    sim.control = {
        "law": ctl.law.name, "gains": dict(ctl.law.gains), "control_rate": ctl.rate,
        "converter": ctl.converter.to_dict(), "measurements": [],
        "e_storage": energy["e_storage"], "p_storage": energy["e_storage"] / T,
        "p_electric": energy["e_electric"] / T, "p_out": energy["e_out"] / T,
        "body_acc_rms": float(np.sqrt(np.mean(sim.body_acc ** 2))),
        "body_acc_wk_rms": float(np.sqrt(np.mean(wk ** 2))),
        "tire_load_rms": float(np.max(np.sqrt(np.mean(sim.tire_load ** 2, axis=0)))),
        "tire_load_ratio": float(np.max(np.sqrt(np.mean(sim.tire_load ** 2, axis=0))
                                        / plant.static[[j for j, law in enumerate(laws)
                                                        if law.kind == "tire"]])),
        "lift_off_time": max((t["time_in_air"] for t in figures["tires"].values()),
                             default=0.0),
        "stroke_rms": float(np.max(np.sqrt(np.mean(stroke_all ** 2, axis=0)))),
        "stroke_peak": float(np.max(np.abs(stroke_all))),
        **electric_figures(i, pe0, pe1, step_e, energy, T)}
