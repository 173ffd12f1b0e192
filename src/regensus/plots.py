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
