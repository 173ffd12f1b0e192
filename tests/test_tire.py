import warnings

import numpy as np
import pytest

from regensus import ExtrapolationWarning, RegensusInputError, fit_tire_damping, tire_damping


def test_law_values():
    # Eq. (2.1) at 1 Hz is alpha itself; at 10 Hz 2283 * 10**-0.9667 = 246.49 N·s/m
    # (reading 1 of docs/model.md: the paper's text says "approximately 382"; we follow the
    # equation)
    # alpha f^beta at f = 1 is alpha times 1.0 exactly: 0 or 1 rounding of the power; 1e-15 leaves
    # 4x of one eps, an equality in practice
    assert tire_damping(1.0) == pytest.approx(2283.0, rel=1e-15)
    # the reference value is printed to 10 digits (246.4937497): its own rounding is <= 5e-8 / 246
    # = 2e-10; 3e-9 leaves 15x of that printing and >= 1e6x of the float power's rounding
    assert tire_damping(10.0) == pytest.approx(246.4937497, rel=3e-9)


def test_broadcasts_and_scalar_out():
    assert isinstance(tire_damping(2.0), float)
    f = np.array([[1.0], [2.0]])
    out = tire_damping(f, alpha=np.array([1000.0, 2000.0]))
    assert out.shape == (2, 2)
    assert out[1, 1] == pytest.approx(2000.0 * 2.0 ** -0.9667)


def test_policies_outside_band():
    with pytest.raises(RegensusInputError, match="outside the tire law's fitted band 0.5-15"):
        tire_damping(0.1, policy="error")
    with pytest.warns(ExtrapolationWarning, match="0.1 Hz"):
        v = tire_damping(0.1)
    assert v == pytest.approx(2283 * 0.1 ** -0.9667)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert tire_damping(0.1, policy="clamp") == pytest.approx(tire_damping(0.5))
        assert tire_damping(40.0, policy="clamp") == pytest.approx(tire_damping(15.0))
        tire_damping(np.array([0.5, 15.0]), policy="error")  # band edges are inside
    with pytest.raises(RegensusInputError, match="policy 'sometimes'"):
        tire_damping(1.0, policy="sometimes")


@pytest.mark.parametrize("f", [0.0, -1.0, np.nan])
def test_nonpositive_frequency_is_an_error(f):
    with pytest.raises(RegensusInputError, match="Hz is outside the allowed range"):
        tire_damping(f)


def test_fit_recovers_law_and_reports_quality():
    f = np.linspace(0.5, 15, 20)
    exact = fit_tire_damping(f, 2283 * f ** -0.9667)
    # a least-squares fit in log space of points on the law itself: rounding ~1e-14 (condition
    # ~1e2); 1e-10 leaves >= 1e4x
    assert exact.alpha == pytest.approx(2283, rel=1e-10)
    assert exact.beta == pytest.approx(-0.9667, rel=1e-10)
    assert exact.r_squared == pytest.approx(1.0, abs=1e-12)
    rng = np.random.default_rng(1)
    noisy = 2283 * f ** -0.9667 * np.exp(rng.normal(0, 0.05, f.size))
    fit = fit_tire_damping(f, noisy)
    assert abs(fit.beta + 0.9667) < 4 * fit.beta_stderr
    assert 0.02 < fit.rms_log_error < 0.1
    with pytest.raises(RegensusInputError, match="finite and > 0"):
        fit_tire_damping(f, -noisy)
    with pytest.raises(RegensusInputError, match="two distinct"):
        fit_tire_damping([1.0, 1.0], [3.0, 3.0])
