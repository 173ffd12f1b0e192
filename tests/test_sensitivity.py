import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus.design import sensitivity as sens
from regensus.design.sensitivity.local import CENTRAL_STEP, default_local_parameters
from regensus.io.errors import RegensusInputError

OUTPUTS = ("eta", "body_acc_rms", "tire_load_rms")


def test_oat_levels_and_shapes(paper):
    oat = sens.one_at_a_time(paper)
    assert oat.frequency.size == 1000
    assert list(oat.levels) == ["m_s", "m_t", "c_s", "k_s", "k_t"]
    np.testing.assert_allclose(oat.levels["c_s"], [600, 800, 1000, 1200, 1400])
    assert oat.eta["k_t"].shape == (5, 1000)
    # the middle level is the base set itself
    np.testing.assert_array_equal(oat.eta["m_t"][2], regensus.harmonic(paper, oat.frequency).eta)
    absolute = sens.one_at_a_time(paper, [1.0, 10.0], parameters=["c_s"],
                                  values={"c_s": [400.0, 500.0]})
    assert absolute.eta["c_s"][0, 0] == pytest.approx(0.527665, abs=1e-6)


def test_local_matches_central_differences(paper):
    f = np.linspace(0.5, 15, 40)
    loc = sens.elasticities(paper, f)
    base = paper.values()
    for name in default_local_parameters(paper):
        h = 1e-5 * abs(base[name])
        up = regensus.harmonic(paper.replace(**{name: base[name] + h}), f)
        dn = regensus.harmonic(paper.replace(**{name: base[name] - h}), f)
        for out in OUTPUTS:
            fd = (getattr(up, out) - getattr(dn, out)) / (2 * h)
            exact = loc.derivative[out][name]
            scale = np.max(np.abs(exact)) + 1e-300
            # central differences carry O(h^2) truncation and rounding ~ eps/h: 1e-6 relative
            np.testing.assert_allclose(exact, fd, rtol=1e-6, atol=1e-6 * scale,
                                       err_msg=f"{out} by {name}")


def test_without_tire_damping_only_dampings_matter(paper):
    loc = sens.elasticities(paper.replace(alpha=0.0), np.linspace(0.5, 15, 50))
    for name in ("m_s", "m_t", "k_s", "k_t", "alpha", "beta"):
        # with c_t = 0, eta does not depend on these parameters at all: the complex step's
        # derivative is exactly zero up to rounding of eta itself, ~1e-16 x eta; 1e-13 leaves >=
        # 1e2x
        np.testing.assert_allclose(loc.elasticity["eta"][name], 0.0, atol=1e-13)
    # eta = c_eq / (c_s + c_eq): S_cs = -c_s / (c_s + c_eq) exactly
    c_eq = paper.c_eq
    np.testing.assert_allclose(loc.elasticity["eta"]["c_s"], -1000 / (1000 + c_eq), rtol=1e-12)
    # and k_e, k_f enter through c_eq alone: S_ke = S_kf = -S_Rm = c_s / (c_s + c_eq)
    np.testing.assert_allclose(loc.elasticity["eta"]["k_e"], 1000 / (1000 + c_eq), rtol=1e-12)
    # the complex step has no cancellation: its error is rounding, ~1e-15 relative; 1e-12 leaves
    # >= 1e2x
    np.testing.assert_allclose(loc.elasticity["eta"]["R_m"], -1000 / (1000 + c_eq), rtol=1e-12)


def ishigami(X, a=7.0, b=0.1):
    return np.sin(X[:, 0]) + a * np.sin(X[:, 1]) ** 2 + b * X[:, 2] ** 4 * np.sin(X[:, 0])


def test_sobol_method_on_ishigami():
    """The sampling/analysis path against the Ishigami function's analytic indices."""
    a, b = 7.0, 0.1
    V = a**2 / 8 + b * np.pi**4 / 5 + b**2 * np.pi**8 / 18 + 0.5
    V1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    V2 = a**2 / 8
    V13 = b**2 * np.pi**8 / 18 - b**2 * np.pi**8 / 50
    S1 = np.array([V1, V2, 0.0]) / V
    ST = np.array([V1 + V13, V2, V13]) / V
    problem = {"num_vars": 3, "names": ["x1", "x2", "x3"], "bounds": [[-np.pi, np.pi]] * 3}
    X = sens.sobol_sample(problem, 4096, seed=3)
    s1, s1c, st, stc = sens.sobol_analyze(problem, ishigami(X), seed=3)
    # agreement within 3 bootstrap half-widths (95 %), and never worse than 0.03 absolute
    assert np.all(np.abs(s1[0] - S1) < np.maximum(3 * s1c[0], 0.01))
    assert np.all(np.abs(st[0] - ST) < np.maximum(3 * stc[0], 0.01))
    assert np.all(np.abs(s1[0] - S1) < 0.03) and np.all(np.abs(st[0] - ST) < 0.03)


def test_sobol_on_model_is_seeded_and_sensible(paper):
    a = sens.sobol(paper, [1.0, 10.0], samples=256, seed=5)
    b = sens.sobol(paper, [1.0, 10.0], samples=256, seed=5)
    c = sens.sobol(paper, [1.0, 10.0], samples=256, seed=6)
    np.testing.assert_array_equal(a.ST["eta"], b.ST["eta"])
    assert not np.array_equal(a.ST["eta"], c.ST["eta"])
    assert a.to_dict()["seed"] == 5
    # at 1 Hz eta is dominated by c_s (ranges +-20 %): ST(c_s) > 0.9
    assert a.ST["eta"][0, a.names.index("c_s")] > 0.9
    # m_s has almost no influence anywhere
    assert np.all(a.ST["eta"][:, a.names.index("m_s")] < 0.02)
    band = sens.sobol(paper, np.linspace(8, 12, 5), samples=256, seed=5, band_average=True)
    assert band.S1["eta"].shape == (1, 5)


@pytest.mark.parametrize("ranges, fragment", [
    ({"m_s": (300, 200)}, "low must be below high"),
    ({"mass": (1, 2)}, "unknown parameter 'mass'"),
    ({"m_t": (-5, 50)}, "m_t = -5 [kg]"),
    ({"k_s": (1, "x")}, "must be [low, high]"),
])
def test_bad_ranges(paper, ranges, fragment):
    with pytest.raises(RegensusInputError) as exc:
        sens.check_ranges(ranges, paper)
    assert fragment in str(exc.value)


def test_claims_are_computed_not_fixed(paper):
    f = np.linspace(0.5, 15, 300)
    claims = sens.paper_claims(sens.one_at_a_time(paper, f), sens.elasticities(paper, f))
    assert set(claims["claims"]) == {"m_s_negligible", "m_t_lowers_high_not_low",
                                     "c_s_lowers_more_at_low", "k_s_low_down_mid_high_up",
                                     "k_t_raises_high", "c_s_most_sensitive"}
    assert claims["claims"]["k_t_raises_high"]["holds"]
    # a suspension with a much heavier body: m_s now matters, and the tool says so
    heavy = paper.replace(m_s=250.0, k_s=16000.0, k_t=40000.0)
    c2 = sens.paper_claims(sens.one_at_a_time(heavy, f, factors=(0.2, 1.0, 3.0)),
                           sens.elasticities(heavy, f))
    assert c2["claims"]["m_s_negligible"]["holds"] is False


def test_cli_local_and_sobol_json(run_cli, tmp_path):
    status, out, err = run_cli("sensitivity", "--method", "local", "--frequency", "1,5,10",
                               "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["frequency"] == [1.0, 5.0, 10.0]
    assert set(d["elasticity"]) == set(default_local_parameters("quarter"))
    assert len(d["elasticity"]["c_s"]) == 3
    ranges = tmp_path / "r.toml"
    ranges.write_text("[ranges]\nc_s = [300.0, 1500.0]\nk_t = [120000.0, 200000.0]\n")
    status, out, err = run_cli("sensitivity", "--method", "sobol", "--frequency", "1,10",
                               "--samples", "128", "--seed", "2", "--ranges", ranges, "--json",
                               "--out", tmp_path / "o")
    assert status == 0, err
    d = json.loads(out)
    assert set(d["S1"]) == {"c_s", "k_t"} and len(d["ST_conf"]["k_t"]) == 2 and d["seed"] == 2
    assert (tmp_path / "o" / "sobol_indices.png").stat().st_size > 5000


@pytest.mark.parametrize("text, fragment", [
    ("c_s = [1500.0, 300.0]", "low must be below high"),
    ("cs = [1.0, 2.0]", "unknown parameter 'cs'"),
    ("k_t = [-1.0, 2.0]", "k_t = -1 [N/m]"),
    ("c_s = [", "is not valid TOML"),
])
def test_cli_bad_ranges(run_cli, tmp_path, text, fragment):
    ranges = tmp_path / "r.toml"
    ranges.write_text(text)
    assert_bad_input(*run_cli("sensitivity", "--method", "sobol", "--ranges", ranges,
                              "--out", tmp_path / "o"), fragment)
    assert not (tmp_path / "o").exists()


def test_the_general_solves_central_differences_are_the_complex_steps(paper):
    """The quarter car's elasticities by its fast path (the complex step, exact to rounding)
    and by central differences of the general solve (``solver="general"``). The differences'
    error: truncation ~ h^2 |S'''| / 6 <= 3e-10 for |S'''| <= 20 at h = 1e-5, plus rounding
    ~ 4 delta / h, delta the general solve's relative noise, measured here against the closed
    form; the tolerance is ten times that sum. The one-at-a-time curves of the two paths
    agree to 1e-12 (both exact; delta below 1e-14 here)."""
    f = np.array([0.8, 1.4, 5.0, 10.0, 14.0])
    names = ("m_s", "m_t", "k_s", "k_t", "c_s", "k_e", "R_m", "alpha", "beta")
    a = sens.elasticities(paper, f, parameters=names)
    b = sens.elasticities(paper, f, parameters=names, solver="general")
    assert a.method == "complex step" and b.method.startswith("central differences")
    g = regensus.harmonic(paper, f, solver="general")
    c = regensus.harmonic(paper, f)
    delta = max(float(np.max(np.abs(getattr(g, k) / getattr(c, k) - 1))) for k in OUTPUTS)
    delta = max(delta, np.finfo(float).eps)
    tol = 10 * (3e-10 + 4 * delta / CENTRAL_STEP)
    for out in a.elasticity:
        for n in names:
            x, y = a.elasticity[out][n], b.elasticity[out][n]
            assert np.all(np.abs(x - y) <= tol), (out, n, np.max(np.abs(x - y)), tol)
    o1 = sens.one_at_a_time(paper, f, parameters=("m_s", "c_s"))
    o2 = sens.one_at_a_time(paper, f, parameters=("m_s", "c_s"), solver="general")
    for k in o1.eta:
        np.testing.assert_allclose(o2.eta[k], o1.eta[k], rtol=1e-12, atol=1e-14)


def test_sobol_over_a_model_is_the_quarter_cars_on_the_quarter(paper):
    """The same samples through the general solve: the quarter car's indices to 1e-10 (the
    outputs agree to ~1e-14, and an index is a ratio of sums of them); on the full car the
    motors' power depends on the dampers (and, near wheel hop, the tires), hardly on the
    springs or the body's mass."""
    ranges = {"c_s": (600.0, 1400.0), "k_s": (12000.0, 20000.0), "m_s": (200.0, 300.0)}
    a = sens.sobol(paper, [1.0, 10.0], ranges=ranges, samples=64, seed=2)
    b = sens.sobol(paper, [1.0, 10.0], ranges=ranges, samples=64, seed=2, solver="general")
    for k in ("S1", "ST", "ST_conf"):
        # Sobol indices of the same samples through two paths of the same model: rounding of N =
        # 64 sample sums, ~1e-13 on indices of size 1; 1e-10 leaves >= 1e2x
        np.testing.assert_allclose(getattr(b, k)["eta"], getattr(a, k)["eta"], atol=1e-10)
    full = sens.sobol("full", [1.4, 11.0], samples=64, seed=0, speed=20.0, band_average=True,
                      outputs=("p_out",))
    st = dict(zip(full.names, full.ST["p_out"][0]))
    dampers = sum(v for k, v in st.items() if k.startswith("c_s"))
    springs = sum(v for k, v in st.items() if k.startswith("k_s"))
    assert dampers > 0.3 and springs < 0.05 * dampers and st["m_s"] < 0.01
    with pytest.raises(RegensusInputError, match="unknown parameter 'c_s_middle'"):
        sens.sobol("half", ranges={"c_s_middle": (1.0, 2.0)}, speed=20.0)


@pytest.mark.slow
def test_sensitivity_of_the_half_car_through_the_cli(run_cli, tmp_path):
    """All three methods on the half car, the figures written; the front damper's local
    elasticity of eta is the derivative of the one-at-a-time curve at the base (a 1 %
    step's secant, to 1e-3); bad input refused."""
    import json

    status, out, err = run_cli("sensitivity", "--model", "half", "--speed", "20", "--frequency",
                               "1.4,10", "--samples", "64", "--out", tmp_path / "s", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["model"] == "half" and {"oat", "local", "sobol"} <= set(d)
    assert (tmp_path / "s" / "fig3_oat.png").is_file()
    assert (tmp_path / "s" / "elasticity_heatmap.png").is_file()
    m = regensus.model("half")
    c = m.values["c_s_front"]
    oat = sens.one_at_a_time(m, [1.4, 10.0], parameters=("c_s_front",),
                             factors=(0.99, 1.0, 1.01), speed=20.0)
    secant = (np.log(oat.eta["c_s_front"][2]) - np.log(oat.eta["c_s_front"][0])) / \
        (np.log(1.01 * c) - np.log(0.99 * c))
    np.testing.assert_allclose(d["local"]["elasticity"]["c_s_front"], secant, rtol=1e-3)
    for args, fragment in [
            (("--model", "half", "--method", "local"), "give a speed"),
            (("--model", "half", "--speed", "20", "--values", "c_s_mid=1,2"),
             "unknown parameter 'c_s_mid'"),
            (("--model", "half", "--speed", "20", "--method", "oat", "--values",
              "c_s_front=-5"), "c_s_front")]:
        status, out, err = run_cli("sensitivity", *args, cwd=tmp_path)
        assert status == 2 and fragment in err and "Traceback" not in err, (args, err)
