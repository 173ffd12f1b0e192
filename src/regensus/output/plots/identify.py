"""The figure of an identification: each channel measured against fitted, and the weighted
residuals across frequency."""

from __future__ import annotations

import numpy as np

from ._canvas import _axes

__all__ = ["identification_figure", "identification_profiles_figure", "rig_comparison_figure"]


def _parity(ax, model, measured, name, unit, what):
    """Measured against the model's values on log axes, the diagonal a perfect match."""
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

    ax.loglog(model, measured, "o", markersize=3)
    both = np.r_[model, measured]
    lo, hi = np.nanmin(both), np.nanmax(both)
    ax.plot([lo, hi], [lo, hi], color="0.4", linewidth=0.8, label=f"measured = {what}")
    ax.set_xlabel(f"{what} {name} [{unit}]", fontsize=8)
    ax.set_ylabel(f"measured [{unit}]", fontsize=8)
    ax.legend(fontsize=7, loc="upper left")  # the data run along the diagonal
    ax.grid(alpha=0.3, which="both")
    for axis in (ax.xaxis, ax.yaxis):  # 1, 2, 5 per decade, no minor labels
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FormatStrFormatter("%g"))
        axis.set_minor_formatter(NullFormatter())
    ax.set_title(name, fontsize=9)


def identification_figure(result, ax=None):
    """Top: each channel's measured values against the fitted model's (the diagonal is a
    perfect fit); bottom: the residuals over their noise at each point's frequency, the band
    of +-2 marked.

    Parameters
    ----------
    result : regensus.design.identify.Identification
    ax : sequence of 2 x n_channels matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ...design.identify import unit_of

    pts = result.points
    chans = list(result.residuals)
    n = len(chans)
    fig, axes = _axes(ax, 2, n, figsize=(3.2 * n + 0.6, 6.0))
    for j, c in enumerate(chans):
        y = pts.values[c]
        fit = y + result.residuals[c]
        ok = np.isfinite(y)
        top, bottom = axes[0, j], axes[1, j]
        _parity(top, fit[ok], y[ok], c, unit_of(c), "fitted")
        sigma = result.sigma_values[c]
        bottom.semilogx(pts.frequency[ok], (result.residuals[c] / sigma)[ok], "o", markersize=3)
        bottom.axhspan(-2, 2, color="0.9", zorder=0)
        bottom.axhline(0, color="0.4", linewidth=0.8)
        bottom.set_xlabel("frequency [Hz]", fontsize=8)
        bottom.set_ylabel("residual / sigma [1]", fontsize=8)
        bottom.grid(alpha=0.3)
    fig.suptitle(f"identified {', '.join(result.fitted)} from {pts.source}: chi2 "
                 f"{result.chi2:.3g} for {result.dof} degrees of freedom (shaded: within 2 "
                 "sigma)", fontsize=9)
    fig.tight_layout()
    return fig


def identification_profiles_figure(result, ax=None):
    """Each fitted parameter's profile likelihood: the rise of the chi-square, re-minimised
    over the others, against the parameter, with the covariance's parabola and the 95 %
    level (3.84) marking both intervals.

    Parameters
    ----------
    result : regensus.design.identify.Identification
        With its profiles (``identify(..., profile=True)``).
    ax : sequence of n_parameters matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ...design.identify.fit import CHI2_95
    from ...io.errors import RegensusInputError

    names = [k for k in result.fitted if k in result.profiles]
    if not names:
        raise RegensusInputError("no profile likelihoods: identify with profile=True (and "
                                 "every parameter identified)")
    fig, axes = _axes(ax, 1, len(names), figsize=(3.1 * len(names) + 0.6, 3.4))
    for a, k in zip(axes[0], names):
        prof, e = result.profiles[k], result.estimates[k]
        v, d = np.array(prof["value"]), np.array(prof["delta_chi2"])
        a.plot(v, d, "o-", markersize=3, label="profile")
        grid = np.linspace(v.min(), v.max(), 200)
        a.plot(grid, ((grid - e["value"]) / e["stderr"]) ** 2, "--", color="0.4",
               linewidth=0.9, label="covariance")
        a.axhline(CHI2_95, color="0.6", linewidth=0.8)
        a.set_ylim(0, max(2 * CHI2_95, float(np.max(d)) * 1.05))
        a.set_xlabel(f"{k} [{e['unit']}]", fontsize=8)
        a.set_ylabel("chi-square rise [1]", fontsize=8)
        a.tick_params(labelsize=7)
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper center")
    fig.suptitle("profile likelihoods (the 95 % level at 3.84)", fontsize=9)
    fig.tight_layout()
    return fig


def rig_comparison_figure(comparison, ax=None):
    """A resistive rig's table against the model: each channel measured against the
    harmonic model's value at every point (the diagonal is a perfect match).

    Parameters
    ----------
    comparison : regensus.response.measured.Comparison
        Of a rig table (``regensus.compare(model, "rig.csv")``).
    ax : sequence of n_channels matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    chans, rows, units = comparison["channels"], comparison["rows"], comparison["units"]
    fig, axes = _axes(ax, 1, len(chans), figsize=(3.2 * len(chans) + 0.6, 3.4))
    for a, c in zip(axes[0], chans):
        pairs = np.array([(r[f"{c}_sim"], r[c]) for r in rows if r.get(c) is not None], float)
        _parity(a, pairs[:, 0], pairs[:, 1], c, units[c], "model")
    fig.suptitle(f"{comparison['source']} against the {comparison['model']} model "
                 f"({comparison['kind']})", fontsize=9)
    fig.tight_layout()
    return fig
