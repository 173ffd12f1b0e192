import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus import Protocol, Supercap
from regensus.io.errors import RegensusInputError
from regensus.response.measured import fit_statistics, load_measured, synthetic_measurements
from regensus.response.protocol import load_protocol

#: the books are integrated with the motion (RK45 at rtol 1e-7): each carries ~1e-7 of its own
#: size, five or six of them enter a residual, so 1e-5 of the road's energy is a 10x margin
BOOKS = 1e-5


def _sine(p, f, Z, c_s, T, cap, **kw):
    return regensus.simulate(p.replace(c_s=c_s), f"sine:{f}:{Z}:{T}", load=cap, **kw)


@pytest.mark.parametrize("f, Z, c_s", [(1.0, 0.015, 200.0), (6.0, 0.015, 400.0),
                                       (12.0, 0.005, 1000.0)])
def test_energy_books_balance(paper, f, Z, c_s):
    cap = Supercap(capacitance=0.5, esr=0.1, v0=1.0, diode_drop=0.4, leakage=200.0)
    e = _sine(paper, f, Z, c_s, 2.0, cap).energy
    assert abs(e["balance_residual"]) < BOOKS * e["e_in"]
    assert abs(e["electrical_residual"]) < BOOKS * e["e_electric"]
    assert e["e_diode"] > 0 and e["e_leak"] > 0 and e["stored_cap"] > 0
    # the motor turns k_e / k_f of its mechanical work into electrical energy
    assert e["e_electric"] == pytest.approx(e["e_out"] * 62.6 / 77.9, rel=BOOKS)


def test_huge_capacitor_ideal_bridge_is_the_linear_motor(paper):
    """v_c stays ~0 and nothing drops: i = k_e |v| / R_m, so the force is c_eq v, as in the
    paper; the rectified force has the same mean power and RMS effect to 1e-3 (what is left of
    the capacitor's charge over 20 s)."""
    cap = Supercap(capacitance=1e7, esr=0.0, v0=0.0, diode_drop=0.0)
    run = _sine(paper, 2.0, 0.01, 400.0, 8.0, cap, window=0.25)
    h = regensus.harmonic(paper.replace(c_s=400.0), 2.0, amplitude=0.01)
    seg = run.segments[0]
    assert seg["body_acc_rms"] == pytest.approx(h.body_acc_rms, rel=1e-3)
    assert seg["p_out"] == pytest.approx(h.p_out, rel=2e-3)


def test_voltage_limit_and_rest(paper):
    run = _sine(paper, 6.0, 0.015, 200.0, 3.0, Supercap(capacitance=0.05, esr=0.05, v_max=5.0))
    assert run.v_c.max() <= 5.0 + 1e-6
    e = run.energy
    assert e["e_shunt"] > 0 and abs(e["balance_residual"]) < BOOKS * e["e_in"]
    with pytest.raises(RegensusInputError, match="capacitance"):
        Supercap(capacitance=0.0)
    with pytest.raises(RegensusInputError, match="above its limit"):
        Supercap(v0=6.0, v_max=5.0)


@pytest.mark.slow
def test_coil_inductance_in_the_rectifier_model(paper):
    cap = Supercap(capacitance=0.5, esr=0.05, diode_drop=0.3, leakage=300.0)
    base = _sine(paper, 2.0, 0.01, 400.0, 1.0, cap)
    small = _sine(paper, 2.0, 0.01, 400.0, 1.0, cap, inductance=1e-5)
    big = _sine(paper, 8.0, 0.005, 400.0, 0.75, cap, inductance=5e-2)
    # a vanishing inductance gives the resistive bridge back (the smooth bridge law costs
    # currents of the order of 1 mA: 1e-3 relative)
    for q in ("cap_voltage_rms", "body_acc_rms", "tire_load_rms"):
        assert small.segments[0][q] == pytest.approx(base.segments[0][q], rel=1e-3), q
    for run in (small, big):
        e = run.energy
        assert abs(e["balance_residual"]) < BOOKS * e["e_in"]
        assert abs(e["electrical_residual"]) < BOOKS * e["e_electric"]
    # 50 mH at 8 Hz (reactance 2.5 Ω against 10.2 Ω) lowers the harvested energy
    ref = _sine(paper, 8.0, 0.005, 400.0, 0.75, cap)
    assert big.energy["stored_cap"] < ref.energy["stored_cap"]


def test_protocol_defaults_follow_section_5():
    p = Protocol()
    assert p.frequencies == (0.5,) + tuple(float(f) for f in range(1, 16))
    assert p.dampers == (200.0, 400.0, 1000.0)
    np.testing.assert_array_equal(p.amplitude([0.5, 7.0, 8.0, 15.0]),
                                  [0.015, 0.015, 0.005, 0.005])


def test_protocol_file(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text("frequencies = [1.0, 2.0]\ndampers = [300.0]\nduration = 3.0\n"
                    "[supercap]\ncapacitance = 0.2\n")
    p = load_protocol(path)
    assert p.frequencies == (1.0, 2.0) and p.supercap.capacitance == 0.2
    path.write_text("frequency = [1.0]\n")
    with pytest.raises(RegensusInputError, match="unknown key 'frequency'"):
        load_protocol(path)
    path.write_text("frequencies = [1.0, -2.0]\n")
    with pytest.raises(RegensusInputError, match="frequencies"):
        load_protocol(path)
    path.write_text("[supercap]\nfarads = 1.0\n")
    with pytest.raises(RegensusInputError, match=r"\[supercap\]: unknown key 'farads'"):
        load_protocol(path)


def test_the_verbs_take_the_protocol_file(tmp_path):
    """``bench`` and ``compare`` take the file ``--protocol`` takes; anything else is refused in
    one line (``compare`` had raised an AttributeError)."""
    path = tmp_path / "p.toml"
    path.write_text("frequencies = [2.0]\ndampers = [300.0]\nduration = 0.5\n")
    by_name = regensus.bench("quarter", str(path))
    assert by_name.rows == regensus.bench("quarter", load_protocol(path)).rows
    measured = tmp_path / "m.csv"
    measured.write_text("frequency_hz,amplitude_m,c_s,body_acc_rms\n2.0,0.015,300,1.0\n")
    assert regensus.compare("quarter", measured, protocol=path)["protocol"]["duration"] == 0.5
    for verb in (lambda p: regensus.bench("quarter", p),
                 lambda p: regensus.compare("quarter", measured, protocol=p)):
        with pytest.raises(RegensusInputError, match=r"^protocol = 5: a regensus.Protocol or a "
                           r"protocol file \(regensus formats protocol\)$"):
            verb(5)
        with pytest.raises(RegensusInputError, match="protocol file 'nope.toml' does not exist"):
            verb("nope.toml")


@pytest.fixture(scope="module")
def small_bench():
    proto = Protocol(frequencies=(1.0, 3.0, 10.0), dampers=(200.0, 1000.0), duration=2.0)
    return regensus.bench(regensus.preset(), proto)


def test_bench_rows_and_findings(small_bench):
    res = small_bench
    assert len(res.rows) == 6 and res.energy_balance < BOOKS
    f, d, cv = res.array("cap_voltage_rms")
    assert f.tolist() == [1.0, 3.0, 10.0] and d.tolist() == [200.0, 1000.0]
    # the paper's finding, computed: a larger damper charges the capacitor less
    assert np.all(cv[:, 0] > cv[:, 1])
    assert res.findings()["cap_voltage_falls_with_damper"] is True


def test_a_bench_point_is_the_simulation_of_its_sine(paper, small_bench):
    """The bench's batch and one simulation of the same sine with the same capacitor: two
    RK45 runs at rtol 1e-7 whose steps differ (one batch chooses them for all points), so
    1e-5."""
    row = small_bench.rows[3]  # 3 Hz, 1000 N·s/m
    cap = small_bench.protocol.supercap
    one = _sine(paper, row["frequency"], row["amplitude"], row["c_s"], 2.0, cap)
    seg = one.segments[0]
    for key in ("cap_voltage_rms", "body_acc_rms", "tire_load_rms"):
        assert row[key] == pytest.approx(seg[key], rel=1e-5), key
    assert row["harvested_energy"] == pytest.approx(one.energy["stored_cap"], rel=1e-5)


@pytest.mark.slow
def test_compare_recovers_perfect_and_noisy_data(tmp_path, small_bench):
    from regensus.io.fileio import write_csv

    proto = small_bench.protocol
    for noise, r2_min in ((0.0, 1 - 1e-9), (0.05, 0.9)):
        rows = synthetic_measurements(small_bench, seed=1, noise=noise)
        path = tmp_path / f"m{noise}.csv"
        write_csv(path, {k: [r[k] for r in rows] for k in rows[0]}, ["SYNTHETIC test data"])
        res = regensus.compare(regensus.preset(), load_measured(path), protocol=proto)
        for q, st in res["statistics"].items():
            assert st["n"] == 6
            assert st["r2"] >= r2_min, (q, st)
            if noise == 0:
                # noise-free data through the same model: rounding of the RK45 path only (rtol
                # 1e-7 runs make both sides alike to ~1e-13 of the largest value); 1e-9 leaves >=
                # 1e3x
                assert st["rmse"] < 1e-9 * np.max([r[q] for r in rows]) + 1e-12


def test_fit_statistics():
    st = fit_statistics([1.0, 2.0, 4.0, np.nan], [1.1, 1.8, 4.0, 3.0])
    assert st["n"] == 3
    assert st["rmse"] == pytest.approx(np.sqrt((0.01 + 0.04) / 3))
    assert st["mean_relative_error"] == pytest.approx((0.1 - 0.1 + 0) / 3)


@pytest.mark.parametrize("text, fragment", [
    ("frequency_hz,c_s,body_acc_rms\n1,400,abc\n", ":2: body_acc_rms = 'abc' is not a number"),
    ("frequency_hz,c_s,amplitude_m\n1,400,15\n", "was it written in mm"),
    ("frequency_hz,c_s,amplitude_m\n1,400,0.015\n1,400,0.015\n", ":3: duplicates line 2"),
    ("frequency_hz,c_s,speed\n1,400,3\n", "unknown column 'speed'"),
    ("frequency_hz,amplitude_m\n1,0.015\n", "the column c_s is required"),
    ("frequency_hz,c_s\n1,400,3\n", ":2: 3 fields, the header has 2"),
    ("# only a comment\n", "no header"),
])
def test_measured_file_errors(tmp_path, text, fragment):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(RegensusInputError) as exc:
        load_measured(path, default_amplitude=Protocol().amplitude)
    assert fragment in str(exc.value)


def test_time_series_import(tmp_path):
    t = np.linspace(0, 4, 4001)
    path = tmp_path / "ts.csv"
    lines = ["# frequency_hz = 2", "# amplitude_m = 0.01", "# c_s = 400",
             "time_s,body_acc,cap_voltage"]
    lines += [f"{a},{3 * np.sin(4 * np.pi * a)},{2.0}" for a in t]
    path.write_text("\n".join(lines))
    m = load_measured(path)
    assert m.kind == "time series" and len(m.rows) == 1
    assert m.rows[0]["body_acc_rms"] == pytest.approx(3 / np.sqrt(2), rel=1e-4)
    assert m.rows[0]["cap_voltage_rms"] == pytest.approx(2.0)
    assert np.isnan(m.rows[0]["tire_load_rms"])


@pytest.mark.slow
def test_cli_bench_and_compare(run_cli, tmp_path):
    proto = tmp_path / "p.toml"
    proto.write_text("frequencies = [1.0, 10.0]\nduration = 1.5\n")
    syn = tmp_path / "synthetic_bench.csv"
    status, out, err = run_cli("bench", "--protocol", proto, "--dampers", "400",
                               "--json", "--out", tmp_path / "b", "--synthetic", syn)
    assert status == 0, err
    d = json.loads(out)
    assert len(d["rows"]) == 2 and {r["c_s"] for r in d["rows"]} == {400.0}
    for key in ("frequency", "amplitude", "c_s", "body_acc_rms", "tire_load_rms",
                "cap_voltage_rms"):
        assert key in d["rows"][0]
    lines = syn.read_text().splitlines()
    assert lines[0].split(",")[-1] == "source" and "SYNTHETIC" in lines[1]
    assert "SYNTHETIC" in (tmp_path / "synthetic_bench.csv.json").read_text()
    assert "SYNTHETIC" in load_measured(syn).source
    assert (tmp_path / "b" / "fig7_bench.png").exists()
    status, out, err = run_cli("compare", "--measured", syn, "--protocol", proto, "--json",
                               "--out", tmp_path / "c")
    assert status == 0, err
    assert json.loads(out)["statistics"]["body_acc_rms"]["n"] == 2
    assert (tmp_path / "c" / "fig8_simulation_vs_test.png").exists()


def test_cli_bench_bad_input(run_cli, tmp_path):
    assert_bad_input(*run_cli("bench", "--dampers", "200,x", "--out", tmp_path / "o"),
                     "--dampers")
    assert_bad_input(*run_cli("bench", "--protocol", tmp_path / "none.toml"), "does not exist")
    # the synthetic table's noise and seed without the table: they had been dropped
    assert_bad_input(*run_cli("bench", "--noise", "0.1", "--out", tmp_path / "o"),
                     "--noise applies with --synthetic FILE.csv only")
    assert_bad_input(*run_cli("bench", "--seed", "2"), "--seed applies with --synthetic")
    bad = tmp_path / "m.csv"
    bad.write_text("frequency_hz,c_s\n1,-4\n")
    assert_bad_input(*run_cli("compare", "--measured", bad, "--out", tmp_path / "o"),
                     ":2: c_s = -4")
    assert not (tmp_path / "o").exists()


def test_protocol_with_coil_inductance(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text("coil_inductance = -1.0\n")
    with pytest.raises(RegensusInputError, match="coil_inductance = -1 H"):
        load_protocol(path)


@pytest.fixture(scope="module")
def half_bench():
    proto = Protocol(frequencies=(1.5, 8.0, 12.0), dampers=(300.0, 1200.0), duration=2.0)
    return regensus.bench("half", proto)


def test_bench_on_the_half_car(half_bench):
    """Both suspensions on the rig: books balance (1e-5: RK45 at rtol 1e-7 over the run); each
    tire's and motor's own figures, the row's the most loaded tire and the motors' mean and
    sum; the linear model beside it; the labelled views carry the per-corner columns."""
    res = half_bench
    assert res.model == "half" and len(res.rows) == 6 and res.energy_balance < BOOKS
    for r in res.rows:
        tires = [r["tire_load_rms.tire_front"], r["tire_load_rms.tire_rear"]]
        volts = [r["cap_voltage_rms.motor_front"], r["cap_voltage_rms.motor_rear"]]
        assert r["tire_load_rms"] == max(tires)
        # the mean and the sum of the row's own per-motor values: two or three roundings (~1e-16);
        # 1e-14 leaves >= 10x
        assert r["cap_voltage_rms"] == pytest.approx(np.mean(volts), rel=1e-14)
        assert r["harvested_energy"] == pytest.approx(
            r["harvested_energy.motor_front"] + r["harvested_energy.motor_rear"], rel=1e-14)
        assert r["harvested_energy"] > 0 and min(volts) > 0
    # a stiffer damper: the nonlinear bench and the linear model agree on the direction
    f, d, cv = res.array("cap_voltage_rms")
    assert np.all(cv[:, 0] > cv[:, 1])
    ds = res.to_xarray()
    assert ds["tire_load_rms.tire_rear"].attrs["units"] == "N" and ds.attrs["model"] == "half"
    assert "tire_load_rms.tire_front [N]" in res.columns()


def test_bench_half_car_driven_as_a_road(paper):
    """With a speed the rear wheel follows the front one by (a + b) / v: at a frequency where
    that delay is half a period, pitch is excited and bounce is not, so the comfort
    acceleration (the body's centre of mass) is far below the in-phase rig's (linear model)."""
    from regensus.response.bench import bench_points

    m = regensus.model("half")
    wb = m.values["a"] + m.values["b"]
    speed = 10.0
    f = speed / (2 * wb)  # delay = half a period
    proto = Protocol(duration=2.0)
    in_phase = bench_points(m, f, 0.01, 1000.0, proto)
    road = bench_points(m, f, 0.01, 1000.0, proto, speed=speed)
    assert road["body_acc_rms_linear"][0] < 0.3 * in_phase["body_acc_rms_linear"][0]
    assert road["body_acc_rms"][0] < 0.5 * in_phase["body_acc_rms"][0]
    assert road["energy_balance"] < BOOKS
    # and the same through the verb: bench(model, protocol, speed=...)
    res = regensus.bench(m, Protocol(frequencies=(f,), dampers=(1000.0,), duration=2.0,
                                     low_amplitude_up_to=20.0, amplitude_low=0.01),
                         speed=speed)
    assert res.speed == speed
    assert res.rows[0]["body_acc_rms"] == pytest.approx(float(road["body_acc_rms"][0]),
                                                        # the verb and the low-level bench run the
                                                        # same arithmetic on the same protocol:
                                                        # rounding only, ~1e-15; 1e-12 leaves >=
                                                        # 1e2x
                                                        rel=1e-12)


def test_compare_on_a_vehicle_model_recovers_its_own_bench(tmp_path, half_bench):
    """Noise-free synthetic data from the half car's rig, compared on the same model: R^2 = 1
    and RMSE ~ 0 (1e-9 of the largest value, the CSV's 17 digits)."""
    from regensus.io.fileio import write_csv

    rows = synthetic_measurements(half_bench, seed=1, noise=0.0)
    path = tmp_path / "half.csv"
    write_csv(path, {k: [r[k] for r in rows] for k in rows[0]}, ["SYNTHETIC test data"])
    res = regensus.compare("half", load_measured(path), protocol=half_bench.protocol)
    assert res["model"] == "half"
    for q, st in res["statistics"].items():
        assert st["n"] == 6 and st["r2"] >= 1 - 1e-9, (q, st)
        assert st["rmse"] < 1e-9 * np.max([r[q] for r in rows]) + 1e-12


@pytest.mark.slow
def test_cli_bench_and_compare_on_a_model(run_cli, tmp_path):
    import json

    syn = tmp_path / "syn.csv"
    proto = tmp_path / "p.toml"
    proto.write_text("frequencies = [2.0, 9.0]\ndampers = [400.0, 1000.0]\nduration = 1.0\n")
    status, out, err = run_cli("bench", "--model", "half", "--protocol", proto, "--json",
                               "--out", tmp_path / "b", "--synthetic", syn)
    assert status == 0, err
    d = json.loads(out)
    assert d["model"] == "half" and len(d["rows"]) == 4
    assert "tire_load_rms.tire_rear [N]" in (tmp_path / "b" / "bench.csv").read_text()
    status, out, err = run_cli("compare", "--measured", syn, "--model", "half", "--protocol",
                               proto, "--json")
    assert status == 0, err
    assert json.loads(out)["model"] == "half"
    for args, fragment in [
            (("bench", "--model", "half", "--speed", "500"), "--speed = 500 m/s"),
            (("bench", "--model", "half", "--set", "c_s_mid=1"), "unknown parameter 'c_s_mid'"),
            (("bench", "--model", "half", "--params", "x.toml"), "does not exist")]:
        status, out, err = run_cli(*args, cwd=tmp_path)
        assert status == 2 and fragment in err and "Traceback" not in err, (args, err)


@pytest.mark.parametrize("name", ["quarter", "half", "full", "half_seat"])
def test_the_compiled_bridge_is_the_bridge_law_on_the_model_equations(name):
    """The harvester's compiled right-hand side against the bridge law written with NumPy on
    the loaded mechanics (``dynamics``), at random states with the voltage limit and leakage
    on: the same sums in another order, rounding only (~1e-15 of each term's size, the
    largest row's scale taken as the size; 1e-12 leaves >= 1e2x)."""
    from regensus.model.loaded import loaded_mechanics
    from regensus.response.harvester import MOTOR_BOOKS, Supercap, _compiled_rhs

    m = regensus.model(name)
    mech = loaded_mechanics(m, frequency=4.0)
    cap = Supercap(capacitance=0.5, esr=0.05, v0=0.0, diode_drop=0.3, leakage=200.0, v_max=2.0)
    n, nm, nc = mech.n_dof, mech.n_motor, mech.cases
    ni = mech.H.shape[1]
    rng = np.random.default_rng(7)
    u0, ud0 = rng.normal(size=(nc, 1, ni)) * 0.01, rng.normal(size=(nc, 1, ni)) * 0.2
    rhs = _compiled_rhs(mech, lambda t: (u0, ud0), cap, lambda t: None)
    nb = len(MOTOR_BOOKS) * nm + 3
    for _ in range(5):
        y = np.concatenate([rng.normal(size=n * nc) * 0.01, rng.normal(size=n * nc) * 0.3,
                            rng.uniform(0.0, 2.5, size=nm * nc), np.zeros(nb * nc)])
        got = rhs(0.0, y).reshape(-1, nc)
        Y = y.reshape(-1, nc)
        q, qd, vc = Y[:n].T, Y[n:2 * n].T, Y[2 * n:2 * n + nm].T
        u, ud = u0[:, 0], ud0[:, 0]
        v = mech.stroke_velocity(qd)
        emf = mech.k_e * np.abs(v)
        i = np.maximum(0.0, emf - 0.6 - vc) / (mech.R_m + cap.esr)
        F = mech.k_f * i * np.sign(v)
        net = i - vc / 200.0
        clamp = (vc >= 2.0) & (net > 0)
        acc, p_road, p_damp, p_tire = mech.dynamics(q, qd, u, ud, F)
        want = np.concatenate([
            qd.T, acc.T, np.where(clamp, 0.0, net / 0.5).T, (F * v).T, (emf * i).T,
            (i * i * mech.R_m).T, (i * i * cap.esr).T, (0.6 * i).T, (vc * vc / 200.0).T,
            np.where(clamp, vc * net, 0.0).T, p_road[None], p_damp[None], p_tire[None]])
        scale = np.max(np.abs(want), axis=1, keepdims=True) + 1e-300
        np.testing.assert_allclose(got / scale, want / scale, rtol=0, atol=1e-12)
