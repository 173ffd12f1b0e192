"""Labelled results: every result object as an ``xarray.Dataset`` and a tidy ``pandas`` frame.

Result classes mix in :class:`Labelled` and build their dataset with :func:`dataset`; every
variable and coordinate carries ``units`` and ``long_name`` in its ``attrs`` (the spirit of the
CF conventions). pandas and xarray are imported here, inside the functions, so that
``import regensus`` stays fast.
"""

from __future__ import annotations

import functools
import html

import numpy as np


def _xr():
    import xarray

    return xarray


def var(dims, values, units: str = "", long_name: str = ""):
    """One variable or coordinate: ``(dims, values, attrs)`` as xarray takes it.

    Parameters
    ----------
    dims : tuple of str
        Dimension names of ``values``.
    values : array_like
        The data.
    units : str
        Unit of the data, e.g. ``"W"`` or ``"1"`` for a ratio.
    long_name : str
        What the data is, in words.

    Returns
    -------
    tuple
        ``(dims, values, attrs)``.
    """
    attrs = {"units": units}
    if long_name:
        attrs["long_name"] = long_name
    return (tuple(dims), np.asarray(values), attrs)


def output(dims, values, name: str, long_name: str = ""):
    """:func:`var` of an output of the glossary (:mod:`regensus.io.glossary`): its unit, and
    its long name unless one is given (e.g. the history of a quantity the glossary gives as a
    mean, such as each element's instantaneous ``power``).

    Parameters
    ----------
    dims : tuple of str
        Dimension names of ``values``.
    values : array_like
        The data.
    name : str
        Its name in the glossary.
    long_name : str, optional
        What the data is, in words, where the glossary's words do not fit.

    Returns
    -------
    tuple
        ``(dims, values, attrs)``.
    """
    from .glossary import OUTPUTS

    unit, words = OUTPUTS[name]
    return var(dims, values, unit, long_name or words)


def dataset(variables: dict, coords: dict | None = None, attrs: dict | None = None):
    """An ``xarray.Dataset`` of :func:`var` entries, with plain-typed ``attrs``.

    Parameters
    ----------
    variables, coords : dict
        Name -> :func:`var` tuple.
    attrs : dict, optional
        Dataset attributes; values that are not numbers or strings are written as JSON text
        so that the dataset can be saved to NetCDF and Zarr.

    Returns
    -------
    xarray.Dataset
    """
    import json

    from .fileio import strict

    clean = {}
    for k, v in (attrs or {}).items():
        if v is None:
            continue
        if isinstance(v, bool):
            clean[k] = int(v)
        elif isinstance(v, (str, int, float, np.integer, np.floating)):
            clean[k] = v
        else:
            clean[k] = json.dumps(strict(v), default=str)
    xr = _xr()
    coords = {k: xr.Variable(*v) for k, v in (coords or {}).items()}
    indexes = {}
    for name, v in coords.items():
        if v.dims == (name,):
            indexes[name] = (_label_index(name, tuple(v.values.tolist()), v.dtype.str)
                             if v.dtype.kind == "U" else
                             xr.indexes.PandasIndex.from_variables({name: v}, options={}))
    data = {k: xr.Variable(*v) for k, v in variables.items()}
    if not (_DIRECT and hasattr(xr.Dataset, "_construct_direct")):
        return xr.Dataset(data, coords=xr.Coordinates(coords, indexes=indexes), attrs=clean)
    # The public constructor merges and aligns what is built aligned here, copying every
    # variable several times (two thirds of the cost of a result's dataset). xarray's own
    # operations build their results with ``_construct_direct``; so does this, with the
    # index coordinates its indexes make and the constructor's order of variables (data,
    # then coordinates). ``tests/test_labelled.py`` checks that the two are identical.
    for name, index in indexes.items():
        coords[name] = index.create_variables({name: coords[name]})[name]
    return xr.Dataset._construct_direct({**data, **coords}, set(coords), attrs=clean,
                                        indexes=indexes)


# False builds every dataset through ``xarray.Dataset(...)``, as the tests do to compare.
_DIRECT = True


@functools.lru_cache(maxsize=256)
def _label_index(name: str, labels: tuple, dtype: str):
    """The index of a text axis (element, DOF, tire, ...): the same few labels on every result
    of a model, so it is built once (building pandas indexes of text is most of the cost of a
    small dataset)."""
    xr = _xr()
    return xr.indexes.PandasIndex.from_variables(
        {name: xr.Variable((name,), np.array(labels, dtype=dtype))}, options={})


def broadcast_axes(shape: tuple, inputs: dict):
    """Name the axes of a broadcast result after the inputs that vary along them.

    An input that varies along one axis only, not yet named, names that axis and becomes its
    index coordinate (``frequency``, ``c_s``, ``speed``, ...); an input that varies along an
    axis already named, or along several, becomes a coordinate on those axes. Axes that no
    input names are ``dim_0``, ``dim_1``, ...

    Parameters
    ----------
    shape : tuple of int
        Shape of the result's arrays.
    inputs : dict
        Name -> ``(values, units, long_name)`` of the inputs, in order of preference.

    Returns
    -------
    dims : tuple of str
        One name per axis.
    coords : dict
        Name -> :func:`var` tuple.
    """
    ndim = len(shape)
    dims: list = [None] * ndim
    shaped = {}
    for name, (values, units, long_name) in inputs.items():
        a = np.asarray(values)
        if a.ndim > ndim:
            continue
        a = a.reshape((1,) * (ndim - a.ndim) + a.shape)
        varying = tuple(i for i, s in enumerate(a.shape) if s > 1)
        shaped[name] = (a, varying, units, long_name)
        if len(varying) == 1 and dims[varying[0]] is None:
            dims[varying[0]] = name
    dims = [d if d is not None else f"dim_{i}" for i, d in enumerate(dims)]
    coords = {}
    for name, (a, varying, units, long_name) in shaped.items():
        squeezed = a.reshape(tuple(a.shape[i] for i in varying))
        coords[name] = var(tuple(dims[i] for i in varying), squeezed, units, long_name)
    return tuple(dims), coords


def stack(per_label: dict, shape: tuple):
    """Arrays keyed by label (element, DOF, tire) as one array with the labels last.

    Parameters
    ----------
    per_label : dict
        Label -> array broadcastable to ``shape``.
    shape : tuple of int

    Returns
    -------
    labels : list of str
    values : numpy.ndarray
        Shape ``shape + (len(labels),)``.
    """
    labels = list(per_label)
    if not labels:
        return labels, np.zeros(tuple(shape) + (0,))
    return labels, np.stack([spread(per_label[k], shape) for k in labels], axis=-1)


def spread(values, shape: tuple):
    """``values`` broadcast to ``shape``: a read-only view, as ``numpy.broadcast_to`` gives,
    without its cost where the array has that shape already.

    Parameters
    ----------
    values : array_like
    shape : tuple of int

    Returns
    -------
    numpy.ndarray
    """
    a = np.asarray(values)
    if a.shape != tuple(shape):
        return np.broadcast_to(a, shape)
    view = a.view()
    view.flags.writeable = False  # a dataset of it must not write into the result's arrays
    return view


def _label(value) -> str:
    if isinstance(value, (float, np.floating)):
        return f"{float(value):g}"
    return str(value)


def tidy_frame(ds, rows: tuple | None = None):
    """A tidy ``pandas.DataFrame`` of ``ds``: one row per point of the ``rows`` dimensions.

    Variables on exactly those dimensions are columns; a variable with further dimensions
    (the DOFs of a vehicle, say) gives one column per label, ``name[label]``. Variables on
    none of the row dimensions are left out (they are in the dataset). The units of every
    column are in ``frame.attrs["units"]``; the dataset's attributes in ``frame.attrs``.

    Parameters
    ----------
    ds : xarray.Dataset
    rows : tuple of str, optional
        The row dimensions; by default those of the variable with the most elements.

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    names = list(ds.data_vars)
    if rows is None:
        biggest = max(names, key=lambda n: (ds[n].size, len(ds[n].dims)), default=None)
        rows = tuple(ds[biggest].dims) if biggest is not None else ()
    rows = tuple(rows)
    shape = tuple(ds.sizes[d] for d in rows)
    n = int(np.prod(shape)) if rows else 1
    index = np.unravel_index(np.arange(n), shape) if rows else ()
    cols: dict = {}
    units: dict = {}
    sizes = ds.sizes
    variables = ds.variables  # the raw variables: no coordinates attached, no alignment
    for d, idx in zip(rows, index):
        if d in ds.coords:
            cols[d] = np.asarray(variables[d].values)[idx]
            units[d] = variables[d].attrs.get("units", "")
        else:
            cols[d] = idx
            units[d] = ""
    # non-index coordinates on the row dimensions (e.g. the amplitude along frequency), and
    # scalar ones as constant columns
    for c in ds.coords:
        var = variables[c]
        if c in rows or not set(var.dims) <= set(rows):
            continue
        cols[c] = np.ravel(_ordered(var, rows, sizes)) if var.dims else \
            np.repeat(np.asarray(var.values), n)
        units[c] = var.attrs.get("units", "")
    for name in names:
        v = variables[name]
        if not set(rows) <= set(v.dims):
            continue
        extra = [d for d in v.dims if d not in rows]
        data = _ordered(v, rows + tuple(extra), sizes).reshape(n, -1)
        if not extra:
            cols[name] = data[:, 0]
            units[name] = v.attrs.get("units", "")
            continue
        labels = [np.asarray(variables[d].values) if d in ds.coords else np.arange(sizes[d])
                  for d in extra]
        for j, combo in enumerate(np.ndindex(*[len(lab) for lab in labels])):
            key = name + "".join(f"[{_label(lab[i])}]" for lab, i in zip(labels, combo))
            cols[key] = data[:, j]
            units[key] = v.attrs.get("units", "")
    frame = pd.DataFrame(cols)
    frame.attrs.update({k: v for k, v in ds.attrs.items()})
    frame.attrs["units"] = units
    return frame


def _ordered(var, dims, sizes):
    """The values of an ``xarray.Variable`` with its axes in the order of ``dims`` (a superset
    of its own), broadcast over those it lacks."""
    data = np.transpose(np.asarray(var.values), [var.dims.index(d) for d in dims
                                                 if d in var.dims])
    shape = [sizes[d] if d in var.dims else 1 for d in dims]
    return np.broadcast_to(data.reshape(shape), tuple(sizes[d] for d in dims))


class Labelled:
    """Mixin of the result objects: ``to_xarray``, ``to_dataframe``, a short ``repr``.

    A class defines ``to_xarray()`` and ``headline()`` (name -> ``(value, unit)`` of the few
    numbers that say what the result is); it may set ``ROWS`` to the row dimensions of its
    tidy frame.
    """

    #: the row dimensions of the tidy frame, or the name of the variable whose dimensions they
    #: are; None for those of the largest variable
    ROWS: tuple | str | None = None

    def to_xarray(self):  # pragma: no cover - every result defines its own
        raise NotImplementedError

    def to_dataframe(self):
        """The result as a tidy ``pandas.DataFrame`` (see :func:`tidy_frame`).

        Returns
        -------
        pandas.DataFrame
            One row per point, one column per quantity; units in ``attrs["units"]``.
        """
        ds = self.to_xarray()
        rows = tuple(ds[self.ROWS].dims) if isinstance(self.ROWS, str) else self.ROWS
        return tidy_frame(ds, rows)

    def headline(self) -> dict:
        """The headline numbers: name -> ``(value, unit)``."""
        return {}

    def _summary(self) -> list[str]:
        out = []
        for k, (v, unit) in self.headline().items():
            if isinstance(v, (float, np.floating)):
                text = f"{float(v):.6g}"
            elif isinstance(v, np.ndarray) and v.size > 1:
                finite = v[np.isfinite(v)] if v.dtype.kind in "fc" else v
                text = (f"{finite.min():.4g} .. {finite.max():.4g} over {v.shape}"
                        if finite.size else f"undefined over {v.shape}")
            elif isinstance(v, np.ndarray):
                text = f"{v.item():.6g}" if v.size == 1 and v.dtype.kind in "iuf" else \
                    f"{v.size} values" if v.size != 1 else str(v.item())
            else:
                text = str(v)
            out.append((k, text + (f" [{unit}]" if unit else "")))
        return out

    def __repr__(self) -> str:
        items = self._summary()
        body = ", ".join(f"{k}={t}" for k, t in items)
        return f"<{type(self).__name__} {body}>"

    def _repr_html_(self) -> str:
        rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(t)}</td></tr>"
                       for k, t in self._summary())
        return (f"<div><strong>{html.escape(type(self).__name__)}</strong>"
                f"<table>{rows}</table></div>")
