"""The spectral grid of the random-road integrals: a composite Gauss-Legendre rule on a geometric
grid over the band, refined around every lightly damped mode, so that a resonance far narrower
than the base panels is still integrated to the rule's accuracy.
"""

from __future__ import annotations

import functools

import numpy as np

from ..io.limits import MAX_LINES, check_count
from ..roads.iso8608 import DEFAULT_BAND, check_band

__all__ = ["spectral_grid", "refinement_modes"]

#: Gauss-Legendre nodes per panel of the spectral grid
GL_NODES = 4

#: growth of the refined panels away from a mode, as a power of 2
REFINE_STEP = 0.5

#: a mode is refined when its half-power width ``2 zeta f_n`` is below this many base panels
REFINE_BELOW_PANELS = 64

_LEGGAUSS = np.polynomial.legendre.leggauss(GL_NODES)


def _threshold(band, lines) -> float:
    """The damping ratio below which :func:`spectral_grid` refines around a mode."""
    lo, hi = band
    return 0.5 * REFINE_BELOW_PANELS * _panel_ratio(lo, hi, lines)


def refinement_modes(model, band, lines: int):
    """The modes the spectral grid is refined around: none when, with the tires' damping left
    out, every mode is damped at least twice as much as refinement asks (the common case, one
    eigenvalue problem; the tires' damping only adds to it), else the model's modes with the
    tire law at each one's frequency (:meth:`VehicleModel.modes`, to 1e-6: only where the
    panels go depends on them).

    Parameters
    ----------
    model : VehicleModel
    band : (low, high)
        The spectral band [Hz].
    lines : int
        Nodes of the base grid.

    Returns
    -------
    (frequency, damping) : arrays or empty tuples
        Natural frequencies [Hz] and damping ratios [1].
    """
    key = ("_refinement", tuple(float(b) for b in check_band(band)), int(lines))
    cached = model.__dict__.get(key[0], {}).get(key[1:])
    if cached is None:  # once per model (its values never change), band and lines
        cached = _refinement_modes(model, band, lines)
        object.__setattr__(model, key[0], {**model.__dict__.get(key[0], {}), key[1:]: cached})
    return cached


def _refinement_modes(model, band, lines):
    mats = model.matrices(policy="clamp", c_t=0.0)
    M, K, C = mats["M"], mats["K"], mats["C"]
    n = M.shape[-1]
    Minv = np.linalg.inv(M)
    lead = np.broadcast_shapes(M.shape[:-2], K.shape[:-2], C.shape[:-2])
    A = np.zeros(lead + (2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n:, :n] = -Minv @ K
    A[..., n:, n:] = -Minv @ C
    lam = np.linalg.eigvals(A)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(np.abs(lam) > 0, -lam.real / np.abs(lam), 1.0)
    if np.all(zeta >= 2.0 * _threshold(check_band(band), lines)):
        return (), ()
    return model.modes(policy="clamp", rtol=1e-6)


def spectral_grid(band=DEFAULT_BAND, lines: int = 10000, mode_frequency=(), mode_damping=()):
    """Nodes [Hz] and weights [Hz] of the spectral integration over ``band``.

    Composite Gauss-Legendre (:data:`GL_NODES` nodes a panel) on ``lines / GL_NODES`` panels
    spaced geometrically, plus, around each lightly damped mode (natural frequency ``f_n``,
    damping ratio ``zeta``), panel edges at ``f_n +- zeta f_n 2^(k/2)`` from a sixteenth of the
    half-power half-width up to the base spacing: a resonance of any sharpness is resolved by the
    same number of panels, so the integral keeps its accuracy as ``zeta -> 0``.

    Parameters
    ----------
    band : (low, high)
        Temporal frequency band [Hz].
    lines : int
        Nodes of the base grid (rounded to whole panels).
    mode_frequency, mode_damping : array_like
        Natural frequencies [Hz] and damping ratios [1] of the modes to resolve.

    Returns
    -------
    (f, weights) : arrays
        ``integral g df ~ sum(weights * g(f))``.

    References
    ----------
    .. [1] P. J. Davis and P. Rabinowitz, Methods of Numerical Integration, 2nd ed., Academic
       Press (1984): composite Gauss-Legendre rules.
    """
    lo, hi = check_band(band)
    lines = check_count(lines, "lines", 10, MAX_LINES)
    if np.size(mode_frequency) == 0:
        return _base_grid(float(lo), float(hi), lines)
    return _grid(lo, hi, lines, mode_frequency, mode_damping)


@functools.lru_cache(maxsize=32)
def _base_grid(lo, hi, lines):
    """The grid without refinement, made once per band and lines (read-only arrays)."""
    f, w = _grid(lo, hi, lines, (), ())
    f.flags.writeable = w.flags.writeable = False
    return f, w


def _panel_ratio(lo, hi, lines):
    """A base panel's width over its frequency."""
    return (hi / lo) ** (1.0 / max(lines // GL_NODES, 2)) - 1.0


def _refined(fn, z, lo, hi, ratio) -> bool:
    """A mode inside the band, damped less than the base panels resolve."""
    return bool(lo < fn < hi and np.isfinite(z) and 2 * z < REFINE_BELOW_PANELS * ratio)


def _grid(lo, hi, lines, mode_frequency, mode_damping):
    panels = max(lines // GL_NODES, 2)
    edges = [np.geomspace(lo, hi, panels + 1)]
    ratio = _panel_ratio(lo, hi, lines)
    for fn, z in zip(np.ravel(mode_frequency), np.ravel(mode_damping)):
        if not _refined(fn, z, lo, hi, ratio):
            continue
        half = max(z, 1e-15) * fn
        top = np.log2(max(ratio * fn / half, 1.0)) + 1.0
        d = half * 2.0 ** np.arange(-4.0, top + REFINE_STEP, REFINE_STEP)
        edges.append(np.concatenate([[fn], fn - d, fn + d]))
    e = np.unique(np.clip(np.concatenate(edges), lo, hi))
    e = e[np.concatenate([[True], np.diff(e) > 1e-14 * e[1:]])]
    x, w = _LEGGAUSS
    mid, half = 0.5 * (e[1:] + e[:-1]), 0.5 * np.diff(e)
    f = (mid[:, None] + half[:, None] * x).ravel()
    weights = (half[:, None] * w).ravel()
    return f, weights
