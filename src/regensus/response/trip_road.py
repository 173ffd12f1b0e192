"""The road a trip meets: a speed trace, the trip's time samples along it, and the road under
each of a model's wheels, behind the front ones on its own track.

:func:`regensus.response.trip.drive` integrates a trip in the time domain on these samples;
:func:`regensus.response.periodic.trip_lines` takes the same roads as a Fourier series in time,
for the design verbs.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError

__all__ = ["load_speed_trace", "check_trace", "as_trace", "timeline", "wheel_geometry",
           "wheel_roads"]


def load_speed_trace(path):
    """Read a speed trace: CSV columns ``time_s`` [s] and ``speed_mps`` [m/s].

    Parameters
    ----------
    path : str or path-like
        A speed-trace file (``regensus formats speed-trace``).

    Returns
    -------
    time : numpy.ndarray
        Strictly increasing times [s], from 0.
    speed : numpy.ndarray
        Speeds [m/s], >= 0.

    References
    ----------
    .. [1] The ``speed-trace`` file format: ``regensus formats speed-trace``.
    """
    from ..io.reading import read_numeric_columns

    cols = read_numeric_columns(path, "speed trace", ("time_s", "speed_mps"))
    return check_trace(cols["time_s"], cols["speed_mps"], f"speed trace {Path(path).name}")


def check_trace(time, speed, label: str):
    """A speed trace checked: at least two samples, finite, times strictly increasing, speeds
    in the allowed range and not all 0, lasting at most the longest trip.

    Parameters
    ----------
    time, speed : array_like
        Times [s] and speeds [m/s].
    label : str
        What the trace is, for the message (``speed trace trace.csv``).

    Returns
    -------
    time, speed : numpy.ndarray
        Times from 0 [s] and the speeds [m/s].
    """
    from ..io.limits import DURATION, MAX_SAMPLES, SPEED, as_float_array, check_budget

    for x in (time, speed):  # before any copy
        check_budget(np.size(x), MAX_SAMPLES, f"samples of the {label}")
    t = as_float_array(time, f"{label}: time", "s")
    v = as_float_array(speed, f"{label}: speed", "m/s")
    if t.ndim != 1 or t.shape != v.shape or t.size < 2:
        raise RegensusInputError(f"{label}: needs at least 2 samples of time [s] and speed [m/s]")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
        raise RegensusInputError(f"{label}: times [s] and speeds [m/s] must be finite")
    if np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0))
        raise RegensusInputError(f"{label}: time must increase strictly; sample {i + 2} "
                                 f"(t = {t[i + 1]:g} s) does not follow {t[i]:g} s")
    if np.any(v < 0) or np.any(v > SPEED[1]):
        bad = float(v[(v < 0) | (v > SPEED[1])][0])
        raise RegensusInputError(f"{label}: speed {bad:g} m/s is outside 0..{SPEED[1]:g} m/s")
    if np.max(v) <= 0:
        raise RegensusInputError(f"{label}: the vehicle never moves (every speed is 0 m/s)")
    if t[-1] - t[0] > DURATION[1]:
        raise RegensusInputError(f"{label}: it lasts {t[-1] - t[0]:g} s; a trip lasts at most "
                                 f"{DURATION[1]:g} s")
    return t - t[0], v


def as_trace(speed_trace):
    """A speed trace given as its file or as a pair ``(times, speeds)``, checked
    (:func:`check_trace`).

    Parameters
    ----------
    speed_trace : str, path-like or (array_like, array_like)
        A speed-trace file (:func:`load_speed_trace`), or times [s] and speeds [m/s].

    Returns
    -------
    time, speed : numpy.ndarray
        Times from 0 [s] and the speeds [m/s].
    """
    if isinstance(speed_trace, (str, os.PathLike)):
        return load_speed_trace(speed_trace)
    if isinstance(speed_trace, (bytes, dict)) or not hasattr(speed_trace, "__len__") \
            or len(speed_trace) != 2:
        raise RegensusInputError("speed trace: its file (regensus formats speed-trace) or a "
                                 "pair (times [s], speeds [m/s]), as load_speed_trace gives it")
    return check_trace(*speed_trace, "speed trace")


def timeline(profile, trace_t, trace_v, dt: float, why: str | None = None):
    """The trip's time samples: from 0, ``dt`` apart, until the trace ends or the front
    wheels reach the end of the road.

    Parameters
    ----------
    profile : RoadProfile
        The road.
    trace_t, trace_v : numpy.ndarray
        The checked speed trace: times [s] from 0 and speeds [m/s].
    dt : float
        Time step [s].
    why : str, optional
        What set the step, to end the message of a trip with too many samples (default: the
        road's spacing at the trace's top speed).

    Returns
    -------
    t, speed, x : numpy.ndarray
        Times [s], the front wheels' speed [m/s] (linear between the trace's samples) and
        distance along the road [m] (its exact integral).

    References
    ----------
    .. [1] The ``speed-trace`` file format: ``regensus formats speed-trace``.
    """
    from ..io.limits import MAX_SAMPLES, check_budget

    if why is None:
        why = (f"the road's {profile.spacing:g} m spacing at {float(np.max(trace_v)):g} m/s); "
               "resample the road coarser or drive a shorter part")
    seg = np.diff(trace_t) * 0.5 * (trace_v[1:] + trace_v[:-1])
    x_trace = np.concatenate([[0.0], np.cumsum(seg)])
    t_end = float(trace_t[-1])
    if x_trace[-1] > profile.length:
        t_end = float(np.interp(profile.length, x_trace, trace_t))
    n = int(np.floor(t_end / dt + 1e-9)) + 1
    check_budget(n, MAX_SAMPLES, "time samples of the trip",
                 f"at most {MAX_SAMPLES} (time step {dt:.3g} s from {why}")
    t = dt * np.arange(n)
    return t, np.interp(t, trace_t, trace_v), np.interp(t, trace_t, x_trace)


def wheel_geometry(model):
    """Where each of the model's wheels meets the road.

    Parameters
    ----------
    model : VehicleModel
        The vehicle; its wheels' positions must be scalar parameters.

    Returns
    -------
    behind, lateral : numpy.ndarray
        Each wheel's distance behind the front wheels [m] and lateral offset [m],
        (n_inputs,).

    References
    ----------
    .. [1] The models' geometry: ``docs/guide/models.md`` (``a``, ``b``, the tracks).
    """
    vals = model.values
    try:
        behind = np.zeros(len(model.inputs)) if model.input_position is None else \
            np.array([float(np.asarray(p)) for p in model.input_position(vals)])
        lateral = np.zeros(len(model.inputs)) if model.input_lateral is None else \
            np.array([float(np.asarray(p)) for p in model.input_lateral(vals)])
    except TypeError:
        raise RegensusInputError(f"the {model.name} model's wheel positions on a measured road "
                                 "are one value each: its geometry cannot be an array (a "
                                 "design variable) there") from None
    return behind, lateral


def wheel_roads(model, profile, x) -> np.ndarray:
    """The road height under each of the model's wheels when the front wheels are at ``x``:
    each wheel on the track nearest its lateral position, at its distance behind the front;
    the road flat at its first height before the start.

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    profile : RoadProfile
        The road.
    x : numpy.ndarray
        The front wheels' distances along the road [m], (n_t,).

    Returns
    -------
    numpy.ndarray
        Heights (n_t, n_inputs) [m].

    References
    ----------
    .. [1] The ``profile`` file format: ``regensus formats profile``.
    """
    return np.stack([profile.height(x - b, lat, beyond="flat")
                     for b, lat in zip(*wheel_geometry(model))], axis=1)
