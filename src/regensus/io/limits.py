"""The documented limits of regensus: the physical range of every quantity and the work budget
of every command, in one place.

Every request is checked against these *before* any work is done or any memory allocated: a
value outside its range, or a request whose size exceeds its budget, is a
:class:`~regensus.io.errors.RegensusInputError` that names the value, its unit and the limit. The
budgets fit a 2-core machine with 24 GB of memory; each says what it protects.

Ranges are deliberately wide (they admit any vehicle, bench or test rig, and the extreme values
sensitivity studies use); they exist so that no computation ever overflows, divides by zero or
produces a NaN or Inf as if it were a result.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import RegensusInputError, short

# --- physical ranges [SI] ------------------------------------------------------------------------
#: excitation frequency [Hz]: far below a body mode to far above a wheel mode (and the wide
#: bands of the spectral checks)
FREQUENCY = (1e-3, 1e4)
#: road amplitude [m]
AMPLITUDE = (1e-9, 1.0)
#: vehicle speed [m/s] (0.01 m/s to 360 km/h)
SPEED = (1e-2, 100.0)
#: ISO 8608 G_d(n0) [m^3]: a thousand times below class A to a thousand times above class H
GD0 = (1e-9, 1e2)
#: ISO 8608 waviness w [1]
WAVINESS = (0.5, 4.0)
#: a simulated duration [s]
DURATION = (1e-6, 1e5)
#: a time step [s]
TIME_STEP = (1e-6, 1.0)
#: coil inductance [H], when there is one (0 means none)
INDUCTANCE = (1e-9, 10.0)
#: supercapacitor capacitance [F] (up to "infinite": the limit where the bridge is a linear motor)
CAPACITANCE = (1e-6, 1e9)
#: resistances of the circuit (ESR, leakage) [Ω]
RESISTANCE = (0.0, 1e12)
#: voltages of the circuit (initial, diode drop, limit) [V]
VOLTAGE = (0.0, 1e4)
#: damper coefficients given on the command line [N·s/m]
DAMPING = (0.0, 1e7)
#: seeds of the random methods: what NumPy's generators accept
SEED = (0, 2 ** 32 - 1)
#: the relative tolerance of an integration [1]: finer than rounding is not reached, coarser
#: than 1 % is not an answer
RTOL = (1e-13, 1e-2)

# --- work budgets ------------------------------------------------------------------------------
#: values of one start:stop:count range or list
MAX_VALUES = 10_000_000
#: points of one harmonic solve (frequencies x parameter values; a model of n DOFs counts
#: (n / 2)^2 per point): about 1.5 GB of outputs at the limit
MAX_HARMONIC_POINTS = 10_000_000
#: points of a harmonic sweep (frequency x every swept parameter); computed and written in chunks
MAX_SWEEP_POINTS = 10_000_000
#: points per chunk of a sweep (about 25 MB of outputs)
SWEEP_CHUNK = 131_072
#: approximate CSV bytes per sweep point (23 columns) and NPZ bytes per point (8 B per column)
SWEEP_CSV_BYTES_PER_POINT = 450
SWEEP_NPZ_BYTES_PER_POINT = 8 * 23
#: sweep points written as NetCDF or Parquet: the labelled grid is held in memory whole
#: (about 200 MB at the limit) before it is written
MAX_LABELLED_SWEEP_POINTS = 1_000_000
#: frequencies of a sensitivity study
MAX_SENSITIVITY_FREQUENCIES = 100_000
#: OAT levels per parameter
MAX_OAT_LEVELS = 100
#: Sobol base samples N (SALib)
MAX_SOBOL_SAMPLES = 2 ** 20
#: model evaluations of a Sobol study: N (D + 2) x frequencies
MAX_SOBOL_EVALUATIONS = 50_000_000
#: frequencies of one optimisation (a band mean)
MAX_OPTIMIZE_FREQUENCIES = 1_000
#: frequencies of a damping schedule (about 1 ms each)
MAX_SCHEDULE_FREQUENCIES = 20_000
#: swarm particles, swarm iterations, NSGA-II population and generations
MAX_PARTICLES = 10_000
MAX_ITERATIONS = 10_000
#: model evaluations of a swarm or NSGA-II run: particles x iterations x frequencies
MAX_OPTIMIZE_EVALUATIONS = 50_000_000
#: bench points (frequencies x dampers)
MAX_BENCH_POINTS = 2_000
#: spectral lines of a random-road integration
MAX_LINES = 1_000_000
#: segments of a route
MAX_ROUTE_SEGMENTS = 10_000
#: time samples of one simulation (about 1 GB of time histories)
MAX_SAMPLES = 5_000_000
#: samples x cases of the nonlinear harvester's output
MAX_HARVEST_SAMPLES = 20_000_000
#: estimated steps of an ODE integration (the harvester): at about 0.3 ms a step for the 48 bench
#: points, this is about a minute of work; beyond it the run would take many minutes
MAX_ODE_STEPS = 200_000
#: rows of a measured data file
MAX_MEASURED_ROWS = 100_000
#: bytes of an input file (TOML or CSV)
MAX_INPUT_BYTES = 64 * 2 ** 20
#: nesting depth of a TOML input file
MAX_TOML_DEPTH = 16


def check_range(value, name: str, unit: str, bounds, *, low_open: bool = False):
    """``value`` as a float array after checking each element is finite and in ``bounds``.

    Parameters
    ----------
    value : numeric
        The value(s) to check.
    name : str
        What the value is, as the user named it (e.g. ``"--amplitude"``).
    unit : str
        Its SI unit, e.g. ``"m"``.
    bounds : (low, high)
        The allowed closed range [unit]; with ``low_open`` the low end is excluded.

    Returns
    -------
    numpy.ndarray
        The value as floats [unit].

    Raises
    ------
    RegensusInputError
        Naming the first bad value, its unit and the allowed range.
    """
    arr = as_float_array(value, name, unit)
    if arr.size == 0:
        raise RegensusInputError(f"{name} [{unit}] is empty: give at least one value")
    lo, hi = bounds
    ok = np.isfinite(arr) & (arr <= hi) & ((arr > lo) if low_open else (arr >= lo))
    if not np.all(ok):
        bad = arr[~ok].ravel()[0] if arr.ndim else float(arr)
        left = "(" if low_open else "["
        u = "" if unit == "1" else f" {unit}"  # a ratio needs no unit after its numbers
        raise RegensusInputError(
            f"{name} = {bad:g}{u} is outside the allowed range {left}{lo:g}, {hi:g}]{u}")
    return arr


def check_scalar(value, name: str, unit: str, bounds) -> float:
    """One value (not an array) in ``bounds``, as a float (see :func:`check_range`)."""
    if np.ndim(value) != 0:
        raise RegensusInputError(f"{name} = {short(value)}: one value [{unit}]")
    return float(check_range(value, name, unit, bounds))


def as_float_array(value, name: str, unit: str, *, complex_ok: bool = False) -> np.ndarray:
    """``value`` as a float array; booleans, strings, bytes, dates and objects are refused.

    With ``complex_ok`` a complex array is returned as it is (the complex-step derivatives of
    the sensitivity module pass through the model so)."""
    if isinstance(value, (bool, str, bytes, np.bool_)):
        raise RegensusInputError(f"{name} = {short(value)} [{unit}] is not a number")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        raise RegensusInputError(f"{name} [{unit}] is not an array of numbers") from None
    if complex_ok and arr.dtype.kind == "c":
        return arr
    if arr.dtype.kind not in "iuf":
        raise RegensusInputError(
            f"{name} [{unit}] must be real numbers, got {arr.dtype} data")
    return arr.astype(float)


def check_count(value, name: str, low: int, high: int, what: str = "") -> int:
    """A whole number in ``[low, high]``; ``what`` says what the limit protects (True and
    False are switches, not counts)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        try:
            ok = not isinstance(value, (bool, np.bool_)) and float(value).is_integer()
        except (TypeError, ValueError, OverflowError):
            ok = False
        if not ok:
            raise RegensusInputError(f"{name} = {short(value)} must be a whole number")
    v = int(value)
    if not low <= v <= high:
        extra = f" ({what})" if what else ""
        raise RegensusInputError(f"{name} = {v} is outside the allowed range {low}..{high}{extra}")
    return v


def check_budget(amount: float, limit: float, what: str, advice: str = "") -> None:
    """Refuse a request whose size ``amount`` exceeds ``limit`` (both counts of ``what``)."""
    if not math.isfinite(amount) or amount > limit:
        tail = f"; {advice}" if advice else ""
        raise RegensusInputError(
            f"this request needs {amount:.3g} {what}, more than the limit of {limit:.3g}{tail}")


def toml_number(value, where: str, unit: str) -> float:
    """A number read from a TOML file: an int or float, finite; a boolean, a string, a list or a
    table, or an integer too large for a float, is refused naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RegensusInputError(f"{where} = {short(value)} [{unit}] is not a number")
    try:
        v = float(value)
    except OverflowError:
        raise RegensusInputError(f"{where} = {str(value)[:20]}... [{unit}] is too large "
                                 "for a number") from None
    if not math.isfinite(v):
        raise RegensusInputError(f"{where} = {v} [{unit}] must be finite")
    return v


def toml_numbers(value, where: str, unit: str) -> tuple[float, ...]:
    """A list of numbers read from a TOML file (see :func:`toml_number`)."""
    if not isinstance(value, list):
        raise RegensusInputError(f"{where} = {value!r} [{unit}] must be a list of numbers")
    return tuple(toml_number(v, f"{where}[{i}]", unit) for i, v in enumerate(value))


def check_inductance(value, name: str = "inductance") -> float:
    """A coil inductance [H]: 0 (none) or inside :data:`INDUCTANCE`."""
    if np.ndim(value) != 0:
        raise RegensusInputError(f"{name} {short(value, 40)}: one value [H]")
    v = float(as_float_array(value, name, "H"))
    if v != 0:
        check_range(v, name, "H", INDUCTANCE)
    return v


def check_flag(value, name: str) -> bool:
    """A switch: True or False (a number, a text or an array is refused)."""
    if not isinstance(value, (bool, np.bool_)):
        raise RegensusInputError(f"{name} = {short(value, 40)}: True or False")
    return bool(value)


def check_names(value, name: str, example: str) -> tuple:
    """Names given as one text (comma-separated) or a list or tuple of texts; ``example`` is
    shown when it is neither (``"('passive', 'skyhook')"``)."""
    if isinstance(value, str):
        return tuple(x.strip() for x in value.split(",") if x.strip())
    if not isinstance(value, (list, tuple)) or not all(isinstance(x, str) for x in value):
        raise RegensusInputError(f"{name} = {short(value, 40)}: names, e.g. {example}")
    return tuple(value)


def check_mapping(value, name: str, example: str) -> dict:
    """An optional table of options: None (none) or a dict; ``example`` shows its form."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise RegensusInputError(f"{name} = {short(value, 40)}: a dict, e.g. {example}")
    return value


def check_seed(seed, name: str = "seed") -> int:
    """A seed of the random methods: a whole number in ``[0, 2^32 - 1]``."""
    return check_count(seed, name, SEED[0], SEED[1])


def check_seeds(seeds, most: int = 1000) -> list[int]:
    """The seeds of repeated realisations: a count ``n`` (seeds 0 to n - 1) or the seeds
    themselves, each once (the same realisation twice would understate a standard error)."""
    from collections.abc import Sequence

    if isinstance(seeds, np.ndarray) and seeds.ndim == 0:
        seeds = seeds.item()
    many = isinstance(seeds, np.ndarray) or (isinstance(seeds, Sequence)
                                             and not isinstance(seeds, (str, bytes)))
    if many:  # the seeds themselves: counted before they are read
        check_count(np.size(seeds) if isinstance(seeds, np.ndarray) else len(seeds),
                    "seeds: the number of seeds", 1, most, "road realisations")
        out = [check_seed(s) for s in (seeds.ravel() if isinstance(seeds, np.ndarray)
                                       else seeds)]
    else:
        out = list(range(check_count(seeds, "seeds", 1, most, "road realisations")))
    if len(set(out)) != len(out):
        raise RegensusInputError(f"seeds {out!r:.60}: a seed is given twice (the same road "
                                 "twice would understate the standard error)")
    return out


def did_you_mean(name: str, choices) -> str:
    """``"; did you mean 'x'?"`` for the closest of ``choices`` to a mistyped ``name`` (by
    :func:`difflib.get_close_matches`), or ``""`` when none is close."""
    import difflib

    close = difflib.get_close_matches(str(name), [str(c) for c in choices], n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def unknown(what: str, name, choices, where: str = "") -> RegensusInputError:
    """The one error of an unknown name: ``[where: ]unknown WHAT 'name'[; did you mean ...]; the
    CHOICES: a, b, c`` (to raise)."""
    shown = short(name)
    close = did_you_mean(name, choices) if isinstance(name, str) else ""
    head = f"{where}: " if where else ""
    return RegensusInputError(f"{head}unknown {what} {shown}{close}; "
                              f"valid: {', '.join(str(c) for c in choices)}")


def check_choice(value, what: str, choices, where: str = ""):
    """``value`` if it is one of ``choices`` (text); else :func:`unknown`'s one line, for a
    value that is not text (an array, a number, None) as for a mistyped name.

    Parameters
    ----------
    value : object
        What was given.
    what : str
        What it names, for the message (``"method"``).
    choices : sequence of str
        The names allowed.
    where : str
        Where it was given, for the message.

    Returns
    -------
    str
        ``value``.
    """
    if not isinstance(value, str) or value not in choices:
        raise unknown(what, value, choices, where)
    return value


def check_keys(table, allowed, where: str, what: str = "key") -> dict:
    """``table`` after checking that it is a table whose every key is ``allowed`` (the one
    unknown-key check of every input file and API mapping).

    Parameters
    ----------
    table : dict
        A table read from a file, or a mapping given to the API.
    allowed : sequence of str
        The keys it may have.
    where : str
        How the error names the table (e.g. ``"spec [analysis] harmonic"``).
    what : str
        What a key is, for the message (``"key"``, ``"parameter"``).

    Returns
    -------
    dict
        ``table`` itself.
    """
    if not isinstance(table, dict):
        raise RegensusInputError(f"{where}: expected a table of {what}s, got {table!r:.60}")
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            raise unknown(what, key, allowed, where)
    return table


#: a number as users write one: decimal digits, an optional point and exponent (no Python
#: underscores, no hex, no "inf" or "nan")
_NUMBER = __import__("re").compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def parse_number(text, name: str, unit: str) -> float:
    """A finite number from text (an option's or a file's value): ``1``, ``-2.5``, ``3e-4``;
    ``1_0``, ``0x10``, ``inf`` and ``nan`` are refused naming ``name`` and its ``unit``."""
    s = str(text).strip()
    if len(s) > 40 or not _NUMBER.fullmatch(s):
        shown = s if len(s) <= 40 else s[:30] + f"... ({len(s)} characters)"
        raise RegensusInputError(f"{name} = {shown!r} is not a number [{unit}]")
    v = float(s)
    if not math.isfinite(v):
        raise RegensusInputError(f"{name} = {s} [{unit}] is too large for a number")
    return v
