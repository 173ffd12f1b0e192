import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus.io.errors import RegensusInputError
from regensus.response import random_road as rr
from regensus.response.iso2631 import wk_weighting
from regensus.roads.iso8608 import CLASSES, realise, road_psd


def test_classes_and_psd():
    assert CLASSES["A"] == pytest.approx(16e-6)
    assert CLASSES["H"] == pytest.approx(16e-6 * 4 ** 7)
    # G_z(f) = G_d(f/v)/v; at n = n0: G_d0 / v
    assert road_psd(2.0, 20.0, 256e-6) == pytest.approx(256e-6 / 20.0)
    assert road_psd(4.0, 20.0, 256e-6) == pytest.approx(256e-6 / 20.0 / 4)


def test_power_balance(paper):
    """The road's power (from the tire force) is what the elements dissipate, to rounding
    (1e-9); the load's share is k_e / k_f R_L / (R_m + R_L) exactly; the tire-load ratio is the
    RMS load over the static (m_s + m_t) g."""
    r = regensus.random_road(paper.replace(R_L=5.0), "D", speed=15.0)
    assert r.p_in == pytest.approx(r.p_cs + r.p_ct + r.p_out, rel=1e-9)
    assert r.p_load == pytest.approx(r.p_out * 62.6 / 77.9 * 5 / 15.16, rel=1e-12)
    assert r.tire_load_ratio == pytest.approx(r.tire_load_rms / (295 * 9.80665), rel=1e-12)


@pytest.mark.parametrize("change", [{}, {"c_s": 300.0}, {"c_s": 3000.0}, {"m_s": 400.0},
                                    {"k_s": 30000.0}, {"m_t": 30.0}])
def test_zuo_zhang_closed_form_without_tire_damping(paper, change):
    p = paper.replace(alpha=0.0, **change)
    r = regensus.random_road(p, "C", speed=20.0, band=(0.01, 2000.0), lines=200000,
                             policy="clamp")
    expected = rr.zuo_zhang_power(p.k_t, CLASSES["C"], 20.0)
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
        assert wk_weighting(f) == pytest.approx(v / 1000, rel=0.005), f


@pytest.mark.parametrize("name", ["quarter", "half", "full"])
def test_linear_in_road_and_each_line_has_its_own_ct(name):
    """Class C has four times class B's G_d(n0): powers scale by 4, RMS figures by 2, eta not
    at all (exact, so to rounding: 1e-12)."""
    a = regensus.random_road(name, "B", speed=20.0, lines=4000)
    b = regensus.random_road(name, "C", speed=20.0, lines=4000)
    assert b.p_out == pytest.approx(4 * a.p_out, rel=1e-12)
    assert b.body_acc_rms == pytest.approx(2 * a.body_acc_rms, rel=1e-12)
    assert b.eta == pytest.approx(a.eta, rel=1e-12)
    # with a constant c_t (beta = 0) the result differs: the frequency dependence matters
    flat = regensus.random_road(regensus.model(name, beta=0.0, alpha=500.0), "C", speed=20.0,
                                lines=4000)
    assert abs(flat.p_ct / b.p_ct - 1) > 0.05


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_a_grid_of_designs_broadcasts_with_the_speeds(name):
    m = regensus.model(name)
    key = m.keys_of("c_s")[0]
    cs = np.linspace(200, 2000, 7)
    v = np.array([10.0, 20.0, 30.0])
    grid = regensus.random_road(m.replace(c_s=cs), "C", speed=v, lines=4000)
    assert grid.p_out.shape == (7, 3) and grid.body_acc_wk_rms.shape == (7, 3)
    one = regensus.random_road(m.replace(c_s=cs[2]), "C", speed=v[1], lines=4000)
    # each grid point is the single design's arithmetic, batched: rounding ~1e-15; 1e-12 leaves >=
    # 1e3x
    assert grid.p_out[2, 1] == pytest.approx(one.p_out, rel=1e-12)
    assert grid.tire_load_rms_of(m.tires()[-1].name)[2, 1] == pytest.approx(
        one.tire_load_rms_of(m.tires()[-1].name), rel=1e-12)
    assert key in m.values


def test_time_realisation_agrees_with_spectrum(paper):
    real = realise("C", 20.0, duration=20.0, sample_rate=400.0, seed=4)
    sim = regensus.simulate(paper, real)
    # over the whole period of the realisation, cross terms vanish: the time mean of p_out is
    # the discrete spectral sum exactly (the samples' mean over one whole period is exact for
    # every line below the Nyquist frequency: rounding only)
    h = regensus.harmonic(paper, real.frequency, amplitude=1.0)
    discrete = np.sum(real.amplitude ** 2 * h.p_out)
    p_motor = sim.power["motor"]
    assert np.mean(p_motor) == pytest.approx(discrete, rel=1e-9)
    # the realisation's lines and the spectrum's are the same lines: the exact time-domain
    # integral over whole periods equals the sum of the lines' powers up to rounding of 1e4-term
    # sums, ~2e-12 x 0.1; 1e-12 leaves >= 10x
    assert sim.energy["e_out"] / sim.solver["period"] == pytest.approx(discrete, rel=1e-12)
    # and that discrete sum approximates the continuous spectral integral (df = 0.05 Hz)
    spectral = regensus.random_road(paper, "C", speed=20.0, lines=20000)
    assert discrete == pytest.approx(spectral.p_out, rel=0.01)
    # random amplitudes and a short window: the seeds' mean within 3 standard errors
    values = []
    for seed in range(24):
        r = realise("C", 20.0, duration=5.0, sample_rate=400.0, seed=seed,
                    random_amplitudes=True)
        values.append(np.sqrt(np.mean(regensus.simulate(paper, r).body_acc ** 2)))
    values = np.array(values)
    se = values.std(ddof=1) / np.sqrt(values.size)
    assert abs(np.sqrt(np.mean(values ** 2)) - spectral.body_acc_rms) < 3 * se + 0.02 * \
        spectral.body_acc_rms


def test_time_domain_monte_carlo_agrees_with_the_spectral_half_car():
    """Seeded ISO 8608 realisations (Rayleigh amplitudes) driven through the half car with the
    front-rear delay, in the time domain: each realisation's books over its period are its
    lines' powers (exact superposition) and balance; the ensemble means of the motors' power
    and of the pitch acceleration's mean square (which the delay shapes: a wrong delay or
    phase sign would move it far) agree with the spectral solution within three standard
    errors."""
    h = regensus.model("half")
    speed = 20.0
    spectral = regensus.random_road(h, "C", speed=speed)
    means, pitch = [], []
    for seed in range(12):
        real = realise("C", speed, 10.0, 400.0, seed=seed, random_amplitudes=True)
        sim = regensus.simulate(h, real)
        e = sim.energy
        assert abs(e["balance_residual"]) < 1e-9 * e["e_in"]
        lines = regensus.harmonic(h, real.frequency, amplitude=1.0, speed=speed)
        per_line = sum(np.sum(lines.power[m.name] * real.amplitude ** 2) for m in h.motors())
        assert e["e_out"] / sim.solver["period"] == pytest.approx(per_line, rel=1e-9)
        means.append(per_line)
        acc = sim.acceleration("theta")
        pitch.append(np.mean(acc ** 2))
    for sample, ref in ((np.array(means), spectral.p_out),
                        (np.array(pitch), spectral.acceleration_rms["theta"] ** 2)):
        se = sample.std(ddof=1) / np.sqrt(sample.size)
        assert abs(sample.mean() - ref) < 3 * se, (sample.mean(), ref, se)


def test_realisation_is_seeded():
    a = realise("C", 20.0, seed=1)
    b = realise("C", 20.0, seed=1)
    c = realise("C", 20.0, seed=2)
    np.testing.assert_array_equal(a.phase, b.phase)
    assert not np.array_equal(a.phase, c.phase)
    assert a.seed == 1


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_route(tmp_path, name):
    path = tmp_path / "r.toml"
    path.write_text('[[segment]]\nclass = "C"\nspeed_kmh = 72\nduration_s = 3600\n'
                    '[[segment]]\ngd0 = 64e-6\nspeed = 30\ndistance_km = 54\n'
                    'c_s = 800\n')
    segs = regensus.load_route(path)
    assert segs[0].speed == pytest.approx(20.0) and segs[1].duration == pytest.approx(1800)
    res = regensus.route(name, segs)
    one = regensus.random_road(name, "C", speed=20.0, lines=4000)
    # a route's segments are the same random-road evaluations, a mean times a duration: rounding
    # ~1e-15; 1e-12 leaves >= 1e3x
    assert res["segments"][0]["energy_motor_wh"] == pytest.approx(one.p_out, rel=1e-12)
    assert res["total"]["energy_motor_wh"] == pytest.approx(
        sum(s["energy_motor_wh"] for s in res["segments"]), rel=1e-12)
    # the second segment's c_s sets every suspension damper of the model
    m = regensus.model(name, c_s=800.0)
    two = regensus.random_road(m, None, gd0=64e-6, speed=30.0, lines=4000)
    # as above: ~1e-15; 1e-12 leaves >= 1e3x
    assert res["segments"][1]["p_out"] == pytest.approx(two.p_out, rel=1e-12)


@pytest.mark.parametrize("text, fragment", [
    ('[[segment]]\nclass = "Z"\nspeed = 3\nduration_s = 4\n', "not an ISO 8608 class"),
    ('[[segment]]\nclass = "C"\nduration_s = 4\n', "speed [m/s] or speed_kmh"),
    ('[[segment]]\nclass = "C"\nspeed = -3\nduration_s = 4\n', "speed = -3 m/s"),
    ('[[segment]]\nclass = "C"\nspeed = 3\n', "give one of duration_s"),
    ('[[segment]]\nclass = "C"\nspeed = 3\nduration_s = 4\ncolour = 1\n', "unknown key"),
    ('speed = 3\n', "unknown key 'speed'; valid: segment"),
])
def test_bad_routes(tmp_path, text, fragment):
    path = tmp_path / "r.toml"
    path.write_text(text)
    with pytest.raises(RegensusInputError) as exc:
        regensus.load_route(path)
    assert fragment in str(exc.value)


def test_cli(run_cli, tmp_path):
    status, out, err = run_cli("random-road", "--road-class", "C", "--speed", "20", "--json")
    assert status == 0, err
    d = json.loads(out)
    for k in ("p_cs", "p_ct", "p_out", "p_in", "p_load", "eta", "body_acc_rms",
              "body_acc_wk_rms", "tire_load_rms", "stroke_rms", "lift_off_probability"):
        assert k in d
    ref = regensus.random_road(regensus.preset(), "C", speed=20.0)
    assert d["p_out"] == float(ref.p_out) and d["body_acc_wk_rms"] == float(ref.body_acc_wk_rms)
    status2, out2, _ = run_cli("random-road", "--road-class", "C", "--speed-kmh", "72", "--json")
    # the same computation read back from repr-exact JSON: ~1 eps; 1e-12 leaves >= 1e3x
    assert json.loads(out2)["p_out"] == pytest.approx(d["p_out"], rel=1e-12)
    status, out, err = run_cli("random-road", "--model", "full", "--road-class", "B", "--speed",
                               "25", "--coherence", "0.5", "--json")
    assert status == 0, err
    assert json.loads(out)["coherence"] == 0.5
    route = tmp_path / "r.toml"
    route.write_text('[[segment]]\nclass = "C"\nspeed_kmh = 50\ndistance_km = 2\n')
    status, out, err = run_cli("route", route, "--json", "--out", tmp_path / "o")
    assert status == 0, err
    assert json.loads(out)["total"]["energy_motor_wh"] > 0
    assert (tmp_path / "o" / "route.csv").exists()
    status, out, err = run_cli("route", route, "--model", "half", "--json")
    assert status == 0, err
    ref = regensus.random_road("half", "C", speed=50 / 3.6, lines=4000)
    assert json.loads(out)["segments"][0]["p_out"] == pytest.approx(float(ref.p_out),
                                                                    # the same computation read
                                                                    # back from repr-exact JSON:
                                                                    # ~1 eps; 1e-12 leaves >= 1e3x
                                                                    rel=1e-12)
    # --lines reaches every segment's grid (it had no option on the command line)
    status, out, err = run_cli("route", route, "--model", "half", "--lines", "300", "--json")
    assert status == 0, err
    ref = regensus.random_road("half", "C", speed=50 / 3.6, lines=300)
    assert json.loads(out)["lines"] == 300
    # the same computation read back from repr-exact JSON: ~1 eps; 1e-12 leaves >= 1e3x
    assert json.loads(out)["segments"][0]["p_out"] == pytest.approx(float(ref.p_out), rel=1e-12)


@pytest.mark.parametrize("args, fragment", [
    (["--road-class", "Q", "--speed", "20"], "use one of A-H"),
    (["--road-class", "C", "--speed", "0"], "speed = 0 m/s"),
    (["--road-class", "C", "--speed", "-5"], "speed = -5 m/s"),
    (["--road-class", "C", "--speed", "20", "--band", "15:0.5"], "empty or inverted"),
    (["--road-class", "C", "--speed", "20", "--band", "2:2"], "empty or inverted"),
    (["--road-class", "C", "--speed", "20", "--band", "a:b"], "--band = 'a' is not a number [Hz]"),
    (["--road-class", "C", "--speed", "20", "--band", "2"], "expected LO:HI"),
    (["--road-class", "C"], "--speed"),
    (["--speed", "20"], "--road-class A-H"),
    (["--model", "full", "--road-class", "C", "--speed", "9", "--coherence", "2"], "--coherence"),
])
def test_cli_bad_input(run_cli, args, fragment):
    assert_bad_input(*run_cli("random-road", *args), fragment)


def test_cli_bad_route(run_cli, tmp_path):
    route = tmp_path / "r.toml"
    route.write_text("[[segment]\n")
    assert_bad_input(*run_cli("route", route, "--out", tmp_path / "o"), "is not valid TOML")
    assert not (tmp_path / "o").exists()


def test_what_is_solved_once_per_model_is_never_stale(paper):
    """The quarter car of a Params set, its refinement modes and the base spectral grid are
    made once and kept: a second call, another band or another set gives what a fresh model
    gives, bit for bit."""
    import regensus
    from regensus.model.catalogue import _build_from_params

    assert regensus.as_model(paper) is regensus.as_model(paper)
    for p in (paper, paper.replace(c_s=400.0), paper.replace(c_s=400.0)):
        for band, lines in (((0.5, 15.0), 10000), ((1.0, 12.0), 400), ((0.5, 15.0), 10000)):
            got = regensus.random_road(p, "C", speed=20.0, band=band, lines=lines)
            fresh = regensus.random_road(_build_from_params(p), "C", speed=20.0, band=band,
                                         lines=lines)
            assert got.p_out == fresh.p_out and got.body_acc_rms == fresh.body_acc_rms
    assert regensus.random_road(paper.replace(c_s=400.0), "C", speed=20.0).p_out != \
        regensus.random_road(paper, "C", speed=20.0).p_out


def test_many_designs_without_refinement_are_each_their_own_small_batch():
    """Past the spectral chunk the designs are integrated a block at a time; where no mode
    needs refinement (the common case) every block is on the base grid. Each design is then
    the same arithmetic as in a small batch: equal to rounding (measured 0), checked at 1e-12."""
    import regensus

    m = regensus.model("quarter", R_L=5.0)
    k_t = np.linspace(150000.0, 170000.0, 384)
    many = regensus.random_road(m.replace(k_t=k_t), "C", speed=20.0)
    few = regensus.random_road(m.replace(k_t=k_t[::37]), "C", speed=20.0)
    for key in ("p_load", "body_acc_wk_rms", "tire_load_rms"):
        a, b = np.asarray(getattr(many, key))[::37], np.asarray(getattr(few, key))
        assert np.max(np.abs(a / b - 1)) < 1e-12, key


def test_a_vehicles_designs_in_blocks_equal_each_design_alone():
    """A full car's designs are solved in blocks of equal grids, each design on its own grid
    (the base one where its modes refine nothing, else refined at them): each design's
    figures equal its own solve at two speeds. Both kinds are in the grid (checked). The same
    arithmetic batched, only the products' order within BLAS may differ: rounding ~1e-15
    (measured 5e-16); checked at 1e-12."""
    from regensus.response.spectral import refinement_modes, spectral_grid

    m = regensus.model("full")
    corners = [k for k in m.values if k.startswith("c_s_")]
    cs = np.array([300.0, 305.0, 800.0, 1800.0, 2400.0, 3000.0])  # 300, 305: one refined block
    alone = [m.replace(**dict.fromkeys(corners, c)) for c in cs]
    sizes = [spectral_grid((0.5, 15.0), 2000, *refinement_modes(one, (0.5, 15.0), 2000))[0].size
             for one in alone]
    base = spectral_grid((0.5, 15.0), 2000)[0].size  # a refined grid has more nodes
    assert sizes[0] == sizes[1] > sizes[2] > sizes[3] == sizes[4] == sizes[5] == base, sizes
    v = [15.0, 25.0]
    grid = regensus.random_road(m.replace(**{k: cs[:, None] for k in corners}), "C", speed=v,
                                lines=2000)
    for i, one in enumerate(alone):
        r = regensus.random_road(one, "C", speed=v, lines=2000)
        for key in ("p_out", "p_cs", "p_in", "body_acc_wk_rms", "tire_load_rms", "stroke_rms"):
            got = np.asarray(getattr(grid, key)).reshape(len(cs), len(v))[i]
            np.testing.assert_allclose(got, np.ravel(getattr(r, key)), rtol=1e-12, atol=0,
                                       err_msg=key)
        for e, p in r.power.items():
            np.testing.assert_allclose(np.asarray(grid.power[e]).reshape(len(cs), len(v))[i],
                                       np.ravel(p), rtol=1e-12, atol=0, err_msg=e)
