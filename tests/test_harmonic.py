import numpy as np
import pytest

import regensus
from regensus import harmonic
from regensus.output.verify import steady_state_ivp


def random_sets(n, seed=0):
    rng = np.random.default_rng(seed)
    base = regensus.preset()
    for _ in range(n):
        yield base.replace(
            m_s=rng.uniform(150, 600), m_t=rng.uniform(20, 80), k_s=rng.uniform(8e3, 60e3),
            k_t=rng.uniform(1e5, 4e5), c_s=rng.uniform(0, 4000), k_e=rng.uniform(0, 100),
            k_f=rng.uniform(1, 100), R_m=rng.uniform(1, 20), R_L=rng.uniform(0, 30),
            alpha=rng.uniform(0, 5000), beta=rng.uniform(-1.5, 0),
        )


def test_power_balance_over_grid_and_random_sets():
    f = np.geomspace(0.5, 15, 400)
    for p in random_sets(25):
        r = harmonic(p, f)
        total = r.p_cs + r.p_ct + r.p_out
        # P_in is computed from the tire force and road velocity, not as the sum: 1e-9 relative
        # the power balance of the closed form: rounding of sums whose terms are of the size of
        # p_in, amplified at most by the solve's conditioning (< 50): ~1e-14; 1e-9 leaves >= 1e4x
        np.testing.assert_allclose(r.p_in, total, rtol=1e-9)
        assert np.all(r.eta >= 0) and np.all(r.eta <= 1)


def test_no_tire_damping_gives_damper_share_exactly(paper):
    p = paper.replace(alpha=0.0, c_s=np.array([0.0, 250.0, 400.0, 3000.0])[:, None])
    r = harmonic(p, np.linspace(0.5, 15, 50))
    expected = p.c_eq / (p.c_s + p.c_eq)
    # a ratio of two sums of the same terms: ~4 roundings, 9e-16; 1e-14 leaves >= 10x
    np.testing.assert_allclose(r.eta, np.broadcast_to(expected, r.eta.shape), rtol=1e-14)


def test_static_limit_body_follows_road(paper):
    r = harmonic(paper, 1e-3, policy="clamp")
    z_s, z_t = r.X[..., 0], r.X[..., 1]
    assert abs(z_s / r.amplitude - 1) < 1e-4
    assert abs(z_t / r.amplitude - 1) < 1e-4
    assert r.stroke_peak / r.amplitude < 1e-4


def test_closed_form_matches_complex_solution(paper):
    """The real-form kernel against the complex amplitudes of Eq. (3.3) solved directly."""
    f = np.linspace(0.5, 15, 60)
    r = harmonic(paper.replace(c_s=400.0), f)
    w = 2 * np.pi * f
    c = 400.0 + paper.c_eq
    ct = r.c_t
    A = np.array([[paper.k_s + 1j * w * c - w**2 * paper.m_s, -paper.k_s - 1j * w * c],
                  [-paper.k_s - 1j * w * c,
                   paper.k_s + paper.k_t + 1j * w * (c + ct) - w**2 * paper.m_t]])
    b = np.array([np.zeros_like(w), (1j * w * ct + paper.k_t) * 0.015])
    z = np.linalg.solve(np.moveaxis(A, -1, 0), np.moveaxis(b, -1, 0)[..., None])[..., 0]
    x1 = z[:, 0] - z[:, 1]
    # the 2x2 complex solve has condition <= 31 on this grid (numpy.linalg.cond): rounding <= 31 x
    # a few eps ~ 2e-14 on both sides; 1e-12 leaves >= 50x
    np.testing.assert_allclose(r.stroke_peak, np.abs(x1), rtol=1e-12)
    np.testing.assert_allclose(r.body_acc_peak, w**2 * np.abs(z[:, 0]), rtol=1e-12)
    np.testing.assert_allclose(r.tire_load_peak, paper.k_t * np.abs(z[:, 1] - 0.015), rtol=1e-12)
    zs = r.X[..., 0]
    np.testing.assert_allclose(zs, z[:, 0], rtol=1e-12)


def test_paper_headline_efficiencies(paper):
    # The paper prints eta to two digits ("53 %", "39 %"): its rounding allows +-0.5 points.
    eta_1 = harmonic(paper.replace(c_s=400.0), 1.0, amplitude=0.015).eta
    assert eta_1 == pytest.approx(0.53, abs=0.005)
    assert eta_1 == pytest.approx(0.527665, abs=1e-6)  # our value, to pin regressions
    # At 10 Hz Eq. (2.1) gives c_t = 246.5 N·s/m and eta = 37.8 %, 1.2 points below the
    # paper's 39 % (its own c_t of "approx. 382" would give 33.7 %): we report the difference
    # and allow the 1.5 points it needs.
    eta_10 = harmonic(paper.replace(c_s=500.0), 10.0, amplitude=0.015).eta
    assert eta_10 == pytest.approx(0.39, abs=0.015)
    assert eta_10 == pytest.approx(0.377693, abs=1e-6)


@pytest.mark.parametrize("f", [1.0, 3.3, 10.0])
def test_against_time_domain_integration(paper, f):
    """The closed form against Eq. (2.2) integrated from rest by DOP853 until the transient has
    decayed by e^-30: at rtol 1e-8 the integration's error, measured against rtol 1e-10, is
    below 3e-9 at these frequencies, so 1e-6 leaves >= 300x of it."""
    p = paper.replace(c_s=400.0)
    ref = steady_state_ivp(p, f, 0.015, rtol=1e-8, atol=1e-11)
    r = harmonic(p, f, amplitude=0.015)
    z_s, z_t = r.X[..., 0], r.X[..., 1]
    assert abs(ref.z_s / z_s - 1) < 1e-6
    assert abs(ref.z_t / z_t - 1) < 1e-6
    assert ref.eta == pytest.approx(r.eta, rel=1e-6)
    assert ref.p_ct == pytest.approx(r.p_ct, rel=1e-6)


def test_scalar_list_array_inputs(paper):
    s = harmonic(paper, 2.0)
    assert np.ndim(s.eta) == 0 and isinstance(s.to_dict()["eta"], float)
    lst = harmonic(paper, [1.0, 2.0, 3.0])
    arr = harmonic(paper, np.array([1.0, 2.0, 3.0]))
    assert lst.eta.shape == (3,)
    np.testing.assert_array_equal(lst.eta, arr.eta)
    assert lst.eta[1] == s.eta


def test_broadcasting_over_two_parameters(paper):
    cs = np.array([200.0, 400.0, 1000.0])
    kt = np.array([1.2e5, 1.6e5])
    f = np.array([1.0, 5.0, 10.0, 12.0])
    r = harmonic(paper.replace(c_s=cs[:, None, None], k_t=kt[None, :, None]), f)
    assert r.eta.shape == (3, 2, 4)
    for i, c in enumerate(cs):
        for j, k in enumerate(kt):
            one = harmonic(paper.replace(c_s=c, k_t=k), f)
            # each grid point is computed by the same element-wise arithmetic as the single
            # design: identical operations, rounding <= 1 eps (2.2e-16); 1e-15 leaves 4x of a
            # bitwise equality that numpy's element-wise kernels give exactly
            np.testing.assert_allclose(r.eta[i, j], one.eta, rtol=1e-15)
            np.testing.assert_allclose(r.tire_load_rms[i, j], one.tire_load_rms, rtol=1e-15)


def test_compiled_path_equals_numpy_path(paper, monkeypatch):
    f = np.linspace(0.5, 15, 300)[:, None]
    p = paper.replace(c_s=np.linspace(50, 3000, 250)[None, :], m_t=np.full((1, 250), 40.0))
    fast = harmonic(p, f)  # 75 000 points: the compiled, blocked path
    from regensus.model import quarter

    monkeypatch.setattr(quarter, "COMPILED_MIN_SIZE", 10**12)
    slow = harmonic(p, f)
    # the same function, compiled: its operations in the same order, so equal to the last
    # bit or two (LLVM keeps IEEE arithmetic without fast-math): 1e-13 is 500 ulps
    for k in ("eta", "p_cs", "p_ct", "p_out", "p_in", "body_acc_peak", "tire_load_peak",
              "tire_force_peak", "stroke_peak"):
        np.testing.assert_allclose(getattr(fast, k), getattr(slow, k), rtol=1e-13, atol=0)


def test_motor_power_split(paper):
    # with k_e = k_f the machine is lossless: P_out = p_load + p_coil
    p = paper.replace(k_f=62.6, R_L=30.0)
    r = harmonic(p, 3.0)
    assert r.p_conversion == pytest.approx(0.0, abs=1e-15)
    assert r.p_load == pytest.approx(r.p_out * 30.0 / (10.16 + 30.0), rel=1e-14)
    # a split of one product into two terms: ~2 roundings, 4e-16; 1e-14 leaves >= 20x
    assert r.p_load + r.p_coil == pytest.approx(r.p_out, rel=1e-14)
    # Table 1's k_e != k_f: of the mechanical power only k_e/k_f becomes electrical (products
    # and quotients of a few numbers: ~3 roundings, 7e-16; 1e-14 leaves >= 10x)
    q = harmonic(paper.replace(R_L=10.16), 3.0)
    assert q.p_electric == pytest.approx(q.p_out * 62.6 / 77.9, rel=1e-14)
    assert q.p_load == pytest.approx(q.p_coil, rel=1e-14)
    # a motor with its coil open (R_L huge) takes no power
    # R_L = 1e12 ohm: the motor's power is k_e^2 v^2 / R ~ 1e-9 of its R_L = 0 value (a few W) in
    # W, i.e. ~1e-11 W; the bound 1e-9 W leaves >= 1e2x
    assert harmonic(paper.replace(R_L=1e12), 3.0).p_out < 1e-9


def test_bad_amplitude(paper):
    with pytest.raises(regensus.RegensusInputError, match="amplitude = -0.01 m"):
        harmonic(paper, 1.0, amplitude=-0.01)


def test_motor_split_broadcasts_over_motor_constants(paper):
    r = harmonic(paper.replace(k_f=np.array([0.0, 31.3, 62.6]), R_L=5.0), 2.0)
    assert r.p_electric.shape == (3,)
    assert r.p_electric[0] == 0.0 and r.p_out[0] == 0.0
    # the same product in another order: ~2 roundings, 4e-16; 1e-14 leaves >= 20x
    assert r.p_electric[2] == pytest.approx(r.p_out[2], rel=1e-14)
