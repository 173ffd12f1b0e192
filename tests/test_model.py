"""The vehicle model layer: the quarter car's fast path against the general solve, the power
books of every model, the reductions between models, Zuo and Zhang's random-road result, the
state space and its export."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import regensus
from regensus.io.errors import RegensusInputError
from regensus.model import model
from regensus.model.closed_form import KERNEL_KEYS
from regensus.response import random_road as rr
from regensus.roads.iso8608 import CLASSES, track_coherence

F = np.geomspace(0.5, 15.0, 57)
MODELS = ["quarter", "quarter_seat", "half", "half_seat", "full"]


def _random_quarter(rng, n):
    """Random Table-1-like quarter cars, as arrays (none of them the paper's)."""
    return regensus.preset().replace(
        m_s=rng.uniform(150, 600, n), m_t=rng.uniform(20, 80, n), k_s=rng.uniform(8e3, 4e4, n),
        k_t=rng.uniform(1e5, 4e5, n), c_s=rng.uniform(0, 4000, n), k_e=rng.uniform(0, 120, n),
        k_f=rng.uniform(1, 120, n), R_m=rng.uniform(1, 20, n), R_L=rng.uniform(0, 50, n),
        alpha=rng.uniform(0, 4000, n), beta=rng.uniform(-1.2, 0.2, n))


def test_the_fast_path_is_the_general_solve_on_random_sets():
    """Random sets, as arrays: every closed-form output equals the general solve's. Both are
    exact; the general one goes through a pivoted LU of a 2x2 system whose condition number is
    below 1e4 here, so rounding leaves ~1e-12 relative: 1e-10."""
    rng = np.random.default_rng(7)
    n = 300
    p = _random_quarter(rng, n)
    f = rng.uniform(0.5, 15.0, n)
    fast = regensus.harmonic(p, f)
    general = regensus.harmonic(p, f, solver="general")
    assert fast.method == "closed form" and general.method == "general"
    for k in KERNEL_KEYS:
        np.testing.assert_allclose(getattr(general, k), getattr(fast, k), rtol=1e-10, atol=0,
                                   err_msg=k)
    for k in ("p_electric", "p_load", "p_coil", "eta_load", "body_acc_rms", "tire_load_rms"):
        np.testing.assert_allclose(getattr(general, k), getattr(fast, k), rtol=1e-10, err_msg=k)


def test_the_random_road_fast_path_is_the_general_solve_on_random_sets():
    """The same on ISO roads: the closed form's spectral integral and the general solve's, on
    the same grid of lines, agree to rounding (1e-9: sums of 4000 lines of ~1e-12 each)."""
    rng = np.random.default_rng(11)
    p = _random_quarter(rng, 6)
    for speed, cls in ((12.0, "B"), (27.0, "D")):
        fast = regensus.random_road(p, cls, speed=speed, lines=4000)
        general = regensus.random_road(p, cls, speed=speed, lines=4000, solver="general")
        assert fast.method != general.method
        for k in ("p_out", "p_cs", "p_ct", "p_in", "p_load", "eta", "body_acc_rms",
                  "body_acc_wk_rms", "tire_load_rms", "tire_force_rms", "stroke_rms",
                  "tire_load_ratio", "lift_off_probability"):
            np.testing.assert_allclose(getattr(general, k), getattr(fast, k), rtol=1e-9,
                                       err_msg=f"{k} at {speed} m/s, class {cls}")


def test_every_analysis_accepts_a_params_a_name_and_a_model(paper):
    """The three ways of naming the quarter car give one answer, bit for bit."""
    by_params = regensus.harmonic(paper, F)
    by_name = regensus.harmonic("quarter", F)
    by_model = regensus.harmonic(model("quarter"), F)
    for r in (by_name, by_model):
        np.testing.assert_array_equal(r.eta, by_params.eta)
        np.testing.assert_array_equal(r.p_out, by_params.p_out)
    a = regensus.random_road(paper, "C", speed=20.0, lines=2000)
    b = regensus.random_road("quarter", "C", speed=20.0, lines=2000)
    assert a.p_out == b.p_out and a.body_acc_wk_rms == b.body_acc_wk_rms


@pytest.mark.parametrize("name, preset", [(n, None) for n in MODELS] + [("full", "paper_vehicle")])
def test_power_balance_of_every_model(name, preset):
    """The road's power, computed from the tire forces, is what the elements dissipate: two
    independent sums of the same solution, equal to rounding (1e-9)."""
    m = model(name, preset=preset)
    r = regensus.harmonic(m, F, amplitude=0.01, speed=15.0)
    np.testing.assert_allclose(r.p_in, r.p_out + r.p_cs + r.p_ct, rtol=1e-9)
    assert np.all(r.p_out > 0) and np.all(np.isfinite(r.eta))
    np.testing.assert_allclose(r.p_electric, r.p_load + r.p_coil, rtol=1e-12)
    assert np.all(r.p_load < r.p_electric) and np.all(r.p_electric <= r.p_out)
    road = regensus.random_road(m, "C", speed=20.0, lines=4000)
    assert road.p_in == pytest.approx(road.p_out + road.p_cs + road.p_ct, rel=1e-9)


@pytest.mark.parametrize("speed", [5.0, 17.0, 40.0])
def test_half_car_with_dynamic_index_one_is_two_quarter_cars(speed):
    """With a pitch inertia I = m a b the axles decouple: each is a quarter car with its share
    of the body on its own (delayed) road; exact, so to rounding (1e-9)."""
    h = model("half")
    v = h.values
    m, a, b = v["m_s"], v["a"], v["b"]
    h = h.replace(I_pitch=m * a * b)
    r = regensus.harmonic(h, F, amplitude=0.01, speed=speed)
    for axle, share in (("front", b / (a + b)), ("rear", a / (a + b))):
        q = regensus.preset().replace(
            m_s=m * share, m_t=v[f"m_t_{axle}"], k_s=v[f"k_s_{axle}"], k_t=v[f"k_t_{axle}"],
            c_s=v[f"c_s_{axle}"], k_e=v[f"k_e_{axle}"], k_f=v[f"k_f_{axle}"],
            R_m=v[f"R_m_{axle}"], R_L=v[f"R_L_{axle}"], alpha=v["alpha"])
        ref = regensus.harmonic(q, F, amplitude=0.01)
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
    hf = regensus.harmonic(full, F, amplitude=0.01, speed=20.0)
    hh = regensus.harmonic(half, F, amplitude=0.01, speed=20.0)
    # two models of identical equations (the full car's roll decouples): solves of condition <=
    # 45, rounding ~1e-14; 1e-9 leaves >= 1e4x
    np.testing.assert_allclose(hf.p_out, hh.p_out, rtol=1e-9)
    np.testing.assert_allclose(hf.p_load, hh.p_load, rtol=1e-9)
    np.testing.assert_allclose(hf.acceleration("z"), hh.acceleration("z"), rtol=1e-9)
    np.testing.assert_allclose(hf.acceleration("theta"), hh.acceleration("theta"), rtol=1e-9)
    assert np.max(hf.acceleration("phi")) < 1e-9 * np.max(hf.acceleration("theta"))
    rf = regensus.random_road(full, "C", speed=20.0, coherence=1.0, lines=4000)
    rh = regensus.random_road(half, "C", speed=20.0, lines=4000)
    # as above: ~1e-14 relative; 1e-9 leaves >= 1e4x
    assert rf.p_out == pytest.approx(rh.p_out, rel=1e-9)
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
        g = regensus.harmonic(seat, F, amplitude=0.01)
        ref = regensus.harmonic(q, F, amplitude=0.01)
        return max(np.max(np.abs(g.power["motor"] / ref.p_out - 1)),
                   np.max(np.abs(g.acceleration("z_s") / ref.body_acc_peak - 1)),
                   np.max(np.abs(g.tire_load("tire") / ref.tire_load_peak - 1)))

    near, nearer = error(1.0), error(0.1)
    assert nearer < 1e-3
    assert nearer < 0.2 * near  # first order in the seat's mass or compliance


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
        g = regensus.harmonic(seat, f, amplitude=0.01, speed=20.0)
        r = regensus.harmonic(ref, f, amplitude=0.01, speed=20.0)
        return max(np.max(np.abs(g.p_out / r.p_out - 1)),
                   np.max(np.abs(g.tire_load("tire_front") / r.tire_load("tire_front") - 1)),
                   np.max(np.abs(g.tire_load("tire_rear") / r.tire_load("tire_rear") - 1)))

    near, nearer = error(1.0), error(0.1)
    assert nearer < 1e-3
    assert nearer < 0.2 * near


def test_half_seat_books_and_static_loads():
    from regensus.model.params import G
    from regensus.model.solve import static_wheel_load

    m = model("half_seat")
    r = regensus.harmonic(m, np.linspace(0.5, 15, 40), amplitude=0.01, speed=15.0)
    # the power balance of the general solver: rounding in solves of condition <= 48, ~1e-14; 1e-9
    # leaves >= 1e4x
    np.testing.assert_allclose(r.p_in, r.p_out + r.p_cs + r.p_ct, rtol=1e-9)
    assert "seat_damper" in r.power and r.power["seat_damper"].max() > 0
    v = m.values
    total = sum(static_wheel_load(m, t) for t in m.tires())
    weight = (v["m_s"] + v["m_seat"] + v["m_t_front"] + v["m_t_rear"]) * G
    # a sum of the static wheel loads against the weight: ~10 roundings, 2e-15; 1e-12 leaves >=
    # 1e2x
    assert total == pytest.approx(weight, rel=1e-12)
    road = regensus.random_road(m, "C", speed=20.0, lines=4000)
    assert road.body_acc_wk_rms > 0 and set(road.acceleration_rms) >= {"z_seat", "theta"}
    assert m.comfort_dof == "z_seat"
    assert road.body_acc_rms == road.acceleration_rms["z_seat"]


def _zz(m, v=20.0):
    return sum(rr.zuo_zhang_power(m.values[t.keys["k"]], CLASSES["C"], v) for t in m.tires())


WIDE = dict(band=(0.01, 2000.0), lines=100000, policy="clamp")  # all but ~1e-5 (c_t = 0)


@pytest.mark.parametrize("name, preset", [("quarter", None), ("half", None), ("full", None),
                                          ("full", "paper_vehicle"), ("quarter_seat", None)])
def test_zuo_zhang_with_independent_wheel_inputs(name, preset):
    """c_t = 0 and independent inputs: the road's power is pi^2 k_t G_d(n0) n0^2 v per wheel
    (Zuo and Zhang 2013) times the wheel's static transmissibility T_jj(0). That is 1 where the
    wheel follows its own road statically (quarter, quarter with seat, half car), and below 1
    for the full car, whose rigid body cannot warp (0.977 for paper_vehicle): a sum rule, the
    integral of the driving-point admittance fixed by its high-frequency limit less its static
    part. 1e-3: the spectral integral over 0.01-2000 Hz (its truncation ~1e-5)."""
    from regensus.model.solve import static_transfer

    m = model(name, preset=preset, alpha=0.0)
    r = regensus.random_road(m, "C", speed=20.0, coherence="independent", **WIDE)
    T0 = static_transfer(m)
    wheels = [int(np.argmax(np.abs(m.connection(t)[0]))) for t in m.tires()]
    share = np.array([T0[w, j] for j, w in enumerate(wheels)])
    zz = np.array([rr.zuo_zhang_power(m.values[t.keys["k"]], CLASSES["C"], 20.0)
                   for t in m.tires()])
    assert r.p_in == pytest.approx(float(np.sum(share * zz)), rel=1e-3)
    if name == "full":  # the plain result is off by the warp: 2.3 % for paper_vehicle
        assert r.p_in < 0.985 * np.sum(zz)
    else:
        np.testing.assert_allclose(share, 1.0, rtol=1e-12)


def test_zuo_zhang_with_the_front_rear_delay():
    """The rear wheel sees the front's road later: with a pitch inertia I = m a b (dynamic
    index 1) the axles decouple and the result holds (1e-5: the truncation of the integral);
    with a coupled body it moves (by +0.6 % for half_midsize at 20 m/s)."""
    h = model("half", alpha=0.0)
    v = h.values
    one = regensus.random_road(h.replace(I_pitch=v["m_s"] * v["a"] * v["b"]), "C",
                               speed=20.0, **WIDE)
    coupled = regensus.random_road(h, "C", speed=20.0, **WIDE)
    assert one.p_in == pytest.approx(_zz(h), rel=1e-4)
    change = coupled.p_in / _zz(h) - 1
    assert 1e-3 < abs(change) < 5e-2, change


def test_track_coherence():
    f = np.geomspace(0.1, 30, 50)
    g = track_coherence(f, 20.0, 1.5)
    assert np.all((g > 0) & (g <= 1)) and np.all(np.diff(g) < 0)  # falls with frequency
    assert track_coherence(1e-6, 20.0, 1.5) == pytest.approx(1.0, abs=1e-6)
    from scipy.special import k1

    x = 2 * np.pi * 2.0 / 20.0 * 1.5  # w = 2: x K_1(x), Kamash and Robson (1978)
    # scipy's k1 against the same closed form: ~1e-15 (scipy.special's accuracy, a few eps); 1e-12
    # leaves >= 1e2x
    assert track_coherence(2.0, 20.0, 1.5) == pytest.approx(x * k1(x), rel=1e-12)
    np.testing.assert_array_equal(track_coherence(f, 20.0, 1.5, coherence=0.0), 0.0)


@pytest.mark.parametrize("args, kwargs, fragment", [
    (("bus",), {}, "unknown model 'bus'"),
    (("quater",), {}, "did you mean 'quarter'"),
    (("half",), dict(c_s_middle=1.0), "unknown parameter 'c_s_middle'"),
    (("half",), dict(a=-1.0), "a = -1"),
    (("full",), dict(I_pitch=-5.0), "I_pitch = -5"),
    (("half",), dict(preset="paper"), "is for the model 'quarter'"),
    (("full",), dict(c_s=float("nan")), "c_s"),
])
def test_model_bad_input(args, kwargs, fragment):
    with pytest.raises(RegensusInputError, match=fragment):
        model(*args, **kwargs)


def test_a_corner_parameter_sets_every_corner_or_an_axle():
    """``c_s`` on a vehicle sets every corner, ``c_s.front`` one axle; a corner's own value
    wins over both."""
    full = model("full", c_s=1700.0)
    assert {full.values[f"c_s_{c}"] for c in ("fl", "fr", "rl", "rr")} == {1700.0}
    axle = model("full", **{"c_s.front": 2100.0})
    assert axle.values["c_s_fl"] == axle.values["c_s_fr"] == 2100.0
    assert axle.values["c_s_rl"] == model("full").values["c_s_rl"]
    half = model("half", c_s=900.0)
    assert half.values["c_s_front"] == half.values["c_s_rear"] == 900.0


@pytest.mark.parametrize("analysis", [
    lambda m: regensus.harmonic(m, 1.0),
    lambda m: regensus.random_road(m, "C", speed=None),
])
def test_a_vehicle_road_needs_a_speed(analysis):
    with pytest.raises(RegensusInputError, match="speed"):
        analysis(model("half"))


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_modes_are_the_state_space_eigenvalues(name):
    """With the tire law held constant (beta = 0) the modes are the state matrix's
    eigenvalues: frequency |lambda| / 2 pi and damping -Re(lambda) / |lambda| (the fixed point
    of the tire law then holds at once; eig's rounding ~1e-13 relative: 1e-9)."""
    from regensus.model.statespace import statespace_matrices

    m = model(name, beta=0.0)
    f, zeta = m.modes()
    lam = np.linalg.eigvals(statespace_matrices(m, 5.0).A)
    lam = lam[lam.imag > 0]  # one of each underdamped pair
    order = np.argsort(np.abs(lam))
    np.testing.assert_allclose(f, np.abs(lam[order]) / (2 * np.pi), rtol=1e-9)
    np.testing.assert_allclose(zeta, -lam[order].real / np.abs(lam[order]), rtol=1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model("full").modes()


@pytest.mark.parametrize("name", MODELS)
def test_python_control_frequency_response_equals_the_harmonic_solver(name):
    """With the tire law held constant (beta = 0: c_t = alpha at every frequency), python-
    control's frequency response of the exported state space equals the general solver's
    (two evaluations of the same rational function: 1e-9)."""
    control = pytest.importorskip("control")
    from regensus.model.solve import transfer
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
        # python-control evaluates C (jwI - A)^-1 B, the solver (-w^2 M + jwC + K)^-1: the same
        # rational function, each rounding ~ cond x eps (cond <= 1e3 for the first-order form) ~
        # 2e-13; 1e-9 leaves >= 1e3x
        np.testing.assert_allclose(resp.complex[out, j], -(w ** 2) * T[:, i, j], rtol=1e-9)
    tire = m.tires()[0]
    G, H = m.connection(tire)
    k = m.values[tire.keys["k"]]
    out = sys_.output_labels.index(f"tire_load_{tire.suspension or 'tire'}")
    for j in range(len(m.inputs)):
        # the same rational function as above, times the tire's rate: ~2e-13; 1e-9 leaves >= 1e3x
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


@pytest.mark.parametrize("name", MODELS)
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
    # the same sums in another order and a solve with M (condition <= 45): ~1e-14; 1e-12 leaves >=
    # 1e2x
    np.testing.assert_allclose(acc[0], want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    fast = mech.dynamics(q, qd, u, ud, ceq * mech.stroke_velocity(qd))  # the integrators' path
    np.testing.assert_allclose(fast[0], acc, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    np.testing.assert_allclose(fast[1:], mech.powers(q, qd, u, ud), rtol=1e-12)
    G, H = m.stacked()
    delta = G @ q[0] - H @ u[0]
    stored = 0.5 * qd[0] @ mats["M"] @ qd[0] + 0.5 * np.sum(k * delta ** 2)
    # a quadratic form summed in another order: ~n eps, 3e-15; 1e-12 leaves >= 1e2x
    assert mech.stored(q, qd, u)[0] == pytest.approx(stored, rel=1e-12)


@pytest.mark.parametrize("name", ["quarter", "half", "full"])
def test_compiled_solve_equals_numpy(name):
    """Large grids go through the compiled point-by-point solve: the same DOF amplitudes as
    NumPy's batched LU to 1e-10 (both pivot; only rounding, ~1e-13, differs)."""
    from regensus.model import solve

    m = model(name)
    key = next(k for k in m.values if k.startswith("c_s"))
    f = np.geomspace(0.5, 15.0, 250)[:, None]
    grid = m.replace(**{key: np.linspace(100.0, 5000.0, 100)})
    assert f.size * 100 >= solve.COMPILED_MIN_POINTS
    U = 0.01 * np.exp(-1j * 2 * np.pi * f[..., None] * m.input_delays(20.0))
    k, c = grid.coefficients(f)
    fast = solve._compiled_solve(grid, k, c, 2 * np.pi * f, U[..., None])[..., 0]
    slow = solve._numpy_solve(grid, f, U, "warn")
    np.testing.assert_allclose(fast, slow, rtol=1e-10, atol=1e-14)
    lines = np.geomspace(0.5, 15.0, 20_000)  # the random road's transfer, per wheel
    np.testing.assert_allclose(solve.transfer(m, lines), solve._transfer_numpy(m, lines, "warn"),
                               rtol=1e-10, atol=1e-14)
