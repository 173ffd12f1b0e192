"""The paper's figures (Fig. 1, 4, 5, 7, 8) and the random-road figures of its study."""

from __future__ import annotations

import numpy as np

from ._canvas import _axes

__all__ = [
    "tire_damping_figure", "fig4_panel", "fig4_figure", "fig5_figure", "fig7_figure",
    "fig8_figure", "power_vs_speed_figure", "mark_amplitude_switch", "broken_at_switch",
    "random_road_cs_figure",
]


def tire_damping_figure(frequency, c_t, f_mark=10.0, c_paper=382.0, c_law=None, band=None,
                        ax=None):
    """Fig. 1: tire damping against frequency, with the paper's text value and the law's marked.

    Parameters
    ----------
    frequency, c_t : array_like
        Frequencies [Hz] and tire damping [N·s/m].
    f_mark : float
        Frequency at which the two values are compared [Hz].
    c_paper, c_law : float
        The paper's text value and the law's value at ``f_mark`` [N·s/m].
    band : tuple of float, optional
        Fitted band of the law [Hz], shaded.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, figsize=(6.4, 4.2))
    ax = axes[0, 0]
    ax.plot(frequency, c_t, lw=2, label=r"Eq. (2.1): $c_t = \alpha f^\beta$")
    if band is not None:
        ax.axvspan(*band, color="0.93", zorder=0, label="fitted band")
    if c_law is not None:
        ax.plot([f_mark], [c_law], "o", color="C0", label=f"law at {f_mark:g} Hz: {c_law:.1f}")
    ax.plot([f_mark], [c_paper], "s", color="C3",
            label=f"paper's text at {f_mark:g} Hz: ≈{c_paper:g}")
    ax.set_xlabel("excitation frequency f [Hz]")
    ax.set_ylabel(r"tire damping $c_t$ [N·s/m]")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("Fig. 1 - tire damping against frequency")
    return fig


def tire_fit_figure(fit, ax=None):
    """A fit of the tire law: the data points and ``c_t = alpha f^beta`` over their band, on
    log axes.

    Parameters
    ----------
    fit : regensus.model.tire.TireFit
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, figsize=(6.4, 4.2))
    ax = axes[0, 0]
    ax.loglog(fit.frequency, fit.c_t, "o", ms=4, label=f"data ({fit.n} points)")
    f = np.geomspace(fit.f_min, fit.f_max, 200)
    ax.loglog(f, fit.alpha * f ** fit.beta, lw=2,
              label=rf"$c_t = {fit.alpha:.4g}\,f^{{{fit.beta:.4g}}}$ (R² {fit.r_squared:.4f})")
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("tire damping c_t [N·s/m]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def fig4_panel(ax, c_s, eta, metric, metric_label, limit_rms=None, limit_label="",
               c_opt=None, c_pso=None, paper_cs=None, paper_eta=None, title="",
               c_headline=None, headline_label="", variable="c_s"):
    """One panel of Fig. 4: eta and a comfort / road-holding metric against ``c_s``.

    The paper's point is an open square drawn below the swarm's filled triangle, so that both
    stay visible where they coincide; ``c_headline`` marks another optimum (e.g. the 10 Hz
    headline at the bench's 5 mm) with ``headline_label``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    c_s, eta, metric : array_like
        Dampers [N·s/m], ``eta`` [1] and the metric there.
    metric_label : str
        The metric's axis label, with its unit.
    limit_rms : float, optional
        A limit drawn on the metric's axis.
    limit_label : str
    c_opt, c_pso : float, optional
        The exact and the swarm's optimum [N·s/m].
    paper_cs, paper_eta : float, optional
        The paper's point.
    title : str
    c_headline : float, optional
        Another optimum to mark [N·s/m].
    headline_label : str
    variable : str
        The design variable along the axis (``c_s``, or another; its unit from the glossary).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax.plot(c_s, 100 * np.asarray(eta), color="C0", lw=2, label=r"$\eta$")
    if variable == "c_s":
        ax.set_xlabel(r"damper coefficient $c_s$ [N·s/m]")
    else:
        from ...model.fields import unit_of

        ax.set_xlabel(f"{variable} [{unit_of(variable)}]")
    ax.set_ylabel(r"energy efficiency $\eta$ [%]", color="C0")
    ax2 = ax.twinx()
    ax2.plot(c_s, metric, color="C1", lw=2, label=metric_label)
    ax2.set_ylabel(metric_label, color="C1")
    if limit_rms is not None:
        ax2.axhline(limit_rms, color="C1", ls="--", lw=1, label=limit_label)
    if c_opt is not None:
        ax.axvline(c_opt, color="k", ls=":", lw=1.2, label=f"exact optimum {c_opt:.1f}")
    if c_headline is not None:
        ax.axvline(c_headline, color="C2", ls="--", lw=1.2,
                   label=headline_label or f"optimum {c_headline:.1f}")
    if paper_cs is not None:
        ax.plot([paper_cs], [100 * paper_eta], "s", color="C3", ms=11, mfc="none", mew=1.8,
                zorder=4, label=f"paper: {paper_cs:g} N·s/m, {100 * paper_eta:.0f} %")
    if c_pso is not None:
        lo, hi = float(np.min(c_s)), float(np.max(c_s))
        edge = abs(c_pso - lo) <= 1e-6 * (hi - lo) or abs(c_pso - hi) <= 1e-6 * (hi - lo)
        ax.plot([c_pso], [100 * np.interp(c_pso, c_s, eta)], "k^", ms=6, zorder=5,
                label=f"swarm found {c_pso:.1f}" + (" (on the bound)" if edge else ""))
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16),
              ncol=2, frameon=False)  # below the panel: the curves fill it
    ax.grid(alpha=0.3)
    ax.set_title(title)
    return ax


def fig4_figure(panels, ax=None):
    """Fig. 4 (a) 1 Hz and (b) 10 Hz.

    Parameters
    ----------
    panels : list of dict
        Keyword arguments of :func:`fig4_panel`, one dict per panel.
    ax : sequence of matplotlib.axes.Axes, optional
        One Axes per panel.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 1, len(panels), figsize=(6.2 * len(panels), 5.4))
    for ax, kw in zip(axes.ravel(), panels):
        fig4_panel(ax, **kw)
    fig.suptitle("Fig. 4 - damper coefficient against efficiency, comfort and road holding")
    fig.tight_layout()
    return fig


def optimum_figure(result, ax=None):
    """Fig. 4 of one optimum: ``eta`` and the weighted metric against the first design
    variable (:meth:`~regensus.design.optimize.OptimizationResult.design_curve`), the exact
    and the swarm's optima marked, and the limit as an RMS line (peak / sqrt 2) on a harmonic
    or ISO road (a measured road's limits bound its own peaks: no line).

    Parameters
    ----------
    result : regensus.design.optimize.OptimizationResult
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ...model.closed_form import SQRT2

    curve = result.design_curve()
    v, key = curve["variable"], curve["metric"]
    road = key == "tire_load_rms"
    limit = result.constraints["tire_load_peak" if road else "body_acc_peak"]
    on_own_peaks = curve["kind"] in ("profile", "route")
    return fig4_figure([dict(
        c_s=curve[v], eta=curve["eta"], metric=curve[key],
        metric_label="RMS tire dynamic load [N]" if road else "RMS body acceleration [m/s²]",
        limit_rms=None if limit is None or on_own_peaks else limit / SQRT2,
        limit_label="constraint (peak limit / √2)",
        c_opt=result.x_exact[0] if result.x_exact and result.feasible else None,
        c_pso=result.x_opt[0] if result.method == "pso" else None, variable=v,
        title=f"{curve['road']}, {result.form} form"
              + ("" if result.feasible else " - infeasible"))],
        ax=None if ax is None else [ax])


def fig5_figure(sim, ax=None):
    """Fig. 5: (a) road, (b) body acceleration, (c) tire dynamic load against time.

    Where the fastest segment's cycles are too many to see at the whole run's scale, a column
    beside zooms in on the start of that segment (eight of its periods), so that the waveform
    and the change of segment can be read.

    Parameters
    ----------
    sim : regensus.response.timedomain.Simulation
    ax : sequence of three matplotlib.axes.Axes, optional
        The three panels (no zoom column is drawn then).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fast = max(sim.segments, key=lambda seg: seg["frequency"]) if sim.segments else None
    span = float(sim.t[-1] - sim.t[0]) if sim.t.size > 1 else 0.0
    zoom = ax is None and fast is not None and fast["frequency"] * span > ZOOM_CYCLES
    if zoom:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(12.5, 7.2))
        grid = fig.add_gridspec(3, 2, width_ratios=(3.2, 1.0))
        first = fig.add_subplot(grid[0, 0])
        axes = [first] + [fig.add_subplot(grid[i, 0], sharex=first) for i in (1, 2)]
        zooms = [fig.add_subplot(grid[i, 1]) for i in range(3)]
    else:
        fig, axes = _axes(ax, 3, 1, figsize=(9, 7.2), sharex=True)
        axes, zooms = list(axes[:, 0]), []
    series = [(1000 * sim.z_g[:, None] if sim.z_g.ndim == 1 else 1000 * sim.z_g, "road z_g [mm]",
               ["C0"], [None]),
              (sim.body_acc[:, None], "body acceleration [m/s²]", ["C1"], [None]),
              (sim.tire_load, "tire dynamic load [N]",
               [f"C{2 + j}" for j in range(len(sim.tires))],
               list(sim.tires) if len(sim.tires) > 1 else [None])]
    for panel, (ax, (y, ylabel, colors, labels)) in enumerate(zip(axes, series)):
        for j in range(y.shape[1]):
            ax.plot(sim.t, y[:, j], lw=0.8, color=colors[j], label=labels[j])
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.set_title(f"({'abc'[panel]})", loc="left", fontsize=9)
        if labels[0] is not None:
            ax.legend(fontsize=7)
    axes[2].set_xlabel("time [s]")
    for seg in sim.segments:
        for ax in axes:
            ax.axvline(seg["t_start"], color="0.6", lw=0.6, ls=":")
        # above the panel, over the middle of the segment: never on the signal
        axes[0].annotate(f"{seg['frequency']:.3g} Hz",
                         (seg["t_start"] + 0.5 * seg.get("duration", 0.0), 1.0),
                         xycoords=("data", "axes fraction"), xytext=(0, 3),
                         textcoords="offset points", fontsize=8, ha="center", va="bottom")
    if zoom:
        t0 = fast["t_start"]
        window = (t0 - 4.0 / fast["frequency"], t0 + 4.0 / fast["frequency"])
        inside = (sim.t >= window[0]) & (sim.t <= window[1])
        for z, ax, (y, _, colors, _) in zip(zooms, axes, series):
            for j in range(y.shape[1]):
                z.plot(sim.t[inside], y[inside, j], lw=0.9, color=colors[j])
            z.axvline(t0, color="0.6", lw=0.6, ls=":")
            z.grid(alpha=0.3)
            z.set_ylim(ax.get_ylim())
            ax.axvspan(*window, color="0.85", zorder=0)
        zooms[0].set_title(f"zoom: {window[0]:.3g} to {window[1]:.3g} s", fontsize=9)
        zooms[2].set_xlabel("time [s]")
    damper = sim.model.suspension_dampers()[0]
    fig.suptitle(f"Fig. 5 - time-domain simulation of the {sim.model.name} model, "
                 f"{damper.keys['c']} = {sim.model.values[damper.keys['c']]:g} N·s/m")
    fig.tight_layout()
    return fig


#: cycles of the fastest segment over the whole run above which Fig. 5 adds a zoom column
ZOOM_CYCLES = 100


def fig7_figure(bench, ax=None):
    """Fig. 7: RMS body acceleration, tire dynamic load and capacitor voltage per damper.

    Parameters
    ----------
    bench : regensus.response.bench.BenchResult
    ax : sequence of three matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 1, 3, figsize=(14, 4.2))
    axes = axes[0]
    labels = (("body_acc_rms", "RMS body acceleration [m/s²]"),
              ("tire_load_rms", "RMS tire dynamic load [N]"),
              ("cap_voltage_rms", "RMS supercapacitor voltage [V]"))
    for ax, (key, lab), letter in zip(axes, labels, "abc"):
        f, d, y = bench.array(key)
        for j, c in enumerate(d):
            ax.plot(*broken_at_switch(f, y[:, j], bench.protocol.amplitude(f)), "o-", ms=3,
                    label=f"c_s = {c:g} N·s/m")
        mark_amplitude_switch(ax, bench.protocol.amplitude(f), f)
        ax.set_xlabel("excitation frequency [Hz]")
        ax.set_ylabel(lab)
        ax.set_title(f"({letter})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Fig. 7 - simulated bench test with the supercapacitor load "
                 f"({bench.protocol.duration:g} s per point)")
    fig.tight_layout()
    return fig


def fig8_figure(rows, reference_label="linear model", measured_label="bench (supercap)",
                voltage_reference="RMS coil EMF of the linear model [V]", ax=None):
    """Fig. 8: one quantity per panel, the reference against the bench/measured values.

    ``rows`` are dicts with ``frequency``, ``c_s``, optionally ``amplitude``, and, per quantity
    ``q``, ``q`` (bench or measured) and ``q_ref`` (reference). The capacitor-voltage panel
    names its reference on the axis (``voltage_reference``): against the linear model it is
    the coil's EMF, the most the capacitor could reach, not a capacitor voltage. ``ax`` is a
    sequence of one Axes per quantity drawn.

    Parameters
    ----------
    rows : list of dict
        As above.
    reference_label, measured_label : str
        The legends of the lines and the points.
    voltage_reference : str
        What the voltage panel's reference is.
    ax : sequence of matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    quantities = [q for q in ("body_acc_rms", "tire_load_rms", "cap_voltage_rms")
                  if any(np.isfinite(r.get(q, np.nan)) and np.isfinite(r.get(q + "_ref", np.nan))
                         for r in rows)]
    labels = {"body_acc_rms": "RMS body acceleration [m/s²]",
              "tire_load_rms": "RMS tire dynamic load [N]",
              "cap_voltage_rms": "RMS capacitor voltage [V]"}
    fig, axes = _axes(ax, 1, len(quantities), figsize=(4.6 * len(quantities), 4.8))
    dampers = sorted({r["c_s"] for r in rows})
    for ax, q, letter in zip(axes.ravel(), quantities, "abc"):
        # the voltage panel's reference is another quantity (the EMF bounds the capacitor's
        # voltage): dashed, so that the gap reads as physics, not as a model's error
        style = "--" if q == "cap_voltage_rms" and voltage_reference else "-"
        for j, c in enumerate(dampers):
            sel = sorted((r for r in rows if r["c_s"] == c), key=lambda r: r["frequency"])
            f = [r["frequency"] for r in sel]
            amp = [r.get("amplitude", 0.0) for r in sel]
            ax.plot(*broken_at_switch(f, [r[q + "_ref"] for r in sel], amp), style,
                    color=f"C{j}")
            ax.plot(f, [r[q] for r in sel], "o", ms=3, color=f"C{j}")
        if all("amplitude" in r for r in rows):
            order = sorted(rows, key=lambda r: r["frequency"])
            mark_amplitude_switch(ax, [r["amplitude"] for r in order],
                                  [r["frequency"] for r in order])
        ax.set_xlabel("excitation frequency [Hz]")
        ax.set_ylabel(labels[q])
        ax.set_title(f"({letter})")
        ax.grid(alpha=0.3)
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=f"C{j}", lw=6, label=f"c_s = {c:g} N·s/m")
               for j, c in enumerate(dampers)]
    handles += [Line2D([], [], color="0.3", ls="-", label=f"{reference_label} (lines)"),
                Line2D([], [], color="0.3", ls="", marker="o", ms=4,
                       label=f"{measured_label} (points)")]
    if "cap_voltage_rms" in quantities and voltage_reference:
        handles.append(Line2D([], [], color="0.3", ls="--", label=voltage_reference))
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=8,
               frameon=False)
    fig.suptitle(f"Fig. 8 - {reference_label} against {measured_label}")
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig


def power_vs_speed_figure(speed_kmh, power, classes, eta=None, shorted=True, ax=None):
    """Motor power against speed for several ISO 8608 classes, log scale.

    With ``shorted`` (``R_L = 0``, the paper's coil closed on itself) the title says that the
    motor's electrical power heats its own coil: nothing is harvested.

    Parameters
    ----------
    speed_kmh : array_like
        Speeds [km/h].
    power : array_like
        Mean motor power [W], shape (classes, speeds).
    classes : sequence of str
        ISO 8608 classes.
    eta : array_like, optional
        Unused: ``eta`` does not depend on the road (the model is linear).
    shorted : bool
        ``R_L = 0``: say that the power heats the coil.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, figsize=(6.6, 4.4))
    ax = axes[0, 0]
    for j, c in enumerate(classes):
        ax.plot(speed_kmh, power[j], label=f"class {c}")
    ax.set_yscale("log")
    ax.set_xlabel("vehicle speed [km/h]")
    ax.set_ylabel(r"mean motor power $P_{out}$ [W]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Random road (ISO 8608): motor power against speed"
                 + ("\n(R_L = 0: the coil is shorted, this power heats the motor's own coil)"
                    if shorted else ""), fontsize=10)
    return fig


def mark_amplitude_switch(ax, amplitude, frequency):
    """Shade where the road amplitude changes along ``frequency`` (the bench's 15 mm to 5 mm
    between 7 and 8 Hz) and label the two amplitudes; nothing when it does not change.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    amplitude : array_like
        Road amplitude [m] at each frequency.
    frequency : array_like
        Frequencies [Hz].
    """
    a = np.asarray(amplitude, dtype=float)
    f = np.asarray(frequency, dtype=float)
    if a.size < 2:
        return
    order = np.argsort(f)
    a, f = a[order], f[order]
    for i in np.flatnonzero(np.diff(a) != 0):
        ax.axvspan(f[i], f[i + 1], color="0.85", zorder=0)
        # upright in the band, where the curves are broken (:func:`broken_at_switch`)
        ax.annotate(f"{1000 * a[i]:g} → {1000 * a[i + 1]:g} mm", (0.5 * (f[i] + f[i + 1]), 0.5),
                    xycoords=("data", "axes fraction"), ha="center", va="center",
                    rotation=90, fontsize=7, color="0.3")


def broken_at_switch(frequency, y, amplitude):
    """``(frequency, y)`` in frequency order with a gap where the road amplitude changes, so
    that a line does not join points of two amplitudes as if it were one response.

    Parameters
    ----------
    frequency, y, amplitude : array_like
        Frequencies [Hz], the values, and the road amplitude [m] at each frequency.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
    """
    f, y = np.asarray(frequency, float), np.asarray(y, float)
    a = np.broadcast_to(np.asarray(amplitude, float), f.shape)
    order = np.argsort(f, kind="stable")
    f, y, a = f[order], y[order], a[order]
    cut = np.flatnonzero(np.diff(a) != 0) + 1
    return np.insert(f, cut, np.nan), np.insert(y, cut, np.nan)


def random_road_cs_figure(c_s, eta, power, classes, speed_kmh, ax=None):
    """``eta`` (the same for every class: the model is linear) and power against ``c_s``.

    ``ax`` is a sequence of two Axes.

    Parameters
    ----------
    c_s : array_like
        Dampers [N·s/m].
    eta : array_like
        ``eta`` [1] at each damper.
    power : array_like
        Mean motor power [W], shape (classes, dampers).
    classes : sequence of str
        ISO 8608 classes.
    speed_kmh : float
        The speed [km/h], for the title.
    ax : sequence of two matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 1, 2, figsize=(11.8, 4.2))
    axes = axes[0]
    axes[0].plot(c_s, 100 * eta, color="k")
    axes[0].set_ylabel(r"$\eta$ [%] (every class)")
    for j, c in enumerate(classes):
        axes[1].plot(c_s, power[j], label=f"class {c}")
    axes[1].set_yscale("log")
    axes[1].set_ylabel(r"mean motor power $P_{out}$ [W]")
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    for ax in axes:
        ax.set_xlabel(r"damper coefficient $c_s$ [N·s/m]")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"Random road at {speed_kmh:g} km/h: efficiency and power against the damper")
    fig.tight_layout()
    return fig
