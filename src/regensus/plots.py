"""Figures. Plotting is kept apart from computing: every function takes result objects or arrays
and returns a matplotlib Figure; matplotlib is imported here only, with the Agg backend.
"""

from __future__ import annotations

import io
import os

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def save(fig, path: str | os.PathLike, dpi: int = 120):
    """Write ``fig`` as PNG to ``path`` atomically and close it."""
    from .fileio import write_bytes

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    _plt().close(fig)
    return write_bytes(path, buf.getvalue())


def tire_damping_figure(frequency, c_t, f_mark=10.0, c_paper=382.0, c_law=None, band=None):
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
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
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


def oat_figure(oat):
    """Fig. 3: ``eta(f)`` at each level of each parameter, one panel per parameter."""
    from .params import FIELD_BY_NAME

    plt = _plt()
    names = list(oat.levels)
    ncol = 3 if len(names) > 4 else len(names)
    nrow = int(np.ceil(len(names) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.3 * nrow), squeeze=False)
    for ax, name in zip(axes.ravel(), names):
        lv = oat.levels[name]
        cmap = plt.get_cmap("viridis")
        for i, (v, row) in enumerate(zip(lv, oat.eta[name])):
            ax.plot(oat.frequency, 100 * row, color=cmap(i / max(1, len(lv) - 1)),
                    label=f"{v:.4g} {FIELD_BY_NAME[name].unit}")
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


def elasticity_heatmap(local, output="eta"):
    """Heat map of the exact elasticities ``S_p(f)`` (parameter x frequency)."""
    plt = _plt()
    S = local.elasticity[output]
    names = list(S)
    data = np.array([S[p] for p in names])
    lim = float(np.nanmax(np.abs(data))) or 1.0
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(names) + 1.6))
    f = local.frequency
    mesh = ax.pcolormesh(f, np.arange(len(names) + 1) - 0.5, data[:, :-1] if f.size > 1 else data,
                         cmap="RdBu_r", vmin=-lim, vmax=lim, shading="flat")
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("excitation frequency [Hz]")
    fig.colorbar(mesh, ax=ax, label=f"elasticity (p / {output}) d{output}/dp [1]")
    ax.set_title(f"Local sensitivity of {output} (exact, complex step)")
    return fig


def sobol_figure(sobol, output="eta", max_panels=12):
    """Bar charts of first-order and total Sobol indices, one panel per frequency."""
    plt = _plt()
    rows = len(sobol.labels)
    pick = np.unique(np.linspace(0, rows - 1, min(rows, max_panels)).round().astype(int))
    ncol = min(4, pick.size)
    nrow = int(np.ceil(pick.size / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.4 * ncol, 2.8 * nrow), squeeze=False)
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
        ax.grid(axis="y", alpha=0.3)
    axes.ravel()[0].legend(fontsize=8)
    for ax in axes.ravel()[pick.size:]:
        ax.set_visible(False)
    fig.suptitle(f"Sobol indices of {output} (N = {sobol.samples}, seed {sobol.seed}, "
                 f"{int(100 * sobol.conf_level)} % intervals)")
    fig.tight_layout()
    return fig
