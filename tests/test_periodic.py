"""A measured road at a constant speed, line by line (regensus.response.periodic), and the
design verbs on it: checked against independent paths (the quarter car's closed form line by
line, the time samples of the superposition of sines), the books, the tracks and the grade."""

import json

import numpy as np
import pytest

import regensus
from conftest import _in_process
from regensus.design.excitation import excitation
from regensus.design.objective import Objective
from regensus.io.errors import RegensusInputError
from regensus.response.periodic import periodic_figures, profile_lines
from regensus.roads.iso8608 import Realisation
from regensus.roads.profiles import RoadProfile, realise_profile, write_profile_csv


@pytest.fixture(scope="module")
def road():
    """A 200 m class C road, one track, 5 cm spacing."""
    return realise_profile("C", length=200.0, spacing=0.05, seed=3)


def test_the_lines_are_the_quarter_cars_closed_form_summed(road):
    """Each line through the quarter car's closed form (its fast path, other code than the
    general transfer), its mean powers and mean squares summed: the sums of a few hundred
    terms agree to rounding, 1e-10 leaves >= 1e3x of it."""
    m = regensus.model("quarter", c_s=700.0, R_L=8.0)  # not the paper's base
    lines = profile_lines(road, 17.0)
    r = periodic_figures(m, lines)
    a = np.abs(lines.amplitude[:, 0])
    h = regensus.harmonic(m, lines.frequency, amplitude=a)
    assert h.method == "closed form"
    for name, key in (("damper", "p_cs"), ("motor", "p_out"), ("tire", "p_ct")):
        assert float(r["power"][name]) == pytest.approx(float(np.sum(getattr(h, key))),
                                                        rel=1e-10)
    assert float(r["body_acc_rms"]) == pytest.approx(
        float(np.sqrt(np.sum(h.body_acc_peak ** 2) / 2)), rel=1e-10)
    assert float(r["tire_load_rms"]["tire"]) == pytest.approx(
        float(np.sqrt(np.sum(h.tire_load_peak ** 2) / 2)), rel=1e-10)
    # the road's power, from the tire forces, balances the dissipation
    total = sum(float(x) for x in r["power"].values())
    assert float(r["p_in"]) == pytest.approx(total, rel=1e-10)


def test_the_peaks_and_means_are_the_time_samples_of_the_sines(road):
    """The half car (two inputs, the rear delayed) through the superposition of sines in the
    time domain (regensus.simulate of the same lines as a Realisation): the peaks of its
    samples on the same grid and the means of its sampled powers equal the inverse FFT's
    peaks and Parseval's sums to rounding (1e-9: sums of 1e4 samples)."""
    m = regensus.model("half", c_s=1300.0)
    lines = profile_lines(road, 22.0)
    r = periodic_figures(m, lines)
    A = lines.amplitude[:, 0]
    t = np.arange(lines.samples) * lines.period / lines.samples
    sines = Realisation(lines.frequency, np.abs(A), np.angle(A) + np.pi / 2, t, seed=3,
                        random_amplitudes=False, speed=22.0)
    sim = regensus.simulate(m, sines)
    assert float(r["body_acc_peak"]) == pytest.approx(float(np.max(np.abs(sim.body_acc))),
                                                      rel=1e-9)
    for i, tire in enumerate(sim.tires):
        assert float(r["tire_load_peak"][tire]) == pytest.approx(
            float(np.max(np.abs(sim.tire_load[:, i]))), rel=1e-9)
        assert float(r["tire_force_peak"][tire]) == pytest.approx(
            float(np.max(np.abs(sim.tire_force[:, i]))), rel=1e-9)
    for name, p in r["power"].items():
        assert float(p) == pytest.approx(float(np.mean(sim.power[name])), rel=1e-9)
    assert float(r["body_acc_rms"]) == pytest.approx(float(np.sqrt(np.mean(sim.body_acc ** 2))),
                                                     rel=1e-9)


def test_each_wheel_follows_its_own_track():
    """A symmetric full car on two tracks: the left wheels' figures are those of the right
    wheels with the tracks swapped (bit for bit up to rounding, 1e-12), and equal tracks give
    equal left and right figures."""
    two = realise_profile("C", length=150.0, spacing=0.05, seed=5, tracks=2)
    swapped = RoadProfile(two.distance, two.z[:, ::-1].copy(), two.tracks, two.lateral)
    m = regensus.model("full")
    a = periodic_figures(m, profile_lines(two, 20.0))
    b = periodic_figures(m, profile_lines(swapped, 20.0))
    for side, other in (("fl", "fr"), ("rl", "rr")):
        assert float(a["power"][f"damper_{side}"]) == pytest.approx(
            float(b["power"][f"damper_{other}"]), rel=1e-12)
        assert float(a["tire_load_peak"][f"tire_{side}"]) == pytest.approx(
            float(b["tire_load_peak"][f"tire_{other}"]), rel=1e-12)
    assert float(a["power"]["damper_fl"]) != pytest.approx(float(a["power"]["damper_fr"]),
                                                           rel=1e-3)
    same = RoadProfile(two.distance, two.z[:, [0, 0]].copy(), two.tracks, two.lateral)
    c = periodic_figures(m, profile_lines(same, 20.0))
    assert float(c["power"]["damper_fl"]) == pytest.approx(float(c["power"]["damper_fr"]),
                                                           rel=1e-12)


def test_a_grade_does_not_move_the_suspension(road):
    """The same road on a 3 % climb: every figure unchanged (the grade is taken off before the
    series; what is left is rounding of heights 6 m larger, 1e-9)."""
    climb = road.with_heights(road.z + 0.03 * road.distance[:, None], "a 3 % grade")
    m = regensus.model("quarter")
    a = periodic_figures(m, profile_lines(road, 15.0))
    b = periodic_figures(m, profile_lines(climb, 15.0))
    for key in ("body_acc_rms", "body_acc_peak", "p_in"):
        assert float(b[key]) == pytest.approx(float(a[key]), rel=1e-9)


def test_a_profile_of_iso_lines_gives_the_random_roads_figures():
    """A realisation has the class's spectral amplitudes on the series' lines, so its sums are
    the random road's integral by the rectangle rule at df = v / L = 0.02 Hz: for the
    quarter car's widest-spaced features (modes of half-width ~0.3 Hz) an error of order
    (df / 0.3)^2 / 24 ~ 2e-4, and 5e-3 leaves >= 10x of it."""
    p = realise_profile("C", length=1000.0, spacing=0.05, seed=7)
    m = regensus.model("quarter")
    r = periodic_figures(m, profile_lines(p, 20.0))
    iso = regensus.random_road(m, "C", speed=20.0)
    assert float(r["power"]["motor"]) == pytest.approx(float(iso.p_out), rel=5e-3)
    assert float(r["body_acc_rms"]) == pytest.approx(float(iso.body_acc_rms), rel=5e-3)
    assert float(r["tire_load_rms"]["tire"]) == pytest.approx(float(iso.tire_load_rms),
                                                              rel=5e-3)


def test_a_measured_road_optimum_is_where_a_dense_sweep_has_its_minimum(road):
    """The exact optimum of the full car's dampers on a measured road against the same
    objective on 300 dampers: within one step of the sweep's best, and no better than it
    (1e-12, the objective's rounding)."""
    two = realise_profile("C", length=200.0, spacing=0.05, seed=11, tracks=2)
    res = regensus.optimize("full", two, speed=20.0, method="exact")
    assert res.excitation["kind"] == "profile" and res.feasible
    lo, hi = res.bounds["c_s"]
    grid = np.linspace(lo, hi, 300)
    J, violation = Objective("full", excitation(two, speed=20.0))(grid[:, None])
    ok = violation <= 0
    assert abs(res.x_opt[0] - grid[ok][np.argmin(J[ok])]) <= grid[1] - grid[0]
    assert res.objective <= np.min(J[ok]) * (1 + 1e-12)


def test_the_limits_bound_the_histories_peaks(road):
    """On a measured road the constraint is the history's own peak: a limit just below the
    base design's peak comfort acceleration makes the base design infeasible by its relative
    excess (the same peak computed twice: rounding, 1e-9 leaves >= 1e5x of it)."""
    m = regensus.model("quarter")
    peak = float(periodic_figures(m, profile_lines(road, 20.0))["body_acc_peak"])
    obj = Objective(m, excitation(road, speed=20.0),
                    constraints=regensus.Constraints(body_acc_peak=0.99 * peak,
                                                     tire_load_peak=None))
    _, violation = obj(np.array([[m.values["c_s"]]]))
    assert violation[0] == pytest.approx(1 / 0.99 - 1, rel=1e-9)


def test_the_design_commands_on_a_road_file(tmp_path):
    """optimize, --schedule-speed and --pareto with --road FILE, through main(argv): the
    command's optimum is the verb's on the same file (the same computation: equal but for the
    JSON's rounding of the decimal, 1e-12)."""
    path = write_profile_csv(realise_profile("C", length=80.0, spacing=0.05, seed=8),
                             tmp_path / "road.csv")
    status, out, err = _in_process(["optimize", "--road", path, "--speed", "20", "--method",
                                    "exact", "--json"])
    assert status == 0, err
    best = json.loads(out)
    direct = regensus.optimize("quarter", regensus.read_road(path), speed=20.0, method="exact")
    assert best["x_opt"] == pytest.approx(direct.x_opt, rel=1e-12)
    assert best["excitation"]["kind"] == "profile"
    status, out, err = _in_process(["optimize", "--model", "quarter", "--road", path,
                                    "--schedule-speed", "10,20", "--out", tmp_path / "s"])
    assert status == 0, err
    assert (tmp_path / "s" / "schedule.png").exists()
    status, _, err = _in_process(["optimize", "--road", path, "--speed", "20", "--pareto",
                                  "--population", "12", "--generations", "4", "--out",
                                  tmp_path / "p"])
    assert status == 0, err
    assert (tmp_path / "p" / "pareto_front.csv").exists()


@pytest.mark.parametrize("args, words", [
    (["--speed", "20", "--frequency", "2"], "one of"),
    ([], "--road needs the speed"),
    (["--schedule-class", "A,B", "--speed", "20"], "--schedule-speed"),
])
def test_a_road_file_refused_in_one_line(tmp_path, road, args, words):
    path = write_profile_csv(road, tmp_path / "road.csv")
    out = tmp_path / "out"
    status, _, err = _in_process(["optimize", "--road", path, *args, "--out", out])
    assert status == 2
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_the_api_refuses_a_measured_road_without_a_speed_or_a_wave_in_the_band(road):
    short = realise_profile("C", length=0.5, spacing=0.05)
    with pytest.raises(RegensusInputError, match="no wave of it falls in 0.5-15 Hz"):
        profile_lines(short, 20.0)
    with pytest.raises(RegensusInputError, match="needs the speed"):
        regensus.optimize("quarter", road)
    with pytest.raises(RegensusInputError, match="needs the speeds"):
        regensus.schedule("quarter", road)


@pytest.mark.parametrize("excite, speed", [(2.0, None), ("C", 20.0), ("profile", 20.0)])
def test_the_optimum_reports_the_power_to_the_loads(road, excite, speed):
    """``p_load`` at the optimum, on every excitation: the fast path's equals the general
    path's (the quarter car's closed form against the general solve: rounding, 1e-12), and on
    a measured road it is the motor's power at the optimum times its shares to the load."""
    m = regensus.model("quarter", R_L=10.0, c_s=400.0)
    e = road if excite == "profile" else excite
    fast = regensus.optimize(m, e, speed=speed, method="exact", lines=200)
    general = Objective(m, excitation(e, speed=speed, lines=200), solver="general")
    assert fast.p_load > 0
    assert fast.p_load == pytest.approx(
        float(general.metrics(np.array([fast.x_opt]))["p_load"][0]), rel=1e-12)
    if excite == "profile":
        r = periodic_figures(m.replace(c_s=fast.x_opt[0]), profile_lines(road, 20.0))
        v = m.values
        share = v["k_e"] / v["k_f"] * v["R_L"] / (v["R_m"] + v["R_L"])
        assert fast.p_load == pytest.approx(float(r["power"]["motor"]) * share, rel=1e-12)


def test_a_large_design_grid_in_blocks_equals_the_designs_one_by_one(road, monkeypatch):
    """Above ``BLOCK`` designs x lines the designs are solved a block at a time: the figures
    equal those of each design alone (the same arithmetic per design: rounding, 1e-12)."""
    from regensus.response import periodic

    monkeypatch.setattr(periodic, "BLOCK", 500)  # a few designs per block
    lines = profile_lines(road, 20.0)
    m = regensus.model("quarter", R_L=10.0)
    c = np.linspace(300.0, 3000.0, 7)
    grid = periodic_figures(m.replace(c_s=c[:, None]), lines)
    assert grid["body_acc_peak"].shape == (7,)
    for i, ci in enumerate(c):
        one = periodic_figures(m.replace(c_s=ci), lines)
        assert grid["power"]["motor"][i] == pytest.approx(float(one["power"]["motor"]), rel=1e-12)
        assert grid["body_acc_peak"][i] == pytest.approx(float(one["body_acc_peak"]), rel=1e-12)
        assert grid["tire_load_rms"]["tire"][i] == pytest.approx(
            float(one["tire_load_rms"]["tire"]), rel=1e-12)
