import json

import numpy as np
import pytest

from conftest import assert_bad_input
from regensus import harmonic_response
from regensus.bench import Protocol, load_protocol, run_bench
from regensus.errors import RegensusInputError
from regensus.harvester import Supercap, simulate_supercap
from regensus.measured import compare, fit_statistics, load_measured, synthetic_measurements


def test_energy_books_balance(paper):
    run = simulate_supercap(paper, [1.0, 6.0, 12.0], [0.015, 0.015, 0.005], [200.0, 400.0, 1000.0],
                            6.0, Supercap(capacitance=0.5, esr=0.1, v0=1.0, diode_drop=0.4,
                                          leakage=200.0))
    bal = run.balance()
    for name, residual in bal.items():
        assert np.all(np.abs(residual) < 1e-3), name
    e = run.energies
    assert np.all(e["e_diode"] > 0) and np.all(e["e_leak"] > 0) and np.all(e["stored_cap"] > 0)
    # the motor turns k_e / k_f of its mechanical work into electrical energy
    np.testing.assert_allclose(e["e_electric"], e["w_motor"] * 62.6 / 77.9, rtol=1e-6)


def test_huge_capacitor_ideal_bridge_is_the_linear_motor(paper):
    # v_c stays ~0, no drops: i = k_e |v| / R_m, so the force is c_eq v, as in the paper
    cap = Supercap(capacitance=1e7, esr=0.0, v0=0.0, diode_drop=0.0)
    run = simulate_supercap(paper.replace(c_s=400.0), [2.0], [0.01], [400.0], 20.0, cap,
                            sample_rate=2000)
    h = harmonic_response(paper.replace(c_s=400.0), 2.0, 0.01)
    assert run.window_rms(run.body_acc, 0.3)[0] == pytest.approx(h.body_acc_rms, rel=1e-3)
    assert run.window_powers(0.3)["p_out"][0] == pytest.approx(h.p_out, rel=2e-3)


def test_voltage_limit_and_rest(paper):
    run = simulate_supercap(paper, [6.0], [0.015], [200.0], 6.0,
                            Supercap(capacitance=0.05, esr=0.05, v_max=5.0))
    assert run.v_c.max() <= 5.0 + 1e-6
    assert run.energies["e_shunt"][0] > 0
    assert np.all(np.abs(list(run.balance().values())) < 1e-3)
    with pytest.raises(RegensusInputError, match="capacitance"):
        Supercap(capacitance=0.0)
    with pytest.raises(RegensusInputError, match="above its limit"):
        Supercap(v0=6.0, v_max=5.0)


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
    with pytest.raises(RegensusInputError, match="unknown supercap key 'farads'"):
        load_protocol(path)


@pytest.fixture(scope="module")
def small_bench():
    import regensus

    proto = Protocol(frequencies=(1.0, 3.0, 10.0), dampers=(200.0, 1000.0), duration=4.0)
    return run_bench(regensus.preset(), proto)


def test_bench_rows_and_findings(small_bench):
    res = small_bench
    assert len(res.rows) == 6 and res.energy_balance < 1e-3
    f, d, cv = res.array("cap_voltage_rms")
    assert f.tolist() == [1.0, 3.0, 10.0] and d.tolist() == [200.0, 1000.0]
    # the paper's finding, computed: a larger damper charges the capacitor less
    assert np.all(cv[:, 0] > cv[:, 1])
    assert res.findings()["cap_voltage_falls_with_damper"] is True


def test_compare_recovers_perfect_and_noisy_data(tmp_path, small_bench):
    import regensus
    from regensus.fileio import write_csv

    proto = small_bench.protocol
    for noise, r2_min in ((0.0, 1 - 1e-9), (0.05, 0.9)):
        rows = synthetic_measurements(small_bench, seed=1, noise=noise)
        path = tmp_path / f"m{noise}.csv"
        write_csv(path, {k: [r[k] for r in rows] for k in rows[0]}, ["SYNTHETIC test data"])
        res = compare(regensus.preset(), load_measured(path), proto)
        for q, st in res["statistics"].items():
            assert st["n"] == 6
            assert st["r2"] >= r2_min, (q, st)
            if noise == 0:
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


def test_cli_bench_and_compare(run_cli, tmp_path):
    proto = tmp_path / "p.toml"
    proto.write_text("frequencies = [1.0, 10.0]\nduration = 3.0\n")
    syn = tmp_path / "synthetic_bench.csv"
    status, out, err = run_cli("bench", "--protocol", proto, "--dampers", "200,400",
                               "--json", "--out", tmp_path / "b", "--synthetic", syn)
    assert status == 0, err
    d = json.loads(out)
    assert len(d["rows"]) == 4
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
    assert json.loads(out)["statistics"]["body_acc_rms"]["n"] == 4
    assert (tmp_path / "c" / "fig8_simulation_vs_test.png").exists()


def test_cli_bench_bad_input(run_cli, tmp_path):
    assert_bad_input(*run_cli("bench", "--dampers", "200,x", "--out", tmp_path / "o"),
                     "--dampers")
    assert_bad_input(*run_cli("bench", "--protocol", tmp_path / "none.toml"), "does not exist")
    bad = tmp_path / "m.csv"
    bad.write_text("frequency_hz,c_s\n1,-4\n")
    assert_bad_input(*run_cli("compare", "--measured", bad, "--out", tmp_path / "o"),
                     ":2: c_s = -4")
    assert not (tmp_path / "o").exists()


def test_coil_inductance_in_the_rectifier_model(paper):
    cap = Supercap(capacitance=0.5, esr=0.05, diode_drop=0.3, leakage=300.0)
    base = simulate_supercap(paper, [2.0], [0.01], [400.0], 3.0, cap)
    small = simulate_supercap(paper, [2.0], [0.01], [400.0], 3.0, cap, inductance=1e-5)
    big = simulate_supercap(paper, [8.0], [0.005], [400.0], 3.0, cap, inductance=5e-2)
    # a vanishing inductance gives the resistive bridge back (the smooth bridge law costs
    # currents of the order of 1 mA: 1e-3 relative)
    for q in ("cap_voltage", "body_acc", "tire_load"):
        a = base.window_rms(getattr(base, q))[0]
        b = small.window_rms(getattr(small, q))[0]
        assert b == pytest.approx(a, rel=1e-3), q
    for run in (small, big):
        for name, residual in run.balance().items():
            assert abs(residual[0]) < 1e-3, name
        assert "stored_magnetic" in run.energies
    # 50 mH at 8 Hz (reactance 2.5 Ω against 10.2 Ω) lowers the harvested energy
    ref = simulate_supercap(paper, [8.0], [0.005], [400.0], 3.0, cap)
    assert big.energies["stored_cap"][0] < ref.energies["stored_cap"][0]


def test_protocol_with_coil_inductance(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text("coil_inductance = -1.0\n")
    with pytest.raises(RegensusInputError, match="coil_inductance = -1 H"):
        load_protocol(path)
