import json

import numpy as np
import pytest

from conftest import assert_bad_input
from regensus import harmonic_response
from regensus.io.errors import RegensusInputError
from regensus.response import random_road as rr
from regensus.response.timedomain import multisine_response


def test_classes_and_psd():
    assert rr.CLASSES["A"] == pytest.approx(16e-6)
    assert rr.CLASSES["H"] == pytest.approx(16e-6 * 4 ** 7)
    # G_z(f) = G_d(f/v)/v; at n = n0: G_d0 / v
    assert rr.road_psd(2.0, 20.0, 256e-6) == pytest.approx(256e-6 / 20.0)
    assert rr.road_psd(4.0, 20.0, 256e-6) == pytest.approx(256e-6 / 20.0 / 4)


def test_power_balance(paper):
    r = rr.random_road_response(paper.replace(R_L=5.0), "D", 15.0)
    assert r.p_in == pytest.approx(r.p_cs + r.p_ct + r.p_out, rel=1e-9)
    assert r.p_load == pytest.approx(r.p_out * 62.6 / 77.9 * 5 / 15.16, rel=1e-12)
    assert r.tire_load_ratio == pytest.approx(r.tire_load_rms / (295 * 9.80665))


@pytest.mark.parametrize("change", [{}, {"c_s": 300.0}, {"c_s": 3000.0}, {"m_s": 400.0},
                                    {"k_s": 30000.0}, {"m_t": 30.0}])
def test_zuo_zhang_closed_form_without_tire_damping(paper, change):
    p = paper.replace(alpha=0.0, **change)
    r = rr.random_road_response(p, "C", 20.0, band=(0.01, 2000.0), lines=200000,
                                policy="clamp")
    expected = rr.zuo_zhang_power(p.k_t, rr.CLASSES["C"], 20.0)
    # the band 0.01-2000 Hz captures all but ~1e-6 of the integral; 200 000 lines: 1e-5
    assert r.p_cs + r.p_out == pytest.approx(expected, rel=1e-5)


def test_wk_against_iso_2631_table():
    # ISO 2631-1:1997 Table 3, W_k x 1000 at the nominal one-third-octave frequencies, printed
    # to 3 digits (132 at 80 Hz is +-0.4 %): 0.5 % allowed
    table = {0.5: 418, 0.63: 459, 0.8: 477, 1.0: 482, 1.25: 484, 1.6: 494, 2.0: 531, 2.5: 631,
             3.15: 804, 4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988, 12.5: 902,
             16.0: 768, 20.0: 636, 25.0: 513, 31.5: 405, 40.0: 314, 50.0: 246, 63.0: 186,
             80.0: 132}
    for f, v in table.items():
        assert rr.wk_weighting(f) == pytest.approx(v / 1000, rel=0.005), f


def test_linear_in_road_and_each_line_has_its_own_ct(paper):
    a = rr.random_road_response(paper, "B", 20.0)
    b = rr.random_road_response(paper, "C", 20.0)
    assert b.p_out == pytest.approx(4 * a.p_out, rel=1e-12)
    assert b.body_acc_rms == pytest.approx(2 * a.body_acc_rms, rel=1e-12)
    assert b.eta == pytest.approx(a.eta, rel=1e-12)
    # with a constant c_t (beta = 0) the result differs: the frequency dependence matters
    flat = rr.random_road_response(paper.replace(beta=0.0, alpha=500.0), "C", 20.0)
    assert abs(flat.p_ct / b.p_ct - 1) > 0.05


def test_map_broadcasts(paper):
    cs = np.linspace(200, 2000, 7)
    v = np.array([10.0, 20.0, 30.0])
    m = rr.random_road_response(paper, "C", v, c_s=cs)
    assert m.p_out.shape == (7, 3)
    one = rr.random_road_response(paper.replace(c_s=cs[2]), "C", v[1])
    assert m.p_out[2, 1] == pytest.approx(one.p_out, rel=1e-12)


def test_time_realisation_agrees_with_spectrum(paper):
    real = rr.realise("C", 20.0, duration=20.0, sample_rate=400.0, seed=4)
    ms = multisine_response(paper, real.frequency, real.amplitude, real.phase, real.t)
    # over the whole period of the realisation, cross terms vanish: the time mean of p_out is
    # the discrete spectral sum exactly
    h = harmonic_response(paper, real.frequency, 1.0)
    discrete = np.sum(real.amplitude ** 2 * h.p_out)
    assert np.mean(ms["p_out"]) == pytest.approx(discrete, rel=1e-9)
    # and that discrete sum approximates the continuous spectral integral (df = 0.05 Hz)
    spectral = rr.random_road_response(paper, "C", 20.0, lines=20000)
    assert discrete == pytest.approx(spectral.p_out, rel=0.01)
    # random amplitudes and a short window: the seeds' mean within 3 standard errors
    values = []
    for seed in range(24):
        r = rr.realise("C", 20.0, duration=20.0, sample_rate=400.0, seed=seed,
                       random_amplitudes=True)
        sig = multisine_response(paper, r.frequency, r.amplitude, r.phase, r.t[:2000])
        values.append(np.sqrt(np.mean(sig["body_acc"] ** 2)))
    values = np.array(values)
    se = values.std(ddof=1) / np.sqrt(values.size)
    assert abs(np.sqrt(np.mean(values ** 2)) - spectral.body_acc_rms) < 3 * se + 0.01 * \
        spectral.body_acc_rms


def test_realisation_is_seeded():
    a = rr.realise("C", 20.0, seed=1)
    b = rr.realise("C", 20.0, seed=1)
    c = rr.realise("C", 20.0, seed=2)
    np.testing.assert_array_equal(a.phase, b.phase)
    assert not np.array_equal(a.phase, c.phase)
    assert a.seed == 1


def test_route(tmp_path, paper):
    path = tmp_path / "r.toml"
    path.write_text('[[segment]]\nclass = "C"\nspeed_kmh = 72\nduration_s = 3600\n'
                    '[[segment]]\ngd0 = 64e-6\nspeed = 30\ndistance_km = 54\n')
    segs = rr.load_route(path)
    assert segs[0].speed == pytest.approx(20.0) and segs[1].duration == pytest.approx(1800)
    res = rr.route_energy(paper, segs)
    one = rr.random_road_response(paper, "C", 20.0, lines=4000)
    assert res["segments"][0]["energy_motor_wh"] == pytest.approx(one.p_out, rel=1e-12)
    assert res["total"]["energy_motor_wh"] == pytest.approx(
        sum(s["energy_motor_wh"] for s in res["segments"]))


@pytest.mark.parametrize("text, fragment", [
    ('[[segment]]\nclass = "Z"\nspeed = 3\nduration_s = 4\n', "not an ISO 8608 class"),
    ('[[segment]]\nclass = "C"\nduration_s = 4\n', "speed [m/s] or speed_kmh"),
    ('[[segment]]\nclass = "C"\nspeed = -3\nduration_s = 4\n', "speed = -3 m/s"),
    ('[[segment]]\nclass = "C"\nspeed = 3\n', "give one of duration_s"),
    ('[[segment]]\nclass = "C"\nspeed = 3\nduration_s = 4\ncolour = 1\n', "unknown key"),
    ('speed = 3\n', "list of [[segment]]"),
])
def test_bad_routes(tmp_path, text, fragment):
    path = tmp_path / "r.toml"
    path.write_text(text)
    with pytest.raises(RegensusInputError) as exc:
        rr.load_route(path)
    assert fragment in str(exc.value)


def test_cli(run_cli, tmp_path):
    status, out, err = run_cli("random-road", "--class", "C", "--speed", "20", "--json")
    assert status == 0, err
    d = json.loads(out)
    for k in ("p_cs", "p_ct", "p_out", "p_in", "eta", "body_acc_rms", "body_acc_wk_rms",
              "tire_load_rms", "stroke_rms"):
        assert k in d
    status2, out2, _ = run_cli("random-road", "--class", "C", "--speed-kmh", "72", "--json")
    assert json.loads(out2)["p_out"] == pytest.approx(d["p_out"], rel=1e-12)
    route = tmp_path / "r.toml"
    route.write_text('[[segment]]\nclass = "C"\nspeed_kmh = 50\ndistance_km = 2\n')
    status, out, err = run_cli("route", route, "--json", "--out", tmp_path / "o")
    assert status == 0, err
    assert json.loads(out)["total"]["energy_motor_wh"] > 0
    assert (tmp_path / "o" / "route.csv").exists()


@pytest.mark.parametrize("args, fragment", [
    (["--class", "Q", "--speed", "20"], "use one of A-H"),
    (["--class", "C", "--speed", "0"], "speed = 0 m/s"),
    (["--class", "C", "--speed", "-5"], "speed = -5 m/s"),
    (["--class", "C", "--speed", "20", "--band", "15:0.5"], "empty or inverted"),
    (["--class", "C", "--speed", "20", "--band", "2:2"], "empty or inverted"),
    (["--class", "C", "--speed", "20", "--band", "a:b"], "expected LO:HI"),
    (["--class", "C"], "--speed"),
    (["--speed", "20"], "--class A-H"),
])
def test_cli_bad_input(run_cli, args, fragment):
    assert_bad_input(*run_cli("random-road", *args), fragment)


def test_cli_bad_route(run_cli, tmp_path):
    route = tmp_path / "r.toml"
    route.write_text("[[segment]\n")
    assert_bad_input(*run_cli("route", route, "--out", tmp_path / "o"), "is not valid TOML")
    assert not (tmp_path / "o").exists()
