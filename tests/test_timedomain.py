import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus.io.errors import RegensusInputError
from regensus.output.verify import steady_state_ivp
from regensus.roads.iso8608 import Realisation
from regensus.roads.signals import SineSegment, check_signal, load_road_csv, parse_road


@pytest.fixture
def p400(paper):
    return paper.replace(c_s=400.0)


def test_segments_steady_figures_match_harmonic(p400):
    """Exact sine segments: a segment's window figures are the harmonic solution's once its
    transient has decayed (e^-30 of the slowest mode by 10 s: 1e-4 covers the window's edge)."""
    segs = [SineSegment(1.0, 0.015, 20), SineSegment(4.0, 0.015, 20),
            SineSegment(10.0, 0.005, 20), SineSegment(13.0, 0.005, 20)]
    sim = regensus.simulate(p400, segs)
    assert sim.method.startswith("exact")
    for s in sim.segments:
        assert s["settled"]
        h = regensus.harmonic(p400, s["frequency"], amplitude=s["amplitude"])
        assert s["body_acc_rms"] == pytest.approx(h.body_acc_rms, rel=1e-4)
        assert s["tire_load_rms"] == pytest.approx(h.tire_load_rms, rel=1e-4)
        assert s["stroke_rms"] == pytest.approx(h.stroke_rms, rel=1e-4)
        assert s["eta"] == pytest.approx(h.eta, rel=1e-4)
        assert s["c_t"] == pytest.approx(h.c_t, rel=1e-12)


@pytest.mark.parametrize("name", ["half", "full", "quarter_seat"])
def test_sine_segments_through_a_vehicle_model(name):
    """Sine segments through any model: the steady motor power of a long segment is the
    harmonic solver's (exact segments for one input; the first-order hold at 1 ms for the
    delayed wheels: (2 pi f dt)^2 / 12 ~ 7e-6 at 1.4 Hz, plus the window: 1e-3); two segments
    balance their books and carry the state across the join."""
    m = regensus.model(name)
    sim = regensus.simulate(m, "sine:1.4:0.01:30", speed=20.0)
    motor = m.motors()[-1].name
    last = sim.t >= 20.0
    ref = regensus.harmonic(m, 1.4, amplitude=0.01, speed=20.0)
    assert np.mean(sim.power[motor][last]) == pytest.approx(float(ref.power[motor]), rel=1e-3)
    two = regensus.simulate(m, "sine:1:0.015:5,sine:10:0.005:3", speed=20.0)
    e = two.energy
    assert abs(e["balance_residual"]) < 1e-9 * e["e_in"]
    assert two.t[-1] == pytest.approx(8.0) and np.all(np.isfinite(two.q))
    assert np.max(np.abs(np.diff(two.q_dot[:, 0]))) < 0.05  # no jump of the body's rate


def test_state_carries_across_segments_and_matches_an_ode_solver(p400):
    """The exact segments against DOP853 at rtol 1e-11 on the same state space: 1e-8 m (the
    integrator's error ~1e-11 relative, the position ~1e-2 m) and the transient after the join
    reported as unsettled."""
    from scipy.integrate import solve_ivp

    from regensus.model.statespace import statespace_matrices

    m = regensus.as_model(p400)
    sim = regensus.simulate(m, [SineSegment(1.0, 0.015, 3.0), SineSegment(5.0, 0.01, 2.0)])
    ss = [statespace_matrices(m, c_t=s["c_t"]) for s in sim.segments]

    def rhs(t, x):  # the same road, piece by piece, integrated by a generic solver
        if t < 3.0:
            s, f, Z, tau = ss[0], 1.0, 0.015, t
        else:
            s, f, Z, tau = ss[1], 5.0, 0.01, t - 3.0
        return s.A @ x + s.B @ np.array([Z * np.sin(2 * np.pi * f * tau)])

    first = solve_ivp(rhs, (0, 3.0), np.zeros(4), rtol=1e-11, atol=1e-14, method="DOP853")
    x3 = first.y[:, -1].copy()
    # the velocity-form state p = q' - M^-1 C_u u jumps with the road's height at the join
    # (here 0: both sines start at zero), so it carries over as it is
    second = solve_ivp(rhs, (3.0, 5.0), x3, rtol=1e-11, atol=1e-14, method="DOP853",
                       dense_output=True)
    k = int(round(3.0 / 1e-3))
    np.testing.assert_allclose(sim.q[k], x3[:2], rtol=0, atol=1e-8)
    ref = second.sol(sim.t[k:])
    np.testing.assert_allclose(sim.q[k:, 0], ref[0], rtol=0, atol=1e-8)
    np.testing.assert_allclose(sim.q[k:, 1], ref[1], rtol=0, atol=1e-8)
    assert sim.segments[1]["settled"] is False


def test_first_order_hold_converges_at_second_order(p400):
    """The hold against the exact segments on the same sine: halving dt divides the error by
    4 (order 2), within 10 %."""
    errors = []
    for dt in (2e-3, 1e-3, 5e-4):
        t = np.arange(0.0, 8.0 + dt / 2, dt)
        road = check_signal(t, 0.01 * np.sin(2 * np.pi * 3 * t))
        held = regensus.simulate(p400, road, ct_at="frequency:3")
        exact = regensus.simulate(p400, [SineSegment(3.0, 0.01, 8.0)], dt=dt)
        assert held.method.startswith("first-order hold")
        errors.append(np.max(np.abs(held.q[:, 0] - exact.q[:, 0]))
                      / np.max(np.abs(exact.q[:, 0])))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.1)


def _two_pairs_two_real(rng):
    """A real 6 x 6 system matrix with two complex pairs (-0.5 +- 8j, -2 +- 60j) and two real
    modes (-40, -900, a coil's say), in coordinates mixed by a random matrix."""
    A = np.zeros((6, 6))
    A[0:2, 0:2] = [[-0.5, 8.0], [-8.0, -0.5]]
    A[2:4, 2:4] = [[-2.0, 60.0], [-60.0, -2.0]]
    A[4, 4], A[5, 5] = -40.0, -900.0
    P = rng.normal(size=(6, 6))
    return P @ A @ np.linalg.inv(P)


def test_the_free_response_in_blocks_equals_the_matrix_exponential():
    """``free_response`` (each conjugate pair once, each exponential a block's times a
    step's) against ``expm(A t) x0`` and the direct ``exp(lambda t)``, on a real A with two
    complex pairs and two real modes, 5000 steps of 1 ms. The error estimate: the phases
    ``lambda t`` are rounded to eps |lambda| t (up to 1.1e-16 * 60 * 5 s ~ 3e-14 rad), times
    cond(V) (19): ~6e-13 of the state's size (1.4e-15 measured); asserted at 1e-11."""
    from scipy.linalg import expm

    from regensus.response.timedomain.exact import free_response

    rng = np.random.default_rng(11)
    A = _two_pairs_two_real(rng)
    lam, V = np.linalg.eig(A)
    assert np.sum(lam.imag == 0) == 2
    x0 = rng.normal(size=6)
    c = np.linalg.solve(V, x0)
    dt, steps = 1e-3, 5000
    got = free_response(lam, V, c, dt, steps)
    assert got.shape == (steps + 1, 6) and got.dtype == float
    tau = np.arange(steps + 1) * dt
    direct = ((np.exp(np.outer(tau, lam)) * c) @ V.T).real
    scale = np.abs(direct).max()
    np.testing.assert_allclose(got, direct, rtol=0, atol=1e-11 * scale)
    for j in (0, 1, 63, 64, 65, 1234, steps):
        np.testing.assert_allclose(got[j], expm(A * tau[j]) @ x0, rtol=0, atol=1e-11 * scale)


def test_the_modal_recursion_equals_a_plain_loop():
    """x[k+1] = Phi x[k] + w[k], run mode by mode with each conjugate pair once, against the
    plain loop, on a real Phi with two complex pairs and two real modes (a coil's, say) over
    5000 steps. The roundings of the slowest mode (|lambda| = 1 - 5e-4) are remembered for
    some 2000 steps, so the two differ by up to cond(V) (14) * 2000 * 1.1e-16 ~ 3e-12 of the
    state's size (1.4e-12 measured); asserted at 1e-10."""
    from scipy.linalg import expm

    from regensus.response.timedomain.hold import linear_recursion

    rng = np.random.default_rng(7)
    Phi = expm(_two_pairs_two_real(rng) * 1e-3)
    assert np.sum(np.linalg.eigvals(Phi).imag == 0) == 2
    w = rng.normal(size=(5000, 6))
    x0 = rng.normal(size=6)
    plain = np.empty((5001, 6))
    plain[0] = x0
    for k in range(5000):
        plain[k + 1] = Phi @ plain[k] + w[k]
    got = linear_recursion(Phi, x0, w)
    assert got.dtype == float
    np.testing.assert_allclose(got, plain, rtol=0, atol=1e-10 * np.abs(plain).max())


@pytest.mark.parametrize("kind", ["exact", "hold", "inductance", "general"])
def test_energy_books_balance(p400, kind):
    """The books are exact integrals of the road as solved (Van Loan for the hold, the closed
    forms for the segments): residuals at rounding, 1e-9 of the road's energy."""
    if kind == "hold":
        sim = regensus.simulate(p400, "sweep:0.5:12:0.01:10", dt=5e-4)
    elif kind == "exact":
        sim = regensus.simulate(p400, "sine:2:0.015:5,sine:9:0.005:5", dt=5e-4)
    elif kind == "general":  # the same segments by the hold: the quarter car off its path
        sim = regensus.simulate(p400, "sine:2:0.015:5,sine:9:0.005:5", dt=5e-4,
                                solver="general")
        assert sim.method.startswith("first-order hold")
    else:
        sim = regensus.simulate(p400.replace(R_L=5.0), [SineSegment(6.0, 0.01, 5.0)],
                                dt=2.5e-4, inductance=2e-3)
    e = sim.energy
    assert abs(e["balance_residual"]) < 1e-9 * e["e_in"]
    assert abs(e["electrical_residual"]) < 1e-9 * e["e_in"]
    assert e["e_load"] <= e["e_joule"] + 1e-12 * e["e_in"]


def test_small_inductance_tends_to_the_damper_model(paper):
    p = paper.replace(c_s=400.0, R_L=10.0)
    a = regensus.simulate(p, [SineSegment(3.0, 0.01, 20.0)], dt=5e-4)
    b = regensus.simulate(p, [SineSegment(3.0, 0.01, 20.0)], dt=5e-4, inductance=1e-6)
    # L / R = 5e-8 s: the current lags the EMF by w L / R ~ 1e-6 rad, so 1e-4
    assert b.segments[0]["body_acc_rms"] == pytest.approx(a.segments[0]["body_acc_rms"],
                                                          rel=1e-4)
    # a real inductance (20 mH, L/R = 1 ms) lowers the motor's force at 10 Hz
    c = regensus.simulate(p, [SineSegment(10.0, 0.005, 20.0)], dt=2.5e-4, inductance=2e-2)
    d = regensus.simulate(p, [SineSegment(10.0, 0.005, 20.0)], dt=2.5e-4)
    assert c.segments[0]["p_out"] < d.segments[0]["p_out"]


def test_load_power_from_the_coil_current_matches_the_closed_form(paper):
    """With an inductance the load power is i^2 R_L from the simulated current: it agrees with
    the closed form's p_load = P_out (k_e / k_f) R_L / (R_m + R_L) (the k_e != k_f split)."""
    p = paper.replace(c_s=400.0, R_L=10.0)
    sim = regensus.simulate(p, [SineSegment(3.0, 0.01, 20.0)], dt=2.5e-4, inductance=1e-5)
    h = regensus.harmonic(p, 3.0, amplitude=0.01)
    seg = sim.segments[0]
    assert seg["p_load"] == pytest.approx(h.p_load, rel=1e-3)
    assert seg["p_out"] == pytest.approx(h.p_out, rel=1e-3)
    assert h.p_load < h.p_out * 10 / (10 + 10.16)  # less than the resistive share alone


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_multisine_superposition(name):
    """A road of three sines: each sample is the sum of the lines' steady responses (the same
    arithmetic in another order: 1e-12), and over the common period (1 s) each mean power is
    the sum of the lines' harmonic mean powers."""
    m = regensus.model(name)
    f = np.array([1.0, 4.0, 11.0])
    Z = np.array([0.01, 0.004, 0.002])
    phase = np.array([0.3, -1.0, 2.0])
    t = np.arange(0, 1.0, 1 / 2000)
    real = Realisation(frequency=f, amplitude=Z, phase=phase, t=t, seed=None,
                       random_amplitudes=False, speed=10.0)
    z_g = (Z * np.sin(2 * np.pi * np.outer(t, f) + phase)).sum(1)
    sim = regensus.simulate(m, real)
    h = regensus.harmonic(m, f, amplitude=1.0, speed=10.0)
    dof = m.comfort_dof
    i = m.dofs.index(dof)
    total = np.zeros_like(t)
    for j, (zi, ph) in enumerate(zip(Z, phase)):
        x = h.solution.X[j, i]
        total += (zi * np.exp(1j * ph) / 1j * x * np.exp(2j * np.pi * f[j] * t)).real
    # superposition of the lines' exact steady states: rounding of ~10 sinusoids of amplitude <=
    # 0.02 m, ~1e-17 m; 1e-12 m leaves >= 1e4x
    np.testing.assert_allclose(sim.q[:, i], total, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sim.u[:, 0], z_g, rtol=0, atol=1e-12)
    lines = regensus.harmonic(m, f, amplitude=Z, speed=10.0)
    assert np.mean(sim.p_in) == pytest.approx(
        # the mean powers of the same superposition, summed two ways: ~1e-14 relative; 1e-9 leaves
        # >= 1e4x
        sum(np.mean(p) for p in sim.power.values()), rel=1e-9)
    for e in m.motors():
        # the mean over whole periods of a superposition is the sum of its lines' powers: exact
        # up to rounding of the samples' sum, ~1e-13 relative; 1e-9 leaves >= 1e4x
        assert np.mean(sim.power[e.name]) == pytest.approx(np.sum(lines.power[e.name]),
                                                           rel=1e-9)


def test_single_line_against_an_ode_solver(p400):
    """The closed form's body amplitude against DOP853 settled (rtol 1e-10): 1e-6."""
    ref = steady_state_ivp(p400, 2.0, 0.01)
    h = regensus.harmonic(p400, 2.0, amplitude=0.01)
    assert h.displacement("z_s") == pytest.approx(abs(ref.z_s), rel=1e-6)


@pytest.mark.parametrize("spec, fragment", [
    ("", "road spec is empty"),
    ("sine:1:0.015", "expected sine:F:Z:T"),
    ("sine:1:-0.015:10", "all > 0"),
    ("sine:1:0.015:10,bump:round:0.05:0.5@10", "stand alone"),
    ("chirp:1:2", "road kind 'chirp'"),
    ("bump:round:0.05:0.5", "@X"),
    ("bump:square:0.05:0.5@3", "square"),
])
def test_bad_road_specs(spec, fragment):
    with pytest.raises(RegensusInputError) as exc:
        parse_road(spec, speed=10.0)
    assert fragment in str(exc.value)


def test_signal_validation():
    t = np.arange(0, 1, 0.01)
    with pytest.raises(RegensusInputError, match="time must increase strictly"):
        check_signal(np.r_[t[:5], t[3:]], np.zeros(t.size + 2))
    with pytest.raises(RegensusInputError, match="not finite"):
        check_signal(t, np.r_[np.zeros(t.size - 1), np.nan])
    with pytest.raises(RegensusInputError, match="too coarse"):
        check_signal(t, 0.01 * np.sin(2 * np.pi * 20 * t))
    with pytest.raises(RegensusInputError, match="uniform"):
        check_signal(np.r_[t, 1.5], np.zeros(t.size + 1))
    with pytest.raises(RegensusInputError, match="dt = 0.01 s"):
        regensus.simulate("quarter", [SineSegment(10, 0.01, 1)], dt=0.01)
    with pytest.raises(RegensusInputError, match="scalar parameters"):
        regensus.simulate(regensus.preset().replace(c_s=np.array([1.0, 2.0])), "sine:1:0.01:1")


@pytest.mark.parametrize("road, solver", [("sine:1:0.015:2,sine:6:0.01:2", "general"),
                                          ("bump:round:0.05:1@5", "auto")])
def test_histories_are_each_elements_law_at_every_sample(road, solver):
    """A run's histories, with the tires' damping held per segment (two values) or throughout
    (one): every element's ``k delta + c delta'`` at each sample from the coordinates, and its
    power ``c delta'^2``. The same products in another order: a few roundings, about 1e-15 of
    each history's largest value; 1e-12 is the margin."""
    m = regensus.model("half")
    sim = regensus.simulate(m, road, speed=10.0, solver=solver, ct_at="wheel-hop")
    G, H = m.stacked()
    delta, rate = sim.q @ G.T - sim.u @ H.T, sim.q_dot @ G.T - sim.u_dot @ H.T
    ct = np.broadcast_to(sim.c_t, sim.t.shape)
    assert np.unique(ct).size == (2 if "," in road else 1)
    tires = [i for i, e in enumerate(m.elements) if e.kind == "tire"]
    k_t = np.array([m.values[m.elements[i].keys["k"]] for i in tires])
    force = k_t * delta[:, tires] + ct[:, None] * rate[:, tires]
    np.testing.assert_allclose(sim.tire_force, force, rtol=0, atol=1e-12 * np.abs(force).max())
    load = k_t * delta[:, tires]
    np.testing.assert_allclose(sim.tire_load, load, rtol=0, atol=1e-12 * np.abs(load).max())
    for i, e in enumerate(m.elements):
        if e.kind in ("damper", "tire"):
            c = m.values[e.keys["c"]] if e.kind == "damper" else ct
            p = c * rate[:, i] ** 2
            np.testing.assert_allclose(sim.power[e.name], p, rtol=0, atol=1e-12 * p.max())


def test_road_csv(tmp_path, p400):
    t = np.arange(0, 4, 1e-3)
    path = tmp_path / "road.csv"
    path.write_text("# a road\ntime_s,z_g_m\n" + "\n".join(
        f"{a},{0.01 * np.sin(2 * np.pi * 2 * a)}" for a in t))
    road = load_road_csv(path)
    assert road.dominant_frequency() == pytest.approx(2.0, abs=0.3)
    sim = regensus.simulate(p400, path, ct_at="frequency:2")
    assert sim.segments[0]["body_acc_rms"] > 0
    by_name = regensus.simulate(p400, str(path), ct_at="frequency:2")  # a file's name
    assert np.array_equal(by_name.q, sim.q)
    with pytest.raises(RegensusInputError, match="road file 'nope.csv' does not exist"):
        regensus.simulate(p400, "nope.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,z_g_m\n0,0\n0.001,abc\n")
    with pytest.raises(RegensusInputError, match=":3: expected numbers in time_s, z_g_m"):
        load_road_csv(bad)
    mm = tmp_path / "mm.csv"
    mm.write_text("time_s,z_g_m\n" + "\n".join(f"{a},{15 * np.sin(a)}" for a in t[:50]))
    with pytest.raises(RegensusInputError, match="in mm"):
        load_road_csv(mm)


def test_the_load_as_the_command_line_writes_it():
    """``load`` takes ``--load``'s text: a resistor is every motor's R_L, ``short`` R_L = 0,
    a supercapacitor its Supercap (the same runs, to the bit); a resistor with a control law
    is refused as ``--load`` is."""
    road = "sine:2:0.01:1"
    for text, r_l in (("resistor:5", 5.0), ("short", 0.0)):
        by_text = regensus.simulate("quarter", road, load=text)
        assert by_text.energy == regensus.simulate(regensus.model("quarter", R_L=r_l),
                                                   road).energy
    cap = regensus.simulate("half", road, speed=10.0, load="supercap:0.5,0.05,0")
    same = regensus.simulate("half", road, speed=10.0, load=regensus.Supercap(0.5, 0.05, 0.0))
    assert np.array_equal(cap.v_c, same.v_c)
    with pytest.raises(RegensusInputError, match="^load 'resist:5': use short, resistor:R"):
        regensus.simulate("quarter", road, load="resist:5")
    with pytest.raises(RegensusInputError, match="^load = 5: a Supercap"):
        regensus.simulate("quarter", road, load=5)
    with pytest.raises(RegensusInputError, match="no load or coil inductance"):
        regensus.simulate("quarter", road, load="resistor:5", control="skyhook:c_sky=2000")


def test_supercap_on_a_sampled_road_matches_the_sine_case(paper):
    """The same sine, sampled (a cubic spline of it) or as a segment, through the
    supercapacitor: the figures agree to 1e-5 (two solve_ivp runs at rtol 1e-7 and the
    spline's error ~(2 pi f dt)^4 / 384 ~ 4e-9); the books close to 1e-6 (the integrator's
    tolerance)."""
    t = np.arange(0.0, 3.0 + 1e-9, 1e-3)
    sampled = check_signal(t, 0.01 * np.sin(2 * np.pi * 2 * t))
    cap = regensus.Supercap(capacitance=0.5)
    p = paper.replace(c_s=400.0)
    a = regensus.simulate(p, sampled, load=cap, ct_at="frequency:2")
    b = regensus.simulate(p, [SineSegment(2.0, 0.01, 3.0)], load=cap)
    for key in ("cap_voltage_rms", "body_acc_rms", "tire_load_rms", "p_out"):
        assert a.segments[0][key] == pytest.approx(b.segments[0][key], rel=1e-5), key
    e = a.energy
    assert abs(e["balance_residual"]) < 1e-6 * e["e_in"]
    assert abs(e["electrical_residual"]) < 1e-6 * e["e_electric"]
    assert 0 < e["stored_cap"] < e["e_out"]


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_supercap_on_every_motor_of_any_model(name):
    """A rectifier and supercapacitor behind every motor: the books balance to 1e-6 (the
    integrator's tolerance), mechanical and electrical, and every capacitor charges."""
    m = regensus.model(name)
    sim = regensus.simulate(m, "sweep:1:8:0.01:2", load=regensus.Supercap(), speed=10.0,
                            ct_at="frequency:10")
    e = sim.energy
    assert abs(e["balance_residual"]) < 1e-6 * e["e_in"]
    assert abs(e["electrical_residual"]) < 1e-6 * e["e_electric"]
    assert np.all(sim.cap_voltage[-1] > 0) and sim.cap_voltage.shape[1] == len(m.motors())


def test_cli_simulate(run_cli, tmp_path):
    status, out, err = run_cli("simulate", "--road", "sine:1:0.015:10,sine:10:0.005:5",
                               "--cs", "400", "--json", "--out", tmp_path)
    assert status == 0, err
    d = json.loads(out)
    assert [s["frequency"] for s in d["segments"]] == [1.0, 10.0]
    for key in ("frequency", "amplitude", "body_acc_rms", "tire_load_rms", "p_out", "eta"):
        assert key in d["segments"][0]
    assert "e_in" in d["energy"]
    assert (tmp_path / "fig5_time_domain.png").stat().st_size > 10000
    status, out, err = run_cli("simulate", "--road", "sine:2:0.01:4", "--load",
                               "supercap:0.5,0.05,0", "--json")
    d = json.loads(out)
    assert status == 0 and d["segments"][0]["cap_voltage_rms"] > 0
    assert d["harvested_energy"] > 0


def test_cli_simulate_a_vehicle(run_cli, tmp_path):
    status, out, err = run_cli("simulate", "--model", "half", "--road-class", "C", "--speed",
                               "20", "--duration", "4", "--seed", "3", "--json", "--out",
                               tmp_path / "sim")
    assert status == 0, err
    d = json.loads(out)
    assert d["seed"] == 3 and d["model"] == "half"
    e = d["energy"]
    # exact books of the held road: rounding of the step sums, ~2e-12 relative; 1e-9 leaves >=
    # 1e2x
    assert abs(e["balance_residual"]) < 1e-9 * e["e_in"]
    header = (tmp_path / "sim" / "time_series.csv").read_text().splitlines()[0]
    assert "acceleration.theta [rad/s^2]" in header and "road_rear [m]" in header
    status, out, err = run_cli("simulate", "--model", "half", "--road",
                               "bump:round:0.05:1@10", "--speed", "10", "--json")
    assert status == 0, err
    d = json.loads(out)
    # as above: ~2e-12 relative; 1e-9 leaves >= 1e2x
    assert abs(d["energy"]["balance_residual"]) < 1e-9 * d["energy"]["e_in"]
    assert d["energy"]["motor_rear"] > 0


@pytest.mark.parametrize("args, fragment", [
    (["--road", "sine:1:0.015:10", "--load", "battery"], "use short, resistor"),
    (["--road", "sine:1:0.015:10", "--load", "resistor:-3"], "R >= 0"),
    (["--road", "sine:1:0.015:10", "--inductance", "-1"], "--inductance = -1 H"),
    (["--road", "sine:1:0.015:10", "--load", "supercap:1,0.05"], "C,ESR,V0"),
    (["--road", "sine:1:0.015:10", "--dt", "0.1"], "dt = 0.1 s"),
    (["--road", "sine:1:0.015:10", "--road-file", "x.csv"], "give one road"),
    (["--road", "sweep:1:2:0.01:5", "--ct-at", "frequency:-1"], "ct"),
    (["--model", "half", "--road", "sine:1:0.01:1"], "give a speed"),
    (["--model", "half", "--road-class", "C", "--speed", "20"], "--duration"),
    # options that had been accepted where they mean nothing, and dropped
    (["--road", "sine:1:0.015:10", "--seed", "3"], "--seed applies with --road-class only"),
    (["--road", "sine:1:0.015:10", "--duration", "5"], "--duration applies with a bump road"),
    (["--road", "sine:1:0.015:10", "--window", "0.3"], "--window applies with --load supercap"),
])
def test_cli_simulate_bad_input(run_cli, tmp_path, args, fragment):
    assert_bad_input(*run_cli("simulate", *args, "--out", tmp_path / "o", cwd=tmp_path),
                     fragment)
    assert not (tmp_path / "o").exists()


def test_cli_supercap_with_a_road_file(run_cli, tmp_path):
    t = np.arange(0, 3, 1e-3)
    path = tmp_path / "road.csv"
    path.write_text("time_s,z_g_m\n" + "\n".join(
        f"{a},{0.01 * np.sin(2 * np.pi * 3 * a)}" for a in t))
    status, out, err = run_cli("simulate", "--road-file", path, "--load", "supercap:0.5,0.05,0",
                               "--json", "--out", tmp_path / "o")
    assert status == 0, err
    d = json.loads(out)
    assert d["segments"][0]["frequency"] == pytest.approx(3.0, abs=0.4)
    assert d["harvested_energy"] > 0
    header = (tmp_path / "o" / "time_series.csv").read_text().splitlines()[0]
    assert "cap_voltage" in header


def test_a_bump_holds_the_tires_law_at_the_wheel_hop_by_default(tmp_path):
    """A bump has no dominant spectral line: its largest lies near one over the run's length
    (0.3 Hz here), below the law's band, where ``c_t`` would be forty times the wheel hop's.
    ``dominant`` holds the law at the wheel hop there, as on a road of sines; a sampled record
    keeps its dominant line."""
    import warnings

    m = regensus.model("half")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no extrapolation of the tire law
        sim = regensus.simulate(m, "bump:round:0.05:1@5", speed=10.0)
    hop = regensus.simulate(m, "bump:round:0.05:1@5", speed=10.0, ct_at="wheel-hop")
    assert "wheel-hop" in sim.method
    np.testing.assert_array_equal(sim.c_t, hop.c_t)
    assert sim.energy["e_ct"] == hop.energy["e_ct"]
    t = np.arange(0, 4, 1e-3)
    path = tmp_path / "road.csv"
    path.write_text("time_s,z_g_m\n" + "\n".join(
        f"{a},{0.01 * np.sin(2 * np.pi * 3 * a)}" for a in t))
    rec = regensus.simulate("quarter", str(path))
    assert "dominant frequency 3" in rec.method
