"""Parameter identification (#22, first part): the quarter car's named parameters from
harmonic bench points, their intervals, and what the data cannot separate.

Error estimates behind the tolerances:

- noise-free data: the fit's residuals vanish at the truth and trust-region least squares
  converges quadratically there (``xtol = ftol = gtol = 1e-15``); the estimates are then the
  truth to rounding of the predictions (about 1e-14 relative), checked at 1e-8, the issue's;
- the Jacobian is central differences in the logarithms (step 1e-6: truncation 1e-12,
  rounding 1e-10 relative), so a direction the data cannot see has a singular value about
  1e-10 of the largest, under the rank tolerance 1e-6 by 1e4;
- coverage: a 95 % interval holds the truth in a Binomial(200, 0.95) count, 190 +- 3.1; the
  issue's band 93-97 % is 186-194. A wrong interval (the standard error off by a factor 2) would
  give 68 % or 99.99 %.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import regensus
from regensus import RegensusInputError
from regensus.cli import main
from regensus.design.identify import BenchPoints, identify, load_bench_points, predict

EXAMPLE = "examples/synthetic_identification.csv"


def _points(n_freq=16, channels=("body_acc_rms", "tire_load_rms", "current_rms"),
            loads=(2.0, 5.0, 20.0), truth=None):
    f = np.repeat(np.geomspace(0.8, 12.0, n_freq), 3)
    Z = np.where(f < 5.0, 0.015, 0.005)
    cs = np.tile([200.0, 400.0, 1000.0], n_freq)
    RL = None if loads is None else np.tile(loads, n_freq)
    pts = BenchPoints(f, Z, cs, RL, {c: np.zeros(f.size) for c in channels})
    pred = predict(truth or regensus.model("quarter"), pts, channels)
    pts.values = {c: pred[c].copy() for c in channels}
    return pts, pred


def test_noise_free_data_give_back_the_truth():
    truth = regensus.model("quarter")
    pts, _ = _points()
    start = regensus.model("quarter", k_e=50.0, k_f=90.0, R_m=8.0, k_t=180000.0)
    r = identify(start, pts, fit=("k_e", "k_f", "R_m", "k_t"), noise="1%", profile=False)
    for k, e in r.estimates.items():
        assert e["identified"]
        assert abs(e["value"] / truth.values[k] - 1) < 1e-8, k
    assert r.identifiability["rank"] == 4


def test_the_intervals_cover_the_truth_95_times_in_100():
    """A correct interval's count is Binomial(200, 0.95): 190 +- 3.1, so the issue's band
    186-194 holds for about 4 seeds in 5 (of seeds 0-5, 0, 1, 3 and 4 do; the seed here is
    the one nearest the mean). Beside it a check that holds for any seed: the errors over
    their standard errors have a standard deviation of 1 +- 0.05 (1 / sqrt(2 x 200)), checked
    within 3 of those (0.85-1.15); a standard error off by a factor 2 fails both."""
    truth = regensus.model("quarter")
    pts, pred = _points(n_freq=8, channels=("body_acc_rms", "current_rms"))
    sigma = {c: 0.005 * float(np.mean(v)) for c, v in pred.items()}
    rng = np.random.default_rng(3)
    inside = {"k_e": 0, "R_m": 0}
    z = {k: [] for k in inside}
    for _ in range(200):
        noisy = BenchPoints(pts.frequency, pts.amplitude, pts.c_s, pts.R_L,
                            {c: v + sigma[c] * rng.standard_normal(v.size)
                             for c, v in pred.items()})
        r = identify(truth, noisy, fit=("k_e", "R_m"), noise=sigma, starts=1, profile=False)
        for k in inside:
            e = r.estimates[k]
            inside[k] += e["ci95"][0] <= truth.values[k] <= e["ci95"][1]
            z[k].append((e["value"] - truth.values[k]) / e["stderr"])
    for k, hits in inside.items():
        assert 186 <= hits <= 194, (k, hits)
        assert 0.85 < np.std(z[k]) < 1.15, k


def test_one_load_and_no_electrical_channel_cannot_separate_the_motor(tmp_path, capsys):
    base = regensus.model("quarter", R_L=5.0)
    pts, _ = _points(channels=("body_acc_rms", "tire_load_rms"), loads=None, truth=base)
    r = identify(base, pts, fit=("k_e", "k_f", "R_m"), noise="1%", profile=False)
    idf = r.identifiability
    assert idf["rank"] == 1 and set(idf["free"]) == {"k_e", "k_f", "R_m"}
    assert [c["formula"] for c in idf["determined"]] == ["k_e k_f / (R_m + R_L)"]
    assert idf["determined"][0]["value"] == pytest.approx(62.6 * 77.9 / 15.16, rel=1e-8)
    assert "measure current_rms [A]" in idf["would_separate"]
    assert any("second load" in t for t in idf["would_separate"])
    assert all(e["stderr"] is None for e in r.estimates.values())
    # the CLI writes it all, strict JSON (no NaN) and a vehicle file that says so
    path = tmp_path / "mech.csv"
    rows = ["frequency_hz,amplitude_m,c_s,body_acc_rms,tire_load_rms"] + [
        ",".join(repr(float(x)) for x in row) for row in zip(
            pts.frequency, pts.amplitude, pts.c_s, pts.values["body_acc_rms"],
            pts.values["tire_load_rms"])]
    path.write_text("\n".join(rows) + "\n")
    out = tmp_path / "id"
    assert main(["identify", "--measured", str(path), "--fit", "k_e,k_f,R_m", "--noise", "1%",
                 "--set", "R_L=5", "--out", str(out), "--json"]) == 0
    text = capsys.readouterr().out

    def no_nan(c):
        raise AssertionError(f"{c} in the JSON")

    d = json.loads(text, parse_constant=no_nan)
    assert d["estimates"]["k_e"]["identified"] is False
    json.loads((out / "identification.json").read_text(), parse_constant=no_nan)
    assert "not separated by these data" in (out / "identified.toml").read_text()
    # the points at several loads, the same channels: c_eq(R_L) = k_e k_f / (R_m + R_L) at
    # three loads separates R_m from the product k_e k_f, not k_e from k_f (force and motion
    # see only their product); the coil current separates those too
    pts3, _ = _points(channels=("body_acc_rms", "tire_load_rms"), truth=base)
    r3 = identify(base.replace(k_e=55.0), pts3, fit=("k_e", "k_f", "R_m"), noise="1%",
                  profile=False)
    idf3 = r3.identifiability
    assert idf3["rank"] == 2 and set(idf3["free"]) == {"k_e", "k_f"}
    assert "k_e k_f" in [c["formula"] for c in idf3["determined"]]
    assert r3.estimates["R_m"]["value"] == pytest.approx(10.16, rel=1e-8)
    assert "measure current_rms [A]" in idf3["would_separate"]
    pts4, _ = _points(channels=("body_acc_rms", "current_rms"), truth=base)
    r4 = identify(base.replace(k_e=55.0), pts4, fit=("k_e", "k_f", "R_m"), noise="1%",
                  profile=False)
    assert r4.identifiability["rank"] == 3
    assert r4.estimates["k_e"]["value"] == pytest.approx(62.6, rel=1e-8)


def test_the_profile_intervals_and_the_cli_round_trip(tmp_path, capsys):
    out = tmp_path / "id"
    assert main(["identify", "--measured", EXAMPLE, "--fit", "k_e,k_f,R_m,k_t", "--noise", "1%",
                 "--out", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert (out / "identification.png").is_file() and (out / "report.txt").is_file()
    assert (out / "profiles.png").is_file()
    for k in ("k_e", "k_f", "R_m", "k_t"):
        e = d["estimates"][k]
        assert set(e) >= {"value", "stderr", "ci95", "profile95"}
        lo, hi = e["ci95"]
        assert lo < e["value"] < hi
        # a nearly linear fit: the profile's interval is the covariance's within a tenth
        half = (hi - lo) / 2
        assert abs(e["profile95"][0] - lo) < 0.1 * half and abs(e["profile95"][1] - hi) < 0.1 * half
        # the truth (Table 1) within 4 standard errors (a miss has probability 6e-5)
        assert abs(e["value"] - regensus.model("quarter").values[k]) < 4 * e["stderr"]
    # identified.toml is a vehicle file every command takes; its predictions are the fit's
    from regensus.model.catalogue import load_model

    back = load_model(out / "identified.toml")
    pts = load_bench_points(EXAMPLE)
    for k in ("k_e", "k_f", "R_m", "k_t"):
        assert back.values[k] == d["estimates"][k]["value"]
        assert "identified from" in back.sources[k]
    assert main(["harmonic", "--params", str(out / "identified.toml"), "--frequency", "2"]) == 0
    capsys.readouterr()
    fitted = predict(back, pts, pts.channels())
    assert set(fitted) == {"body_acc_rms", "tire_load_rms", "current_rms"}
    # compare takes the rig's table: identified.toml reproduces the fit's residuals (the file
    # carries every digit: the same predictions, equal to rounding, 1e-9 is a margin of 1e6)
    cmp_dir = tmp_path / "cmp"
    assert main(["compare", "--measured", EXAMPLE, "--params", str(out / "identified.toml"),
                 "--json", "--out", str(cmp_dir)]) == 0
    c = json.loads(capsys.readouterr().out)
    assert c["kind"] == "resistive rig (harmonic)" and (cmp_dir / "comparison.csv").is_file()
    for ch, rms in d["residual_rms"].items():  # the same arithmetic: equal to rounding
        assert abs(c["statistics"][ch]["rmse"] / rms - 1) < 1e-9, ch
        sim = np.array([r[f"{ch}_sim"] for r in c["rows"]])
        assert np.max(np.abs(sim / fitted[ch] - 1)) < 1e-9, ch
    # the supercapacitor bench's options do not apply to it, and are refused in one line
    assert main(["compare", "--measured", EXAMPLE, "--tire-contact", "unilateral"]) == 2
    assert "resistive rig's table" in capsys.readouterr().err


@pytest.mark.parametrize("args, message", [
    (["--fit", "k_x"], "unknown parameter 'k_x'"),
    (["--fit", "k_e,k_f", "--fix", "k_e=60"], "k_e: fitted and fixed at once"),
    (["--fit", "k_e", "--noise", "0"], "all-zero noise"),
    (["--fit", "k_e", "--noise", "1_0"], "a positive number"),
    (["--fit", "k_e", "--noise", "1e-9"], "below 1e-08 of its typical value"),
    (["--fit", "k_e", "--noise", "1e-9%"], "finer than any measurement"),
    (["--fit", "c_s", "--noise", "1%"], "c_s: fitted, but the measured file sets c_s"),
    (["--fit", "k_e", "--noise", "body_acc_rms=1%"], "give tire_load_rms's noise"),
    (["--fit", "k_e"], "no repeated points to estimate its noise"),
    (["--fit", "k_e", "--noise", "1%", "--propagate", "C"], "expected CLASS@SPEED"),
    (["--fit", "k_e", "--noise", "1%", "--propagate", "C@500"], "speed"),
])
def test_bad_identification_input_is_refused_in_one_line(args, message, tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["identify", "--measured", EXAMPLE, *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err
    assert not out.exists()


@pytest.mark.parametrize("text, message", [
    ("frequency_hz,amplitude_m,cap_voltage_rms\n1,0.01,2\n", "cannot predict a capacitor"),
    ("frequency_hz,amplitude_m,body_acc_rms\n1,0.01,nan\n", "no channel measured on this row"),
    ("frequency_hz,amplitude_m,body_acc_rms\n1,0.01,0.3\n", "1 measured values for 2"),
    ("frequency_hz,amplitude_m,body_acc_rms\n1,0.01,-0.3\n", "is outside 0-200 m/s^2"),
    ("frequency_hz,amplitude_m,speed\n1,0.01,3\n", "unknown column 'speed'"),
    ("frequency_hz,amplitude_m,body_acc_rms\n1,0.01,0.3\n2,0.01,1e-300\n3,0.01,0.5\n",
     "would weigh that point more than 1e16 times"),
])
def test_bad_measured_files_are_refused_in_one_line(text, message, tmp_path, capsys):
    path = tmp_path / "m.csv"
    path.write_text(text)
    assert main(["identify", "--measured", str(path), "--fit", "k_e,R_m", "--noise",
                 "1%"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err
    with pytest.raises(RegensusInputError):
        identify("quarter", path, fit=("k_e", "R_m"), noise="1%")


def test_a_half_car_is_identified_from_a_rig_that_shakes_every_wheel():
    """Noise-free: the truth to rounding (see the module docstring), checked at 1e-8."""
    truth = regensus.model("half")
    chans = ("body_acc_rms", "tire_load_rms.tire_front", "tire_load_rms.tire_rear",
             "current_rms.motor_front", "current_rms.motor_rear")
    f = np.repeat(np.geomspace(0.8, 12.0, 12), 3)
    pts = BenchPoints(f, np.where(f < 5.0, 0.015, 0.005), np.tile([800.0, 1500.0, 3000.0], 12),
                      np.tile([2.0, 5.0, 20.0], 12), {c: np.zeros(f.size) for c in chans})
    pts.values = {c: v.copy() for c, v in predict(truth, pts, chans).items()}
    fit = ("k_e_front", "k_e_rear", "R_m_front", "k_t_rear")
    start = truth.replace(k_e_front=50.0, k_e_rear=70.0, R_m_front=8.0, k_t_rear=2.2e5)
    r = identify(start, pts, fit=fit, noise="1%", profile=False)
    for k in fit:
        assert abs(r.estimates[k]["value"] / truth.values[k] - 1) < 1e-8, k
    bad = BenchPoints(f, pts.amplitude, pts.c_s, pts.R_L,
                      {"tire_load_rms": pts.values["tire_load_rms.tire_front"]})
    with pytest.raises(RegensusInputError, match="name one as tire_load_rms.NAME"):
        identify(truth, bad, fit=("k_t_rear",), noise="1%")
    bad.values = {"tire_load_rms.tire_middle": pts.values["tire_load_rms.tire_front"]}
    with pytest.raises(RegensusInputError, match="unknown tire_load_rms element"):
        identify(truth, bad, fit=("k_t_rear",), noise="1%")
    with pytest.raises(RegensusInputError, match="c_s_front: fitted, but the measured file"):
        identify(truth, pts, fit=("c_s_front",), noise="1%")
    with pytest.raises(RegensusInputError, match="seed"):
        identify(truth, pts, fit=("k_t_rear",), noise="1%", seed=-1)


def test_a_profile_is_the_covariance_parabola_where_the_fit_is_nearly_linear():
    """With 1 % noise the predictions are linear in the parameters to about 1 % over an
    interval, so the profile's chi-square rise is the parabola ``((p - p_hat) / stderr)^2``
    to a few % of 3.84; checked within 0.2 at every point of the profile."""
    from figure_layout import problems

    r = identify("quarter", EXAMPLE, fit=("k_e", "k_f", "R_m", "k_t"), noise="1%")
    for k, prof in r.profiles.items():
        e = r.estimates[k]
        v, d = np.array(prof["value"]), np.array(prof["delta_chi2"])
        assert v.size >= 8 and np.min(d) == 0.0
        assert np.max(np.abs(d - ((v - e["value"]) / e["stderr"]) ** 2)) < 0.2, k
    assert not problems(r.plot_profiles())


def test_the_noise_from_repeated_points_and_the_propagation_to_a_road(tmp_path):
    """Repeats: the pooled standard deviation of 4 x 24 draws of sigma has a relative error
    of about 1 / sqrt(2 x 72) = 8 %, checked within 30 % (3.5 of those). Propagation: the
    linearised and the sampled intervals of the same nearly linear prediction agree to the
    sampling error of 100 draws' percentiles (about 14 % of the width), checked at 45 % (the
    draws are now Sobol' points, 192 of them, whose error is smaller still). The variance
    shares are Saltelli's estimates from 32 base points, good to about 0.15: the gap of 0.5
    asked between the two parameters' first-order shares is their linearised split
    (R_m's about 0.85) with that error 3 times over."""
    from figure_layout import problems

    truth = regensus.model("quarter", R_L=5.0)
    pts, pred = _points(n_freq=8, channels=("body_acc_rms", "current_rms"), truth=truth)
    sigma = {c: 0.01 * float(np.mean(v)) for c, v in pred.items()}
    rng = np.random.default_rng(4)
    rep = 4
    noisy = BenchPoints(np.tile(pts.frequency, rep), np.tile(pts.amplitude, rep),
                        np.tile(pts.c_s, rep), np.tile(pts.R_L, rep),
                        {c: np.tile(v, rep) + sigma[c] * rng.standard_normal(v.size * rep)
                         for c, v in pred.items()})
    r = identify(truth, noisy, fit=("k_e", "R_m"), starts=1)
    assert r.noise_from == "repeats"
    for c in sigma:
        assert abs(r.sigma[c] / sigma[c] - 1) < 0.3, c
    p = r.propagate("C", speed=20.0, output="p_load", samples=100, seed=1)
    lin, smp = p["linearised"]["ci95"], p["sampled"]["ci95"]
    assert lin[0] < p["value"] < lin[1] and smp[0] < p["value"] < smp[1]
    width = lin[1] - lin[0]
    assert abs(smp[0] - lin[0]) < 0.45 * width and abs(smp[1] - lin[1]) < 0.45 * width
    assert "Sobol" in p["sampled"]["method"] and p["sampled"]["samples"] >= 100
    # k_e and R_m are correlated here (0.98): no variance shares, and the note says why
    assert abs(r.correlation[0, 1]) > 0.9 and p["sampled"]["variance_shares"] is None
    assert "correlated" in p["sampled"]["variance_shares_note"]
    # R_m and k_t from the example's points are nearly uncorrelated (0.08): their shares
    two = identify(truth, EXAMPLE, fit=("R_m", "k_t"), noise="1%", profile=False)
    assert abs(two.correlation[0, 1]) < 0.3
    shares = two.propagate("C", speed=20.0, samples=100, seed=0)["sampled"]["variance_shares"]
    assert shares["R_m"]["S1"] - shares["k_t"]["S1"] > 0.5
    assert not problems(r.plot())
    base = regensus.model("quarter", R_L=5.0)
    mech, _ = _points(channels=("body_acc_rms",), loads=None, truth=base)
    free = identify(base, mech, fit=("k_e", "k_f"), noise="1%", profile=False)
    with pytest.raises(RegensusInputError, match="not identified"):
        free.propagate("C", speed=20.0)


def test_raw_time_series_of_the_points_identify_as_their_table(tmp_path, capsys):
    """Each series is a sine with the truth's RMS over whole periods of the window, where the
    trapezoid rule integrates it exactly (to rounding), so the fit recovers the truth as from
    the table: 1e-8."""
    truth = regensus.model("quarter")
    files = []
    for f in (1.0, 2.0, 5.0):
        for RL in (2.0, 10.0):
            pts = BenchPoints(np.array([f]), np.array([0.01]), None, np.array([RL]),
                              {"body_acc_rms": np.zeros(1), "current_rms": np.zeros(1)})
            pred = predict(truth, pts, pts.values)
            t = np.arange(0.0, 2.0 + 1e-9, 1.0 / 400)  # its last half: whole periods
            path = tmp_path / f"point_{f:g}_{RL:g}.csv"
            rows = [f"# frequency_hz = {f}", "# amplitude_m = 0.01", f"# R_L = {RL}",
                    "time_s,body_acc,current"]
            acc = np.sqrt(2) * pred["body_acc_rms"][0] * np.sin(2 * np.pi * f * t)
            cur = np.sqrt(2) * pred["current_rms"][0] * np.cos(2 * np.pi * f * t)
            rows += [f"{a:.6f},{float(b)!r},{float(c)!r}" for a, b, c in zip(t, acc, cur)]
            path.write_text("\n".join(rows) + "\n")
            files.append(str(path))
    points = load_bench_points(files)
    assert points.size == 6 and set(points.values) == {"body_acc_rms", "current_rms"}
    start = truth.replace(k_e=50.0, R_m=8.0)
    r = identify(start, points, fit=("k_e", "R_m"), noise="1%", profile=False)
    for k in ("k_e", "R_m"):
        assert abs(r.estimates[k]["value"] / truth.values[k] - 1) < 1e-8, k
    assert main(["identify", "--measured", *files[:2], "--fit", "k_e", "--noise", "1%"]) == 0
    assert "from point_1_2.csv, point_1_10.csv" in capsys.readouterr().out
    bad = tmp_path / "bad.csv"
    bad.write_text("# frequency_hz = 1\ntime_s,body_acc\n0,0\n0.1,1\n0.2,0\n")
    with pytest.raises(RegensusInputError, match="'# amplitude_m = VALUE'"):
        load_bench_points(bad)
