"""Real roads: OpenCRG and CSV profiles, ISO 8608 classification, bumps, trips, ISO 2631 VDV."""

import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus.model import model
from regensus.response.iso2631 import crest_factor, vdv, weighted_acceleration, wk_response
from regensus.response.trip import drive
from regensus.response.trip_road import load_speed_trace
from regensus.roads.classify import classify
from regensus.roads.crg import CRG_FORMATS, read_crg, write_crg
from regensus.roads.events import Bump, parse_event, place_events
from regensus.roads.iso8608 import class_gd0, class_limits
from regensus.roads.profiles import RoadProfile, read_profile_csv, read_road, realise_profile

EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples"


# --- classification ----------------------------------------------------------------------------
@pytest.mark.parametrize("road_class", list("ABCDEFGH"))
def test_classification_of_seeded_realisations(road_class):
    """Every class A-H: the right letter, G_d(n0) within 5 %, w within 0.05 of 2.

    A random-phase realisation's PSD is the class's up to the estimator's scatter (Welch
    averaging of 4 km in 409.6 m segments): 5 % is the issue's bound; seeds 0-7 give
    0.1-2.2 %."""
    seed = "ABCDEFGH".index(road_class)
    prof = realise_profile(road_class, 4000.0, 0.1, seed=seed, n_min=0.005)
    r = classify(prof)
    assert r.road_class == road_class
    assert r.gd0 == pytest.approx(class_gd0(road_class), rel=0.05)
    assert r.waviness == pytest.approx(2.0, abs=0.05)
    lo, hi = r.gd0_ci
    assert lo < r.gd0 < hi and hi / lo < 1.3


def test_class_limits_are_the_standards_factor_of_four():
    lim = class_limits()
    assert lim["A"][0] == 0 and np.isinf(lim["H"][1])
    for a, b in zip("ABCDEFG", "BCDEFGH"):
        assert lim[a][1] == pytest.approx(lim[b][0]) and lim[b][1] / lim[b][0] == \
            pytest.approx(4.0) or b == "H"


@pytest.mark.parametrize("fmt", CRG_FORMATS)
def test_crg_round_trip_gives_back_the_class_and_gd0(tmp_path, fmt):
    prof = realise_profile("D", 1500.0, 0.1, seed=11, tracks=2, n_min=0.005)
    path = tmp_path / f"synthetic_{fmt}.crg"
    write_crg(prof, path, fmt=fmt, comment="SYNTHETIC round trip")
    back = read_crg(path, lateral=(0.75, -0.75))
    # single-precision formats store heights to ~1e-7 relative of their range
    np.testing.assert_allclose(back.z, prof.z, atol=2e-6 * np.max(np.abs(prof.z)))
    np.testing.assert_allclose(back.distance, prof.distance, atol=1e-9)
    a, b = classify(prof), classify(back)
    assert b.road_class == "D" == a.road_class
    assert b.gd0 == pytest.approx(a.gd0, rel=1e-4)
    assert b.gd0 == pytest.approx(class_gd0("D"), rel=0.05)
    assert "SYNTHETIC round trip" in back.notes[0]


def test_crg_wheel_paths_sample_the_surface_between_tracks(tmp_path):
    x = np.arange(0, 50.0, 0.1)
    left, right = 0.01 * np.sin(x), -0.01 * np.sin(x)
    prof = RoadProfile(x, np.stack([left, right], 1), ("left", "right"), (0.5, -0.5), "two")
    write_crg(prof, tmp_path / "two.crg")
    mid = read_crg(tmp_path / "two.crg", lateral=(0.0,))  # OpenCRG interpolates linearly in v
    np.testing.assert_allclose(mid.z[:, 0], 0.0, atol=1e-7)
    edge = read_crg(tmp_path / "two.crg", lateral=(0.5,))
    np.testing.assert_allclose(edge.z[:, 0], left, atol=1e-7)


def test_csv_profiles_one_and_two_tracks_and_resampling(tmp_path):
    p = tmp_path / "p.csv"
    p.write_text("distance_m,z_left_m,z_right_m\n0,0,0\n0.1,0.001,0.002\n0.2,0.002,0.001\n"
                 "0.3,0.001,0\n")
    prof = read_profile_csv(p, track_width=1.6)
    assert prof.tracks == ("left", "right") and prof.lateral == (0.8, -0.8)
    q = tmp_path / "q.csv"
    q.write_text("distance_m,z_m\n0,0\n0.1,0.001\n0.25,0.002\n0.3,0.001\n0.4,0\n")
    with pytest.warns(UserWarning, match="resampled"):
        r = read_profile_csv(q)
    assert r.spacing == pytest.approx(0.1) and any("resampled" in n for n in r.notes)
    assert r.height(0.2) == pytest.approx(0.001 + 0.001 * (0.1 / 0.15))


@pytest.mark.parametrize("text, fragment", [
    ("distance_m,z_m\n0,0\n0.1,0\n0.1,0\n", "increase strictly"),
    ("distance_m,z_m\n0,0\n0.1,5\n0.2,-5\n0.3,5\n", "metres (not mm)"),
    ("distance_m,height\n0,0\n", "distance_m, z_m"),
    ("distance_m,z_m\n0,0\n0.1,abc\n0.2,0\n", "not a number"),
])
def test_bad_profiles_are_refused(tmp_path, run_cli, text, fragment):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    assert_bad_input(*run_cli("road", "classify", path), fragment)


def test_a_broken_crg_is_one_line(tmp_path, run_cli):
    bad = tmp_path / "bad.crg"
    bad.write_text("$CT\nnot a crg\n$\n")
    assert_bad_input(*run_cli("road", "classify", bad), "OpenCRG file")


# --- events ------------------------------------------------------------------------------------
def test_bump_shapes():
    x = np.linspace(0, 10, 100001)
    r = Bump("round", 0.08, 0.5, 5.0)
    z = r.height_at(x)
    assert z.max() == pytest.approx(0.08, rel=1e-6) and x[np.argmax(z)] == pytest.approx(5.25)
    assert z[(x < 5.0) | (x > 5.5)].max() == 0
    R = (0.5 ** 2 / 4 + 0.08 ** 2) / (2 * 0.08)  # the arc's radius, through the ends
    assert r.height_at(5.25 + 0.1) == pytest.approx(np.sqrt(R ** 2 - 0.1 ** 2) - (R - 0.08))
    f = Bump("flat", 0.1, 4.0, 2.0, plateau=2.0).height_at(x)
    assert f[(x > 3.0) & (x < 5.0)].min() == pytest.approx(0.1)  # the plateau
    assert Bump("flat", 0.1, 4.0, 2.0, plateau=2.0).height_at(2.5) == pytest.approx(0.05)
    s = Bump("sine", -0.05, 1.0, 1.0).height_at(x)  # a pothole
    assert s.min() == pytest.approx(-0.05, rel=1e-6) and s.max() == 0
    assert parse_event("flat:0.07:3:1@60") == Bump("flat", 0.07, 3.0, 60.0, 1.0)


@pytest.mark.parametrize("spec, fragment", [
    ("round:0.08:0.5", "SHAPE:HEIGHT:LENGTH"), ("cube:0.1:1@3", "bump shape"),
    ("round:0.4:0.5@3", "half its length"), ("flat:0.1:1:2@3", "plateau"),
    ("sine:0:1@3", "non-zero"), ("round:x:1@3", "numbers"),
])
def test_bad_bumps(spec, fragment, run_cli):
    assert_bad_input(*run_cli("drive", "--road", EXAMPLES / "synthetic_profile.csv",
                              "--speed", "10", "--bump", spec), fragment)


def test_a_bump_past_the_end_is_refused():
    prof = realise_profile("A", 20.0, 0.05, seed=0)
    with pytest.raises(regensus.RegensusInputError, match="past the end"):
        place_events(prof, [Bump("round", 0.05, 0.5, 19.9)])


# --- trips -------------------------------------------------------------------------------------
def _sine_profile(wavelength=5.0, Z=0.01, length=400.0, spacing=0.01):
    x = np.arange(0, length + 1e-9, spacing)
    return RoadProfile(x, (Z * np.sin(2 * np.pi * x / wavelength))[:, None], ("centre",),
                       (0.0,), "sine")


def test_a_sine_profile_at_constant_speed_gives_the_harmonic_response():
    """The steady second half of a 400 m sine road at 10 m/s (2 Hz), with the tire law at the
    road's own frequency (as the sine segments do): the harmonic closed form.

    Tolerance 5e-4: the profile's linear interpolation at 500 samples a wavelength changes
    the mean square of a sine by about (pi / 500)^2 / 3 = 1.3e-5, the window's edges and the
    gradient-based power add less; an error in the wheel delay, c_t or the books would be
    far larger."""
    q = model("quarter")
    trip = drive(q, _sine_profile(), speed=10.0, ct_at="dominant")
    assert trip.c_t_frequency == pytest.approx(2.0, rel=1e-4)
    ref = regensus.harmonic(regensus.preset(), trip.c_t_frequency, amplitude=0.01)
    steady = trip.t >= trip.duration / 2
    assert np.mean(trip.power["motor"][steady]) == pytest.approx(ref.p_out, rel=5e-4)
    assert np.mean(trip.power["damper"][steady]) == pytest.approx(ref.p_cs, rel=5e-4)
    assert np.sqrt(np.mean(trip.tire_load["tire"][steady] ** 2)) == \
        pytest.approx(ref.tire_load_rms, rel=5e-4)
    assert np.sqrt(np.mean(trip.body_acc[steady] ** 2)) == \
        pytest.approx(ref.body_acc_rms, rel=5e-4)


@pytest.mark.parametrize("name", ["quarter", "half", "full"])
def test_bump_energy_books_balance(name):
    prof = realise_profile("B", 60.0, 0.05, seed=2, tracks=2 if name == "full" else 1)
    trip = drive(model(name), prof, speed=8.0, events=[parse_event("round:0.08:0.5@30")])
    e = trip.energy
    # the books are exact integrals of the held road (Van Loan): rounding only, 1e-10
    dissipated = sum(e[m.name] for m in trip.model.elements if m.kind != "spring")
    assert e["e_in"] == pytest.approx(dissipated + e["stored_change"], rel=1e-10)
    assert e["e_cs"] + e["e_ct"] + e["e_out"] == pytest.approx(dissipated, rel=1e-12)
    assert abs(e["balance_residual"]) < 1e-10 * e["e_in"]
    # exact integrals of the held road (Van Loan): rounding of n ~ 1e4 step sums, ~2e-12 relative
    # (observed ~1e-14); 1e-10 leaves >= 10x
    assert abs(trip.summary()["energy_balance"]) < 1e-10
    assert trip.summary()["peak_motor_power"] > 10 * trip.summary()["mean_motor_power"]


def test_speed_trace_at_constant_speed_equals_the_constant_speed_path(tmp_path):
    prof = realise_profile("C", 120.0, 0.05, seed=4, tracks=2)
    m = model("full")
    a = drive(m, prof, speed=12.0)
    trace = tmp_path / "trace.csv"
    trace.write_text("time_s,speed_mps\n0,12\n5,12\n20,12\n")
    b = drive(m, prof, speed_trace=load_speed_trace(trace))
    assert a.t.size == b.t.size
    # the same road sampled through the same interpolation: rounding of the distances, ~1e-15 m x
    # the slope; 1e-12 m leaves >= 1e2x
    np.testing.assert_allclose(b.road, a.road, rtol=0, atol=1e-12)
    for k in a.energy:
        # the same trip on a time grid built another way (the trace's cumulative sums): rounding
        # ~1e-13 of the time grid carried through the books; 1e-9 leaves >= 1e3x
        assert b.energy[k] == pytest.approx(a.energy[k], rel=1e-9, abs=1e-12)
    assert b.summary()["vdv"] == pytest.approx(a.summary()["vdv"], rel=1e-9)


def test_each_wheel_sees_its_own_position_and_track():
    prof = realise_profile("C", 80.0, 0.05, seed=5, tracks=2, track_width=1.55)
    m = model("full")
    trip = drive(m, prof, speed=10.0)
    wheelbase = m.values["a"] + m.values["b"]
    i = trip.t.size // 2
    x = trip.position[i]
    assert trip.road[i, 0] == pytest.approx(prof.height(x, 0.775))  # front left
    assert trip.road[i, 1] == pytest.approx(prof.height(x, -0.775))  # front right
    assert trip.road[i, 3] == pytest.approx(prof.height(x - wheelbase, -0.775))  # rear right
    assert trip.road[i, 0] != pytest.approx(trip.road[i, 1])


def test_varying_speed_trip_covers_the_trace_distance():
    prof = realise_profile("B", 300.0, 0.05, seed=6)
    t, v = load_speed_trace(EXAMPLES / "speed_trace.csv")
    trip = drive(model("quarter"), prof, speed_trace=(t, v))
    expected = np.trapezoid(v, t)
    assert trip.position[-1] == pytest.approx(expected, rel=1e-3)
    assert trip.speed[0] == 5.0 and trip.speed.max() == 15.0


# --- ISO 2631-1 --------------------------------------------------------------------------------
def test_vdv_and_crest_factor_of_a_sine():
    """A 4 Hz sine of 1 m/s^2 for 60 s: weighted by |W_k(4 Hz)|, VDV = a (3 T / 8)^(1/4), crest
    factor sqrt 2 (the filter's start-up transient costs < 0.5 %)."""
    fs, T, f = 1000.0, 60.0, 4.0
    t = np.arange(0, T, 1 / fs)
    aw = weighted_acceleration(np.sin(2 * np.pi * f * t), fs)
    g = abs(wk_response(f))
    assert np.sqrt(np.mean(aw[t > 5] ** 2)) == pytest.approx(g / np.sqrt(2), rel=1e-3)
    assert vdv(aw, fs) == pytest.approx(g * (3 * T / 8) ** 0.25, rel=5e-3)
    assert crest_factor(aw[t > 5]) == pytest.approx(np.sqrt(2), rel=1e-3)


def test_wk_response_is_the_product_of_the_standards_four_filters():
    """The weighting, written once as one rational function, against its four filters of
    ISO 2631-1 Annex A evaluated one by one here, from 1 mHz to 100 kHz; and its magnitude
    against the real-arithmetic one the spectral analyses use. Each side takes some 30
    roundings of 1.1e-16, so they agree to ~1e-14; asserted at 1e-12."""
    from regensus.response.iso2631 import wk_weighting

    f = np.logspace(-3, 5, 2001)
    s = 2j * np.pi * f
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * x for x in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
    q1, q4, q5, q6 = 1 / np.sqrt(2), 0.63, 0.91, 0.91
    high_pass = s ** 2 / (s ** 2 + w1 / q1 * s + w1 ** 2)
    low_pass = w2 ** 2 / (s ** 2 + w2 / q1 * s + w2 ** 2)
    transition = (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    step = (s ** 2 + w5 / q5 * s + w5 ** 2) / (s ** 2 + w6 / q6 * s + w6 ** 2)
    expected = high_pass * low_pass * transition * step
    got = wk_response(f)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=0)
    np.testing.assert_allclose(wk_weighting(f), np.abs(expected), rtol=1e-12, atol=0)
    assert wk_response(0.0) == 0


def test_wk_gain_matches_the_standards_table():
    # ISO 2631-1:1997 Table 3, W_k x 1000: 1 Hz 482, 4 Hz 967, 8 Hz 1036, 16 Hz 768
    for f, w in ((1.0, 0.482), (4.0, 0.967), (8.0, 1.036), (16.0, 0.768)):
        assert abs(wk_response(f)) == pytest.approx(w, rel=0.02)


# --- command line ------------------------------------------------------------------------------
@pytest.mark.slow
def test_cli_realise_classify_and_drive(tmp_path, run_cli):
    crg = tmp_path / "synthetic_c.crg"
    status, _, err = run_cli("road", "realise", crg, "--road-class", "C", "--length", "200",
                             "--tracks", "2", "--seed", "3")
    assert status == 0, err
    status, out, err = run_cli("road", "classify", crg, "--json", "--out", tmp_path / "cls")
    assert status == 0, err
    d = json.loads(out)
    assert d["class"] == "C" and d["units"]["gd0"] == "m^3"
    assert (tmp_path / "cls" / "psd.png").stat().st_size > 10000
    status, out, err = run_cli("drive", "--road", crg, "--speed", "15", "--model", "half",
                               "--bump", "round:0.08:0.5@100", "--json", "--out",
                               tmp_path / "trip")  # the full car: the guide's cli_usage page
    assert status == 0, err
    s = json.loads(out)
    assert s["distance"] == pytest.approx(200.0, abs=0.1)
    assert set(s["tires"]) == {"tire_front", "tire_rear"}
    assert s["vdv"] > 0 and s["units"]["vdv"] == "m/s^1.75"
    for f in ("trip.csv", "trip.csv.json", "summary.json", "road.png", "trip.png"):
        assert (tmp_path / "trip" / f).is_file()
    import pandas as pd

    frame = pd.read_csv(tmp_path / "trip" / "trip.csv")
    assert "motor_power [W]" in frame.columns and len(frame) > 1000


def test_cli_realise_refuses_a_name_that_hides_synthetic(tmp_path, run_cli):
    assert_bad_input(*run_cli("road", "realise", tmp_path / "measured.crg"), "synthetic")
    assert not (tmp_path / "measured.crg").exists()


@pytest.mark.parametrize("args, fragment", [
    (["--speed", "10", "--speed-trace", "x.csv"], "one of --speed"),
    ([], "one of --speed"),
    (["--speed", "-3"], "speed"),
])
def test_cli_drive_bad_input(args, fragment, run_cli, tmp_path):
    assert_bad_input(*run_cli("drive", "--road", EXAMPLES / "synthetic_profile.csv", *args,
                              "--out", tmp_path / "t"), fragment)
    assert not (tmp_path / "t").exists()


def test_cli_bad_speed_trace(tmp_path, run_cli):
    trace = tmp_path / "trace.csv"
    trace.write_text("time_s,speed_mps\n0,5\n1,-2\n")
    assert_bad_input(*run_cli("drive", "--road", EXAMPLES / "synthetic_profile.csv",
                              "--speed-trace", trace), "speed -2 m/s")


def test_shipped_examples_are_labelled_synthetic():
    assert "SYNTHETIC" in (EXAMPLES / "synthetic_profile.csv").read_text().splitlines()[0]
    prof = read_road(EXAMPLES / "synthetic_class_c.crg")
    assert "SYNTHETIC" in prof.notes[0]
    assert classify(prof).road_class == "C"


def test_a_route_mixes_spectral_and_measured_segments():
    segs = regensus.load_route(EXAMPLES / "route_mixed.toml")
    assert [s.profile is not None for s in segs] == [False, True, False]
    r = regensus.route(regensus.preset(), segs)
    measured = r["segments"][1]
    trip = drive(model("quarter"), read_road(EXAMPLES / "synthetic_profile.csv"),
                 speed=10.0)
    assert measured["class"] == "measured"
    # a route's measured segment is the same trip, its energy divided by 3600: 1 rounding; 1e-12
    # leaves >= 1e3x
    assert measured["energy_motor_wh"] == pytest.approx(trip.energy["motor"] / 3600, rel=1e-12)
    assert measured["duration_s"] == pytest.approx(trip.duration, abs=1e-3)
    assert r["total"]["energy_motor_wh"] == pytest.approx(
        sum(s["energy_motor_wh"] for s in r["segments"]))
    half = regensus.route("half", segs)
    assert half["segments"][1]["energy_load_wh"] > 0  # the half car's motors have a load


def test_a_measured_segment_takes_no_road_class(tmp_path):
    route = tmp_path / "r.toml"
    route.write_text(f'[[segment]]\nprofile = "{EXAMPLES / "synthetic_profile.csv"}"\n'
                     'speed = 10\nclass = "C"\n')
    with pytest.raises(regensus.RegensusInputError, match="does not go with profile"):
        regensus.load_route(route)


def test_events_on_a_long_road_are_refused_before_the_fine_grid_is_made():
    """A short bump resamples the road at a twentieth of its length: on a long road that grid
    is counted and refused before it is allocated."""
    prof = realise_profile("A", 30000.0, 0.5, seed=0)
    with pytest.raises(regensus.RegensusInputError, match="profile samples at the events'"):
        drive(model("quarter"), prof, speed=10.0, events=[parse_event("sine:0.05:0.01@100")])
