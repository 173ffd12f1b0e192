"""The figure of the control laws' yardstick: harvested power against comfort, one curve per
law, the passive damper's sweep as the reference."""

from __future__ import annotations

import numpy as np

from ._canvas import _axes

__all__ = ["control_front_figure"]


def control_front_figure(comparison, ax=None):
    """Each law's energy-comfort front over its gain sweep (the seeds' means, with their
    standard errors as bars), the passive damper's sweep dashed, and the passive design's
    comfort level as a vertical line.

    Parameters
    ----------
    comparison : regensus.response.control.compare.ControlComparison
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 1, 1, figsize=(6.4, 4.6))
    a = axes[0, 0]
    for name in comparison.laws:
        rows = [p for p in comparison.points if p["law"] == name]
        x = np.array([p["body_acc_wk_rms"] for p in rows])
        y = np.array([p["p_storage"] for p in rows])
        xe = np.array([p["body_acc_wk_rms_stderr"] for p in rows])
        ye = np.array([p["p_storage_stderr"] for p in rows])
        style = {"linestyle": "--", "color": "0.3"} if name == "passive" else {}
        label = "passive (load sweep)" if name == "passive" else name
        marker = "s" if len(rows) == 1 else "o"
        a.errorbar(x, y, xerr=np.nan_to_num(xe), yerr=np.nan_to_num(ye), marker=marker,
                   markersize=3.5, capsize=2, label=label, **style)
    if comparison.table:
        a.axvline(comparison.table[0]["passive_design_body_acc_wk_rms"], color="0.6", linewidth=0.8,
                  linestyle=":", label="comfort of the passive design")
    r = comparison.road
    a.set_xlabel(r"comfort: $W_k$-weighted RMS acceleration [m/s$^2$]")
    a.set_ylabel("mean power to the storage [W]")
    a.set_title(f"control laws on the {comparison.model.name} model, ISO class "
                f"{r['road_class']} at {r['speed']:g} m/s, {len(r['seeds'])} seed(s)",
                fontsize=9)
    a.grid(alpha=0.3)
    a.legend(fontsize=7)
    fig.tight_layout()
    return fig
