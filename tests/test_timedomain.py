import numpy as np
import pytest

from conftest import assert_bad_input
from regensus import harmonic_response
from regensus.io.errors import RegensusInputError
from regensus.output.verify import steady_state_ivp
from regensus.response.timedomain import multisine_response, simulate_segments, simulate_signal
from regensus.roads.signals import SineSegment, check_signal, load_road_csv, parse_road


@pytest.fixture
def p400(paper):
    return paper.replace(c_s=400.0)


def test_segments_steady_rms_match_harmonic(p400):
    segs = [SineSegment(1.0, 0.015, 20), SineSegment(4.0, 0.015, 20),
            SineSegment(10.0, 0.005, 20), SineSegment(13.0, 0.005, 20)]
    sim = simulate_segments(p400, segs, dt=1e-3)
    for s in sim.segments:
        assert s["settled"]
        h = harmonic_response(p400, s["frequency"], s["amplitude"])
        assert s["body_acc_rms"] == pytest.approx(h.body_acc_rms, rel=1e-4)
        assert s["tire_load_rms"] == pytest.approx(h.tire_load_rms, rel=1e-4)
        assert s["stroke_rms"] == pytest.approx(h.stroke_rms, rel=1e-4)
        assert s["eta"] == pytest.approx(h.eta, rel=1e-4)
        assert s["c_t"] == pytest.approx(h.c_t, rel=1e-12)


def test_state_carries_across_segments_and_matches_an_ode_solver(p400):
    sim = simulate_segments(p400, [SineSegment(1.0, 0.015, 3.0), SineSegment(5.0, 0.01, 2.0)],
                            dt=1e-3)
    from scipy.integrate import solve_ivp

    from regensus.response.timedomain import linear_model
    c_t = [s["c_t"] for s in sim.segments]
    models = [linear_model(p400, c) for c in c_t]

    def rhs(t, x):  # the same road, piece by piece, integrated by a generic solver
        if t < 3.0:
            m, f, Z, tau = models[0], 1.0, 0.015, t
        else:
            m, f, Z, tau = models[1], 5.0, 0.01, t - 3.0
        w = 2 * np.pi * f
        return m.A @ x + m.B @ np.array([Z * np.sin(w * tau), Z * w * np.cos(w * tau)])

    first = solve_ivp(rhs, (0, 3.0), np.zeros(4), rtol=1e-11, atol=1e-14, method="DOP853")
    second = solve_ivp(rhs, (3.0, 5.0), first.y[:, -1], rtol=1e-11, atol=1e-14,
                       method="DOP853", dense_output=True)
    k = int(round(3.0 / 1e-3))
    np.testing.assert_allclose([sim.z_s[k], sim.z_t[k], sim.v_s[k], sim.v_t[k]],
                               first.y[:, -1], rtol=1e-6, atol=1e-10)
    t2 = sim.t[k:]
    ref = second.sol(t2)
    np.testing.assert_allclose(sim.z_s[k:], ref[0], rtol=0, atol=1e-8)
    np.testing.assert_allclose(sim.v_t[k:], ref[3], rtol=0, atol=1e-6)
    # the transient at the start of the second segment is real and reported as unsettled
    assert sim.segments[1]["settled"] is False


def test_first_order_hold_converges_at_second_order(p400):
    errors = []
    for dt in (2e-3, 1e-3, 5e-4):
        t = np.arange(0.0, 8.0 + dt / 2, dt)
        road = check_signal(t, 0.01 * np.sin(2 * np.pi * 3 * t))
        foh = simulate_signal(p400, road, "frequency:3")
        exact = simulate_segments(p400, [SineSegment(3.0, 0.01, 8.0)], dt)
        errors.append(np.max(np.abs(foh.z_s - exact.z_s)) / np.max(np.abs(exact.z_s)))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # halving dt divides the error by 4 (order 2), within 10 %
    np.testing.assert_allclose(rates, 2.0, atol=0.1)


@pytest.mark.parametrize("kind", ["exact", "foh", "inductance"])
def test_energy_balance(p400, kind):
    if kind == "foh":
        sim = simulate_signal(p400, parse_road("sweep:0.5:12:0.01:10", 5e-4), "dominant")
        tol = 2e-4  # second-order quadrature of the step-wise powers at 0.5 ms
    elif kind == "exact":
        sim = simulate_segments(p400, parse_road("sine:2:0.015:5,sine:9:0.005:5"), 5e-4)
        tol = 2e-5
    else:
        sim = simulate_segments(p400.replace(R_L=5.0), [SineSegment(6.0, 0.01, 5.0)], 2.5e-4,
                                inductance=2e-3)
        tol = 2e-5
    e = sim.energy_totals()
    assert abs(e["balance_residual"]) < tol * e["e_in"]


def test_small_inductance_tends_to_the_damper_model(paper):
    p = paper.replace(c_s=400.0, R_L=10.0)
    a = simulate_segments(p, [SineSegment(3.0, 0.01, 20.0)], 5e-4)
    b = simulate_segments(p, [SineSegment(3.0, 0.01, 20.0)], 5e-4, inductance=1e-6)
    assert b.segments[0]["body_acc_rms"] == pytest.approx(a.segments[0]["body_acc_rms"],
                                                          rel=1e-4)
    # a real inductance (20 mH, L/R = 1 ms) lowers the motor's force at 10 Hz
    c = simulate_segments(p, [SineSegment(10.0, 0.005, 20.0)], 2.5e-4, inductance=2e-2)
    d = simulate_segments(p, [SineSegment(10.0, 0.005, 20.0)], 2.5e-4)
    assert c.segments[0]["p_out"] < d.segments[0]["p_out"]


def test_multisine_superposition(p400):
    f = np.array([1.0, 4.0, 11.0])
    Z = np.array([0.01, 0.004, 0.002])
    phase = np.array([0.3, -1.0, 2.0])
    t = np.linspace(0, 3, 3001)
    ms = multisine_response(p400, f, Z, phase, t)
    # line by line equals the sum of single-line steady responses
    total = np.zeros_like(t)
    for fi, zi, ph in zip(f, Z, phase):
        h = harmonic_response(p400, fi, 1.0)
        zs, _ = h.complex_amplitudes()
        total += (zi * np.exp(1j * ph) / 1j * zs * np.exp(2j * np.pi * fi * t)).real
    np.testing.assert_allclose(ms["z_s"], total, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ms["z_g"], (Z * np.sin(2 * np.pi * np.outer(t, f) + phase)).sum(1),
                               atol=1e-12)
    # mean power balance over the common period (1 s): in = damper + motor + tire, and each
    # mean equals the sum of the lines' closed-form mean powers
    one = t <= 1.0

    def mean(y):
        return np.trapezoid(y[one], t[one])

    lines = harmonic_response(p400, f, Z)
    assert mean(ms["p_in"]) == pytest.approx(
        mean(ms["p_cs"]) + mean(ms["p_out"]) + mean(ms["p_ct"]), rel=1e-9)
    assert mean(ms["p_ct"]) == pytest.approx(np.sum(lines.p_ct), rel=1e-9)
    assert mean(ms["p_out"]) == pytest.approx(np.sum(lines.p_out), rel=1e-9)


def test_single_line_time_signal_against_ivp(p400):
    ref = steady_state_ivp(p400, 2.0, 0.01)
    ms = multisine_response(p400, [2.0], [0.01], [0.0], np.linspace(0, 0.5, 2001))
    amp = np.max(np.abs(ms["z_s"]))
    assert amp == pytest.approx(abs(ref.z_s), rel=1e-4)


@pytest.mark.parametrize("spec, fragment", [
    ("", "road spec is empty"),
    ("sine:1:0.015", "expected sine:F:Z:T"),
    ("sine:1:-0.015:10", "all > 0"),
    ("sine:1:0.015:10,bump:0.05:0.5:10:2", "stand alone"),
    ("chirp:1:2", "road kind 'chirp'"),
])
def test_bad_road_specs(spec, fragment):
    with pytest.raises(RegensusInputError) as exc:
        parse_road(spec)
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
        simulate_segments(__import__("regensus").preset(), [SineSegment(10, 0.01, 1)], 0.01)


def test_road_csv(tmp_path, p400):
    t = np.arange(0, 4, 1e-3)
    path = tmp_path / "road.csv"
    path.write_text("# a road\ntime_s,z_g_m\n" + "\n".join(
        f"{a},{0.01 * np.sin(2 * np.pi * 2 * a)}" for a in t))
    road = load_road_csv(path)
    assert road.dominant_frequency() == pytest.approx(2.0, abs=0.3)
    sim = simulate_signal(p400, road, "frequency:2")
    assert sim.segments[0]["body_acc_rms"] > 0
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,z_g_m\n0,0\n0.001,abc\n")
    with pytest.raises(RegensusInputError, match=":3: expected numbers in time_s, z_g_m"):
        load_road_csv(bad)
    mm = tmp_path / "mm.csv"
    mm.write_text("time_s,z_g_m\n" + "\n".join(f"{a},{15 * np.sin(a)}" for a in t[:50]))
    with pytest.raises(RegensusInputError, match="in mm"):
        load_road_csv(mm)


def test_cli_simulate(run_cli, tmp_path):
    import json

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


@pytest.mark.parametrize("args, fragment", [
    (["--road", "sine:1:0.015:10", "--load", "battery"], "use short, resistor"),
    (["--road", "sine:1:0.015:10", "--load", "resistor:-3"], "R >= 0"),
    (["--road", "sine:1:0.015:10", "--inductance", "-1"], "--inductance = -1 H"),
    (["--road", "sine:1:0.015:10", "--load", "supercap:1,0.05"], "C,ESR,V0"),
    (["--road", "sine:1:0.015:10", "--dt", "0.1"], "dt = 0.1 s"),
    (["--road", "sine:1:0.015:10", "--road-file", "x.csv"], "give one road"),
    (["--road", "sweep:1:2:0.01:5", "--ct-rule", "frequency:-1"], "ct rule"),
])
def test_cli_simulate_bad_input(run_cli, tmp_path, args, fragment):
    assert_bad_input(*run_cli("simulate", *args, "--out", tmp_path / "o"), fragment)
    assert not (tmp_path / "o").exists()


def test_load_power_from_the_coil_current_matches_the_closed_form(paper):
    """With an inductance the load power is i^2 R_L from the simulated current: it agrees with
    the closed form's p_load = P_out (k_e / k_f) R_L / (R_m + R_L) (the k_e != k_f split)."""
    p = paper.replace(c_s=400.0, R_L=10.0)
    sim = simulate_segments(p, [SineSegment(3.0, 0.01, 20.0)], 2.5e-4, inductance=1e-5)
    h = harmonic_response(p, 3.0, 0.01)
    seg = sim.segments[0]
    assert seg["p_load"] == pytest.approx(h.p_load, rel=1e-3)
    assert seg["p_out"] == pytest.approx(h.p_out, rel=1e-3)
    assert h.p_load < h.p_out * 10 / (10 + 10.16)  # less than the resistive share alone


def test_supercap_on_a_sampled_road_matches_the_sine_case(paper):
    from regensus.response.harvester import Supercap, simulate_supercap_road

    t = np.arange(0.0, 6.0 + 1e-9, 1e-3)
    sampled = check_signal(t, 0.01 * np.sin(2 * np.pi * 2 * t))
    cap = Supercap(capacitance=0.5)
    a = simulate_supercap_road(paper.replace(c_s=400.0), sampled, cap, ct_rule="frequency:2")
    b = simulate_supercap_road(paper.replace(c_s=400.0), [SineSegment(2.0, 0.01, 6.0)], cap)
    for key in ("cap_voltage_rms", "body_acc_rms", "tire_load_rms", "p_out"):
        assert a["segments"][0][key] == pytest.approx(b["segments"][0][key], rel=1e-5), key
    books = a["energy_books"]
    assert books["e_in"] == pytest.approx(books["e_cs"] + books["e_ct"] + books["w_motor"]
                                          + books["stored_mech"], rel=1e-6)
    assert 0 < a["recovery_efficiency_to_capacitor"] < 1


def test_cli_supercap_with_a_road_file(run_cli, tmp_path):
    import json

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
    assert "cap_voltage [V]" in header
