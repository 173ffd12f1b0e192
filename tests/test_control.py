"""Controlled regenerative suspensions: the laws, the converter's limits, the exact stepping and
its books, against independent paths (#20)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import regensus
from regensus import RegensusInputError
from regensus.cli import main
from regensus.response.control import Converter, controlled, law
from regensus.roads.iso8608 import realise


@pytest.fixture(scope="module")
def road_c():
    """A short seeded class C road at 20 m/s (lines up to 50 Hz)."""
    return realise("C", speed=20.0, duration=8.0, sample_rate=1000.0, seed=4)


def test_the_plant_with_motor_inputs_pushes_k_f_i_against_the_stroke():
    """``inputs="road+motor"``: the motor's column of B is ``-M^-1 G_m^T k_f`` (quarter car:
    -k_f / m_s on the body's rate, +k_f / m_t on the wheel's): one division and a matrix
    inverse of a diagonal mass matrix, so rounding of a few ulp, 1e-14 relative."""
    m = regensus.model("quarter")
    v = m.values
    ss = regensus.to_statespace(m, inputs="road+motor")
    assert list(ss.input_labels) == ["road", "i_motor"]
    B = np.asarray(ss.B)
    assert B[2, 1] == pytest.approx(-v["k_f"] / v["m_s"], rel=1e-14)
    assert B[3, 1] == pytest.approx(v["k_f"] / v["m_t"], rel=1e-14)
    # the motors left the damping matrix: the body's rate row holds c_s alone
    assert np.asarray(ss.A)[2, 2] == pytest.approx(-v["c_s"] / v["m_s"], rel=1e-14)


def test_the_lqr_gain_equals_python_controls_on_matrices_built_by_hand():
    """The quarter car's LQR design written out here from the equations of motion (state
    ``[z_s, z_t, p_s, p_t, u]``, ``p_t = z_t' - c_t u / m_t``), solved by ``control.lqr``: the
    gain regensus uses equals it to 1e-9 (both solve the same Riccati equation; its condition
    here is below 1e4, so rounding stays near 1e-12)."""
    import control

    from regensus.model.statespace import statespace_matrices
    from regensus.response.control.laws import LQR_ROAD_CORNER, lqr_gain

    m = regensus.model("quarter")
    v = m.values
    the_law = law("lqr", comfort=2.0, road=0.5, travel=0.3, power=0.7, current=0.01)
    ss = statespace_matrices(m, 12.0, inputs="road+motor")
    ms, mt, ks, kt, cs, kf, ke, Rm = (v[k] for k in ("m_s", "m_t", "k_s", "k_t", "c_s", "k_f",
                                                     "k_e", "R_m"))
    ct = ss.c_t
    r = ct / mt  # z_t' = p_t + r u
    # rows of p_s' and p_t' over [z_s, z_t, p_s, p_t, u] and the current
    ps = np.array([-ks, ks, -cs, cs, cs * r]) / ms
    pt = np.array([ks, -ks - kt, cs, -cs - ct, -cs * r + kt - ct * r]) / mt
    A = np.zeros((5, 5))
    A[0, 2] = 1.0
    A[1, 3], A[1, 4] = 1.0, r
    A[2], A[3] = ps, pt
    A[4, 4] = -2 * np.pi * LQR_ROAD_CORNER
    B = np.array([[0.0], [0.0], [-kf / ms], [kf / mt], [0.0]])
    g = 9.80665
    static = (ms + mt) * g
    rows = [ps, np.array([0, kt, 0, 0, -kt]) / static, np.array([1, -1, 0, 0, 0]) / 0.01]
    drows = [np.array([-kf / ms]), np.array([0.0]), np.array([0.0])]
    W = np.diag([2.0, 0.5, 0.3])
    Cz, Dz = np.array(rows), np.array(drows)
    vel = np.array([0, 0, 1, -1, -r])  # the stroke velocity z_s' - z_t'
    Q = Cz.T @ W @ Cz
    N = Cz.T @ W @ Dz - 0.5 * 0.7 / 100.0 * ke * vel[:, None]
    R = Dz.T @ W @ Dz + 0.01 + 0.7 / 100.0 * Rm
    K_ref, _, _ = control.lqr(A, B, Q, R, N)
    K = lqr_gain(m, ss, the_law)["K"]
    assert np.allclose(K, K_ref, rtol=1e-9, atol=1e-9 * np.abs(K_ref).max())


def test_a_zero_gain_skyhook_is_the_open_coil_damper(road_c):
    """``skyhook:c_sky=0`` sets no current: the run equals the first-order hold of the model
    whose motors work into R_L = 1e9 Ω (c_eq 5e-6 N·s/m beside c_s = 1000: a relative change
    near 5e-9 of the response, so 1e-6 holds with a margin of 200)."""
    m = regensus.model("quarter")
    sim = controlled(m, road_c, "skyhook:c_sky=0", speed=20.0, ct_at="frequency:10")
    assert sim.control["peak_current"] == 0.0
    ref = regensus.simulate(m.replace(R_L=1e9), _sampled(sim), ct_at="frequency:10",
                            solver="general")
    assert np.allclose(sim.q, ref.q, rtol=0, atol=1e-6 * np.abs(ref.q).max())
    assert sim.energy["e_cs"] == pytest.approx(ref.energy["e_cs"], rel=1e-6)


def _sampled(sim):
    from regensus.roads.signals import SampledRoad

    return SampledRoad(t=sim.t, z_g=sim.u[:, 0])


def test_a_fixed_resistor_converges_to_the_passive_run_at_first_order_in_the_rate():
    """``passive:R_L=R_m`` samples the current and holds it (a delay of half a step on
    average): its error against the exact passive run is ``a dt + b dt^2 + O(dt^3)``. So each
    halving of the step halves it (the finest ratio within 0.1 of 2: the dt^2 term is 3 % of
    it there), and the Richardson combination ``2 e(dt/2) - e(dt)``, of order dt^2, falls by 4
    per halving (within 0.6: the dt^3 term is a few % of it)."""
    m = regensus.model("quarter", R_L=10.16)
    errors = []
    road = "sine:3:0.01:4"
    for rate in (2000.0, 4000.0, 8000.0, 16000.0):
        sim = controlled(m, road, "passive", control_rate=rate, ct_at="frequency:3")
        ref = regensus.simulate(m, road, dt=1.0 / rate, solver="general")
        errors.append((sim.energy["e_out"] - ref.energy["e_out"]) / ref.energy["e_out"])
    e = np.array(errors)
    assert abs(e[-2] / e[-1] - 2.0) < 0.1, e
    richardson = 2 * e[1:] - e[:-1]
    assert np.all(np.abs(richardson[:-1] / richardson[1:] - 4.0) < 0.6), (e, richardson)
    assert abs(e[-1]) < 1e-4


def test_a_sine_road_with_the_passive_resistor_equals_the_harmonic_solution():
    """The quarter car on a 2 Hz sine with ``passive:R_L=20`` at 20 kHz: the steady RMS body
    acceleration over the last second equals ``harmonic``'s. The held current lags half a step,
    a relative error of about w dt / 2 x (the motor's share of the damping) = 1.6e-4 x 0.3;
    the sampled sine's hold adds (w dt)^2 / 12 < 1e-6; 2e-3 is a margin of 40."""
    m = regensus.model("quarter", R_L=20.0)
    sim = controlled(m, "sine:2:0.01:10", "passive", control_rate=20000.0,
                     ct_at="frequency:2")
    h = regensus.harmonic(m, 2.0, amplitude=0.01)
    last = sim.t >= 9.0
    acc = sim.body_acc[last]
    assert np.sqrt(np.mean(acc ** 2)) == pytest.approx(float(h.body_acc_rms), rel=2e-3)


@pytest.mark.parametrize("model", ["quarter", "half", "full"])
def test_every_law_balances_its_books_and_a_semi_active_motor_never_supplies_power(road_c,
                                                                                   model):
    """Every law, semi-active with a current limit, and the LQR active through a lossy
    converter with a power limit: the books balance to 1e-9 of the road's energy (they are
    exact integrals: rounding is near 1e-13); semi-active, the terminal power at every sample
    is >= 0 (to rounding, 1e-9 of the peak) and every |i| <= i_max."""
    conv = Converter(i_max=1.5, R_L_min=2.0)
    for name in ("passive", "load-matching", "skyhook", "skyhook-onoff", "groundhook",
                 "groundhook-onoff", "hybrid", "lqr"):
        sim = controlled(model, road_c, name, speed=20.0, converter=conv, duration=4.0)
        c, e = sim.control, sim.energy
        assert abs(e["books_residual"]) < 1e-9 * e["e_in"], name
        assert abs(e["electrical_residual"]) < 1e-9 * e["e_in"], name
        assert c["min_electric_power"] >= -1e-9 * max(c["peak_electric_power"], 1e-12), name
        assert c["peak_current"] <= 1.5 * (1 + 1e-12), name
    active = Converter(mode="active", efficiency=0.9, power_max=200.0)
    sim = controlled(model, road_c, "lqr:power=2", speed=20.0, converter=active, duration=4.0)
    e = sim.energy
    assert abs(e["books_residual"]) < 1e-9 * e["e_in"]
    assert e["e_converter"] >= 0
    assert sim.control["peak_electric_power"] <= 200.0 * (1 + 1e-12)


def test_a_controller_of_your_own_is_added_to_the_law(road_c):
    """A static python-control controller from the stroke velocity to the current, with gain
    ``k_e / (R_m + R_L)``, on the open coils equals the passive law into R_L, to rounding."""
    import control

    m = regensus.model("quarter")
    v = m.values
    RL = 15.0
    gain = control.ss([], [], [], [[v["k_e"] / (v["R_m"] + RL)]])
    own = controlled(m, road_c, "open", speed=20.0, controller=(gain, "velocity_suspension"),
                     duration=3.0)
    ref = controlled(m, road_c, f"passive:R_L={RL}", speed=20.0, duration=3.0)
    assert np.allclose(own.current, ref.current, rtol=1e-12, atol=1e-12)
    assert own.control["measurements"] == ["velocity_suspension"]


def test_the_comparison_runs_every_law_on_the_same_roads():
    """``control``: each law's sweep on the same seeds, the passive sweep added as the
    reference; the load-matching point lies on the passive sweep's curve at R_L = R_m (the
    same arithmetic on the same road: equal to rounding, 1e-12 relative)."""
    m = regensus.model("quarter", R_L=10.16)
    Rm = m.values["R_m"]
    cmp = regensus.control(m, "C", speed=20.0, laws=("load-matching", "skyhook"),
                           gains={"passive": [Rm], "skyhook": [200.0, 800.0]}, seeds=2,
                           duration=6.0)
    assert cmp.laws == ["passive", "load-matching", "skyhook"]
    assert len(cmp.runs) == (1 + 1 + 2) * 2
    front = cmp.front("passive")
    matched = cmp.front("load-matching")
    assert matched["p_storage"][0] == pytest.approx(front["p_storage"][0], rel=1e-12)
    assert cmp.road["seeds"] == [0, 1]
    ds = cmp.to_xarray()
    assert ds["p_storage"].attrs["units"] == "W"
    assert list(cmp.to_dataframe()["law"]) == ["passive", "load-matching", "skyhook",
                                               "skyhook"]


def test_cli_control_compare_and_simulate_control(tmp_path, capsys):
    """The commands end to end. The books are exact integrals (rounding near 1e-13 of the
    throughput, so 1e-9 is a wide margin); the clip bounds the current exactly, and its
    terminal power at a sample is R_L i^2 >= 0 up to rounding (1e-9 W)."""
    out = tmp_path / "ctl"
    assert main(["control", "compare", "--speed", "20", "--laws", "skyhook", "--gains",
                 "passive=5,50;skyhook=100,1000", "--seeds", "1", "--duration", "4", "--out",
                 str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [(p["law"], p["value"]) for p in d["points"]] == [
        ("passive", 5.0), ("passive", 50.0), ("skyhook", 100.0), ("skyhook", 1000.0)]
    for p in d["points"]:
        assert p["books_relative"] < 1e-9
        assert p["min_electric_power"] >= -1e-9
    assert d["units"]["p_storage"] == "W"
    assert (out / "points.csv").is_file() and (out / "control_front.png").is_file()
    assert main(["simulate", "--model", "half", "--road-class", "C", "--speed", "20",
                 "--duration", "3", "--control", "groundhook:c_gnd=400", "--i-max", "2",
                 "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["control"]["law"] == "groundhook"
    assert s["control"]["peak_current"] <= 2.0 * (1 + 1e-12)
    assert main(["control", "laws"]) == 0
    assert "c_sky" in capsys.readouterr().out


@pytest.mark.parametrize("argv, needle", [
    (["--control", "skyhok"], "unknown control law 'skyhok'; did you mean 'skyhook'?"),
    (["--control", "skyhook:c_gnd=1"], "unknown gain of the skyhook law 'c_gnd'"),
    (["--control", "skyhook:c_sky=-5"], "skyhook gain c_sky = -5 N·s/m: allowed 0"),
    (["--control", "skyhook:c_sky=nan"], "is not a number [N·s/m]"),
    (["--control", "skyhook:c_sky=1,c_sky=2"], "the gain c_sky is given twice"),
    (["--control", "lqr:comfort=-1"], "lqr gain comfort = -1: allowed 0 to 1e+09"),
    (["--control", "skyhook", "--control-rate", "15"], "at least twice the highest mode"),
    (["--control", "skyhook", "--control-rate", "1e6", "--road", "sine:2:0.01:10"],
     "time samples"),
    (["--control", "skyhook", "--i-max", "0"], "--i-max = 0 A is outside"),
    (["--control", "skyhook", "--efficiency", "1.5"], "--efficiency = 1.5 is outside"),
    (["--control", "skyhook", "--efficiency", "50:0.8,20:0.9"], "powers [W] must be >= 0 and "
     "increasing"),
    (["--control", "skyhook", "--efficiency", "50:1.2"], "--efficiency = 1.2 is outside"),
    (["--control", "skyhook", "--efficiency", "50:0.8:1"], "expected POWER:EFFICIENCY"),
    (["--control", "skyhook", "--efficiency", "1_0:0.9"], "'1_0' is not a number [W]"),
    (["--control", "skyhook", "--load", "short"], "no --load or --inductance"),
    # a converter's option without a law had been accepted and dropped
    (["--mode", "active"], "--mode applies with --control LAW only"),
    (["--control-rate", "2000"], "--control-rate applies with --control LAW only"),
    (["--unstable", "run"], "--unstable applies with --control LAW only"),
])
def test_bad_control_input_gets_one_line_and_nothing_written(tmp_path, capsys, argv, needle):
    out = tmp_path / "sim"
    status = main(["simulate", "--road", "sine:2:0.01:2", "--out", str(out)] + argv)
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists()


@pytest.mark.parametrize("argv, needle", [
    (["--seeds", "0"], "--seeds '0': a count of realisations"),
    (["--seeds", "1.5,2"], "'1.5' is not a whole number"),
    (["--seeds", "3,3"], "a seed is given twice"),
    (["--gains", "skyhook=-1"], "--gains skyhook (c_sky) = -1 N·s/m is outside"),
    (["--gains", "sky=1"], "unknown law of --gains 'sky'"),
    (["--laws", "sky"], "unknown control law 'sky'"),
    ([], "needs --speed"),
    (["--fixed", "skyhook"], "--fixed 'skyhook': give the gains held"),
    (["--fixed", "skyhook:c_gnd=3"], "unknown gain of the skyhook law 'c_gnd'"),
    (["--fixed", "skyhook:c_sky=abc"], "c_sky = 'abc' is not a number [N·s/m]"),
    (["--fixed", "hybrid:c_gnd=300"], "unknown law of the fixed gains 'hybrid'"),
])
def test_bad_compare_input_gets_one_line_and_nothing_written(tmp_path, capsys, argv, needle):
    out = tmp_path / "ctl"
    speed = [] if needle == "needs --speed" else ["--speed", "20"]
    status = main(["control", "compare", "--duration", "2", "--laws", "skyhook", "--out",
                   str(out)] + speed + argv)
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists()


def test_the_command_lines_efficiency_curve_is_the_apis(capsys):
    """``--efficiency P:ETA,...`` is the API's curve: the same run, the same arithmetic, so
    the storage's energy is equal to the digits printed (``--json``: every digit)."""
    import json

    curve = [(0.0, 0.6), (2.0, 0.95)]  # over the run's terminal powers, 0 to a few W
    assert main(["simulate", "--road", "sine:2:0.01:2", "--control", "skyhook",
                 "--efficiency", "0:0.6,2:0.95", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    run = regensus.simulate("quarter", "sine:2:0.01:2", control="skyhook",
                            converter=Converter(efficiency=curve))
    assert got["control"]["e_storage"] == run.control["e_storage"]
    assert got["control"]["converter"]["efficiency"] == [list(p) for p in curve]
    low, high = (regensus.simulate("quarter", "sine:2:0.01:2", control="skyhook",
                                   converter=Converter(efficiency=e)).control["e_storage"]
                 for e in (0.6, 0.95))
    assert low < run.control["e_storage"] < high  # the curve is used, between its ends


def test_bad_api_input_raises_one_line():
    import control

    # an absent limit is written None and read back as none
    conv = Converter(i_max=3.0, efficiency=0.9)
    assert conv.to_dict()["power_max"] is None and Converter(**conv.to_dict()) == conv

    with pytest.raises(RegensusInputError, match="excludes every current but zero"):
        Converter(R_L_min=float("inf"))
    with pytest.raises(RegensusInputError, match="must lie in"):
        Converter(efficiency=[[0.0, 0.5], [100.0, 1.2]])
    with pytest.raises(RegensusInputError, match="i_max = -1 A"):
        Converter(i_max=-1)
    two = control.ss([], [], [], [[1.0, 2.0]])
    with pytest.raises(RegensusInputError, match="2 inputs and 1 outputs, but the model has 1"):
        controlled("quarter", "sine:2:0.01:1", "open",
                   controller=(two, ["velocity_suspension"]))
    with pytest.raises(RegensusInputError, match="unknown measurement 'velocity'"):
        controlled("quarter", "sine:2:0.01:1", "open",
                   controller=(control.ss([], [], [], [[1.0]]), ["velocity"]))
    # a negative damper through an active converter: the loop is refused with its eigenvalue
    push = control.ss([], [], [], [[-200.0]])
    with pytest.raises(RegensusInputError, match=r"closed loop is unstable: eigenvalue "):
        controlled("quarter", "sine:2:0.01:1", "open", converter=Converter(mode="active"),
                   controller=(push, "velocity_suspension"))
    with pytest.raises(RegensusInputError, match="unknown control law"):
        regensus.control("quarter", speed=20.0, laws=("passive", "sky"))


@pytest.mark.parametrize("name", ["passive", "lqr"])
def test_the_spectral_closed_loop_equals_the_monte_carlo_mean_on_the_half_car(name):
    """An LTI law (the matched resistor; LQR through an active converter) on the half car: the
    closed loop's spectral figures equal the mean of six seeded realisations with Rayleigh
    amplitudes, simulated at 2 kHz, within three standard errors of that mean. (Its other
    errors are far smaller: the held current's half-step delay, about 6e-4 relative; the start
    from rest and the realisations' line grid, about 2e-3; the standard error is about 4 %.)"""
    from regensus.response.control.spectral import closed_loop_spectral

    m = regensus.model("half")
    conv = Converter(mode="active") if name == "lqr" else None
    sp = closed_loop_spectral(m, "C", speed=20.0, control=name, converter=conv)
    assert abs(sp["p_in"] - sp["p_cs"] - sp["p_ct"] - sp["p_out"]) < 1e-9 * sp["p_in"]
    runs = []
    for seed in range(6):
        road = realise("C", speed=20.0, duration=20.0, sample_rate=1000.0, seed=seed,
                       random_amplitudes=True)
        c = controlled(m, road, name, speed=20.0, converter=conv, control_rate=2000.0).control
        runs.append([c[k] for k in ("p_electric", "body_acc_rms", "tire_load_rms",
                                    "stroke_rms")])
    runs = np.array(runs)
    mean = runs.mean(axis=0)
    stderr = runs.std(axis=0, ddof=1) / np.sqrt(len(runs))
    spectral = np.array([sp[k] for k in ("p_electric", "body_acc_rms", "tire_load_rms",
                                         "stroke_rms")])
    assert np.all(np.abs(spectral - mean) < 3 * stderr), (spectral, mean, stderr)


def test_the_spectral_solution_refuses_what_would_clip():
    from regensus.response.control.spectral import closed_loop_spectral

    with pytest.raises(RegensusInputError, match="not linear"):
        closed_loop_spectral("half", control="skyhook-onoff")
    with pytest.raises(RegensusInputError, match="semi-active set clips it"):
        closed_loop_spectral("half", control="lqr")
    with pytest.raises(RegensusInputError, match="current or power limit"):
        closed_loop_spectral("half", control="passive", converter=Converter(i_max=2.0))


def _case(tmp_path, text):
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


SMALL_CASE = """
laws = ["skyhook"]
gains = 2
seeds = 1
duration = 3.0
[converter]
R_L_min = 2.0
[[vehicle]]
model = "quarter"
[roads]
classes = ["C"]
speeds = [20.0]
[bump]
height = 0.05
length = 0.5
at = 5.0
speed = 8.0
"""


def test_the_benchmark_case_is_the_comparison_row_by_row(tmp_path, capsys):
    """``control benchmark``: each road row is its comparison's (the same seeds and settings
    give the same arithmetic: equal to rounding, 1e-12), each bump row a controlled
    ``simulate`` over the bump with its books balanced (exact integrals: 1e-9 is a wide
    margin). The shipped case reads."""
    from regensus.response.control.benchmark import benchmark, load_case

    shipped = load_case(Path(__file__).resolve().parents[1] / "examples"
                        / "control_benchmark.toml")
    assert [m.name for m in shipped["vehicles"]] == ["quarter", "full"]
    assert shipped["classes"] == ["A", "B", "C", "D"] and shipped["bump"] is not None
    case = load_case(_case(tmp_path, SMALL_CASE))
    b = benchmark(case)
    cmp = regensus.control("quarter", "C", speed=20.0, laws=["skyhook"], gains=2, seeds=1,
                           duration=3.0, converter=Converter(R_L_min=2.0))
    for row in b.rows:
        front = cmp.front(row["law"])
        assert row["p_storage_best"] == pytest.approx(float(np.max(front["p_storage"])),
                                                      rel=1e-12)
    assert [r["law"] for r in b.bump] == ["passive", "skyhook"]
    assert all(r["books_relative"] < 1e-9 for r in b.bump)
    out = tmp_path / "bench"
    assert main(["control", "benchmark", str(_case(tmp_path, SMALL_CASE)), "--out", str(out),
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["roads"]) == 2 and len(d["bump"]) == 2
    assert {p.name for p in out.iterdir()} >= {"roads.csv", "bump.csv", "benchmark.json"}


@pytest.mark.parametrize("text, needle", [
    (SMALL_CASE + "\nbogus = 1\n", "unknown key 'bogus'"),
    (SMALL_CASE.replace('classes = ["C"]', 'classes = ["Z"]'), "'Z' is not an ISO 8608 class"),
    (SMALL_CASE.replace("speeds = [20.0]", "speeds = [500.0]"), "[roads] speed = 500 m/s"),
    (SMALL_CASE.replace('model = "quarter"', 'model = "quarter"\nparams = "car.toml"'),
     "params (a vehicle file) or a model"),
    (SMALL_CASE.replace("gains = 2", "gains = 2.5"), "gains = 2.5 must be a whole number"),
    (SMALL_CASE.replace('laws = ["skyhook"]', 'laws = ["skyhok"]'), "unknown control law"),
])
def test_a_bad_benchmark_case_gets_one_line_and_nothing_written(tmp_path, capsys, text,
                                                                 needle):
    out = tmp_path / "bench"
    status = main(["control", "benchmark", str(_case(tmp_path, text)), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists()


def test_a_controlled_trip_is_the_hold_of_its_own_road_to_first_order_in_the_step():
    """``drive(..., control="passive")`` on the quarter car equals the first-order hold of
    the same road samples with the motor into R_L: the held current's half-step delay is the
    only difference, measured about 1e-5 of the motor's energy at 5 kHz on this profile
    (it falls with the step), so 2e-4 is a margin near 20. Under skyhook the trip's books
    balance (exact integrals: 1e-9 of the road's energy is a wide margin) and its energy to
    the storage is its controlled run's."""
    from regensus.response.timedomain.hold import hold

    road = Path(__file__).resolve().parents[1] / "examples" / "synthetic_class_c.crg"
    m = regensus.model("quarter", R_L=10.0)
    trip = regensus.drive(m, road, speed=15.0, control="passive", control_rate=5000.0)
    ref = hold(m, trip.t, trip.road, ct_frequency=trip.c_t_frequency)
    assert trip.energy["e_out"] == pytest.approx(ref.energy["e_out"], rel=2e-4)
    from regensus.roads.events import parse_event

    sky = regensus.drive("half", road, speed=15.0, control="skyhook:c_sky=600",
                         converter=Converter(R_L_min=2.0),
                         events=[parse_event("round:0.08:0.5@120")])
    s = sky.summary()
    assert abs(sky.energy["books_residual"]) < 1e-9 * sky.energy["e_in"]
    assert s["energy_load"] == pytest.approx(s["control"]["e_storage"], rel=1e-12)
    assert s["control"]["min_electric_power"] >= -1e-9
    # the bump's 3 mm grid is finer than the control grid's 15 mm: the trip says so
    assert any("sampled at the control rate" in n for n in s["notes"])


def test_cli_drive_under_control(tmp_path, capsys):
    road = str(Path(__file__).resolve().parents[1] / "examples" / "synthetic_class_c.crg")
    out = tmp_path / "trip"
    assert main(["drive", "--road", road, "--speed", "15", "--control", "groundhook",
                 "--i-max", "2", "--out", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["control"]["law"] == "groundhook" and d["control"]["peak_current"] <= 2.0
    assert "storage_power [W]" in (out / "trip.csv").read_text().splitlines()[0].split(",")
    bad = tmp_path / "bad"
    assert main(["drive", "--road", road, "--speed", "15", "--control", "skyhook:c_sky=-1",
                 "--out", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "c_sky = -1 N·s/m" in err
    assert not bad.exists()
    assert main(["drive", "--road", road, "--speed", "15", "--i-max", "2", "--out",
                 str(bad)]) == 2  # a converter's option without a law: it would mean nothing
    assert "--i-max applies with --control LAW only" in capsys.readouterr().err
    assert not bad.exists()


def test_a_bad_control_exploration_is_refused_in_one_line(tmp_path):
    from regensus.design.explore import load_spec

    base = (Path(__file__).resolve().parents[1] / "examples" / "explore_control.toml"
            ).read_text()
    for old, new, needle in [
        ("c_sky = [100.0, 3000.0]", "c_sky = [100.0, 3e9]", "c_sky"),
        ("c_sky = [100.0, 3000.0]", "c_gnd = [100.0, 3000.0]", "unknown parameter 'c_gnd'"),
        ('law = "skyhook"', 'law = "skyhok"', "unknown control law 'skyhok'"),
        ("control_rate = 1000.0", "control_rate = 10.0", "at least twice the highest mode"),
        ("R_L_min = 2.0", "R_L_min = -2.0", "R_L_min = -2"),
        ("speed = 20.0 ", "", "control needs the speed [m/s]"),
        ("seeds = [0]", "seeds = [1, 1]", "a seed is given twice"),
        ("seeds = [0]", "seeds = 0", "seeds = 0"),
        ("[analysis.converter]", "[analysis.fixed]\nc_sky = -1.0\n[analysis.converter]",
         "c_sky = -1"),
    ]:
        path = tmp_path / "spec.toml"
        path.write_text(base.replace(old, new))
        with pytest.raises(RegensusInputError, match=None) as err:
            load_spec(path)
        assert needle in str(err.value) and "\n" not in str(err.value), (new, err.value)
