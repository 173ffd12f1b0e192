"""Nonlinear suspensions (#21): tire lift-off, stops and asymmetric dampers as switched exact
regimes, against an independent event-driven ODE integration, an analytic flight, the linear
time domain they reduce to, and their own energy books.

Error estimates behind the tolerances:

- the switched run is exact within a regime; a switch is bracketed to ``dt / 2^18`` (3.8 ns at
  1 ms), after which the run goes on in the new regime. Where the force is continuous across
  the switch (contact, a damper's zero or knee, a stop without damping) that costs
  ``O(jerk jump dt_e^2)``; a stop's damping jumps by ``c_stop v`` at engagement, an
  acceleration jump ``c_stop v / m_t`` (800 x 0.5 / 45 ~ 9 m/s^2) held at most 3.8 ns: a
  velocity error of 3.4e-8 m/s per event, a few 1e-8 relative to the run's velocities;
- the reference (``solve_ivp``, DOP853, ``rtol = 1e-12``, each regime integrated on its own
  between road nodes, exits located by the solver's root finder to ``4 eps``) is good to about
  1e-10 relative;
- so the trajectories and energies agree to about 1e-7 relative at worst: the tolerance 1e-6
  has a margin of at least 10; the books of the run balance to rounding (measured ~1e-15 of
  the throughput), checked at 1e-9.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import regensus
from regensus import RegensusInputError
from regensus.cli import main
from regensus.model.fields import G
from regensus.model.solve import static_wheel_load
from regensus.response.nonlinear import run_switched, switched
from regensus.response.timedomain.hold import hold
from regensus.roads.signals import SampledRoad

pytestmark = pytest.mark.filterwarnings("ignore::regensus.model.tire.ExtrapolationWarning")


# --- an independent reference: the quarter car's equations written out, one regime at a time --
class QuarterReference:
    """The quarter car with a unilateral tire, stops and an asymmetric, bilinear damper, from
    its free-body diagram, integrated regime by regime with events (``solve_ivp``)."""

    def __init__(self, m: regensus.VehicleModel, c_t: float, unilateral: bool):
        v, nl = m.values, m.nonlinear
        self.m_s, self.m_t, self.k_s, self.k_t = v["m_s"], v["m_t"], v["k_s"], v["k_t"]
        self.c_j = v["c_s"]
        self.c_r = nl.get("c_s_rebound", self.c_j)
        self.v_k = nl.get("v_knee", np.inf)
        self.ratio = nl.get("knee_slope", 1.0)
        self.c_eq = v["k_e"] * v["k_f"] / (v["R_m"] + v["R_L"])
        self.c_t = c_t
        self.F0 = (self.m_s + self.m_t) * G  # the quarter car's static wheel load
        self.gap_j = nl.get("stop_gap", np.inf)
        self.gap_r = nl.get("stop_gap_rebound", np.inf)
        self.k_stop, self.c_stop = nl.get("k_stop", 0.0), nl.get("c_stop", 0.0)
        self.unilateral = unilateral
        self.stop_labels = ((["bump"] if np.isfinite(self.gap_j) else []) + ["free"]
                            + (["rebound"] if np.isfinite(self.gap_r) else []))

    # each element's segment boundaries on its variable
    def bounds(self):
        vk = self.v_k
        return {"tire": [0.0] if self.unilateral else [],
                "stop": [b for b in (-self.gap_j, self.gap_r) if np.isfinite(b)],
                "damper": [] if (self.c_r == self.c_j and not np.isfinite(vk)) else
                [b for b in (-vk, 0.0, vk) if np.isfinite(b)]}

    def variables(self, x, zg, vg):
        d, dv = x[0] - x[1], x[2] - x[3]
        return {"tire": self.F0 - self.k_t * (x[1] - zg) - self.c_t * (x[3] - vg),
                "stop": d, "damper": dv}

    def regime_of(self, x, zg, vg):
        w = self.variables(x, zg, vg)
        return {k: int(np.searchsorted(b, w[k], side="right")) for k, b in self.bounds().items()}

    def damper_force(self, dv, seg):
        b = self.bounds()["damper"]
        lo = b[seg - 1] if seg > 0 else -np.inf
        hi = b[seg] if seg < len(b) else np.inf
        rebound = lo >= 0.0
        c = self.c_r if rebound else self.c_j
        above = (rebound and lo >= self.v_k) or (not rebound and hi <= -self.v_k)
        if not above:
            return c * dv
        sign = 1.0 if rebound else -1.0  # c v_k at the knee, then the slope c ratio
        return sign * (c * self.v_k + c * self.ratio * (abs(dv) - self.v_k))

    def rhs(self, reg, zg0, slope, t0):
        def f(t, x):
            zg, vg = zg0 + slope * (t - t0), slope
            d, dv = x[0] - x[1], x[2] - x[3]
            Fd = self.damper_force(dv, reg["damper"])
            Fm = self.c_eq * dv
            label = self.stop_labels[reg["stop"]]
            Fs = 0.0
            if label == "bump":
                Fs = self.k_stop * (d + self.gap_j) + self.c_stop * dv
            elif label == "rebound":
                Fs = self.k_stop * (d - self.gap_r) + self.c_stop * dv
            contact = (not self.unilateral) or reg["tire"] == 1
            ft = (self.F0 - self.k_t * (x[1] - zg) - self.c_t * (x[3] - vg)) if contact else 0.0
            a_s = (-self.k_s * d - Fd - Fm - Fs) / self.m_s
            a_t = (self.k_s * d + Fd + Fm + Fs + ft - self.F0) / self.m_t
            engaged = 0.0 if label == "free" else 1.0
            tire_d = self.c_t * (x[3] - vg) ** 2 if contact else 0.0
            return [x[2], x[3], a_s, a_t, ft * vg, Fd * dv, Fm * dv, tire_d,
                    engaged * self.c_stop * dv * dv]
        return f

    def run(self, t, u, x0):
        """The states at the nodes ``t`` of the held road ``u`` (n_t,) from ``x0``: DOP853 at
        ``rtol = 1e-12`` on each regime's smooth field (its error estimate about 1e-10
        relative over a run), each exit located by the solver's root finder to ``4 eps``."""
        x = np.concatenate([x0, np.zeros(5)])
        out = [x.copy()]
        switches = []
        for k in range(t.size - 1):
            slope = (u[k + 1] - u[k]) / (t[k + 1] - t[k])
            t0, t_end = t[k], t[k + 1]
            reg = self.regime_of(x, u[k], slope)
            while True:
                f = self.rhs(reg, u[k], slope, t[k])
                events = []
                for name, b in self.bounds().items():
                    s = reg[name]
                    for edge, direction in ((s - 1, -1), (s, 1)):
                        if 0 <= edge < len(b):
                            def ev(tt, xx, name=name, level=b[edge], z0=u[k], t0=t[k],
                                   slope=slope):
                                zg = z0 + slope * (tt - t0)
                                return self.variables(xx, zg, slope)[name] - level
                            ev.terminal, ev.direction = True, direction
                            ev.name, ev.step = name, direction
                            events.append(ev)
                sol = solve_ivp(f, (t0, t_end), x, method="DOP853", rtol=1e-12,
                                atol=1e-13, events=events or None)
                x = sol.y[:, -1].copy()
                hit = [(te[0], e) for te, e in zip(sol.t_events or [], events) if te.size]
                if not hit or sol.status == 0:
                    break
                t0, e = min(hit, key=lambda p: p[0])
                x = sol.y_events[events.index(e)][0].copy()
                reg = dict(reg)
                reg[e.name] += e.step
                switches.append((t0, e.name))
            out.append(x.copy())
        return np.array(out), switches


def _flat(duration, dt=1e-3):
    t = dt * np.arange(int(round(duration / dt)) + 1)
    return SampledRoad(t, np.zeros(t.size), "a flat road")


def _compare(m, road, *, speed=10.0, dt=1e-3, unilateral=True, initial=None, duration=None):
    sim = switched(m, road, speed=speed, dt=dt, ct_at="wheel-hop", duration=duration,
                   tire_contact="unilateral" if unilateral else "linear", initial=initial)
    ref = QuarterReference(m, float(sim.c_t[0]), unilateral)
    x0 = np.zeros(4) if initial is None else np.concatenate([initial[0], initial[1]])
    X, switches = ref.run(sim.t, sim.u[:, 0], x0)
    return sim, X, switches


def _check(sim, X):
    """The switched run against the reference: the estimate of the module docstring (about
    1e-7 relative at worst from the event bracket) under the tolerance 1e-6, a margin of 10;
    the books balance to rounding (about 1e-15 of the throughput), checked at 1e-9."""
    e = sim.energy
    got = np.hstack([sim.q, sim.q_dot])
    scale = np.max(np.abs(X[:, :4]), axis=0)
    assert np.max(np.abs(got - X[:, :4]) / scale) < 1e-6
    throughput = abs(e["e_in"]) + abs(e["stored_change"])  # the road's, or the drop's
    ref = {"e_in": X[-1, 4], "damper": X[-1, 5], "motor": X[-1, 6], "tire": X[-1, 7]}
    if "stop" in e:
        ref["stop"] = X[-1, 8]
    for k, v in ref.items():
        assert abs(e[k] - v) <= 1e-6 * abs(v) + 1e-9 * throughput, k
    assert abs(e["balance_residual"]) < 1e-9 * throughput


def test_a_dropped_quarter_car_flies_lands_and_bounces_as_the_ode_solver_says():
    m = regensus.model("quarter", c_s=200.0, R_L=100.0)  # lightly damped: it bounces
    H = 0.12  # held 12 cm above its rest and let go: the wheel is in the air
    sim, X, switches = _compare(m, _flat(0.8), initial=([H, H], [0.0, 0.0]))
    tire = sim.nonlinear["tires"]["tire"]
    assert sim.nonlinear["switches"]["to"][:3] == ["contact", "flight", "contact"]
    assert tire["lift_offs"] == 1 and tire["time_in_air"] > 0.1  # flight, landing, a bounce
    assert [s for s in sim.nonlinear["switches"]["element"]] == [n for _, n in switches]
    _check(sim, X)


def test_a_pothole_lifts_the_wheel_as_the_ode_solver_says():
    m = regensus.model("quarter")
    sim, X, switches = _compare(m, "bump:flat:-0.06:1.0:0.5@1", duration=0.7)
    assert sim.nonlinear["tires"]["tire"]["lift_offs"] >= 1
    assert len(switches) == sim.nonlinear["events"]
    _check(sim, X)


def test_a_bump_engages_the_damped_stop_as_the_ode_solver_says():
    m = regensus.model("quarter", stop_gap=0.03, stop_gap_rebound=0.05, k_stop=1e5,
                       c_stop=800.0)
    sim, X, switches = _compare(m, "bump:round:0.08:0.5@1", duration=0.6)
    stop = sim.nonlinear["stops"]["stop"]
    assert stop["engagements"] >= 1 and stop["energy"] > 0
    _check(sim, X)


def test_an_asymmetric_digressive_damper_on_a_sine_road_as_the_ode_solver_says():
    m = regensus.model("quarter", c_s_rebound=2600.0, v_knee=0.1, knee_slope=0.35)
    sim, X, switches = _compare(m, "sine:2:0.03:1.5", unilateral=False)
    assert sim.nonlinear["events"] > 10
    assert set(sim.nonlinear["dampers"]["damper"]["time_in"]) == {
        "jounce", "rebound", "jounce above the knee", "rebound above the knee"}
    _check(sim, X)


def test_a_free_falling_wheels_flight_time_and_landing_speed_are_the_analytic_ones():
    # no damping anywhere: the centre of mass falls freely, the spring oscillates about it
    m = regensus.model("quarter", c_s=0.0, k_e=0.0)
    v = m.values
    M, ms, mt, ks, kt = v["m_s"] + v["m_t"], v["m_s"], v["m_t"], v["k_s"], v["k_t"]
    F0 = M * G
    H = 0.1
    w = np.sqrt(ks * (1 / ms + 1 / mt))

    def z_t(t):  # the wheel: the centre of mass less its share of the stretch r = z_s - z_t
        r = F0 / (mt * w * w) * (1 - np.cos(w * t))
        return H - 0.5 * G * t * t - ms / M * r

    def v_t(t):
        return -G * t - ms / M * F0 / (mt * w) * np.sin(w * t)

    landing = brentq(lambda t: z_t(t) - F0 / kt, 1e-3, 0.5)  # the undeformed tire meets it
    sim = switched(m, _flat(0.4), speed=10.0, ct_at="value:0", tire_contact="unilateral",
                   initial=([H, H], [0.0, 0.0]))
    sw = sim.nonlinear["switches"]
    first = sw["to"].index("contact")
    # the landing is bracketed to dt / 2^18 = 3.8 ns (after the crossing): within 40 ns
    assert 0.0 <= sw["time"][first] - landing < 4e-8
    # its speed, within the bracket times the wheel's acceleration (~100 m/s^2): 1e-6 m/s
    assert abs(sw["q_dot"][first][1] - v_t(landing)) < 1e-5
    # the flight itself at the samples before the landing: exact (rounding)
    before = sim.t < landing
    assert np.max(np.abs(sim.q[before, 1] - z_t(sim.t[before]))) < 1e-12


@pytest.mark.parametrize("name", ["quarter", "half", "full"])
def test_with_nothing_engaged_the_run_equals_the_linear_time_domain(name):
    """Both runs are exact for the held road, by different matrix exponentials and
    recursions (the hold's modal lfilter): they differ by rounding, measured about 1e-13
    relative, so 1e-10 leaves a margin of 1000 (1e-9 for the accelerations, a difference of
    two evaluations of the equations of motion)."""
    # stops that never engage, symmetric dampers, a tire that never lifts: today's hold
    m = regensus.model(name, stop_gap=0.5, stop_gap_rebound=0.5, k_stop=1e5)
    lin = regensus.model(name)
    rng = np.random.default_rng(7)
    t = 1e-3 * np.arange(1501)
    u = np.cumsum(rng.normal(0, 2e-4, (t.size, len(m.inputs))), axis=0)  # a rough road
    u -= u[0]  # from the rest at height 0 (the hold's rest has q' = M^-1 C_u u there)
    c_t = 300.0
    sim = run_switched(m, t, u, tire_contact="unilateral", c_t=c_t)
    ref = hold(lin, t, u, c_t=c_t)
    assert sim.nonlinear["events"] == 0
    assert np.max(np.abs(sim.q - ref.q)) < 1e-10 * np.max(np.abs(ref.q))
    assert np.max(np.abs(sim.q_dot - ref.q_dot)) < 1e-10 * np.max(np.abs(ref.q_dot))
    for e in lin.elements:
        if e.kind != "spring":
            assert abs(sim.energy[e.name] - ref.energy[e.name]) < 1e-10 * ref.energy["e_in"]
    # the road's work, with the static loads' (the weight's potential is booked beside it)
    static = sum(static_wheel_load(lin, tr) * (u[-1, j] - u[0, j])
                 for j, tr in enumerate(lin.tires()))
    assert abs(sim.energy["e_in"] - static - ref.energy["e_in"]) < 1e-10 * ref.energy["e_in"]
    # the accelerations, from the equations of motion, equal the linear run's
    lin_sim = regensus.simulate(lin, SampledRoad(t, u[:, 0], "u"),
                                speed=10.0, ct_at=f"value:{c_t}") if name == "quarter" else None
    if lin_sim is not None:
        assert np.max(np.abs(sim.body_acc - lin_sim.body_acc)) < 1e-9 * np.max(
            np.abs(lin_sim.body_acc))


@pytest.mark.parametrize("name", ["half", "full"])
def test_the_books_balance_with_every_element_on_a_crg_road(name):
    """Every book is an exact integral of the same exact trajectory: the residual is rounding,
    measured about 1e-15 of the throughput; 1e-9 is the issue's bound."""
    m = regensus.model(name, stop_gap=0.03, stop_gap_rebound=0.04, k_stop=8e4, c_stop=600.0,
                       c_s_rebound=2800.0, v_knee=0.25, knee_slope=0.5)
    trip = regensus.drive(m, "examples/synthetic_class_c.crg", speed=25.0,
                          events=["flat:-0.08:0.8:0.4@40", "round:0.08:0.5@80"],
                          tire_contact="unilateral")
    e, nl = trip.energy, trip.nonlinear
    throughput = e["e_in"] + abs(e["stored_change"])
    assert abs(e["balance_residual"]) < 1e-9 * throughput
    assert any(t["lift_offs"] for t in nl["tires"].values())
    assert any(s["engagements"] for s in nl["stops"].values())
    # the parts: every dissipation is positive but the contact exchange, which is the law's
    assert e["e_cs"] > 0 and e["e_ct"] > 0 and e["e_out"] > 0 and e["e_stop"] > 0
    for t in nl["tires"].values():
        assert t["contact_energy"] == pytest.approx(t["released_at_lift_off"]
                                                    - t["taken_at_landing"])
    assert 0 < nl["nonlinear_time_share"] <= 1
    s = trip.summary()
    json.dumps(s)  # JSON-ready, the switches' log left out
    assert "switches" not in s["nonlinear"]


def test_statics_give_the_lever_rule_and_an_asymmetric_full_cars_loads():
    """Two solves of the same linear statics, by different formulations: they agree to
    rounding times the condition of the stiffness (about 1e3): 1e-12 on the half car's two
    loads, 1e-10 on the full car's four."""
    half = regensus.model("half")
    v = half.values
    W = (v["m_s"]) * G
    front, rear = half.tires()
    assert static_wheel_load(half, front) == pytest.approx(W * v["b"] / (v["a"] + v["b"])
                                                           + v["m_t_front"] * G, rel=1e-12)
    assert static_wheel_load(half, rear) == pytest.approx(W * v["a"] / (v["a"] + v["b"])
                                                          + v["m_t_rear"] * G, rel=1e-12)
    # an asymmetric full car: stiffer on the left, the centre of mass ahead; an independent
    # solve: the rigid body on four corners of series stiffness k_s k_t / (k_s + k_t)
    car = regensus.model("full", k_s_fl=40000.0, k_s_rl=36000.0, k_t_fr=150000.0, a=1.1)
    v = car.values
    corners = ("fl", "fr", "rl", "rr")
    x = {c: (v["a"] if c[0] == "f" else -v["b"]) for c in corners}
    y = {c: (v["track_front" if c[0] == "f" else "track_rear"] / 2) * (1 if c[1] == "l" else -1)
         for c in corners}
    kc = {c: v[f"k_s_{c}"] * v[f"k_t_{c}"] / (v[f"k_s_{c}"] + v[f"k_t_{c}"]) for c in corners}
    sink = {c: v[f"m_t_{c}"] * G / v[f"k_t_{c}"] for c in corners}  # each wheel's own weight
    A, b = np.zeros((3, 3)), np.array([-v["m_s"] * G, 0.0, 0.0])
    for c in corners:  # a corner's force -k_c (its height + its wheel's sink)
        r = np.array([1.0, x[c], y[c]])
        A += kc[c] * np.outer(r, r)
        b -= kc[c] * sink[c] * r
    z = np.linalg.solve(A, b)  # bounce, pitch, roll of the body
    for tire, c in zip(car.tires(), corners):
        body = -kc[c] * (z[0] + x[c] * z[1] + y[c] * z[2] + sink[c])
        assert static_wheel_load(car, tire) == pytest.approx(body + v[f"m_t_{c}"] * G,
                                                             rel=1e-10)
    total = sum(static_wheel_load(car, t) for t in car.tires())
    assert total == pytest.approx((v["m_s"] + sum(v[f"m_t_{c}"] for c in corners)) * G)


def test_a_vehicle_file_keeps_the_nonlinear_elements(tmp_path):
    from regensus.model.catalogue import load_model, vehicle_file_text

    car = regensus.model("full", stop_gap_front=0.05, k_stop_front=9e4, c_s_rebound=3100.0)
    path = tmp_path / "car.toml"
    path.write_text(vehicle_file_text(car))
    back = load_model(path)
    assert back.nonlinear == car.nonlinear
    assert "stop_gap_fl" in back.table() and "stop_gap_rl" not in back.nonlinear
    assert back.linearised().nonlinear == {}


@pytest.mark.parametrize("changes, message", [
    ({"stop_gap": -0.02, "k_stop": 1e5}, "stop_gap = -0.02 [m] is not allowed"),
    ({"stop_gap": 0.02, "k_stop": 0.0}, "k_stop = 0 [N/m] is not allowed"),
    ({"stop_gap": 0.02}, "needs its stiffness k_stop"),
    ({"k_stop": 1e5}, "give the stop's free play"),
    ({"c_s_rebound": -100.0}, "c_s_rebound = -100 [N·s/m] is not allowed"),
    ({"v_knee": 0.2}, "needs knee_slope"),
    ({"stop_gap": [0.02, 0.03], "k_stop": 1e5}, "take one value"),
])
def test_bad_elements_are_refused_in_one_line(changes, message, tmp_path, capsys):
    with pytest.raises(RegensusInputError, match=message.replace("[", r"\[").replace("]", r"\]")
                       .replace(".", r"\.")):
        regensus.model("quarter", **changes)
    if any(np.ndim(v) for v in changes.values()):
        return
    sets = [a for k, v in changes.items() for a in ("--set", f"{k}={v}")]
    out = tmp_path / "o"
    assert main(["simulate", "--road", "sine:1:0.01:2", *sets, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message.split(" [")[0] in err
    assert not out.exists()


def test_a_run_beyond_its_event_budget_is_stopped_and_writes_nothing(tmp_path, monkeypatch,
                                                                     capsys):
    import regensus.response.nonlinear.run as run

    monkeypatch.setattr(run, "MAX_EVENTS", 5)
    m = regensus.model("quarter", c_s_rebound=2600.0)
    with pytest.raises(RegensusInputError, match="more than 5 switches"):
        switched(m, "sine:2:0.03:1.5")
    out = tmp_path / "o"
    assert main(["simulate", "--road", "sine:2:0.03:1.5", "--set", "c_s_rebound=2600",
                 "--out", str(out)]) == 2
    assert "more than 5 switches" in capsys.readouterr().err
    assert not out.exists()


def test_tire_contact_is_checked_and_a_controller_of_ones_own_is_refused_with_it():
    with pytest.raises(RegensusInputError, match="unknown tire contact 'sticky'"):
        regensus.simulate("quarter", "sine:1:0.01:1", tire_contact="sticky")
    with pytest.raises(RegensusInputError, match="not yet with a controller of your own"):
        regensus.simulate("quarter", "sine:1:0.01:1", tire_contact="unilateral",
                          control="open", controller=(object(), "acc_z_s"))
    with pytest.raises(RegensusInputError, match="initial: q and q_dot need 2"):
        switched("quarter", "sine:1:0.01:1", initial=([0.1], [0.0]))


@pytest.mark.parametrize("name, law, converter", [
    ("quarter", "skyhook:c_sky=2500", {"R_L_min": 2.0, "efficiency": 0.9}),
    ("half", "lqr", {"mode": "active", "i_max": 8.0}),
    ("full", "groundhook-onoff", {"R_L_min": 1.0}),
])
def test_under_control_with_nothing_engaged_the_run_equals_the_controlled_run(name, law,
                                                                               converter):
    """The same held currents and exact steps by two codes (the switched lattice and the
    controlled run's kernel): rounding, measured about 1e-15 relative; 1e-10 leaves 1e5."""
    from regensus.response.control import Converter, controlled

    conv = Converter(**converter)
    m = regensus.model(name, stop_gap=0.5, k_stop=1e5)
    a = switched(m, "bump:round:0.005:0.5@1", speed=10.0, ct_at="wheel-hop",
                 tire_contact="unilateral", control=law, converter=conv)
    b = controlled(regensus.model(name), "bump:round:0.005:0.5@1", law, speed=10.0,
                   ct_at="wheel-hop", converter=conv)
    assert a.nonlinear["events"] == 0
    assert np.max(np.abs(a.q - b.q)) < 1e-10 * np.max(np.abs(b.q))
    assert np.max(np.abs(a.current - b.current)) < 1e-10 * np.max(np.abs(b.current))
    for k in ("e_storage", "e_coil", "e_conversion", "e_converter", "e_cs", "e_ct", "e_out"):
        assert abs(a.energy[k] - b.energy[k]) < 1e-10 * b.energy["e_in"], k


def test_a_controlled_trip_with_lift_off_and_stops_keeps_its_books_and_its_limits():
    """Books: exact integrals of one exact trajectory, rounding (about 1e-15); a motor's work
    two ways (the regimes' forms and the held currents' steps) agree to rounding too."""
    from regensus.response.control import Converter

    m = regensus.model("half", stop_gap=0.03, k_stop=8e4, c_stop=600.0, c_s_rebound=2800.0)
    trip = regensus.drive(m, "examples/synthetic_class_c.crg", speed=20.0,
                          events=["flat:-0.08:0.8:0.4@60"], tire_contact="unilateral",
                          control="skyhook:c_sky=2000",
                          converter=Converter(R_L_min=2.0, i_max=6.0, efficiency=0.9))
    e, c, nl = trip.energy, trip.control, trip.nonlinear
    assert any(t["lift_offs"] for t in nl["tires"].values())
    assert any(s["engagements"] for s in nl["stops"].values())
    assert abs(e["books_residual"]) < 1e-9 * e["e_in"]
    assert abs(e["e_out"] - e["e_motor_steps"]) < 1e-9 * e["e_in"]
    assert c["min_electric_power"] >= -1e-9 and c["peak_current"] <= 6.0
    assert 0 < c["e_storage"] < e["e_electric"]  # 90 % of the terminal energy
    s = trip.summary()
    assert s["control"]["law"] == "skyhook" and "nonlinear" in s


def test_cli_simulate_and_drive_report_the_events_and_the_books(tmp_path, capsys):
    assert main(["simulate", "--road", "bump:round:0.08:0.5@1", "--speed", "10",
                 "--tire-contact", "unilateral", "--set", "stop_gap=0.03", "--set",
                 "k_stop=1e5", "--ct-at", "wheel-hop", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    nl = s["nonlinear"]
    assert nl["tires"]["tire"]["lift_offs"] >= 1 and nl["stops"]["stop"]["engagements"] >= 1
    # the books balance to rounding (about 1e-15 of the road's input)
    assert abs(s["energy"]["balance_residual"]) < 1e-9 * s["energy"]["e_in"]
    assert nl["linear"]["pulls_the_road"] is True
    out = tmp_path / "trip"
    assert main(["drive", "--road", "examples/synthetic_class_c.crg", "--model", "half",
                 "--speed", "20", "--bump", "flat:-0.08:0.8:0.4@60", "--tire-contact",
                 "unilateral", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "in the air" in text and "lift-offs" in text and "against the linear model" in text
    summary = json.loads((out / "summary.json").read_text())
    tires = summary["nonlinear"]["tires"]
    assert set(tires) == {"tire_front", "tire_rear"}
    assert all({"time_in_air", "lift_offs"} <= set(t) for t in tires.values())


def test_a_damper_table_of_the_asymmetric_curve_runs_as_the_curve():
    """The same piecewise-linear law given two ways: the runs are the same arithmetic up to
    the table's slopes (rounding of a division, 1e-16 relative), so they agree to 1e-12."""
    from regensus.model.nonlinear import DamperTable

    curve = regensus.model("quarter", c_s_rebound=2600.0)
    c_j = curve.values["c_s"]
    table = DamperTable([-2.0, 0.0, 2.0], [-2.0 * c_j, 0.0, 2.0 * 2600.0])
    tab = regensus.model("quarter", damper_table=table)
    a = regensus.simulate(curve, "sine:2:0.03:1.5")
    b = regensus.simulate(tab, "sine:2:0.03:1.5")
    assert a.nonlinear["events"] == b.nonlinear["events"] > 0
    assert np.max(np.abs(a.q - b.q)) < 1e-12 * np.max(np.abs(a.q))
    assert b.energy["damper"] == pytest.approx(a.energy["damper"], rel=1e-12)


@pytest.mark.parametrize("rows, message", [
    ("-1,-100\n0,0\n0.5,300\n1,200", "the force must not fall"),
    ("0.1,70\n1,600", "must include 0"),
    ("-1,-100\n0,20\n1,200", "the force at 0 m/s is 20 N"),
    ("-1,-100\n0.5,0\n0.2,300", "must increase strictly"),
    ("-1,-100\n0,0\n1,nan", "force_n = nan is not a finite number"),
])
def test_a_bad_damper_table_is_refused_in_one_line(rows, message, tmp_path, capsys):
    path = tmp_path / "damper.csv"
    path.write_text("velocity_mps,force_n\n" + rows + "\n")
    out = tmp_path / "o"
    assert main(["simulate", "--road", "sine:1:0.01:2", "--damper-table", str(path),
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert not out.exists()
    with pytest.raises(RegensusInputError, match="velocity"):
        from regensus.model.nonlinear import DamperTable

        DamperTable([0.0, float("nan")], [0.0, 1.0])


def test_a_vehicle_file_reads_a_damper_table_beside_it_or_inline(tmp_path):
    from regensus.model.catalogue import load_model, vehicle_file_text

    (tmp_path / "front.csv").write_text("velocity_mps,force_n\n-1,-1500\n0,0\n1,2600\n")
    path = tmp_path / "car.toml"
    path.write_text('model = "half"\n[parameters]\ndamper_table_front = "front.csv"\n'
                    'damper_table_rear = { velocity = [-1.0, 0.0, 1.0], force = [-900.0, 0.0, '
                    '1800.0] }\n')
    car = load_model(path)
    assert car.nonlinear["damper_table_front"].force == (-1500.0, 0.0, 2600.0)
    assert car.nonlinear["damper_table_rear"].force == (-900.0, 0.0, 1800.0)
    again = tmp_path / "again.toml"
    again.write_text(vehicle_file_text(car))  # the tables written out: the file stands alone
    assert load_model(again).nonlinear == car.nonlinear
    path.write_text('model = "half"\n[parameters]\ndamper_table_front = "missing.csv"\n')
    with pytest.raises(RegensusInputError, match="missing.csv"):
        load_model(path)


def test_a_trip_along_a_speed_trace_with_lift_off(tmp_path):
    trace = (np.array([0.0, 6.0, 12.0]), np.array([8.0, 22.0, 22.0]))
    trip = regensus.drive("quarter", "examples/synthetic_class_c.crg", speed_trace=trace,
                          events=["flat:-0.08:0.8:0.4@90"], tire_contact="unilateral")
    nl = trip.nonlinear
    assert nl["tires"]["tire"]["lift_offs"] >= 1
    # the books balance to rounding (about 1e-15 of the throughput)
    assert abs(trip.energy["balance_residual"]) < 1e-9 * trip.energy["e_in"]
    assert trip.summary()["nonlinear"]["tires"]["tire"]["time_in_air"] > 0


def test_a_table_and_a_curve_on_one_damper_contradict_and_model_show_lists_the_keys(capsys):
    from regensus.model.nonlinear import DamperTable

    table = DamperTable([-1.0, 0.0, 1.0], [-900.0, 0.0, 1800.0])
    with pytest.raises(RegensusInputError, match="the table replaces the damper's c_s"):
        regensus.model("quarter", damper_table=table, c_s_rebound=100.0)
    assert main(["model", "show", "--model", "half", "--set", "stop_gap=0.05", "--set",
                 "k_stop=1e5", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)["nonlinear"]
    assert shown["stop_gap"]["keys"] == ["stop_gap_front", "stop_gap_rear"]
    assert shown["stop_gap"]["given"] == {"stop_gap_front": 0.05, "stop_gap_rear": 0.05}
    assert set(shown) == {"c_s_rebound", "v_knee", "knee_slope", "stop_gap",
                          "stop_gap_rebound", "k_stop", "c_stop", "damper_table"}
