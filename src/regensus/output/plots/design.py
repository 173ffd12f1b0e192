"""Figures of the design studies: sensitivity, the damping schedule, Pareto fronts and
exploration main effects."""

from __future__ import annotations

import numpy as np

from ._canvas import _axes, _cmap
from .paper import broken_at_switch, mark_amplitude_switch

__all__ = [
    "oat_figure", "elasticity_heatmap", "sobol_figure", "schedule_figure", "pareto_figure",
    "main_effects_figure", "exploration_pareto_figure",
]


_PANEL = {"m_s": "(a) sprung mass", "m_t": "(b) unsprung mass", "c_s": "(c) damping coefficient",
          "k_s": "(d) spring stiffness", "k_t": "(e) tire stiffness"}


def oat_figure(oat, ax=None):
    """Fig. 3: ``eta(f)`` at each level of each parameter, one panel per parameter.

    Parameters
    ----------
    oat : regensus.design.sensitivity.OATResult
    ax : sequence of matplotlib.axes.Axes, optional
        One Axes per parameter (a grid of three columns is made otherwise).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ...model.fields import field_of

    names = list(oat.levels)
    if ax is not None:
        fig, axes = _axes(ax, 1, len(names))
    else:
        ncol = 3 if len(names) > 4 else len(names)
        nrow = int(np.ceil(len(names) / ncol))
        fig, axes = _axes(None, nrow, ncol, figsize=(4.2 * ncol, 3.3 * nrow))
    cmap = _cmap("viridis")
    top = 100 * max(float(np.nanmax(oat.eta[name])) for name in names)
    bottom = 100 * min(float(np.nanmin(oat.eta[name])) for name in names)
    pad = 0.04 * (top - bottom)
    for ax, name in zip(axes.ravel(), names):
        lv = oat.levels[name]
        for i, (v, row) in enumerate(zip(lv, oat.eta[name])):
            ax.plot(oat.frequency, 100 * row, color=cmap(i / max(1, len(lv) - 1)),
                    label=f"{_level(v, lv)} {field_of(name).unit}")
        ax.set_ylim(bottom - pad, top + pad)  # one scale: the parameters compare by eye
        ax.set_title(_PANEL.get(name, name))
        ax.set_xlabel("excitation frequency [Hz]")
        ax.set_ylabel(r"energy efficiency $\eta$ [%]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.ravel()[len(names):]:
        ax.set_visible(False)
    fig.suptitle("Fig. 3 - influence of each parameter on the energy efficiency")
    fig.tight_layout()
    return fig


def _level(v, levels) -> str:
    """A parameter's level in one notation for all its levels: whole numbers with thousands
    separators where every level is one, else three significant digits."""
    if all(abs(x - round(x)) < 1e-9 * max(1.0, abs(x)) for x in levels):
        return f"{v:,.0f}"
    return f"{v:.3g}"


def elasticity_heatmap(local, output="eta", ax=None):
    """Heat map of the elasticities ``S_p(f)`` (parameter x frequency).

    Parameters
    ----------
    local : regensus.design.sensitivity.LocalSensitivity
    output : str
        The output whose elasticities are drawn.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    S = local.elasticity[output]
    names = list(S)
    data = np.array([S[p] for p in names])
    lim = float(np.nanmax(np.abs(data))) or 1.0
    fig, axes = _axes(ax, figsize=(8, 0.45 * len(names) + 1.6))
    ax = axes[0, 0]
    f = local.frequency
    mesh = ax.pcolormesh(f, np.arange(len(names)), data, cmap="RdBu_r", vmin=-lim, vmax=lim,
                         shading="nearest")
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("excitation frequency [Hz]")
    fig.colorbar(mesh, ax=ax, label=f"elasticity (p / {output}) d{output}/dp [1]")
    how = getattr(local, "method", "complex step")
    ax.set_title(f"Local sensitivity of {output} ("
                 + ("exact, complex step" if how == "complex step" else how) + ")")
    return fig


def sobol_figure(sobol, output="eta", max_panels=12, ax=None):
    """Bar charts of first-order and total Sobol indices, one panel per frequency.

    Parameters
    ----------
    sobol : regensus.design.sensitivity.SobolResult
    output : str
        The output whose indices are drawn.
    max_panels : int
        At most this many frequencies, evenly picked.
    ax : sequence of matplotlib.axes.Axes, optional
        One Axes per panel drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    rows = len(sobol.labels)
    pick = np.unique(np.linspace(0, rows - 1, min(rows, max_panels)).round().astype(int))
    if ax is not None:
        fig, axes = _axes(ax, 1, pick.size)
    else:
        ncol = min(4, pick.size)
        nrow = int(np.ceil(pick.size / ncol))
        fig, axes = _axes(None, nrow, ncol, figsize=(3.4 * ncol, 2.8 * nrow))
    x = np.arange(len(sobol.names))
    # one scale for every panel, tall enough for the whole of every interval
    top = max(1.05, 0.05 + max(float(np.nanmax(sobol.S1[output][j] + sobol.S1_conf[output][j]))
                               for j in pick),
              0.05 + max(float(np.nanmax(sobol.ST[output][j] + sobol.ST_conf[output][j]))
                         for j in pick))
    low = min(-0.05, min(float(np.nanmin(sobol.S1[output][j] - sobol.S1_conf[output][j]))
                         for j in pick) - 0.05)
    for ax, j in zip(axes.ravel(), pick):
        ax.bar(x - 0.2, sobol.S1[output][j], 0.4, yerr=sobol.S1_conf[output][j], label="S1",
               capsize=2)
        ax.bar(x + 0.2, sobol.ST[output][j], 0.4, yerr=sobol.ST_conf[output][j], label="ST",
               capsize=2)
        lab = sobol.labels[j]
        ax.set_title(f"{lab:.3g} Hz" if isinstance(lab, float) else f"{lab} Hz", fontsize=9)
        ax.set_xticks(x, sobol.names, fontsize=8)
        ax.set_ylim(low, top)
        ax.set_ylabel("Sobol index [1]", fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    axes.ravel()[0].legend(fontsize=8)
    for ax in axes.ravel()[pick.size:]:
        ax.set_visible(False)
    from ...model.fields import field_of

    ranges = ", ".join(f"{n} {lo:.4g} to {hi:.4g} {field_of(n).unit}"
                       for n, (lo, hi) in sobol.bounds.items())
    fig.suptitle(f"Sobol indices of {output} (N = {sobol.samples}, seed {sobol.seed}, "
                 f"{int(100 * sobol.conf_level)} % intervals)\nover {ranges}", fontsize=10)
    fig.tight_layout()
    return fig


def schedule_figure(schedule, ax=None):
    """The optimal damper ``c_s*(f)`` and eta, comfort and road holding along it.

    Parameters
    ----------
    schedule : regensus.design.schedule.Schedule
    ax : sequence of four matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 2, 2, figsize=(10, 6.4), sharex=True)
    f = schedule.frequency
    ax = axes[0, 0]
    amp = schedule.amplitude

    def line(a, y, *args, **kwargs):
        return a.plot(*broken_at_switch(f, y, amp), *args, **kwargs)

    line(ax, schedule.x_opt, "k-", lw=2)
    bad = ~schedule.feasible
    if np.any(bad):
        ax.plot(f[bad], schedule.x_opt[bad], "rx", label="infeasible (least violation)")
        ax.legend(fontsize=8)
    lo, hi = schedule.bounds
    at_low = float(np.mean(np.isclose(schedule.x_opt, lo, rtol=1e-6)))
    ax.axhline(lo, color="C3", ls="--", lw=1,
               label=f"lower bound {lo:g}: the optimum there at {100 * at_low:.0f} % of the "
                     "frequencies")
    ax.legend(fontsize=8, loc="upper right")
    from ...model.fields import field_of

    ax.set_ylabel(r"optimal $c_s^*$ [N·s/m]" if schedule.variable == "c_s"
                  else f"optimal {schedule.variable} [{field_of(schedule.variable).unit}]")
    line(axes[0, 1], 100 * schedule.eta, color="C0")
    axes[0, 1].set_ylabel(r"$\eta$ [%]")
    line(axes[1, 0], schedule.body_acc_rms, color="C1")
    axes[1, 0].set_ylabel("RMS body acceleration [m/s²]")
    line(axes[1, 1], schedule.tire_load_rms, color="C2")
    axes[1, 1].set_ylabel("RMS tire dynamic load [N]")
    for a in axes.ravel():
        a.grid(alpha=0.3)
        mark_amplitude_switch(a, schedule.amplitude, f)
    for a in axes[1]:
        a.set_xlabel("excitation frequency [Hz]")
    r1, r2, r3 = schedule.weights
    fig.suptitle(f"Optimal damping by frequency at the bench's amplitudes ({schedule.form} "
                 f"objective: harvested power weighted {r1:g}, comfort {r2:g}, road holding "
                 f"{r3:g})", fontsize=10)
    fig.tight_layout()
    return fig


def _off_the_curve(ax, xy, i, distance: float = 24.0):
    """An offset [points] for a label of the point ``xy[i]`` of a curve of points: across the
    curve's local direction where it can, to the side where the label, inside the axes, lies
    farthest from every point, so that it sits beside the curve, not on it."""
    scale = 72.0 / ax.figure.dpi
    px = ax.transData.transform(xy) * scale  # display, in points
    box = ax.get_window_extent().transformed(ax.figure.dpi_scale_trans.inverted())
    lo, hi = np.array([box.x0, box.y0]) * 72.0 + 4.0, np.array([box.x1, box.y1]) * 72.0 - 4.0
    near = np.argsort(np.hypot(*(px - px[i]).T))[:9]  # the point's neighbourhood
    local = px[near] - px[near].mean(axis=0)
    direction = np.linalg.svd(local, full_matrices=False)[2][0] if len(near) > 1 else \
        np.array([1.0, 0.0])
    normal = np.array([-direction[1], direction[0]])
    angles = np.arctan2(normal[1], normal[0]) + np.pi / 4 * np.array([0, 4, 1, -1, 3, -3, 2, -2])
    best, offset = -np.inf, (distance, -distance)
    for a in angles:  # across the curve first, then ever closer to along it
        side = np.array([np.cos(a), np.sin(a)])
        anchor = px[i] + distance * side
        # the label's box: about 50 points of text from its anchor, 10 high
        width = np.array([50.0 if side[0] >= 0 else -50.0, 0.0])
        height = np.array([0.0, 10.0 if side[1] >= 0 else -10.0])
        corners = [anchor, anchor + width, anchor + height, anchor + width + height]
        inside = all(np.all(c >= lo) and np.all(c <= hi) for c in corners)
        clearance = min(np.hypot(*(px - c).T).min() for c in corners + [anchor + width / 2])
        score = clearance if inside else clearance - 1e6
        if score > best + 1.0:  # a clearly better side; ties keep the earlier, across the curve
            best, offset = score, tuple(distance * side)
    return offset


def pareto_figure(front, title="", ax=None):
    """The Pareto front: RMS body acceleration against eta, coloured by RMS tire load.

    Parameters
    ----------
    front : regensus.design.pareto.ParetoFront
    title : str
        Title; by default the variables and the method.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, figsize=(6.6, 4.6))
    ax = axes[0, 0]
    sc = ax.scatter(front.body_acc_rms, 100 * front.eta, c=front.tire_load_rms, s=10,
                    cmap="plasma")
    if front.eta.size:
        fig.colorbar(sc, ax=ax, label="RMS tire dynamic load [N]")
    if front.variables == ("c_s",) and front.eta.size:
        ax.autoscale_view()
        xy = np.column_stack([front.body_acc_rms, 100 * front.eta])
        for cs in (200, 400, 1000, 2000):
            i = int(np.argmin(np.abs(front.x[:, 0] - cs)))
            if abs(front.x[i, 0] - cs) < 0.02 * cs:
                dx, dy = _off_the_curve(ax, xy, i)
                ax.annotate(f"c_s = {cs}", tuple(xy[i]), fontsize=8, xytext=(dx, dy),
                            textcoords="offset points", ha="left" if dx >= 0 else "right",
                            va="bottom" if dy >= 0 else "top",
                            arrowprops={"arrowstyle": "-", "lw": 0.6})
    if not front.eta.size:  # say so, rather than an empty panel
        ax.text(0.5, 0.5, f"no feasible design: each of the {front.candidates} candidates\n"
                "breaks a constraint (see the limits)", transform=ax.transAxes, ha="center",
                va="center", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    ax.set_xlabel("RMS body acceleration [m/s²]")
    ax.set_ylabel(r"energy efficiency $\eta$ [%]")
    ax.grid(alpha=0.3)
    ax.set_title(title or f"Pareto front over {', '.join(front.variables)} ({front.method})")
    return fig


def main_effects_figure(summary, ax=None, max_outputs: int = 4):
    """Main effects of an exploration: each output's mean over bins of each parameter, the
    points behind it faint.

    Parameters
    ----------
    summary : regensus.design.explore.Summary
    ax : sequence of matplotlib.axes.Axes, optional
        One per (output, parameter) panel, row by row.
    max_outputs : int
        At most this many outputs (rows).

    Returns
    -------
    matplotlib.figure.Figure
    """
    outputs = list(summary.outputs)[:max_outputs]
    names = list(summary.names)
    fig, axes = _axes(ax, len(outputs), len(names),
                      figsize=(3.0 * len(names) + 0.5, 2.4 * len(outputs) + 0.6), sharex="col")
    for i, o in enumerate(outputs):
        y = summary.values[o]
        for j, p in enumerate(names):
            a = axes[i, j]
            a.plot(summary.design[:, j], y, ".", ms=2, color="0.75")
            c, m = summary.effects[p][o]
            a.plot(c, m, "o-", color="C0", ms=3)
            if j == 0:
                a.set_ylabel(f"{o} [{summary.units.get(o, '')}]", fontsize=8)
            if i == len(outputs) - 1:
                a.set_xlabel(f"{p} [{summary.units.get(p, '')}]", fontsize=8)
            a.grid(alpha=0.3)
            a.tick_params(labelsize=7)
    fig.suptitle(f"Main effects over {summary.points} design points", fontsize=10)
    return fig


def exploration_pareto_figure(summary, ax=None):
    """The Pareto set of an exploration: every design that meets the constraints, faint, and
    the non-dominated ones over them, joined in the order of the first output; a third
    output colours the set.

    Parameters
    ----------
    summary : regensus.design.explore.Summary
        From ``summarise(..., pareto=[...])``.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    (a, sa), (b, sb) = summary.pareto_outputs[:2]
    third = summary.pareto_outputs[2][0] if len(summary.pareto_outputs) > 2 else None
    fig, axes = _axes(ax, figsize=(6.6, 4.6))
    ax = axes[0, 0]
    ax.plot(summary.values[a], summary.values[b], ".", ms=2, color="0.8",
            label=f"the {summary.points} designs", zorder=1)
    front = sorted(summary.pareto, key=lambda r: r[a])
    x, y = [r[a] for r in front], [r[b] for r in front]
    ax.plot(x, y, "-", color="C0", lw=1, zorder=2)
    if third is None:
        ax.plot(x, y, "o", color="C0", ms=4, label=f"Pareto set ({len(front)})", zorder=3)
    else:
        sc = ax.scatter(x, y, c=[r[third] for r in front], s=18, cmap="plasma", zorder=3,
                        label=f"Pareto set ({len(front)})")
        fig.colorbar(sc, ax=ax, label=f"{third} [{summary.units.get(third.partition('@')[0], '')}]")

    def label(name, sense):
        base = name.partition("@")[0]
        return f"{name} [{summary.units.get(base, '')}] ({sense})"

    ax.set_xlabel(label(a, sa))
    ax.set_ylabel(label(b, sb))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"Pareto set of {a} and {b}", fontsize=10)
    return fig
