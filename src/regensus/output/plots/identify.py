"""The figure of an identification: each channel measured against fitted, and the weighted
residuals across frequency."""

from __future__ import annotations

import numpy as np

from ._canvas import _axes

__all__ = ["identification_figure"]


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
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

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
        top.loglog(fit[ok], y[ok], "o", markersize=3)
        lo, hi = np.nanmin(np.r_[fit[ok], y[ok]]), np.nanmax(np.r_[fit[ok], y[ok]])
        top.plot([lo, hi], [lo, hi], color="0.4", linewidth=0.8, label="measured = fitted")
        top.set_xlabel(f"fitted {c} [{unit_of(c)}]", fontsize=8)
        top.set_ylabel(f"measured [{unit_of(c)}]", fontsize=8)
        top.legend(fontsize=7, loc="upper left")  # the data run along the diagonal
        top.grid(alpha=0.3, which="both")
        for axis in (top.xaxis, top.yaxis):  # 1, 2, 5 per decade, no minor labels
            axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
            axis.set_major_formatter(FormatStrFormatter("%g"))
            axis.set_minor_formatter(NullFormatter())
        top.set_title(c, fontsize=9)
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
