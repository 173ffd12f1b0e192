"""The fit of an identification: noise, least squares from seeded starts, covariance and
profile likelihoods."""

from __future__ import annotations

import math
import os

import numpy as np

from ...io.errors import RegensusInputError, short
from ...io.limits import check_flag, check_mapping, check_names
from ...io.threads import one_blas_thread
from ...response.rig import (
    BenchPoints,
    _base,
    check_channels,
    load_bench_points,
    predict,
    unit_of,
)
from .identifiability import RANK_TOLERANCE, identifiability
from .result import Identification

__all__ = ["identify", "CHI2_95"]

#: the chi-square quantile of one degree of freedom at 95 %
CHI2_95 = 3.841458820694124
#: a profile's chi-square below the fit's by at most this share of it is the same minimum
#: (the residuals' sums and the solvers' ftol of 1e-14 round at about 1e-14; 1e4 times that)
ROUNDING_CHI2 = 1e-10
#: the finest noise a channel may be given, as a share of its typical value: below it the
#: chi-square's rise of 3.84 is lost in the rounding of residuals of 1e-16 of the values
NOISE_FLOOR = 1e-8


def _noise(points: BenchPoints, noise) -> tuple:
    """Each channel's noise [its unit]: given (a number or ``"5%"`` of each value), or the
    pooled standard deviation of repeated points."""
    chans = points.channels()
    if noise is not None:
        if not isinstance(noise, dict):
            noise = {c: noise for c in chans}
        from ...io.limits import unknown

        sig = {}
        for c in chans:
            if c not in noise:
                raise RegensusInputError(f"noise: give {c}'s noise [{unit_of(c)}] too (a "
                                         "number, or a share such as 5%)")
            sig[c] = _one_noise(noise[c], c, points.values[c])
        for c in noise:
            if c not in chans:
                raise unknown("channel", c, chans, "noise")
        return sig, "given"
    keys = np.stack([points.frequency, points.amplitude,
                     points.c_s if points.c_s is not None else np.zeros(points.size),
                     points.R_L if points.R_L is not None else np.zeros(points.size)], axis=1)
    _, group = np.unique(keys, axis=0, return_inverse=True)
    sig = {}
    for c in chans:
        y = points.values[c]
        ss = dof = 0.0
        for g in np.unique(group):
            vals = y[(group == g) & np.isfinite(y)]
            if vals.size > 1:
                ss += float(np.sum((vals - vals.mean()) ** 2))
                dof += vals.size - 1
        if dof == 0 or ss == 0:
            raise RegensusInputError(f"noise: {c} has no repeated points to estimate its noise "
                                     "from; give the noise (--noise CHANNEL=SIGMA or a share "
                                     "such as 5%)")
        sig[c] = math.sqrt(ss / dof)
    return sig, "repeats"


def _one_noise(value, channel, y):
    from ...io.limits import parse_number

    text = str(value).strip()
    share = text.endswith("%")
    try:
        v = parse_number(text[:-1] if share else text, "noise", "")
        if not v > 0:
            raise RegensusInputError("not positive")
    except RegensusInputError:
        raise RegensusInputError(f"noise of {channel} = {text!r}: a positive number "
                                 f"[{unit_of(channel)}] or a share such as 5% (all-zero noise "
                                 "would weigh the point infinitely)") from None
    sigma = v / 100 * np.abs(y) if share else v
    seen = np.abs(y[np.isfinite(y) & (y != 0)])
    typical = float(np.median(seen)) if seen.size else 0.0
    if share and typical > 0 and np.any(np.abs(y) < NOISE_FLOOR * typical):
        tiny = float(np.min(np.abs(y[np.isfinite(y)])))
        raise RegensusInputError(
            f"noise of {channel} = {text!r}: a share of a value of {tiny:.3g} "
            f"{unit_of(channel)}, below {NOISE_FLOOR:g} of the channel's typical "
            f"({typical:.4g}), would weigh that point more than 1e16 times the others; give "
            "the channel's noise in its unit")
    if (v / 100 < NOISE_FLOOR) if share else (typical > 0 and v < NOISE_FLOOR * typical):
        raise RegensusInputError(
            f"noise of {channel} = {text!r}: below {NOISE_FLOOR:g} of its typical value "
            f"({typical:.4g} {unit_of(channel)}), finer than any measurement and than the "
            "fit's own rounding; give the measurement's noise [the channel's unit] or a "
            "share such as 1%")
    return sigma


@one_blas_thread
def identify(model, measured, *, fit=("k_e", "k_f", "R_m", "c_s"), fix=None, noise=None,
             starts: int = 4, seed: int = 0, profile: bool = True) -> Identification:
    """Fit a model's named parameters to harmonic bench points.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The rig's model (any; a vehicle's rig shakes every wheel in phase) and the start of
        the fit.
    measured : BenchPoints, path or a sequence of paths
        The points (:func:`load_bench_points`).
    fit : sequence of str
        The parameters to fit (the model's, e.g. ``k_e``, ``k_f``, ``R_m``, ``c_s``, ``k_t``).
    fix : dict, optional
        Parameters held at given values [SI] during the fit.
    noise : float, str or dict, optional
        Each channel's noise: a number [the channel's unit], a share such as ``"5%"``, or a
        dict by channel; default estimated from repeated points.
    starts : int
        Starts of the fit, the model's values and ``starts - 1`` seeded log-normal draws
        about them (a factor of about 2).
    seed : int
        The draws' seed.
    profile : bool
        Also the profile likelihood's 95 % interval of each parameter.

    Returns
    -------
    Identification

    References
    ----------
    .. [1] M. A. Branch, T. F. Coleman and Y. Li, "A subspace, interior, and conjugate gradient
       method for large-scale bound-constrained minimization problems", SIAM J. Sci. Comput.
       21 (1999) 1-23 (SciPy's ``least_squares``, method ``trf``).
    .. [2] A. Raue et al., "Structural and practical identifiability analysis of partially
       observed dynamical models by exploiting the profile likelihood", Bioinformatics 25
       (2009) 1923-1929.
    """
    from scipy.optimize import least_squares

    from ...io.limits import check_count, unknown
    from ...model.catalogue import as_model
    from ...model.fields import field_of

    m = as_model(model)
    if not isinstance(measured, (BenchPoints, str, os.PathLike)):
        raise RegensusInputError(f"measured = {short(measured)}: a rig table (regensus formats "
                                 "measured) or its BenchPoints")
    profile = check_flag(profile, "profile")
    names = check_names(fit, "fit", "('k_e', 'k_f', 'R_m')")
    fix = check_mapping(fix, "fix", "{'m_s': 320.0}")
    pts = measured if isinstance(measured, BenchPoints) else load_bench_points(measured)
    if not names:
        raise RegensusInputError("fit: name at least one parameter, e.g. k_e,k_f,R_m,c_s")
    for k in names:
        if k not in m.values:
            raise unknown("parameter", k, list(m.values), f"fit ({m.name} model)")
    if len(set(names)) != len(names):
        raise RegensusInputError("fit: a parameter is named twice")
    fix = dict(fix)
    both = [k for k in names if k in fix]
    if both:
        raise RegensusInputError(f"{both[0]}: fitted and fixed at once; give it to one of "
                                 "--fit and --fix")
    for k, col in (("c_s", pts.c_s), ("R_L", pts.R_L)):
        hit = [x for x in names if x in m.keys_of(k)] if col is not None else []
        if hit:
            raise RegensusInputError(f"{hit[0]}: fitted, but the measured file sets {k} on "
                                     "every row; drop the column or do not fit it")
    starts = check_count(starts, "starts", 1, 50)
    from ...io.limits import SEED

    seed = check_count(seed, "seed", *SEED)
    m = m.replace(**fix) if fix else m
    chans = pts.channels()
    check_channels(m, chans)
    if pts.R_L is None and np.any(m.motor_values("R_L") == 0) and any(
            _base(c) in ("voltage_rms", "power_mean") for c in chans):
        raise RegensusInputError("voltage_rms and power_mean are across the load: with R_L = 0 "
                                 "there is none; give R_L per row or in the model")
    sigma, how = _noise(pts, noise)
    y = np.concatenate([pts.values[c] for c in chans])
    w = np.concatenate([np.broadcast_to(sigma[c], (pts.size,)) for c in chans])
    ok = np.isfinite(y)
    if ok.sum() < len(names):
        raise RegensusInputError(f"{int(ok.sum())} measured values for {len(names)} parameters: "
                                 "give at least as many values as parameters")
    fields = {k: field_of(k) for k in names}
    x0 = np.array([float(m.values[k]) for k in names])
    if np.any(x0 <= 0):
        k = names[int(np.argmax(x0 <= 0))]
        raise RegensusInputError(f"{k} = {m.values[k]:g} {fields[k].unit}: the fit starts from "
                                 "the model's value and fits the logarithm: give a start > 0 "
                                 f"(--set {k}=...)")
    lo = np.log([max(fields[k].bounds[0], 1e-12) for k in names])
    hi = np.log([fields[k].bounds[1] for k in names])

    def model_at(logx):  # logx (B, p) -> predictions (B, N)
        vals = {k: np.exp(logx[:, j:j + 1]) for j, k in enumerate(names)}
        pred = predict(m, pts, chans, vals)
        return np.concatenate([pred[c] for c in chans], axis=-1)

    def residual(logx):
        return ((model_at(logx[None])[0] - y) / w)[ok]

    def jac(logx):  # central differences in the logarithms, all in one batch
        h = 1e-6
        X = np.repeat(logx[None], 2 * len(names), axis=0)
        for j in range(len(names)):
            X[2 * j, j] += h
            X[2 * j + 1, j] -= h
        P = model_at(X)
        return ((P[0::2] - P[1::2]) / (2 * h) / w).T[ok]

    rng = np.random.default_rng(seed)
    inits = [np.log(x0)] + [np.clip(np.log(x0) + rng.normal(0, 0.7, len(names)), lo + 1e-9,
                                    hi - 1e-9) for _ in range(starts - 1)]
    runs = []
    for xs in inits:
        xs = np.clip(xs, lo + 1e-12, hi - 1e-12)
        sol = least_squares(residual, xs, jac=jac, bounds=(lo, hi), method="trf",
                            x_scale=1.0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400)
        runs.append(sol)
    best = min(runs, key=lambda r: r.cost)
    chi2 = 2 * float(best.cost)
    dof = int(ok.sum()) - len(names)
    J = jac(best.x)  # (N, p) in the logarithms
    s = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(s > RANK_TOLERANCE * s[0])) if s.size and s[0] > 0 else 0
    est = np.exp(best.x)
    scale = chi2 / dof if (how == "repeats" and dof > 0) else 1.0
    JtJ = J.T @ J
    cov_log = np.linalg.pinv(JtJ) * scale
    cov = cov_log * np.outer(est, est)  # to the parameters' own units
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    z = 1.959963984540054
    ident = identifiability(m, pts, chans, names, J, s, rank, best.x, sigma, model_at)
    estimates = {}
    free = ident["free"]
    for j, k in enumerate(names):
        unit = fields[k].unit
        estimates[k] = {"value": float(est[j]), "unit": unit,
                        "stderr": None if k in free else float(sd[j]),
                        "ci95": None if k in free else [float(est[j] - z * sd[j]),
                                                        float(est[j] + z * sd[j])],
                        "identified": k not in free}
    spread = max((float(np.max(np.abs(r.x - best.x)[[j for j, k in enumerate(names)
                                                     if k not in free]], initial=0.0))
                  for r in runs if 2 * r.cost <= chi2 * (1 + 1e-6) + 1e-12), default=0.0)
    reached = sum(2 * r.cost <= chi2 * (1 + 1e-6) + 1e-12 for r in runs)
    agree = reached == len(runs) and spread < 1e-4
    notes = []
    if not agree:
        notes.append(f"{reached} of {len(runs)} starts reached the best optimum; the others "
                     "stopped at higher minima of the fit (see the starts)" if reached <
                     len(runs) else "the starts reached the best chi-square at different "
                     "values: the optimum is flat")
    result = Identification(
        model=m.replace(**{k: float(est[j]) for j, k in enumerate(names)}), points=pts,
        fitted=names, estimates=estimates, covariance=cov, correlation=corr, sigma={
            c: (float(v) if np.ndim(v) == 0 else "share of each value") for c, v in
            sigma.items()}, noise_from=how, chi2=chi2, dof=dof,
        residuals={c: r for c, r in zip(chans, np.split(model_at(best.x[None])[0] - y,
                                                        len(chans)))},
        identifiability=ident, starts=[{"chi2": 2 * float(r.cost),
                                        "estimates": dict(zip(names, np.exp(r.x).tolist()))}
                                       for r in runs], agree=agree, notes=notes,
        sigma_values={c: np.broadcast_to(sigma[c], (pts.size,)).astype(float) for c in chans})
    if profile and rank == len(names):
        _profiles(result, residual, best.x, lo, hi, chi2, scale, names, jac)
    return result


def _profiles(result, residual, x, lo, hi, chi2, scale, names, jac) -> None:
    """Each parameter's profile-likelihood 95 % interval: where the chi-square re-minimised
    over the others rises by the 95 % quantile of one degree of freedom (times the noise's
    scale when the noise was estimated)."""
    from scipy.optimize import brentq, least_squares

    p = len(names)
    target = chi2 + CHI2_95 * scale
    sd_log = np.sqrt(np.maximum(np.diag(np.linalg.pinv(jac(x).T @ jac(x))) * scale, 1e-24))
    for j, k in enumerate(names):
        other = [i for i in range(p) if i != j]
        state = {"z": x[other].copy()}
        seen = [(float(x[j]), chi2)]  # the profile's points, (log value, chi-square)

        def prof(t, j=j, other=other, state=state, seen=seen):
            value = _prof(t, j, other, state)
            seen.append((float(t), value))
            return value

        def _prof(t, j, other, state):
            if not other:
                full = x.copy()
                full[j] = t
                return float(np.sum(residual(full) ** 2))

            def res(z):
                full = x.copy()
                full[j] = t
                full[other] = z
                return residual(full)

            def jc(z):
                full = x.copy()
                full[j] = t
                full[other] = z
                return jac(full)[:, other]

            z0 = np.clip(state["z"], lo[other] + 1e-12, hi[other] - 1e-12)
            sol = least_squares(res, z0, jac=jc, bounds=(lo[other], hi[other]), method="trf",
                                xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=200)
            state["z"] = sol.x
            return 2 * float(sol.cost)

        ends = []
        for side in (-1.0, 1.0):
            state["z"] = x[other].copy()
            step, inside, t = 2 * sd_log[j], x[j], None
            for _ in range(14):
                trial = x[j] + side * step
                if trial <= lo[j] or trial >= hi[j]:
                    break
                if prof(trial) > target:
                    t = trial
                    break
                inside, step = trial, 2 * step
            if t is None:
                ends.append(None)  # the interval reaches the parameter's range
                continue
            state["z"] = x[other].copy()
            root = brentq(lambda tt: prof(tt) - target, min(inside, t), max(inside, t),
                          xtol=1e-10, rtol=1e-12)
            ends.append(float(np.exp(root)))
        e = result.estimates[k]
        e["profile95"] = ends
        span = [np.log(v) if v is not None else x[j] + side * 3 * sd_log[j]
                for v, side in zip(ends, (-1.0, 1.0))]
        for far in span:  # its shape inside, from the optimum out
            state["z"] = x[other].copy()
            for share in (0.25, 0.5, 0.75):
                prof(x[j] + share * (far - x[j]))
        pts = sorted(seen)
        # The fit's chi-square is the minimum: a re-minimised point below it by rounding (the
        # sums' and the solver's tolerance, about 1e-14 of chi2) is the minimum too; one below
        # it by more says the fit stopped short, and is kept and said.
        floor = ROUNDING_CHI2 * max(chi2, 1.0)
        lowest = min(b for _, b in pts)
        if lowest < chi2 - floor:
            result.notes.append(f"{k}: the profile found a chi-square {chi2 - lowest:.3g} "
                                "below the fit's: the fit stopped short of the minimum; "
                                "refit from the profile's best point")
        rise = [0.0 if chi2 - floor <= b <= chi2 else float((b - chi2) / scale)
                for _, b in pts]
        result.profiles[k] = {"value": [float(np.exp(a)) for a, _ in pts], "delta_chi2": rise}
        ci = e["ci95"]
        if ci is not None and all(v is not None for v in ends):
            half = (ci[1] - ci[0]) / 2
            if max(abs(ends[0] - ci[0]), abs(ends[1] - ci[1])) > 0.2 * half:
                result.notes.append(f"{k}: the profile likelihood's 95 % interval "
                                    f"[{ends[0]:.4g}, {ends[1]:.4g}] differs from the "
                                    f"covariance's [{ci[0]:.4g}, {ci[1]:.4g}] by more than a "
                                    "fifth of its half-width: the model is nonlinear there; "
                                    "trust the profile's")
        elif any(v is None for v in ends):
            result.notes.append(f"{k}: the profile likelihood does not close within the "
                                "parameter's range on one side: the data bound it on one "
                                "side only")
