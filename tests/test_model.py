"""The vehicle model layer: the general solver against the closed form, the power books of
every model, the reductions between models, and Zuo and Zhang's random-road result."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import regensus
from regensus.io.errors import RegensusInputError
from regensus.model import harmonic_general, model, random_road_general
from regensus.model.closed_form import KERNEL_KEYS
from regensus.response import random_road as rr
from regensus.roads.iso8608 import track_coherence

F = np.geomspace(0.5, 15.0, 57)


def test_general_solver_equals_the_closed_form_on_random_sets():
    """Random Table-1-like sets, as arrays: every closed-form output to 1e-10."""
    rng = np.random.default_rng(7)
    n = 300
    p = regensus.preset().replace(
        m_s=rng.uniform(150, 600, n), m_t=rng.uniform(20, 80, n), k_s=rng.uniform(8e3, 4e4, n),
        k_t=rng.uniform(1e5, 4e5, n), c_s=rng.uniform(0, 4000, n), k_e=rng.uniform(0, 120, n),
        k_f=rng.uniform(1, 120, n), R_m=rng.uniform(1, 20, n), R_L=rng.uniform(0, 50, n),
        alpha=rng.uniform(0, 4000, n), beta=rng.uniform(-1.2, 0.2, n))
    f = rng.uniform(0.5, 15.0, n)
    closed = regensus.harmonic_response(p, f)
    general = harmonic_general(model("quarter", params=p), f).quarter_metrics()
    for k in KERNEL_KEYS:
        np.testing.assert_allclose(general[k], getattr(closed, k), rtol=1e-10, atol=0, err_msg=k)


@pytest.mark.parametrize("name, preset", [("quarter", None), ("quarter_seat", None),
                                          ("half", None), ("full", None),
                                          ("full", "paper_vehicle")])
def test_power_balance_of_every_model(name, preset):
    m = model(name, preset=preset)
    r = harmonic_general(m, F, 0.01, speed=15.0)
    dissipated = r.p_motor + r.p_damper + r.p_tire
    np.testing.assert_allclose(r.p_in, dissipated, rtol=1e-9)
    assert np.all(r.p_motor > 0) and np.all(np.isfinite(r.eta))
    rr_ = random_road_general(m, "C", 20.0)
    assert rr_.p_in == pytest.approx(rr_.p_motor + rr_.p_damper + rr_.p_tire, rel=1e-9)


@pytest.mark.parametrize("speed", [5.0, 17.0, 40.0])
def test_half_car_with_dynamic_index_one_is_two_quarter_cars(speed):
    h = model("half")
    v = h.values
    m, a, b = v["m_s"], v["a"], v["b"]
    h = h.replace(I_pitch=m * a * b)
    r = harmonic_general(h, F, 0.01, speed=speed)
    for axle, share in (("front", b / (a + b)), ("rear", a / (a + b))):
        q = regensus.preset().replace(
            m_s=m * share, m_t=v[f"m_t_{axle}"], k_s=v[f"k_s_{axle}"], k_t=v[f"k_t_{axle}"],
            c_s=v[f"c_s_{axle}"], k_e=v[f"k_e_{axle}"], k_f=v[f"k_f_{axle}"],
            R_m=v[f"R_m_{axle}"], R_L=v[f"R_L_{axle}"], alpha=v["alpha"])
        ref = regensus.harmonic_response(q, F, 0.01)
        np.testing.assert_allclose(r.power[f"motor_{axle}"], ref.p_out, rtol=1e-9)
        np.testing.assert_allclose(r.tire_load(f"tire_{axle}"), ref.tire_load_peak, rtol=1e-9)
        np.testing.assert_allclose(r.stroke(axle), ref.stroke_peak, rtol=1e-9)


def test_symmetric_full_car_with_identical_tracks_is_the_half_car():
    full = model("full")
    v = full.values
    # each axle lumps its two corners: masses, springs, dampers and tires in parallel (values
    # and the tire law's alpha doubled), the two motors' coils in series on one load (k_e,
    # k_f, R_m and R_L doubled: the same c_eq per corner and the same electric share)
    half = model("half", m_s=v["m_s"], I_pitch=v["I_pitch"], a=v["a"], b=v["b"],
                 alpha=2 * v["alpha"],
                 **{f"{k}_{axle}": 2 * v[f"{k}_{c}"] for axle, c in (("front", "fl"),
                                                                     ("rear", "rl"))
                    for k in ("m_t", "k_s", "c_s", "k_e", "k_f", "R_m", "R_L", "k_t")})
    hf = harmonic_general(full, F, 0.01, speed=20.0)
    hh = harmonic_general(half, F, 0.01, speed=20.0)
    np.testing.assert_allclose(hf.p_motor, hh.p_motor, rtol=1e-9)
    np.testing.assert_allclose(hf.acceleration("z"), hh.acceleration("z"), rtol=1e-9)
    np.testing.assert_allclose(hf.acceleration("theta"), hh.acceleration("theta"), rtol=1e-9)
    assert np.max(hf.acceleration("phi")) < 1e-9 * np.max(hf.acceleration("theta"))
    rf = random_road_general(full, "C", 20.0, coherence=1.0)
    rh = random_road_general(half, "C", 20.0)
    assert rf.p_motor == pytest.approx(rh.p_motor, rel=1e-9)
    assert rf.acceleration_rms["z"] == pytest.approx(rh.acceleration_rms["z"], rel=1e-9)


@pytest.mark.parametrize("how", ["vanishing", "rigid"])
def test_quarter_with_a_vanishing_or_rigid_seat_is_the_quarter_car(paper, how):
    """The seat's effect goes as its mass (vanishing seat: ~1e-5 for 1 g) or as
    (f / f_seat)^2 (rigid seat: up to 7e-4 at 15 Hz for k_seat = 1e9 N/m), so 1e-3; and it
    falls tenfold when the limit is approached tenfold closer, which a wrong model would not."""

    def error(scale):
        if how == "vanishing":  # a seat of grams: the body alone carries the motion
            seat = model("quarter_seat", m_seat=1e-2 * scale, k_seat=5e4, c_seat=800.0)
            q = paper
        else:  # a rigid seat: the occupant moves with the body, whose mass grows by m_seat
            seat = model("quarter_seat", m_seat=80.0, k_seat=1e8 / scale, c_seat=0.0)
            q = paper.replace(m_s=250.0 + 80.0)
        g = harmonic_general(seat, F, 0.01)
        ref = regensus.harmonic_response(q, F, 0.01)
        return max(np.max(np.abs(g.power["motor"] / ref.p_out - 1)),
                   np.max(np.abs(g.acceleration("z_s") / ref.body_acc_peak - 1)),
                   np.max(np.abs(g.tire_load("tire") / ref.tire_load_peak - 1)))

    near, nearer = error(1.0), error(0.1)
    assert nearer < 1e-3
    assert nearer < 0.2 * near  # first order in the seat's mass or compliance


def _zz(m, v=20.0):
    return sum(rr.zuo_zhang_power(m.values[t.keys["k"]], rr.CLASSES["C"], v) for t in m.tires())


WIDE = dict(band=(0.01, 2000.0), lines=100000, policy="clamp")  # all but ~1e-5 (c_t = 0)


@pytest.mark.parametrize("name, preset", [("half", None), ("full", None),
                                          ("full", "paper_vehicle"), ("quarter_seat", None)])
def test_zuo_zhang_with_independent_wheel_inputs(name, preset):
    """c_t = 0 and independent inputs: the road's power is pi^2 k_t G_d(n0) n0^2 v per wheel
    (Zuo and Zhang 2013) times the wheel's static transmissibility T_jj(0). That is 1 where the
    wheel follows its own road statically (quarter, quarter with seat, half car), and below 1
    for the full car, whose rigid body cannot warp (0.977 for paper_vehicle): a sum rule, the
    integral of the driving-point admittance fixed by its high-frequency limit less its static
    part. 1e-3: the spectral integral over 0.01-2000 Hz."""
    from regensus.model.general import static_transfer

    m = model(name, preset=preset, alpha=0.0)
    r = random_road_general(m, "C", 20.0, coherence="independent", **WIDE)
    T0 = static_transfer(m)
    wheels = [int(np.argmax(np.abs(m.connection(t)[0]))) for t in m.tires()]
    share = np.array([T0[w, j] for j, w in enumerate(wheels)])
    zz = np.array([rr.zuo_zhang_power(m.values[t.keys["k"]], rr.CLASSES["C"], 20.0)
                   for t in m.tires()])
    assert r.p_in == pytest.approx(float(np.sum(share * zz)), rel=1e-3)
    if name == "full":  # the plain result is off by the warp: 2.3 % for paper_vehicle
        assert r.p_in < 0.985 * np.sum(zz)
    else:
        np.testing.assert_allclose(share, 1.0, rtol=1e-12)


def test_zuo_zhang_with_the_front_rear_delay():
    """The rear wheel sees the front's road later: with a pitch inertia I = m a b (dynamic
    index 1) the axles decouple and the result holds; with a coupled body it moves (by +0.6 %
    for half_midsize at 20 m/s)."""
    h = model("half", alpha=0.0)
    v = h.values
    one = random_road_general(h.replace(I_pitch=v["m_s"] * v["a"] * v["b"]), "C", 20.0, **WIDE)
    coupled = random_road_general(h, "C", 20.0, **WIDE)
    assert one.p_in == pytest.approx(_zz(h), rel=1e-5)
    change = coupled.p_in / _zz(h) - 1
    assert 1e-3 < abs(change) < 5e-2, change


def test_track_coherence():
    f = np.geomspace(0.1, 30, 50)
    g = track_coherence(f, 20.0, 1.5)
    assert np.all((g > 0) & (g <= 1)) and np.all(np.diff(g) < 0)  # falls with frequency
    assert track_coherence(1e-6, 20.0, 1.5) == pytest.approx(1.0, abs=1e-6)
    from scipy.special import k1

    x = 2 * np.pi * 2.0 / 20.0 * 1.5  # w = 2: x K_1(x), Kamash and Robson (1978)
    assert track_coherence(2.0, 20.0, 1.5) == pytest.approx(x * k1(x), rel=1e-12)
    np.testing.assert_array_equal(track_coherence(f, 20.0, 1.5, coherence=0.0), 0.0)


@pytest.mark.parametrize("kwargs, fragment", [
    (dict(name="bus"), "unknown model 'bus'"),
    (dict(name="half", c_s_middle=1.0), "unknown parameter 'c_s_middle'"),
    (dict(name="half", a=-1.0), "a = -1"),
    (dict(name="full", I_pitch=-5.0), "I_pitch = -5"),
    (dict(name="half", preset="paper"), "is for the model 'quarter'"),
])
def test_model_bad_input(kwargs, fragment):
    with pytest.raises(RegensusInputError, match=fragment):
        model(**kwargs)


def test_half_car_road_needs_a_speed():
    with pytest.raises(RegensusInputError, match="give a speed"):
        harmonic_general(model("half"), 1.0)


def test_modes_of_the_quarter_agree_with_the_closed_form_module(paper):
    from regensus.response.timedomain import modes

    f1, z1 = model("quarter").modes()
    f2, z2 = modes(paper)
    np.testing.assert_allclose(f1, f2.ravel(), rtol=1e-6)
    np.testing.assert_allclose(z1, z2.ravel(), rtol=1e-5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model("full").modes()


@pytest.mark.parametrize("name", ["quarter", "quarter_seat", "half", "full"])
def test_python_control_frequency_response_equals_the_harmonic_solver(name):
    """With the tire law held constant (beta = 0: c_t = alpha at every frequency), python-
    control's frequency response of the exported state space equals the general solver's."""
    control = pytest.importorskip("control")
    from regensus.model.general import transfer
    from regensus.model.statespace import to_statespace

    m = model(name, beta=0.0)
    sys_ = to_statespace(m, frequency=5.0)
    f = np.geomspace(0.5, 15.0, 23)
    resp = control.frequency_response(sys_, 2 * np.pi * f)
    T = transfer(m, f)  # (n_f, n_dof, n_in)
    w = 2 * np.pi * f
    body = m.comfort_dof
    i = m.dofs.index(body)
    out = sys_.output_labels.index(f"acc_{body}")
    for j in range(len(m.inputs)):
        np.testing.assert_allclose(resp.complex[out, j], -(w ** 2) * T[:, i, j], rtol=1e-9)
    tire = m.tires()[0]
    G, H = m.connection(tire)
    k = m.values[tire.keys["k"]]
    out = sys_.output_labels.index(f"tire_load_{tire.suspension or 'tire'}")
    for j in range(len(m.inputs)):
        np.testing.assert_allclose(resp.complex[out, j], k * (T[:, :, j] @ G - H[j]), rtol=1e-9)
    assert sys_.input_labels == list(m.inputs)


def test_export_npz_and_mat(tmp_path):
    from scipy.io import loadmat

    from regensus.model.statespace import export, statespace_matrices

    m = model("half")
    ref = statespace_matrices(m, 5.0)
    export(m, tmp_path / "half.npz", frequency=5.0)
    export(m, tmp_path / "half.mat", frequency=5.0)
    z = np.load(tmp_path / "half.npz")
    np.testing.assert_array_equal(z["A"], ref.A)
    assert list(z["outputs"]) == list(ref.outputs)
    mat = loadmat(tmp_path / "half.mat")
    np.testing.assert_allclose(mat["D"], ref.D)
    assert mat["A"].shape == (8, 8)
    with pytest.raises(RegensusInputError, match="use npz or mat"):
        export(m, tmp_path / "half.txt")


def test_cli_models(run_cli, tmp_path):
    import json

    status, out, err = run_cli("model", "show", "full", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["parameters"]["c_s_fl"]["unit"] == "N·s/m" and len(d["modes"]["frequency"]) == 7
    status, out, err = run_cli("model", "show", "half")
    assert status == 0 and "road_rear (delayed (a + b) / v)" in out and "[kg·m^2]" in out
    status, out, err = run_cli("harmonic", "--model", "half", "--freq", "2", "--speed", "15",
                               "--set", "c_s_front=2000", "--json")
    assert status == 0, err
    d = json.loads(out)
    ref = harmonic_general(model("half", c_s_front=2000.0), 2.0, 0.015, speed=15.0)
    assert d["p_motor"] == pytest.approx(float(ref.p_motor), rel=1e-12)
    status, out, err = run_cli("harmonic", "--freq", "3", "--solver", "general", "--json")
    closed = regensus.harmonic_response(regensus.preset(), 3.0)
    assert status == 0 and json.loads(out)["eta"] == pytest.approx(closed.eta, rel=1e-12)
    status, out, err = run_cli("random-road", "--model", "full", "--class", "B", "--speed", "25",
                               "--coherence", "0.5", "--json")
    assert status == 0, err
    assert json.loads(out)["coherence"] == 0.5
    status, _, err = run_cli("model", "export", "quarter_seat", "--out", tmp_path / "s.mat")
    assert status == 0 and (tmp_path / "s.mat").stat().st_size > 0


@pytest.mark.parametrize("args, fragment", [
    (["harmonic", "--model", "bus", "--freq", "1"], "invalid choice: 'bus'"),
    (["harmonic", "--model", "half", "--freq", "1", "--set", "c_s_mid=3", "--speed", "9"],
     "unknown parameter 'c_s_mid'"),
    (["harmonic", "--model", "half", "--freq", "1"], "give a speed"),
    (["harmonic", "--model", "half", "--freq", "1", "--speed", "9", "--set", "a=-1"],
     "a = -1"),
    (["harmonic", "--model", "half", "--freq", "1", "--speed", "9", "--cs", "5"], "--cs"),
    (["random-road", "--model", "full", "--class", "C", "--speed", "9", "--coherence", "2"],
     "--coherence"),
    (["model", "show"], "needs a model name"),
    (["model", "show", "half", "--preset", "paper"], "is for the model 'quarter'"),
    (["model", "export", "half", "--out", "x.txt"], "extension"),
])
def test_cli_model_bad_input(run_cli, tmp_path, args, fragment):
    from conftest import assert_bad_input

    assert_bad_input(*run_cli(*args, cwd=tmp_path), fragment)
    assert list(tmp_path.iterdir()) == []


def test_time_domain_monte_carlo_agrees_with_the_spectral_half_car():
    """Seeded ISO 8608 realisations (Rayleigh amplitudes) driven through the half car with the
    front-rear delay, in the time domain: each realisation's mean powers over its period are
    its lines' powers (exact superposition, 1e-6 by the trapezoidal rule on 400 samples/s),
    and the ensemble means of the motors' power and of the pitch acceleration's mean square
    (which the delay shapes: a wrong delay or phase sign would move it far) agree with the
    spectral solution within three standard errors."""
    from regensus.response.timedomain_vehicle import multisine_history

    h = model("half")
    speed, duration, rate = 20.0, 20.0, 400.0
    spectral = random_road_general(h, "C", speed)
    t = np.linspace(0.0, duration, int(duration * rate) + 1)
    means, pitch = [], []
    i_pitch = h.dofs.index("theta")
    for seed in range(12):
        real = rr.realise("C", speed, duration, rate, seed=seed, random_amplitudes=True)
        hist = multisine_history(h, real.frequency, real.amplitude, real.phase, t, speed=speed)
        motor = sum(v for k, v in hist.mean_power().items() if k.startswith("motor"))
        lines = harmonic_general(h, real.frequency, 1.0, speed=speed)
        per_line = sum(np.sum(lines.power[e.name] * real.amplitude ** 2) for e in h.motors())
        assert motor == pytest.approx(per_line, rel=1e-6)
        dissipated = sum(hist.mean_power().values())
        assert hist.mean_road_power() == pytest.approx(dissipated, rel=1e-6)
        means.append(motor)
        pitch.append(np.trapezoid(hist.acceleration[:, i_pitch] ** 2, t) / duration)
    for sample, ref in ((np.array(means), spectral.p_motor),
                        (np.array(pitch), spectral.acceleration_rms["theta"] ** 2)):
        se = sample.std(ddof=1) / np.sqrt(sample.size)
        assert abs(sample.mean() - ref) < 3 * se, (sample.mean(), ref, se)


def test_cli_simulate_vehicle(run_cli, tmp_path):
    import json

    from conftest import assert_bad_input

    status, out, err = run_cli("simulate", "--model", "half", "--road-class", "C", "--speed",
                               "20", "--duration", "4", "--seed", "3", "--json", "--out",
                               tmp_path / "sim")
    assert status == 0, err
    d = json.loads(out)
    assert d["seed"] == 3 and d["p_in"] == pytest.approx(sum(d["mean_power"].values()),
                                                         rel=1e-6)
    header = (tmp_path / "sim" / "time_series.csv").read_text().splitlines()[0]
    assert "acc_theta [rad/s^2]" in header and "road_rear [m]" in header
    for args, fragment in [(["--road", "sine:1:0.01:1"], "give a speed"),
                           (["--road-class", "C", "--speed", "20"], "--duration"),
                           (["--road-class", "C", "--speed", "20", "--duration", "2",
                             "--load", "resistor:3"], "--load")]:
        assert_bad_input(*run_cli("simulate", "--model", "half", *args, cwd=tmp_path), fragment)


def test_vehicle_objective_is_the_quarter_objective_on_the_quarter_car(paper):
    from regensus.design.objective import WEIGHT_PRESETS, Constraints, Objective, VehicleObjective
    from regensus.design.optimize import optimize, optimize_vehicle

    x = np.linspace(50.0, 3000.0, 41)[:, None]
    for f, w in ((1.0, WEIGHT_PRESETS["1hz"]), ([8.0, 10.0, 12.0], WEIGHT_PRESETS["10hz"])):
        a = Objective(paper, f, w, amplitude=0.005, constraints=Constraints())
        b = VehicleObjective(model("quarter"), f, w, amplitude=0.005,
                             constraints=Constraints(), variables=("c_s",))
        Ja, va = a(x)
        Jb, vb = b(x)
        np.testing.assert_allclose(Jb, Ja, rtol=1e-12)
        np.testing.assert_allclose(vb, va, rtol=1e-12, atol=1e-15)
    ref = optimize(paper, 1.0, WEIGHT_PRESETS["1hz"], method="exact")
    got = optimize_vehicle(model("quarter"), 1.0, WEIGHT_PRESETS["1hz"], method="exact",
                           variables=("c_s",))
    # J is flat at its minimum: the argmin agrees to ~sqrt(1e-15) relative
    assert got.x_opt[0] == pytest.approx(ref.x_opt[0], rel=1e-6)
    assert got.objective == pytest.approx(ref.objective, rel=1e-12)


def test_cli_optimize_half_car(run_cli, tmp_path):
    import json

    from conftest import assert_bad_input

    status, out, err = run_cli("optimize", "--model", "half", "--freq", "1.4", "--speed", "20",
                               "--vars", "c_s_front,c_s_rear", "--particles", "12",
                               "--iterations", "8", "--weights", "1,1,1", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["model"] == "half" and d["variables"] == ["c_s_front", "c_s_rear"]
    assert set(d["at_bound"]) == {"c_s_front", "c_s_rear"} and d["feasible"] in (True, False)
    for args, fragment in [
        (["--vars", "c_s_mid"], "not a parameter of the model 'half'"),
        (["--vars", "c_s_front,c_s_rear", "--schedule", "1:2:3"], "--schedule takes one parameter"),
        (["--vars", "c_s_front", "--bounds", "c_s=1:2"], "NAME=LO:HI"),
        (["--vars", "c_s_front", "--bounds", "c_s_front=5:1"], "need 0 < LO < HI"),
        (["--vars", "c_s_front", "--preset", "1hz", "--weights", "1,1,1"], "not allowed with"),
    ]:
        assert_bad_input(*run_cli("optimize", "--model", "half", "--freq", "1.4", "--speed",
                                  "20", *args, cwd=tmp_path), fragment)


def test_sobol_over_a_model_is_the_quarter_cars_on_the_quarter(paper):
    """The same samples through the general solver: the quarter car's indices to 1e-12; and
    on the full car the motors' power depends on the dampers, hardly on the springs."""
    from regensus.design import sensitivity as sens

    ranges = {"c_s": (600.0, 1400.0), "k_s": (12000.0, 20000.0), "m_s": (200.0, 300.0)}
    a = sens.sobol_indices(paper, ranges, [1.0, 10.0], samples=64, seed=2)
    b = sens.sobol_indices_model(model("quarter"), ranges, [1.0, 10.0], samples=64, seed=2)
    for k in ("S1", "ST", "ST_conf"):
        np.testing.assert_allclose(getattr(b, k)["eta"], getattr(a, k)["eta"], atol=1e-12)
    full = sens.sobol_indices_model(model("full"), None, [1.4, 11.0], samples=64, seed=0,
                                    speed=20.0, band_average=True)
    st = dict(zip(full.names, full.ST["p_motor"][0]))
    assert sum(v for k, v in st.items() if k.startswith("c_s")) > 0.8
    assert max(v for k, v in st.items() if k.startswith("k_s")) < 0.05
    with pytest.raises(RegensusInputError, match="not a parameter of the model"):
        sens.sobol_indices_model(model("half"), {"c_s": (1.0, 2.0)})


def test_cli_sensitivity_model(run_cli, tmp_path):
    import json

    from conftest import assert_bad_input

    (tmp_path / "r.toml").write_text("[ranges]\nc_s_front = [1000.0, 5000.0]\n"
                                     "k_t_rear = [3e5, 5e5]\n")
    status, out, err = run_cli("sensitivity", "--model", "half", "--method", "sobol", "--ranges",
                               "r.toml", "--freq", "2", "--speed", "15", "--samples", "32",
                               "--json", cwd=tmp_path)
    assert status == 0, err
    assert json.loads(out)["names"] == ["c_s_front", "k_t_rear"]
    (tmp_path / "bad.toml").write_text("[ranges]\nc_s = [1.0, 2.0]\n")
    assert_bad_input(*run_cli("sensitivity", "--model", "half", "--method", "sobol", "--ranges",
                              "bad.toml", "--speed", "15", cwd=tmp_path), "not a parameter")
    assert_bad_input(*run_cli("sensitivity", "--model", "half", "--method", "oat",
                              cwd=tmp_path), "give a speed")


def test_sampled_road_through_any_model():
    """A bump through the models by the first-order hold: on the quarter car the same
    trajectory as the quarter-car path (both exact for a piecewise-linear road, 1e-10); every
    model's energy books balance to 1e-9 (integrated exactly for the hold); with I = m a b
    each axle is a quarter car on its own, delayed, road."""
    from regensus.response.timedomain import simulate_signal
    from regensus.response.timedomain_vehicle import simulate_sampled
    from regensus.roads.signals import bump

    p = regensus.preset().replace(c_s=400.0)
    road = bump(0.05, 1.0, 10.0, 2.5, 1e-3)
    a = simulate_signal(p, road, "frequency:10")
    b = simulate_sampled(model("quarter", params=p), road.t, road.z_g, c_t_frequency=10.0)
    np.testing.assert_allclose(b.q[:, 0], a.z_s, rtol=0, atol=1e-10 * np.max(np.abs(a.z_s)))
    np.testing.assert_allclose(b.q_dot[:, 1], a.v_t, rtol=0, atol=1e-10 * np.max(np.abs(a.v_t)))
    for name in ("quarter", "quarter_seat", "half", "full"):  # books exact for the hold
        h = simulate_sampled(model(name), road.t, road.z_g, speed=10.0)
        assert abs(h.energy["residual"]) < 1e-9 * h.energy["e_in"], name
    h = model("half")
    v = h.values
    h = h.replace(I_pitch=v["m_s"] * v["a"] * v["b"])
    sim = simulate_sampled(h, road.t, road.z_g, speed=10.0, c_t_frequency=10.0)
    delay = (v["a"] + v["b"]) / 10.0
    for axle, share, dof in (("front", v["b"] / (v["a"] + v["b"]), "z_t_front"),
                             ("rear", v["a"] / (v["a"] + v["b"]), "z_t_rear")):
        q = p.replace(m_s=v["m_s"] * share, m_t=v[f"m_t_{axle}"], k_s=v[f"k_s_{axle}"],
                      k_t=v[f"k_t_{axle}"], c_s=v[f"c_s_{axle}"], k_e=v[f"k_e_{axle}"],
                      k_f=v[f"k_f_{axle}"], R_m=v[f"R_m_{axle}"], R_L=v[f"R_L_{axle}"],
                      alpha=v["alpha"])
        z = np.interp(road.t - (delay if axle == "rear" else 0.0), road.t, road.z_g,
                      left=0.0)
        ref = simulate_sampled(model("quarter", params=q), road.t, z, c_t_frequency=10.0)
        got = sim.q[:, h.dofs.index(dof)]
        np.testing.assert_allclose(got, ref.q[:, 1], rtol=0, atol=1e-9 * np.max(np.abs(got)))
    with pytest.raises(RegensusInputError, match="give a speed"):
        simulate_sampled(model("full"), road.t, road.z_g)


def test_cli_simulate_vehicle_on_a_bump(run_cli, tmp_path):
    import json

    from conftest import assert_bad_input

    status, out, err = run_cli("simulate", "--model", "half", "--road", "bump:0.05:1:10:2",
                               "--speed", "10", "--ct-rule", "frequency:10", "--json",
                               "--out", tmp_path / "b")
    assert status == 0, err
    d = json.loads(out)
    assert abs(d["energy_balance_relative"]) < 1e-3 and d["energy"]["motor_rear"] > 0
    assert (tmp_path / "b" / "time_series.csv").exists()
    for args, fragment in [(["--road", "sine:1:0.01:1", "--speed", "5", "--load",
                             "supercap:1,0.05,0"], "takes a sampled road"),
                           (["--road", "bump:0.05:1:10:2"], "give a speed"),
                           (["--road", "bump:0.05:1:10:2", "--speed", "5", "--ct-rule",
                             "value:3"], "value:C is for the quarter car")]:
        assert_bad_input(*run_cli("simulate", "--model", "half", *args, cwd=tmp_path), fragment)


def test_harvester_on_every_motor_of_any_model(run_cli, tmp_path):
    """A rectifier and supercapacitor on every motor: on the quarter car the harvester of the
    quarter-car path (1e-5: two solve_ivp runs at rtol 1e-7); the books of the half car
    balance to 1e-6, mechanical and electrical per motor; and through the CLI."""
    import json

    from regensus.response.harvester import Supercap, simulate_supercap_road
    from regensus.response.timedomain_vehicle import harvest_sampled
    from regensus.roads.signals import swept_sine

    p = regensus.preset().replace(c_s=400.0)
    road = swept_sine(1.0, 8.0, 0.01, 3.0, 1e-3)
    a = simulate_supercap_road(p, road, Supercap(), ct_rule="frequency:10")
    b = harvest_sampled(model("quarter", params=p), road.t, road.z_g, c_t_frequency=10.0)
    assert b.harvested()["motor"] == pytest.approx(a["harvested_energy"], rel=1e-5)
    assert b.energy["e_in"] == pytest.approx(a["energy_books"]["e_in"], rel=1e-5)
    h = harvest_sampled(model("half"), road.t, road.z_g, speed=10.0)
    assert abs(h.energy["residual"]) < 1e-6 * h.energy["e_in"]
    for motor in ("motor_front", "motor_rear"):
        assert abs(h.energy[f"{motor}.residual"]) < 1e-6 * h.energy[f"{motor}.electrical"]
        assert h.harvested()[motor] > 0
    status, out, err = run_cli("simulate", "--model", "half", "--road", "sweep:1:8:0.01:2",
                               "--speed", "10", "--load", "supercap:1,0.05,0", "--ct-rule",
                               "frequency:10", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["harvested_total"] > 0 and abs(d["energy_balance_relative"]) < 1e-6


@pytest.mark.parametrize("name", ["quarter", "quarter_seat", "half", "full"])
def test_loaded_mechanics_are_the_model_equations(name):
    """The harvester's mechanics (the model with its motors as force sources) with each motor's
    force set to ``c_eq v`` are the linear model's ``M q'' + C q' + K q = K_u u + C_u u'``
    (1e-12: the same sums in another order); and their stored energy is the quadratic form of
    M and the springs."""
    from regensus.model.loaded import loaded_mechanics

    m = model(name)
    rng = np.random.default_rng(3)
    mech = loaded_mechanics(m, frequency=4.0)
    n, ni = len(m.dofs), len(m.inputs)
    q, qd = rng.normal(size=(1, n)) * 1e-2, rng.normal(size=(1, n)) * 0.1
    u, ud = rng.normal(size=(1, ni)) * 1e-2, rng.normal(size=(1, ni)) * 0.1
    k, c = m.coefficients(4.0)
    ceq = np.array([[c[i] for i, e in enumerate(m.elements) if e.kind == "motor"]])
    acc = mech.acceleration(q, qd, u, ud, ceq * mech.stroke_velocity(qd))
    mats = m.matrices(4.0)
    want = np.linalg.solve(mats["M"], mats["K_u"] @ u[0] + mats["C_u"] @ ud[0]
                           - mats["K"] @ q[0] - mats["C"] @ qd[0])
    np.testing.assert_allclose(acc[0], want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    fast = mech.dynamics(q, qd, u, ud, ceq * mech.stroke_velocity(qd))  # the integrators' path
    np.testing.assert_allclose(fast[0], acc, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    np.testing.assert_allclose(fast[1:], mech.powers(q, qd, u, ud), rtol=1e-12)
    G, H = m.stacked()
    delta = G @ q[0] - H @ u[0]
    stored = 0.5 * qd[0] @ mats["M"] @ qd[0] + 0.5 * np.sum(k * delta ** 2)
    assert mech.stored(q, qd, u)[0] == pytest.approx(stored, rel=1e-12)


def test_harvester_with_a_coil_inductance_on_any_model(run_cli):
    """The coil inductance through the one circuit of every model: on the quarter car the
    quarter-car path's run (1e-5: two LSODA runs at rtol 1e-7), on the half car books that
    balance per motor to 1e-6 with the magnetic energy counted; and through the CLI."""
    from regensus.response.harvester import Supercap, simulate_supercap_road
    from regensus.response.timedomain_vehicle import harvest_sampled
    from regensus.roads.signals import swept_sine

    p = regensus.preset().replace(c_s=400.0)
    road = swept_sine(2.0, 6.0, 0.01, 0.8, 1e-3)
    a = simulate_supercap_road(p, road, Supercap(), ct_rule="frequency:10", inductance=5e-3)
    b = harvest_sampled(model("quarter", params=p), road.t, road.z_g, c_t_frequency=10.0,
                        inductance=5e-3)
    assert b.harvested()["motor"] == pytest.approx(a["harvested_energy"], rel=1e-5)
    h = harvest_sampled(model("half"), road.t, road.z_g, speed=10.0, inductance=5e-3)
    assert abs(h.energy["residual"]) < 1e-6 * h.energy["e_in"]
    for motor in ("motor_front", "motor_rear"):
        assert abs(h.energy[f"{motor}.residual"]) < 1e-6 * h.energy[f"{motor}.electrical"]
        assert h.energy[f"{motor}.stored_magnetic"] != 0.0
    status, out, err = run_cli("simulate", "--model", "half", "--road", "sweep:2:6:0.01:0.5",
                               "--speed", "10", "--load", "supercap:1,0.05,0", "--inductance",
                               "5e-3", "--ct-rule", "frequency:10", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["inductance"] == 5e-3 and abs(d["energy_balance_relative"]) < 1e-6
    status, out, err = run_cli("simulate", "--model", "half", "--road", "sweep:2:6:0.01:1",
                               "--speed", "10", "--inductance", "5e-3")
    assert status == 2 and "--inductance 0.005 H" in err


def test_cli_sweep_vehicle(run_cli, tmp_path):
    import csv

    status, _, err = run_cli("sweep", "--model", "half", "--freq", "0.5:15:7", "--vary",
                             "c_s_front=1000,3000", "--speed", "20", "--out", tmp_path / "g.csv")
    assert status == 0, err
    rows = list(csv.DictReader(line for line in (tmp_path / "g.csv").read_text().splitlines()
                               if not line.startswith("#")))
    assert len(rows) == 14
    row = rows[3]
    ref = harmonic_general(model("half", c_s_front=float(row["c_s_front [N·s/m]"])),
                           float(row["frequency [Hz]"]), 0.015, speed=20.0)
    assert float(row["p_motor [W]"]) == float(ref.p_motor)
    assert float(row["tire_rear_load_peak [N]"]) == float(ref.tire_load("tire_rear"))


@pytest.mark.parametrize("name", ["quarter", "quarter_seat", "half", "full"])
def test_compiled_solve_equals_numpy(name):
    """Large grids go through the compiled point-by-point solve: the same DOF amplitudes as
    NumPy's batched LU to 1e-10 (both pivot; only rounding differs)."""
    from regensus.model import general

    m = model(name)
    key = next(k for k in m.values if k.startswith("c_s"))
    f = np.geomspace(0.5, 15.0, 250)[:, None]
    grid = m.replace(**{key: np.linspace(100.0, 5000.0, 100)})
    assert f.size * 100 >= general.COMPILED_MIN_POINTS
    U = 0.01 * np.exp(-1j * 2 * np.pi * f[..., None] * m.input_delays(20.0))
    k, c = grid.coefficients(f)
    fast = general._compiled_solve(grid, k, c, 2 * np.pi * f, U[..., None])[..., 0]
    slow = general._numpy_solve(grid, f, U, "warn")
    np.testing.assert_allclose(fast, slow, rtol=1e-10, atol=1e-14)
    lines = np.geomspace(0.5, 15.0, 20_000)  # the random road's transfer, per wheel
    np.testing.assert_allclose(general.transfer(m, lines), general._transfer_numpy(m, lines,
                                                                                   "warn"),
                               rtol=1e-10, atol=1e-14)


def test_route_through_a_vehicle_model(run_cli, tmp_path):
    import json

    from conftest import assert_bad_input

    (tmp_path / "r.toml").write_text('[[segment]]\nname = "town"\nclass = "C"\nspeed_kmh = 50\n'
                                     'distance_km = 5\n\n[[segment]]\nclass = "B"\nspeed = 30\n'
                                     'duration_s = 600\n')
    status, out, err = run_cli("route", "r.toml", "--model", "half", "--json", cwd=tmp_path)
    assert status == 0, err
    d = json.loads(out)
    ref = random_road_general(model("half"), "C", 50 / 3.6, lines=4000)
    first = d["segments"][0]
    assert first["p_out"] == pytest.approx(ref.p_motor, rel=1e-12)
    assert d["total"]["energy_motor_wh"] == pytest.approx(
        sum(r["p_out"] * r["duration_s"] for r in d["segments"]) / 3600, rel=1e-12)
    assert 0 < first["p_load"] < first["p_out"]  # matched loads: a share of the motor's power
    (tmp_path / "c.toml").write_text('[[segment]]\nclass = "C"\nspeed = 20\nduration_s = 60\n'
                                     'c_s = 800\n')
    assert_bad_input(*run_cli("route", "c.toml", "--model", "half", cwd=tmp_path),
                     "quarter car's damper")


def test_schedule_and_front_over_a_model_parameter(paper, run_cli, tmp_path):
    """On the quarter car they are the quarter car's schedule and front exactly; on the half
    car they run through the CLI."""
    import json

    from regensus.design import optimize as opt
    from regensus.design import pareto
    from regensus.design.objective import WEIGHT_PRESETS

    f = np.linspace(0.5, 15.0, 8)
    a = opt.damping_schedule(paper, f, WEIGHT_PRESETS["1hz"])
    b = opt.damping_schedule_vehicle(model("quarter"), f, "c_s", WEIGHT_PRESETS["1hz"],
                                     bounds=(50.0, 3000.0))
    np.testing.assert_allclose(b.c_s_opt, a.c_s_opt, rtol=1e-9)
    np.testing.assert_array_equal(b.feasible, a.feasible)
    fa = pareto.pareto_front_1d(paper, 1.0)
    fb = pareto.pareto_front_vehicle(model("quarter"), 1.0, "c_s", bounds=(50.0, 3000.0))
    np.testing.assert_allclose(fb.eta, fa.eta, rtol=1e-12)
    status, out, err = run_cli("optimize", "--model", "half", "--vars", "c_s_rear",
                               "--schedule", "1:12:4", "--speed", "20", "--json",
                               "--out", tmp_path / "s")
    assert status == 0, err
    assert json.loads(out)["variable"] == "c_s_rear"
    assert (tmp_path / "s" / "damping_schedule.png").exists()
    status, out, err = run_cli("optimize", "--model", "half", "--vars", "c_s_front",
                               "--freq", "1.4", "--pareto", "--speed", "20", "--json")
    assert status == 0 and json.loads(out)["variables"] == ["c_s_front"]


def test_nsga2_over_a_models_parameters():
    """NSGA-II on any model: on the quarter car it is the quarter-car front (same seed, same
    bounds: the objectives agree to 1e-12, so the runs coincide); on the half car every design
    of the front is feasible, inside the bounds and non-dominated."""
    from regensus.design.pareto import non_dominated, pareto_front_nsga2

    bd = {"c_s": (50.0, 3000.0), "k_s": (8000.0, 24000.0)}
    a = pareto_front_nsga2(regensus.preset(), 1.0, ("c_s", "k_s"), bd, population=30,
                           generations=15, seed=3)
    b = pareto_front_nsga2(model("quarter"), 1.0, ("c_s", "k_s"), bd, population=30,
                           generations=15, seed=3)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_allclose(b.eta, a.eta, rtol=1e-12)
    half = model("half")
    f = pareto_front_nsga2(half, 1.4, ("c_s_front", "c_s_rear"), population=30,
                           generations=15, seed=1, speed=20.0)
    assert f.eta.size >= 5 and f.variables == ("c_s_front", "c_s_rear")
    lo = 0.1 * np.array([half.values["c_s_front"], half.values["c_s_rear"]])
    assert np.all(f.x >= lo - 1e-9) and np.all(f.x <= 40 * lo + 1e-9)
    costs = np.column_stack([-f.eta, f.body_acc_rms, f.tire_load_rms])
    assert non_dominated(costs).all()


def test_cli_pareto_over_two_parameters_of_a_model(run_cli, tmp_path):
    status, out, err = run_cli("optimize", "--model", "half", "--freq", "1.4", "--speed", "20",
                               "--pareto", "--vars", "c_s_front,c_s_rear", "--particles", "20",
                               "--iterations", "10", "--json", "--out", tmp_path / "p")
    assert status == 0, err
    d = json.loads(out)
    assert d["method"] == "nsga2" and set(d["x"]) == {"c_s_front", "c_s_rear"}
    assert (tmp_path / "p" / "pareto_front.png").is_file()


@pytest.mark.parametrize("how", ["vanishing", "rigid"])
def test_half_car_with_a_vanishing_or_rigid_seat_is_the_half_car(how):
    """As for the quarter car: a seat of grams leaves the half car; a rigid seat adds its mass
    to the body at x_seat (mass, the CoM moved and the pitch inertia about the new CoM by the
    parallel-axis rule). First order in the limit, 1e-3 at the nearer point."""
    half = model("half")
    v = half.values

    def error(scale):
        if how == "vanishing":
            seat = model("half_seat", m_seat=1e-2 * scale, k_seat=5e4, c_seat=800.0,
                         x_seat=0.3)
            ref = half
        else:
            m, x = 80.0, 0.3
            seat = model("half_seat", m_seat=m, k_seat=1e9 / scale, c_seat=0.0, x_seat=x)
            M = v["m_s"] + m
            shift = m * x / M  # the CoM moves forward by this much
            ref = half.replace(m_s=M, a=v["a"] - shift, b=v["b"] + shift,
                               I_pitch=v["I_pitch"] + v["m_s"] * shift ** 2
                               + m * (x - shift) ** 2)
        f = np.linspace(0.5, 15, 60)
        g = harmonic_general(seat, f, 0.01, speed=20.0)
        r = harmonic_general(ref, f, 0.01, speed=20.0)
        return max(np.max(np.abs(g.p_motor / r.p_motor - 1)),
                   np.max(np.abs(g.tire_load("tire_front") / r.tire_load("tire_front") - 1)),
                   np.max(np.abs(g.tire_load("tire_rear") / r.tire_load("tire_rear") - 1)))

    near, nearer = error(1.0), error(0.1)
    assert nearer < 1e-3
    assert nearer < 0.2 * near


def test_half_seat_books_and_static_loads():
    m = model("half_seat")
    r = harmonic_general(m, np.linspace(0.5, 15, 40), 0.01, speed=15.0)
    dissipated = r.p_motor + r.p_damper + r.p_tire
    np.testing.assert_allclose(r.p_in, dissipated, rtol=1e-9)
    assert "seat_damper" in r.power and r.power["seat_damper"].max() > 0
    from regensus.model.general import static_wheel_load
    from regensus.model.params import G

    v = m.values
    total = sum(static_wheel_load(m, t) for t in m.tires())
    weight = (v["m_s"] + v["m_seat"] + v["m_t_front"] + v["m_t_rear"]) * G
    assert total == pytest.approx(weight, rel=1e-12)
    rr_ = random_road_general(m, "C", 20.0, lines=4000)
    assert rr_.comfort_wk_rms > 0 and set(rr_.acceleration_rms) >= {"z_seat", "theta"}


def test_sine_segments_through_a_vehicle_model():
    """Sine segments through the half car: the steady motor power of a long segment is the
    harmonic solver's (first-order hold at 1 ms: (2 pi f dt)^2 / 12 ~ 7e-6 at 1.4 Hz, plus the
    window: 1e-3); two segments balance their books and carry the state across the join."""
    from regensus.response.timedomain_vehicle import simulate_segments_vehicle
    from regensus.roads.signals import parse_road

    m = model("half")
    sim = simulate_segments_vehicle(m, parse_road("sine:1.4:0.01:30"), speed=20.0)
    G, H = m.stacked()
    _, c = m.coefficients(1.4)
    rate = sim.q_dot @ G.T - np.gradient(sim.road, sim.t, axis=0) @ H.T
    i = [e.name for e in m.elements].index("motor_rear")
    last = sim.t >= 20.0
    ref = harmonic_general(m, 1.4, 0.01, speed=20.0)
    assert np.mean(c[i] * rate[last, i] ** 2) == pytest.approx(ref.power["motor_rear"],
                                                                rel=1e-3)
    two = simulate_segments_vehicle(m, parse_road("sine:1:0.015:5,sine:10:0.005:3"),
                                    speed=20.0)
    e = two.energy
    assert abs(e["residual"]) < 1e-10 * e["e_in"]
    assert two.t[-1] == pytest.approx(8.0) and np.all(np.isfinite(two.q))
    assert np.max(np.abs(np.diff(two.q_dot[:, 0]))) < 0.05  # no jump of the body's rate


def test_cli_simulate_a_vehicle_on_sine_segments(run_cli):
    status, out, err = run_cli("simulate", "--model", "half", "--road",
                               "sine:1:0.015:3,sine:10:0.005:2", "--speed", "20", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert abs(d["energy_balance_relative"]) < 1e-10 and "sine segments" in d["road"]
