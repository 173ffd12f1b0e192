"""Running an exploration on Dask: chunks of design points as tasks, streamed into the store.

The points are split into chunks; each chunk is one task (:func:`run_chunk`) on a
``dask.distributed`` cluster: a local one of worker processes by default, or an existing one
given by its address. The process that submitted the tasks writes each finished chunk into
the Zarr store and records it in the manifest, so the workers need no access to the store and
a rerun computes only the chunks the manifest lacks. A worker that dies has its tasks
recomputed by Dask; a point whose analysis raises is NaN in the store with its error in
``errors.json``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import signal
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ...io.errors import RegensusInputError, short
from ...io.labelled import Labelled
from ...io.threads import one_blas_thread

__all__ = ["explore", "ExplorationRun", "as_spec", "cores", "run_chunk", "evaluate_points",
           "default_chunk", "CONNECT_TIMEOUT"]


@dataclass(frozen=True, repr=False)
class ExplorationRun(Labelled):
    """What one call of :func:`explore` did, and its store: the design points' outputs are
    in the store (:meth:`to_xarray`, :meth:`to_dataframe`), their summary in
    :meth:`summarise`."""

    store: str  #: the Zarr store's path
    spec_hash: str  #: the digest of the spec the store holds
    points: int  #: design points of the spec
    chunks: int  #: tasks of ``chunk`` points each
    chunk: int
    computed: int  #: chunks computed by this call
    skipped: int  #: chunks the store already held
    errors: int  #: points whose analysis failed so far (NaN in the store)
    seconds: float  #: this call's wall time [s]
    task_seconds: float  #: the tasks' summed work [s]
    dashboard: str | None = None  #: a distributed scheduler's dashboard

    ROWS = None

    def to_dict(self) -> dict:
        """The run's report (JSON-ready)."""
        return {**asdict(self), "units": {"seconds": "s", "task_seconds": "s"}}

    def to_xarray(self):
        """The store as a lazy ``xarray.Dataset``: every output over the design points, with
        units (:func:`xarray.open_zarr`)."""
        import xarray as xr

        return xr.open_zarr(self.store)

    def summarise(self, **options):
        """:func:`regensus.design.explore.summarise` of the store; ``options`` are its."""
        from .summary import summarise

        return summarise(self.store, **options)

    def headline(self) -> dict:
        return {"points": (self.points, ""), "computed": (f"{self.computed} of {self.chunks}",
                                                          "chunks"),
                "errors": (self.errors, ""), "seconds": (self.seconds, "s")}

#: how long to wait for a scheduler [s]
CONNECT_TIMEOUT = 10.0
#: the address schemes of dask.distributed's communication layers
SCHEMES = ("tcp", "tls", "ucx", "ws", "wss", "inproc")
#: points per task by analysis: about 0.2 s of work or more, so that Dask's per-task cost
#: (a few ms) stays under 5 % of it
CHUNK = {"harmonic": 65536, "random_road": 8, "timedomain": 2, "bench": 1, "trip": 1,
         "control": 2}


def default_chunk(spec, points: int, workers: int) -> int:
    """Points per task: the analysis's (:data:`CHUNK`), fewer when that would leave fewer
    than two tasks per worker.

    Parameters
    ----------
    spec : Spec
    points : int
    workers : int

    Returns
    -------
    int
    """
    return int(max(1, min(CHUNK[spec.analysis], -(-points // (2 * max(1, workers))))))


@one_blas_thread
def evaluate_points(spec, points, offset: int = 0):
    """The spec's analysis at ``points``, point by point where a vectorised call fails.

    Parameters
    ----------
    spec : Spec
    points : numpy.ndarray
        Shape (n, parameters) [SI units].
    offset : int
        Index of the first point (for the error table).

    Returns
    -------
    outputs : dict
        Output -> array over the points (NaN where a point failed).
    errors : dict
        Point index -> ``"ErrorType: message"``.
    """
    from .analyses import ANALYSES

    analysis = ANALYSES[spec.analysis]
    model = spec.base_model()
    n = points.shape[0]
    nf = len(spec.settings["frequency"]) if analysis.per_frequency else None
    shape = (n, nf) if nf else (n,)

    def one_call(rows):
        values = {k: points[rows, j] for j, k in enumerate(spec.names)}
        out = analysis.evaluate(model, values, spec.settings)
        m = len(rows)
        return {k: np.broadcast_to(np.asarray(out[k], float), (m, nf) if nf else (m,))
                for k in spec.outputs}

    errors = {}
    try:
        return one_call(np.arange(n)), errors
    except Exception:  # noqa: BLE001 - isolate the failing points, keep the others
        pass
    result = {k: np.full(shape, np.nan) for k in spec.outputs}
    for i in range(n):
        try:
            got = one_call(np.array([i]))
        except Exception as exc:  # noqa: BLE001 - every failure is recorded, none is fatal
            text = str(exc).splitlines()[0] if str(exc) else ""
            errors[offset + i] = f"{type(exc).__name__}: {text}"
            continue
        for k in spec.outputs:
            result[k][i] = got[k][0]
    return result, errors


def run_chunk(spec, index: int, points):
    """One task: evaluate a chunk of design points.

    Parameters
    ----------
    spec : Spec
    index : int
        The chunk's number.
    points : numpy.ndarray
        The chunk's points, shape (n, parameters).

    Returns
    -------
    tuple
        ``(index, outputs, errors, seconds)``.
    """
    import warnings

    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the tire policy's notes, once per point: not news
        outputs, errors = evaluate_points(spec, points, offset=index * points.shape[0])
    return index, outputs, errors, time.perf_counter() - start


def as_spec(spec):
    """``spec`` as a :class:`~regensus.design.explore.spec.Spec`: a Spec, its TOML table as
    a dict, or the path of its file.

    Parameters
    ----------
    spec : Spec, dict, str or path-like

    Returns
    -------
    Spec
    """
    from .spec import Spec, load_spec, spec_from_dict

    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, dict):
        return spec_from_dict(spec)
    if isinstance(spec, (str, os.PathLike)):
        return load_spec(spec)
    raise RegensusInputError(f"spec = {short(spec)}: an exploration spec (a Spec, its table "
                             "as a dict, or its TOML file; regensus formats explore)")


def cores() -> int:
    """The CPUs this process may run on (its affinity, where the system tells it).

    Returns
    -------
    int
    """
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _address(scheduler):
    """The scheduler's address (given, else ``DASK_SCHEDULER_ADDRESS``), checked; None for a
    local cluster."""
    given = scheduler is not None
    address = scheduler if given else os.environ.get("DASK_SCHEDULER_ADDRESS")
    if address is None:
        return None
    name = "scheduler" if given else "DASK_SCHEDULER_ADDRESS"
    if not isinstance(address, str) or not re.fullmatch(rf"({'|'.join(SCHEMES)})://[^\s/]+",
                                                        address):
        raise RegensusInputError(f"{name} = {address!r}: an address "
                                 f"{'|'.join(SCHEMES)}://HOST:PORT, e.g. tcp://127.0.0.1:8786")
    return address


def _client(address, workers):
    """A ``distributed.Client``: of an existing cluster, or of a new local one."""
    from distributed import Client, LocalCluster

    if address:
        try:
            return Client(address, timeout=CONNECT_TIMEOUT), None
        except Exception as exc:  # noqa: BLE001 - OSError, TimeoutError, or a refused address
            raise RegensusInputError(f"scheduler {address!r} cannot be reached within "
                                     f"{CONNECT_TIMEOUT:g} s ({type(exc).__name__}); start it, "
                                     "or omit --scheduler for a local cluster") from None
    with _workers_ignore_sigint():
        # the cluster's own logs (a task cancelled on the way out, a worker restarted) stay
        # off the user's terminal: what matters is in the report and errors.json
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


@contextlib.contextmanager
def _workers_ignore_sigint():
    """Ctrl-C reaches every process of the terminal's group; the worker processes started in
    this block ignore it (a Python started with SIGINT ignored keeps it so), and this process
    alone stops the run, closes the cluster and says so in one line."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def explore(spec, store, *, scheduler=None, workers: int | None = None,
            chunk: int | None = None, progress: bool = False, stop_after: int | None = None,
            client=None, on_chunk=None) -> dict:
    """Run an exploration into a Zarr store, resuming where an earlier run stopped.

    Parameters
    ----------
    spec : Spec, dict, str or path-like
        From :func:`regensus.design.explore.load_spec`, or what :func:`as_spec` takes.
    store : str or path-like
        The ``.zarr`` folder: created, or resumed if it holds the same spec.
    scheduler : str, optional
        Address of an existing ``dask.distributed`` scheduler (``tcp://HOST:8786``); default
        ``DASK_SCHEDULER_ADDRESS``, else a local cluster.
    workers : int, optional
        Worker processes of the local cluster: 1 to the machine's cores (default: the cores).
        Not with a scheduler, whose cluster has its own.
    chunk : int, optional
        Points per task (default :func:`default_chunk`; a resumed store keeps its own).
    progress : bool
        A progress bar: chunks done, points per second, time left.
    stop_after : int, optional
        Stop after this many chunks (to test resuming).
    client : distributed.Client, optional
        A client to use instead of making one.
    on_chunk : callable, optional
        Called with the running report after each chunk is written (tests use it to kill a
        worker mid-run).

    Returns
    -------
    ExplorationRun
        ``points``, ``chunks``, ``computed`` (chunks run now), ``skipped`` (already done),
        ``errors`` (failed points so far), ``seconds``, ``task_seconds`` (summed work of the
        tasks) and the ``dashboard`` address of a distributed scheduler; the store's outputs
        (``to_xarray``, ``to_dataframe``) and their summary (``summarise``).

    References
    ----------
    .. [1] Dask Development Team, Dask: Library for dynamic task scheduling (2016),
       https://dask.org; ``distributed.Client.submit`` and ``as_completed``.
    .. [2] Zarr, https://zarr.dev; written through ``xarray.Dataset.to_zarr(region=...)``.
    """
    from ...io.limits import check_count
    from .store import (
        create_store,
        grid_chunk,
        manifest_path,
        open_manifest,
        read_errors,
        write_chunk,
    )

    spec = as_spec(spec)
    if not isinstance(store, (str, os.PathLike)) or Path(store).suffix != ".zarr":
        raise RegensusInputError(f"store = {short(store)}: a Zarr store's path, NAME.zarr")
    address = _address(scheduler) if client is None else None
    if workers is not None and (address or client is not None):
        raise RegensusInputError(f"workers = {workers!r}: the number of local worker processes; "
                                 "with a scheduler the cluster's own workers run the tasks")
    workers = cores() if workers is None else check_count(
        workers, "workers", 1, cores(), f"local worker processes: this machine has {cores()} "
        "cores; a scheduler runs on a bigger cluster")
    if chunk is not None:
        chunk = check_count(chunk, "chunk", 1, 1_000_000)
    points = spec.points()
    n = points.shape[0]
    if chunk is None and manifest_path(store).exists():  # a resumed store keeps its chunk
        chunk = open_manifest(store).get("chunk")
    chunk = grid_chunk(spec, int(chunk or spec.chunk or default_chunk(spec, n, workers)))
    own, made = None, client is None
    if made:  # reach the cluster first: an unreachable one leaves no store behind
        client, own = _client(address, workers)
    bar = None
    try:
        done = create_store(store, spec, points, chunk)
        n_chunks = -(-n // chunk)
        todo = [i for i in range(n_chunks) if i not in done]
        report = {"points": n, "chunks": n_chunks, "chunk": chunk, "computed": 0,
                  "skipped": n_chunks - len(todo), "errors": 0, "seconds": 0.0,
                  "task_seconds": 0.0, "dashboard": None}
        if not todo:
            report["errors"] = len(read_errors(store))
            return ExplorationRun(str(store), spec.digest(), **report)
        start = time.perf_counter()
        if address:
            report["dashboard"] = client.dashboard_link
        from distributed import as_completed

        futures = [client.submit(run_chunk, spec, i, points[i * chunk:(i + 1) * chunk],
                                 key=f"regensus-{spec.digest()}-{i}", retries=1)
                   for i in todo]
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(todo), unit="chunk", desc="explore", dynamic_ncols=True,
                       disable=None)  # on a terminal only
        for fut in as_completed(futures):
            index, outputs, errors, secs = fut.result()
            write_chunk(store, spec, index, chunk, outputs, errors)
            report["computed"] += 1
            report["errors"] += len(errors)
            report["task_seconds"] += secs
            if bar is not None:
                rate = report["computed"] * chunk / (time.perf_counter() - start)
                bar.set_postfix_str(f"{rate:.3g} points/s")
                bar.update(1)
            if on_chunk is not None:
                on_chunk(report)
            if stop_after is not None and report["computed"] >= stop_after:
                for f in futures:
                    f.cancel()
                break
    finally:
        if bar is not None:
            bar.close()
        if made:  # the client this call opened (to a scheduler, or to its own cluster)
            client.close()
        if own is not None:
            own.close()
    report["seconds"] = time.perf_counter() - start
    report["errors"] = len(read_errors(store))
    return ExplorationRun(str(store), spec.digest(), **report)

