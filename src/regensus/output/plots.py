"""Figures. Plotting is kept apart from computing: every function takes result objects or arrays
and returns a matplotlib :class:`~matplotlib.figure.Figure`.

Etiquette: figures are built as ``matplotlib.figure.Figure`` objects, never through pyplot's
global state, and the backend is never switched: the user's session is untouched. Every
function takes an optional ``ax``: one ``Axes`` for a one-panel figure, or a sequence of as
many ``Axes`` as the figure has panels; the figure returned is then the one those axes belong
to. matplotlib is imported here only.
"""

from __future__ import annotations

import io
import os

import numpy as np

__all__ = [
    "save",
    "harmonic_figure",
    "profile_figure",
    "classification_figure",
    "trip_figure",
    "main_effects_figure",
    "tire_damping_figure",
    "oat_figure",
    "elasticity_heatmap",
    "sobol_figure",
    "fig4_panel",
    "fig4_figure",
    "schedule_figure",
    "pareto_figure",
    "fig5_figure",
    "fig7_figure",
    "fig8_figure",
    "power_vs_speed_figure",
    "random_road_cs_figure",
    "mark_amplitude_switch",
]



def _axes(ax=None, nrows: int = 1, ncols: int = 1, figsize=(6.4, 4.4), **subplot_kw):
    """The figure and a ``(nrows, ncols)`` array of axes: new ones, or those of ``ax``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or sequence of Axes, optional
        Axes to draw into; at least ``nrows * ncols`` of them.
    nrows, ncols : int
        Panels of the figure.
    figsize : tuple of float
        Size of a new figure [inch].

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : numpy.ndarray of Axes, shape ``(nrows, ncols)``
    """
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize)
        return fig, fig.subplots(nrows, ncols, squeeze=False, **subplot_kw)
    given = np.ravel(np.array(ax, dtype=object))
    need = nrows * ncols
    if given.size < need:
        from ..io.errors import RegensusInputError

        raise RegensusInputError(f"ax: this figure has {need} panels; give {need} Axes, "
                                 f"not {given.size}")
    return given[0].figure, given[:need].reshape(nrows, ncols)


def _cmap(name: str):
    import matplotlib

    return matplotlib.colormaps[name]


def save(fig, path: str | os.PathLike, dpi: int = 110):
    """Write ``fig`` as PNG to ``path`` atomically.

    Figures lay themselves out (``tight_layout``); no ``bbox_inches="tight"``, which would draw
    every figure twice.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or path-like
        The PNG file.
    dpi : int
        Resolution [dots per inch].

    Returns
    -------
    pathlib.Path
    """
    from ..io.fileio import write_bytes

    buf = io.BytesIO()
    if fig.get_layout_engine() is None:
        fig.set_layout_engine("tight")
    fig.savefig(buf, format="png", dpi=dpi)
    return write_bytes(path, buf.getvalue())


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
    from ..model.fields import field_of

    names = list(oat.levels)
    if ax is not None:
        fig, axes = _axes(ax, 1, len(names))
    else:
        ncol = 3 if len(names) > 4 else len(names)
        nrow = int(np.ceil(len(names) / ncol))
        fig, axes = _axes(None, nrow, ncol, figsize=(4.2 * ncol, 3.3 * nrow))
    cmap = _cmap("viridis")
    for ax, name in zip(axes.ravel(), names):
        lv = oat.levels[name]
        for i, (v, row) in enumerate(zip(lv, oat.eta[name])):
            ax.plot(oat.frequency, 100 * row, color=cmap(i / max(1, len(lv) - 1)),
                    label=f"{v:.4g} {field_of(name).unit}")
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
    for ax, j in zip(axes.ravel(), pick):
        ax.bar(x - 0.2, sobol.S1[output][j], 0.4, yerr=sobol.S1_conf[output][j], label="S1",
               capsize=2)
        ax.bar(x + 0.2, sobol.ST[output][j], 0.4, yerr=sobol.ST_conf[output][j], label="ST",
               capsize=2)
        lab = sobol.labels[j]
        ax.set_title(f"{lab:.3g} Hz" if isinstance(lab, float) else f"{lab} Hz", fontsize=9)
        ax.set_xticks(x, sobol.names, fontsize=8)
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel("Sobol index [1]", fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    axes.ravel()[0].legend(fontsize=8)
    for ax in axes.ravel()[pick.size:]:
        ax.set_visible(False)
    fig.suptitle(f"Sobol indices of {output} (N = {sobol.samples}, seed {sobol.seed}, "
                 f"{int(100 * sobol.conf_level)} % intervals)")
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
        from ..model.fields import unit_of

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
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="center right")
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
    fig, axes = _axes(ax, 1, len(panels), figsize=(6.2 * len(panels), 4.4))
    for ax, kw in zip(axes.ravel(), panels):
        fig4_panel(ax, **kw)
    fig.suptitle("Fig. 4 - damper coefficient against efficiency, comfort and road holding")
    fig.tight_layout()
    return fig


def schedule_figure(schedule, ax=None):
    """The optimal damper ``c_s*(f)`` and eta, comfort and road holding along it.

    Parameters
    ----------
    schedule : regensus.design.optimize.Schedule
    ax : sequence of four matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 2, 2, figsize=(10, 6.4), sharex=True)
    f = schedule.frequency
    ax = axes[0, 0]
    ax.plot(f, schedule.x_opt, "k-", lw=2)
    bad = ~schedule.feasible
    if np.any(bad):
        ax.plot(f[bad], schedule.x_opt[bad], "rx", label="infeasible (least violation)")
        ax.legend(fontsize=8)
    lo, hi = schedule.bounds
    ax.axhline(lo, color="C3", ls="--", lw=1, label=f"lower bound {lo:g} N·s/m")
    ax.legend(fontsize=8)
    from ..model.fields import field_of

    ax.set_ylabel(r"optimal $c_s^*$ [N·s/m]" if schedule.variable == "c_s"
                  else f"optimal {schedule.variable} [{field_of(schedule.variable).unit}]")
    axes[0, 1].plot(f, 100 * schedule.eta, color="C0")
    axes[0, 1].set_ylabel(r"$\eta$ [%]")
    axes[1, 0].plot(f, schedule.body_acc_rms, color="C1")
    axes[1, 0].set_ylabel("RMS body acceleration [m/s²]")
    axes[1, 1].plot(f, schedule.tire_load_rms, color="C2")
    axes[1, 1].set_ylabel("RMS tire dynamic load [N]")
    for a in axes.ravel():
        a.grid(alpha=0.3)
        mark_amplitude_switch(a, schedule.amplitude, f)
    for a in axes[1]:
        a.set_xlabel("excitation frequency [Hz]")
    r1, r2, r3 = schedule.weights
    fig.suptitle(f"Damping by frequency: weights r1={r1:g}, r2={r2:g}, r3={r3:g}, "
                 f"form '{schedule.form}', bench-protocol amplitudes")
    fig.tight_layout()
    return fig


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
    fig.colorbar(sc, ax=ax, label="RMS tire dynamic load [N]")
    if front.variables == ("c_s",) and front.eta.size:
        for cs in (200, 400, 1000, 2000):
            i = int(np.argmin(np.abs(front.x[:, 0] - cs)))
            if abs(front.x[i, 0] - cs) < 0.02 * cs:
                ax.annotate(f"c_s={cs}", (front.body_acc_rms[i], 100 * front.eta[i]),
                            fontsize=8, xytext=(5, 5), textcoords="offset points")
    ax.set_xlabel("RMS body acceleration [m/s²]")
    ax.set_ylabel(r"energy efficiency $\eta$ [%]")
    ax.grid(alpha=0.3)
    ax.set_title(title or f"Pareto front over {', '.join(front.variables)} ({front.method})")
    return fig


def fig5_figure(sim, ax=None):
    """Fig. 5: (a) road, (b) body acceleration, (c) tire dynamic load against time.

    Parameters
    ----------
    sim : regensus.response.timedomain.Simulation
    ax : sequence of three matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 3, 1, figsize=(9, 7.2), sharex=True)
    axes = axes[:, 0]
    axes[0].plot(sim.t, 1000 * sim.z_g, lw=0.8)
    axes[0].set_ylabel("road z_g [mm]")
    axes[1].plot(sim.t, sim.body_acc, lw=0.8, color="C1")
    axes[1].set_ylabel("body acceleration [m/s²]")
    for j, tire in enumerate(sim.tires):
        axes[2].plot(sim.t, sim.tire_load[:, j], lw=0.8, color=f"C{2 + j}",
                     label=tire if len(sim.tires) > 1 else None)
    if len(sim.tires) > 1:
        axes[2].legend(fontsize=7)
    axes[2].set_ylabel("tire dynamic load [N]")
    axes[2].set_xlabel("time [s]")
    for seg in sim.segments:
        for ax in axes:
            ax.axvline(seg["t_start"], color="0.6", lw=0.6, ls=":")
        axes[0].annotate(f"{seg['frequency']:.3g} Hz", (seg["t_start"], 0),
                         xycoords=("data", "axes fraction"), xytext=(3, 3),
                         textcoords="offset points", fontsize=8)
    for ax, lab in zip(axes, "abc"):
        ax.grid(alpha=0.3)
        ax.set_title(f"({lab})", loc="left", fontsize=9)
    damper = sim.model.suspension_dampers()[0]
    fig.suptitle(f"Fig. 5 - time-domain simulation of the {sim.model.name} model, "
                 f"{damper.keys['c']} = {sim.model.values[damper.keys['c']]:g} N·s/m")
    fig.tight_layout()
    return fig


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
            ax.plot(f, y[:, j], "o-", ms=3, label=f"c_s = {c:g} N·s/m")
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
              "cap_voltage_rms": "RMS capacitor voltage [V]"
                                 + (f"\nline: {voltage_reference}" if voltage_reference else "")}
    fig, axes = _axes(ax, 1, len(quantities), figsize=(4.6 * len(quantities), 4.2))
    dampers = sorted({r["c_s"] for r in rows})
    for ax, q, letter in zip(axes.ravel(), quantities, "abc"):
        for j, c in enumerate(dampers):
            sel = sorted((r for r in rows if r["c_s"] == c), key=lambda r: r["frequency"])
            f = [r["frequency"] for r in sel]
            ax.plot(f, [r[q + "_ref"] for r in sel], "-", color=f"C{j}",
                    label=f"{reference_label}, {c:g}")
            ax.plot(f, [r[q] for r in sel], "o", ms=3, color=f"C{j}",
                    label=f"{measured_label}, {c:g}")
        if all("amplitude" in r for r in rows):
            order = sorted(rows, key=lambda r: r["frequency"])
            mark_amplitude_switch(ax, [r["amplitude"] for r in order],
                                  [r["frequency"] for r in order])
        ax.set_xlabel("excitation frequency [Hz]")
        ax.set_ylabel(labels[q])
        ax.set_title(f"({letter})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Fig. 8 - {reference_label} against {measured_label}")
    fig.tight_layout()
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
        ax.annotate(f"{1000 * a[i]:g} → {1000 * a[i + 1]:g} mm", (0.5 * (f[i] + f[i + 1]), 1.0),
                    xycoords=("data", "axes fraction"), xytext=(0, -10),
                    textcoords="offset points", ha="center", fontsize=7, color="0.3")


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
    fig, axes = _axes(ax, 1, 2, figsize=(11, 4.2))
    axes = axes[0]
    axes[0].plot(c_s, 100 * eta, color="k")
    axes[0].set_ylabel(r"$\eta$ [%] (every class)")
    for j, c in enumerate(classes):
        axes[1].plot(c_s, power[j], label=f"class {c}")
    axes[1].set_yscale("log")
    axes[1].set_ylabel(r"mean motor power $P_{out}$ [W]")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.set_xlabel(r"damper coefficient $c_s$ [N·s/m]")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"Random road at {speed_kmh:g} km/h: efficiency and power against the damper")
    fig.tight_layout()
    return fig


def harmonic_figure(response, ax=None, max_lines: int = 12):
    """``eta`` and the motor's mean power against frequency, one line per other grid point.

    Parameters
    ----------
    response : regensus.response.harmonic.HarmonicResponse
        A response over frequencies (and possibly a parameter grid).
    ax : sequence of two matplotlib.axes.Axes, optional
    max_lines : int
        At most this many lines per panel, evenly picked from the other grid points.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ds = response.to_xarray()
    power = "p_out"
    fig, axes = _axes(ax, 1, 2, figsize=(11, 4.2))
    axes = axes[0]
    eta = ds["eta"]
    if "frequency" not in eta.dims:
        from ..io.errors import RegensusInputError

        raise RegensusInputError("plot: the response has no frequency axis; give several "
                                 "frequencies")
    others = [d for d in eta.dims if d != "frequency"]
    stacked_eta = eta.transpose(*others, "frequency").values.reshape(-1, ds.sizes["frequency"])
    stacked_p = ds[power].transpose(*others, "frequency").values.reshape(
        -1, ds.sizes["frequency"])
    labels = [""] * stacked_eta.shape[0]
    if others:
        grids = np.meshgrid(*[np.asarray(ds[d].values) for d in others], indexing="ij")
        units = [ds[d].attrs.get("units", "") for d in others]
        labels = [", ".join(f"{d} = {g.ravel()[i]:g} {u}".rstrip()
                            for d, g, u in zip(others, grids, units))
                  for i in range(stacked_eta.shape[0])]
    pick = np.unique(np.linspace(0, stacked_eta.shape[0] - 1,
                                 min(max_lines, stacked_eta.shape[0])).round().astype(int))
    f = np.asarray(ds["frequency"].values)
    for i in pick:
        axes[0].plot(f, 100 * stacked_eta[i], label=labels[i] or None)
        axes[1].plot(f, stacked_p[i], label=labels[i] or None)
    axes[0].set_ylabel(r"energy efficiency $\eta$ [%]")
    axes[1].set_ylabel(f"mean motor power {power} [W]")
    axes[1].set_yscale("log")
    for a in axes:
        a.set_xlabel("excitation frequency [Hz]")
        a.grid(True, which="both", alpha=0.3)
        if others:
            a.legend(fontsize=7)
    fig.suptitle(ds.attrs.get("title", "harmonic response"))
    return fig


def profile_figure(profile, ax=None):
    """A road profile: the height of each track along the distance.

    Parameters
    ----------
    profile : regensus.roads.profiles.RoadProfile
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, figsize=(9, 3.6))
    ax = axes[0, 0]
    for j, name in enumerate(profile.tracks):
        ax.plot(profile.distance, 1000 * profile.z[:, j], lw=0.7, label=name)
    ax.set_xlabel("distance [m]")
    ax.set_ylabel("road height [mm]")
    ax.grid(alpha=0.3)
    if len(profile.tracks) > 1:
        ax.legend(fontsize=8)
    ax.set_title(profile.source + (f"\n{'; '.join(profile.notes[-2:])}" if profile.notes else ""),
                 fontsize=8)
    return fig


def classification_figure(result, ax=None):
    """ISO 8608 classification: the PSD, its band averages, the fitted line and the class
    limits.

    Parameters
    ----------
    result : regensus.roads.classify.Classification
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..roads.iso8608 import N0, class_limits

    fig, axes = _axes(ax, figsize=(7.2, 5.0))
    ax = axes[0, 0]
    keep = result.n > 0
    ax.loglog(result.n[keep], result.psd[keep], color="0.75", lw=0.6, label="PSD (Welch)")
    ax.loglog(result.band_n, result.band_psd, "o", ms=4, color="C0",
              label=f"{result.smoothing} band means")
    n = np.geomspace(*result.band, 50)
    ax.loglog(n, result.line(n), "C3-", lw=2,
              label=f"fit: G_d(n0) = {result.gd0:.3g} m³, w = {result.waviness:.2f}")
    lim = class_limits()
    span = np.geomspace(result.n[keep].min(), result.n[keep].max(), 20)
    for c, (lo, hi) in lim.items():
        if lo > 0:
            ax.loglog(span, lo * (span / N0) ** -2.0, color="0.4", lw=0.6, ls="--")
        mid = (lo * hi) ** 0.5 if np.isfinite(hi) and lo > 0 else (hi / 2 if lo == 0 else 2 * lo)
        ax.annotate(c, (span[-1], mid * (span[-1] / N0) ** -2.0), fontsize=8, color="0.3",
                    xytext=(2, 0), textcoords="offset points")
    ax.axvspan(*result.band, color="C0", alpha=0.06, zorder=0, label="fitted band")
    ax.set_ylim(result.psd[keep].min() / 10, result.psd[keep].max() * 10)
    ax.set_xlabel("spatial frequency n [cycles/m]")
    ax.set_ylabel("displacement PSD G_d(n) [m³]")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title(f"ISO 8608 class {result.road_class}: {result.source}", fontsize=9)
    return fig


def trip_figure(trip, ax=None):
    """A trip: the road under each wheel, the motors' power and the cumulative energy over
    time.

    Parameters
    ----------
    trip : regensus.response.trip.Trip
    ax : sequence of three matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 3, 1, figsize=(9, 7.2), sharex=True)
    axes = axes[:, 0]
    for j, w in enumerate(trip.model.inputs):
        axes[0].plot(trip.t, 1000 * trip.road[:, j], lw=0.7, label=w)
    axes[0].set_ylabel("road under the wheels [mm]")
    axes[0].legend(fontsize=7, ncol=4)
    pm, pl = trip.motor_power(), trip.harvested_power()
    axes[1].plot(trip.t, pm, lw=0.7, label="motors (mechanical)")
    axes[1].plot(trip.t, pl, lw=0.7, label="to the loads R_L")
    axes[1].set_ylabel("power [W]")
    axes[1].legend(fontsize=7)
    dt = float(trip.t[1] - trip.t[0])
    axes[2].plot(trip.t, np.cumsum(pm) * dt, label="motors")
    axes[2].plot(trip.t, np.cumsum(pl) * dt, label="to the loads")
    axes[2].set_ylabel("cumulative energy [J]")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(fontsize=7)
    for a in axes:
        a.grid(alpha=0.3)
    s = trip.summary()
    fig.suptitle(f"{trip.model.name} car, {s['distance']:.0f} m in {s['duration']:.1f} s: "
                 f"{s['energy_load']:.3g} J to the loads, VDV {s['vdv']:.3g} m/s^1.75",
                 fontsize=10)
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
