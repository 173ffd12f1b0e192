"""The figures' canvas: new axes or the user's, colour maps, and the atomic PNG writer."""

from __future__ import annotations

import io
import os

import numpy as np

__all__ = ["save", "save_bytes"]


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
        from ...io.errors import RegensusInputError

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
    from ...io.fileio import write_bytes

    return write_bytes(path, save_bytes(fig, dpi))


def save_bytes(fig, dpi: int = 110, fmt: str = "png") -> bytes:
    """``fig`` as the bytes of a PNG (or ``fmt``: ``svg``, ``pdf``) file, laid out as
    :func:`save` lays it out.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    dpi : int
        Resolution [dots per inch].
    fmt : str
        A format matplotlib writes.

    Returns
    -------
    bytes
    """
    buf = io.BytesIO()
    if fig.get_layout_engine() is None:
        fig.set_layout_engine("tight")
    fig.savefig(buf, format=fmt, dpi=dpi)
    return buf.getvalue()
