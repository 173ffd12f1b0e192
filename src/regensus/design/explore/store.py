"""The exploration's Zarr store: one variable per output on the design's axes (a grid's one
dimension per parameter, with its values; a sampled design's ``point`` axis, the parameters as
its coordinates) and ``frequency`` for the harmonic analysis, units and long names in
``attrs``; the spec, its hash, the seed and the version in the store's attributes; and, beside
the store (so that the store itself stays pure Zarr for every reader; its metadata are
consolidated, so that ``xarray.open_zarr`` reads them at once), a manifest of the
completed chunks (``NAME.zarr.manifest.json``) and the errors of failed points
(``NAME.zarr.errors.json``), both written atomically by the process that writes the store.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ...io.errors import RegensusInputError

__all__ = ["create_store", "open_manifest", "write_chunk", "read_store", "read_errors",
           "grid_chunk", "flat_view",
           "manifest_path", "errors_path", "MANIFEST", "ERRORS"]

MANIFEST = "manifest.json"
ERRORS = "errors.json"


def manifest_path(store) -> Path:
    """The manifest of ``store``: ``NAME.zarr.manifest.json`` beside it.

    Parameters
    ----------
    store : str or path-like
        The ``.zarr`` folder.

    Returns
    -------
    pathlib.Path
    """
    store = Path(store)
    return store.with_name(f"{store.name}.{MANIFEST}")


def errors_path(store) -> Path:
    """The errors of ``store``: ``NAME.zarr.errors.json`` beside it.

    Parameters
    ----------
    store : str or path-like
        The ``.zarr`` folder.

    Returns
    -------
    pathlib.Path
    """
    store = Path(store)
    return store.with_name(f"{store.name}.{ERRORS}")


def _quiet():
    """Zarr notes that the store's manifest and errors files are not Zarr arrays: they are
    ours, and that is as it should be."""
    import contextlib
    import warnings

    @contextlib.contextmanager
    def ctx():
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*not recognized as a component of a "
                                    "Zarr hierarchy")
            warnings.filterwarnings("ignore", message=".*[Cc]onsolidated metadata")
            yield

    return ctx()


def grid_chunk(spec, chunk: int) -> int:
    """Points per chunk: for a grid, whole slabs of its first parameter (a multiple of the
    other axes' points, so that each chunk is one Zarr chunk of the grid); else ``chunk``.

    Parameters
    ----------
    spec : Spec
    chunk : int

    Returns
    -------
    int
    """
    axes = spec.axes()
    if axes is None:
        return int(chunk)
    inner = int(np.prod([a.size for a in axes[1:]])) if len(axes) > 1 else 1
    return inner * max(1, int(round(chunk / inner)))


def _layout(spec, n):
    """The store's design dimensions and their sizes: one per parameter for a grid (C order,
    as the points are numbered), else ``point``."""
    axes = spec.axes()
    if axes is None:
        return ("point",), (n,)
    return tuple(spec.names), tuple(a.size for a in axes)


def _template(spec, points, chunk):
    from ...io.glossary import long_name
    from ...io.labelled import dataset, output, var
    from ...io.version import __version__
    from .analyses import ANALYSES

    analysis = ANALYSES[spec.analysis]
    units = analysis.outputs(spec.base_model(), spec.settings)
    n = points.shape[0]
    dims, shape = _layout(spec, n)
    coords = {"point": var(dims, np.arange(n).reshape(shape), "1", "design point")}
    axes = spec.axes()
    for j, name in enumerate(spec.names):
        unit, what = spec.describe(name)
        coords[name] = var((name,), axes[j], unit, what) if axes is not None else \
            var(("point",), points[:, j], unit, what)
    variables = {}
    extra_dims, extra = (), ()
    if analysis.per_frequency:
        f = np.asarray(spec.settings["frequency"], float)
        coords["frequency"] = output(("frequency",), f, "frequency")
        extra_dims, extra = ("frequency",), (f.size,)
    for k in spec.outputs:
        variables[k] = var(dims + extra_dims, np.full(shape + extra, np.nan), units[k],
                           long_name(k))
    ds = dataset(variables, coords, {
        "title": f"regensus exploration: {spec.analysis} of the {spec.model} model",
        "spec": spec.raw, "spec_hash": spec.digest(), "seed": spec.seed,
        "sampling": spec.method, "regensus_version": __version__, "chunk": chunk})
    rows = chunk // (n // shape[0])  # points per chunk over the points per slab
    for k in list(ds.data_vars) + ["point"]:
        ds[k].encoding["chunks"] = (rows,) + ds[k].shape[1:]
    if axes is None:
        for name in spec.names:
            ds[name].encoding["chunks"] = (chunk,)
    return ds


def create_store(path, spec, points, chunk: int):
    """Create the store (or check the one there belongs to ``spec``).

    Parameters
    ----------
    path : str or path-like
        The ``.zarr`` folder.
    spec : Spec
    points : numpy.ndarray
        The design points, shape (points, parameters).
    chunk : int
        Points per chunk (and per Zarr chunk: each task writes whole chunks).

    Returns
    -------
    set of int
        The chunks already complete (empty for a new store).
    """
    path = Path(path)
    if path.exists():
        if not manifest_path(path).exists():  # made, then killed before its manifest
            _adopt(path, spec, points, chunk)
        manifest = open_manifest(path)
        if manifest.get("spec_hash") != spec.digest():
            raise RegensusInputError(f"store {str(path)!r} belongs to another spec (hash "
                                     f"{manifest.get('spec_hash')}, this spec's is "
                                     f"{spec.digest()}); give a new --out or the same spec")
        if manifest["points"] != points.shape[0]:
            raise RegensusInputError(f"store {str(path)!r}: its manifest counts "
                                     f"{manifest['points']} points, the spec "
                                     f"{points.shape[0]}; the manifest is damaged (delete it "
                                     "to recompute every chunk)")
        if manifest["chunk"] != chunk:
            raise RegensusInputError(f"store {str(path)!r} was written in chunks of "
                                     f"{manifest['chunk']} points; rerun with --chunk "
                                     f"{manifest['chunk']}")
        return _check_against_store(path, spec, points, manifest)
    from ...io.fileio import atomic_directory

    with atomic_directory(path) as tmp:
        with _quiet():
            _template(spec, points, chunk).to_zarr(tmp, mode="w", consolidated=True)
    _write_json(errors_path(path), {})
    _write_json(manifest_path(path), {"spec_hash": spec.digest(), "chunk": chunk,
                                      "points": int(points.shape[0]), "done": []})
    return set()


def _check_against_store(path, spec, points, manifest) -> set:
    """The chunks the manifest calls done that the store really holds.

    The store must open, belong to the spec and hold every output and parameter at the spec's
    shape, or it is refused; a chunk the manifest calls done whose outputs are all missing
    (NaN at every point, none of them a recorded failure: its Zarr chunk files are gone) is
    recomputed, with a warning."""
    import warnings

    import xarray as xr

    from .analyses import ANALYSES

    try:
        with _quiet():
            ds = xr.open_zarr(path, consolidated=False)  # the arrays as they are, not as listed
    except Exception as exc:  # noqa: BLE001 - whatever is wrong, it cannot be read
        raise RegensusInputError(f"store {str(path)!r} cannot be opened as Zarr "
                                 f"({type(exc).__name__}); its metadata are damaged: move it "
                                 "away or give a new --out") from None
    if ds.attrs.get("spec_hash") != manifest["spec_hash"]:
        raise RegensusInputError(f"store {str(path)!r} and its manifest disagree on the spec "
                                 f"(hash {ds.attrs.get('spec_hash')} and "
                                 f"{manifest['spec_hash']}); give a new --out")
    nf = len(spec.settings["frequency"]) if ANALYSES[spec.analysis].per_frequency else None
    dims, design = _layout(spec, points.shape[0])
    shape = design + ((nf,) if nf else ())
    for k in list(spec.outputs) + list(spec.names):
        want = shape if k in spec.outputs else \
            design[:1] if dims == ("point",) else (design[dims.index(k)],)
        if k not in ds.variables or ds[k].shape != want:
            raise RegensusInputError(f"store {str(path)!r}: "
                                     + (f"the array {k!r} is missing" if k not in ds.variables
                                        else f"the array {k!r} has shape {ds[k].shape}, the "
                                        f"spec's is {want}")
                                     + "; the store is damaged: move it away or give a new --out")
    errors = read_errors(path)
    chunk = manifest["chunk"]
    failed = np.zeros(points.shape[0], bool)
    failed[[int(i) for i in errors if 0 <= int(i) < points.shape[0]]] = True
    present = np.zeros(points.shape[0], bool)
    with _quiet():
        for k in spec.outputs:  # chunk by chunk (dask): a big store is never all in memory
            found = ds[k].notnull()
            if "frequency" in found.dims:
                found = found.any("frequency")
            present |= found.values.ravel()  # C order over a grid: the points' numbering
    done, lost = set(), []
    for i in manifest["done"]:
        rows = slice(i * chunk, (i + 1) * chunk)
        (done.add(i) if (present[rows] | failed[rows]).any() else lost.append(i))
    if lost:
        warnings.warn(f"store {path.name}: {len(lost)} chunk(s) its manifest calls done "
                      f"(first {lost[0]}) hold no results; they are recomputed", UserWarning,
                      stacklevel=3)
    return done


def read_errors(path) -> dict:
    """The errors of a store's failed points: point number -> message.

    Parameters
    ----------
    path : str or path-like
        The store.

    Returns
    -------
    dict
    """
    file = errors_path(path)
    if not file.exists():
        return {}
    try:
        doc = json.loads(file.read_text())
    except ValueError as exc:
        raise RegensusInputError(f"{file}: not valid JSON ({exc})") from None
    if not isinstance(doc, dict) or not all(str(k).isdigit() for k in doc):
        raise RegensusInputError(f"{file}: not a table of point number -> error")
    return doc


def _adopt(path, spec, points, chunk):
    """A store whose manifest is missing: if it is a regensus store, start its manifest
    afresh (no chunk counted as done: they are recomputed); otherwise refuse it."""
    import xarray as xr

    try:
        with _quiet():
            attrs = xr.open_zarr(path, consolidated=None).attrs
    except Exception:  # noqa: BLE001 - whatever is there, it is not our store
        attrs = {}
    if "spec_hash" not in attrs:
        raise RegensusInputError(f"{str(path)!r} exists and is not a regensus exploration "
                                 "store; give a new --out")
    _write_json(errors_path(path), {})
    _write_json(manifest_path(path), {"spec_hash": attrs["spec_hash"],
                                      "chunk": int(attrs.get("chunk", chunk)),
                                      "points": int(points.shape[0]), "done": []})


def open_manifest(path) -> dict:
    """The manifest of a store.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    dict
        ``spec_hash``, ``chunk``, ``points`` and ``done`` (the completed chunks).
    """
    path = Path(path)
    file = manifest_path(path)
    if not file.is_file():
        raise RegensusInputError(f"{str(path)!r} is not a regensus exploration store (no "
                                 f"{file.name} beside it)")
    try:
        doc = json.loads(file.read_text())
    except ValueError as exc:
        raise RegensusInputError(f"{file}: not valid JSON ({exc})") from None
    return _check_manifest(file, doc)


def _check_manifest(file, doc) -> dict:
    """The manifest's own consistency: its keys, their types and the chunk numbers."""
    def refuse(what):
        raise RegensusInputError(f"{file}: {what}; the manifest is damaged (delete it to "
                                 "recompute every chunk of the store)")

    if not isinstance(doc, dict):
        refuse(f"{json.dumps(doc)[:40]} is not a manifest (an object of spec_hash, chunk, "
               "points, done)")
    missing = [k for k in ("spec_hash", "chunk", "points", "done") if k not in doc]
    if missing:
        refuse(f"{missing[0]!r} is missing")
    if not isinstance(doc["spec_hash"], str):
        refuse(f"spec_hash = {doc['spec_hash']!r} is not a hash")
    for key in ("chunk", "points"):
        if isinstance(doc[key], bool) or not isinstance(doc[key], int) or doc[key] < 1:
            refuse(f"{key} = {doc[key]!r} is not a whole number >= 1")
    chunks = -(-doc["points"] // doc["chunk"])
    done = doc["done"]
    if not isinstance(done, list) or not all(isinstance(i, int) and not isinstance(i, bool)
                                             for i in done):
        refuse(f"done = {json.dumps(done)[:40]} is not a list of chunk numbers")
    bad = [i for i in done if not 0 <= i < chunks]
    if bad:
        refuse(f"done lists chunk {bad[0]}, outside 0 to {chunks - 1}")
    if len(set(done)) != len(done):
        refuse("done lists a chunk twice")
    return doc


def _write_json(path, doc):
    from ...io.fileio import write_json

    write_json(path, doc)


def write_chunk(path, spec, index: int, chunk: int, outputs: dict, errors: dict):
    """Write one completed chunk into the store, then record it in the manifest.

    Parameters
    ----------
    path : str or path-like
        The store.
    spec : Spec
        Its spec (the store's layout: a grid's slabs, or ranges of points).
    index : int
        The chunk's number.
    chunk : int
        Points per chunk.
    outputs : dict
        Output -> array over the chunk's points (and the frequencies).
    errors : dict
        Point -> error message of the points that failed.
    """
    import xarray as xr

    from .analyses import ANALYSES

    path = Path(path)
    n = next(iter(outputs.values())).shape[0]
    dims, shape = _layout(spec, n)  # the points' count matters only to a grid, known there
    slab = int(np.prod(shape[1:])) if len(shape) > 1 else 1
    extra = ("frequency",) if ANALYSES[spec.analysis].per_frequency else ()
    lo = index * chunk // slab
    ds = xr.Dataset({k: (dims + extra, np.asarray(v, float).reshape(
        (n // slab,) + shape[1:] + np.shape(v)[1:])) for k, v in outputs.items()})
    with _quiet():
        ds.to_zarr(path, region={dims[0]: slice(lo, lo + n // slab)}, mode="r+",
                   consolidated=False)
    manifest = open_manifest(path)
    done = set(manifest["done"])
    done.add(int(index))
    manifest["done"] = sorted(done)
    if errors:
        errs = read_errors(path)
        errs.update({str(k): v for k, v in errors.items()})
        _write_json(errors_path(path), errs)
    _write_json(manifest_path(path), manifest)


def flat_view(ds):
    """A store's dataset on one ``point`` axis (a grid's dimensions stacked in C order, as the
    points are numbered), the view the summary works on.

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    xarray.Dataset
    """
    if "point" in ds.dims:
        return ds
    design = list(ds["point"].dims)
    return ds.drop_vars("point").stack(point=design).reset_index("point").assign_coords(
        point=np.arange(int(np.prod([ds.sizes[d] for d in design]))))


def read_store(path):
    """Open a store as an ``xarray.Dataset`` (loaded), with its manifest and errors.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    ds : xarray.Dataset
    manifest : dict
    errors : dict
        Point -> error message.
    """
    import xarray as xr

    path = Path(path)
    manifest = open_manifest(path)
    with _quiet():
        ds = xr.open_zarr(path, consolidated=None).load()
    return ds, manifest, read_errors(path)
