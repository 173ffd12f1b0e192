"""Shared pieces of the command line: the parser class, option types, the model options and
output."""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..io import limits
from ..io.errors import RegensusInputError
from ..io.fileio import check_output, to_json

EXIT_BAD_INPUT = 2
#: the help of every command's --json flag
JSON_HELP = "print one strict JSON object, with a units map, instead of the table"
#: a speed above this is more than a road vehicle reaches [m/s] (250 km/h): warned of
ROAD_VEHICLE_SPEED = 250 / 3.6


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):  # argparse API
        # the option types say "= VALUE UNIT ...": name the option in front,
        # "--frequency = -1 Hz ..."
        message = re.sub(r"^argument ([^:]+): = ", r"\1 = ", message)
        message = re.sub(r"^argument ([^:]+): ", r"\1: ", message)
        raise RegensusInputError(f"{self.prog.removeprefix('regensus ')}: {message}"
                                 if self.prog != "regensus" else message)


# --- option types: every option is validated when parsed, whether it is used or not -----------
def real(unit: str, bounds, *, low_open: bool = False):
    """An argparse type: a finite number [unit] inside ``bounds`` (``1_0``, ``inf`` and the
    like are not numbers here)."""
    lo, hi = bounds
    shown = "" if unit == "1" else f" {unit}"  # a ratio needs no unit after each number

    def number(text: str) -> float:
        try:
            v = limits.parse_number(text, "value", unit)
        except RegensusInputError:
            raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a number [{unit}]") from None
        if not (v <= hi and (v > lo if low_open else v >= lo)):
            left = "(" if low_open else "["
            raise argparse.ArgumentTypeError(
                f"= {text}{shown} is outside the allowed range {left}{lo:g}, {hi:g}]{shown}")
        return v

    return number


def zero_or(unit: str, bounds):
    """An argparse type: 0 (off, none) or a number [unit] inside ``bounds``."""
    inside = real(unit, bounds)

    def number(text: str) -> float:
        try:
            if limits.parse_number(text, "value", unit) == 0:
                return 0.0
        except RegensusInputError:
            pass
        return inside(text)

    return number


def whole(low: int, high: int):
    """An argparse type: a whole number in ``[low, high]``."""

    def count(text: str) -> int:
        if not re.fullmatch(r"[+-]?\d{1,12}", text.strip()):
            raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a whole number")
        v = int(text)
        if not low <= v <= high:
            raise argparse.ArgumentTypeError(f"= {v} is outside the allowed range {low}..{high}")
        return v

    return count


seed_type = whole(*limits.SEED)


def text_type(what: str):
    """An argparse type: a value that must not be empty."""

    def nonempty(text: str) -> str:
        if not text.strip():
            raise argparse.ArgumentTypeError(f"{what} must not be empty")
        return text

    return nonempty


path_type = text_type("a file path")


def speed_type(text: str) -> float:
    """A vehicle speed [m/s] in :data:`regensus.io.limits.SPEED`; above what a road vehicle
    reaches, a warning that the unit is m/s (``--speed-kmh`` takes km/h)."""
    import warnings

    v = real("m/s", limits.SPEED)(text)
    if v > ROAD_VEHICLE_SPEED:
        warnings.warn(f"--speed {text} m/s is {3.6 * v:.0f} km/h, more than a road vehicle "
                      "reaches; the unit is m/s (give km/h with --speed-kmh)", UserWarning,
                      stacklevel=2)
    return v


def add_speed(sp, required_for: str = "half and full cars: the wheels' delays"):
    """``--speed`` [m/s] and ``--speed-kmh`` [km/h], one of them."""
    g = sp.add_mutually_exclusive_group()
    g.add_argument("--speed", type=speed_type, help=f"vehicle speed [m/s] ({required_for})")
    g.add_argument("--speed-kmh", type=real("km/h", (3.6 * limits.SPEED[0],
                                                      3.6 * limits.SPEED[1])),
                   help="vehicle speed [km/h], instead of --speed")


def speed_of(args):
    """The speed [m/s] of ``--speed`` or ``--speed-kmh``, or None."""
    if getattr(args, "speed_kmh", None) is not None:
        return args.speed_kmh / 3.6
    return getattr(args, "speed", None)


def only_with(args, condition: bool, when: str, **given) -> None:
    """Refuse, in one line, an option given where it means nothing: ``given`` maps each
    option's name (``outputs`` for ``--outputs``) to its value, None when not given, and
    ``condition`` says whether they apply (``when`` says when they do)."""
    if condition:
        return
    for name, value in given.items():
        if value is not None:
            raise RegensusInputError(f"--{name.replace('_', '-')} applies {when} only; leave "
                                     "it out")


# --- shared option parsing -------------------------------------------------------------------
def parse_values(text: str, what: str, unit: str, bounds=None,
                 max_values: int = limits.MAX_VALUES) -> np.ndarray:
    """Parse ``start:stop:count`` (inclusive, evenly spaced), ``a,b,c`` or a single number.

    The count is checked against ``max_values`` before anything is allocated; an empty item
    (``1,,2``), an empty text, a non-finite value or one outside ``bounds`` [unit] is an error.
    """
    text = text.strip()
    form = f"expected start:stop:count, a,b,c or a number [{unit}]"
    if not text:
        raise RegensusInputError(f"{what} is empty: {form}")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3 or not re.fullmatch(r"\d{1,30}", parts[2].strip()):
            raise RegensusInputError(f"{what} {text[:60]!r}: {form}")
        start = limits.parse_number(parts[0], what, unit)
        stop = limits.parse_number(parts[1], what, unit)
        count = int(parts[2])
        if not 1 <= count <= max_values:
            raise RegensusInputError(f"{what} {text!r}: count {count} is outside the allowed "
                                     f"range 1..{max_values}")
        values = np.linspace(start, stop, count)
    else:
        items = text.split(",")
        if len(items) > max_values:
            raise RegensusInputError(
                f"{what}: {len(items)} values, more than the limit of {max_values}")
        if any(not v.strip() for v in items):
            raise RegensusInputError(f"{what} {text[:60]!r}: an item of the list is empty; "
                                     f"{form}")
        values = np.array([limits.parse_number(v, what, unit) for v in items])
    if bounds is not None:
        limits.check_range(values, what, unit, bounds)
    return values


def unique(values: np.ndarray, what: str, unit: str) -> np.ndarray:
    """``values`` unchanged, after checking that none repeats."""
    u, counts = np.unique(values, return_counts=True)
    if np.any(counts > 1):
        raise RegensusInputError(f"{what}: {u[counts > 1][0]:g} {unit} is given more than once")
    return values


def given(args, *names) -> dict:
    """The options of ``names`` that were given (not None), as a verb's keywords: the others
    keep the verb's own defaults."""
    return {k: getattr(args, k) for k in names if getattr(args, k) is not None}


def add_model_options(sp, policy: bool = True):
    """``--model``, ``--preset``, ``--params FILE`` and ``--set KEY=VALUE``: which vehicle, for
    every command (``--policy`` too, unless ``policy`` is False)."""
    from ..model import model_names

    sp.add_argument("--model", choices=model_names(),
                    help="vehicle model (default quarter, the paper's; or the --params "
                    "file's)")
    sp.add_argument("--preset", help="preset of the model (regensus model list; default: the "
                    "model's own, for the quarter car Table 1)")
    sp.add_argument("--params", metavar="FILE.toml", type=path_type,
                    help="your vehicle: a model, a preset and the values that differ "
                    "(regensus formats params; regensus model save writes one)")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="change one parameter [its SI unit] (repeatable; regensus model show "
                    "lists the keys; c_s sets every corner's, c_s.front an axle's)")
    if policy:
        sp.add_argument("--policy", default="warn", choices=("warn", "error", "clamp"),
                        help="tire damping law outside its fitted band (default: warn)")


def model_from_args(args, **options):
    """The vehicle of ``--params FILE`` / ``--model NAME [--preset P]`` with ``--set`` applied.

    ``options`` are the command's own options that set a parameter, as ``key=(option_name,
    value)`` (``value`` None when not given): giving one of them and a ``--set`` of the same
    key, or the same key twice, is a contradiction and an error.
    """
    from ..model.catalogue import load_model, model
    from ..model.presets import parse_set

    name, preset = getattr(args, "model", None), getattr(args, "preset", None)
    if getattr(args, "params", None):
        if preset is not None:
            raise RegensusInputError("give --params FILE or --preset NAME: the file names its "
                                     "own preset")
        m = load_model(args.params)
        if name is not None and name != m.name:
            raise RegensusInputError(f"--model {name}: {args.params} is a {m.name} model")
    else:
        m = model(name or "quarter", preset=preset)
    changes: dict = {}
    for text in getattr(args, "set", None) or []:
        key, value = parse_set(text)
        if key in changes:
            raise RegensusInputError(f"--set {key} is given twice; give it once")
        changes[key] = value
    for key, (option, value) in options.items():
        if value is None:
            continue
        if key in changes:
            raise RegensusInputError(f"{option} {value:g} and --set {key}={changes[key]:g} "
                                     f"both set {key}; give one")
        changes[key] = value
    return m.replace(**changes) if changes else m


def emit(args, obj, text: str):
    """Print ``obj`` as JSON with ``--json``, otherwise ``text``.

    A JSON object gains a ``units`` map (:func:`regensus.output.units.units_of`): the unit of each
    key it holds, those the result gives itself kept."""
    if getattr(args, "json", False):
        if isinstance(obj, dict):
            from ..output.units import with_units_map

            obj = with_units_map(obj)
        print(to_json(obj))
    else:
        print(text)


def output_path(text: str, allowed: Sequence[str]) -> Path:
    """An output file path with one of the ``allowed`` extensions, checked writable before any
    work (see :func:`regensus.io.fileio.check_output`)."""
    path = Path(text)
    if text.endswith(("/", "\\")) or path.suffix.lower() not in allowed:
        raise RegensusInputError(
            f"output file {text!r}: a file name ending in {', '.join(allowed)}")
    check_output(path, "file")
    return path


def output_folder(text: str | None) -> Path | None:
    """An ``--out`` folder, checked writable before any work; None when not given."""
    if text is None:
        return None
    return check_output(text, "folder")


def number(value) -> float:
    """``value`` as a float, NaN for None (for the text tables)."""
    return float("nan") if value is None else float(value)


def fmt(value, spec: str = ".4g") -> str:
    """A number for a text table; ``undefined`` where it has no value."""
    v = number(value)
    return format(v, spec) if math.isfinite(v) else "undefined"


def add_tire_contact(sp, table: bool = True) -> None:
    """``--tire-contact linear|unilateral`` and (with ``table``) ``--damper-table FILE.csv``:
    the nonlinear elements a time-domain command takes beside the model's own (stops, dampers'
    curves)."""
    sp.add_argument("--tire-contact", default="linear", choices=("linear", "unilateral"),
                    help="linear: the tire may pull the road (the paper's model); unilateral: "
                    "the road only pushes and a wheel may leave it (with the model's stops "
                    "and dampers' curves, the run is one of switched exact regimes)")
    if not table:  # the bench sweeps the damper
        return
    sp.add_argument("--damper-table", type=path_type, metavar="FILE.csv",
                    help="every suspension damper's force-velocity curve (regensus formats "
                    "damper), instead of c_s")


def with_damper_table(args, m):
    """The model with ``--damper-table`` set on every suspension's damper."""
    table = getattr(args, "damper_table", None)
    return m if table is None else m.replace(damper_table=str(table))


def nonlinear_lines(nl: dict, e: dict) -> list:
    """The report of a run with a unilateral tire or nonlinear elements: the events, each
    tire's time in the air, the stops, the books and the difference from the linear model."""
    lines = [f"  switched run: {nl['events']} events in {nl['regimes']} regimes (bracketed to "
             f"{nl['event_resolution']:.2g} s); outside the linear regime "
             f"{100 * nl['nonlinear_time_share']:.3g} % of the time"]
    for name, t in nl["tires"].items():
        lines.append(f"  {name:10s} in the air {t['time_in_air']:.4g} s in {t['lift_offs']} "
                     f"lift-offs; contact energy {t['contact_energy']:.4g} J")
    for name, t in nl["stops"].items():
        lines.append(f"  {name:10s} engaged {t['time_engaged']:.4g} s ({t['engagements']} "
                     f"times), dissipated {t['energy']:.4g} J")
    to = (f"to the storage {e['e_storage']:.4g} J" if "e_storage" in e else
          f"to the loads {e['e_load']:.4g} J")
    lines.append(f"  energy: from the road {e['e_in']:.4g} J, dampers {e['e_cs']:.4g} J, tires "
                 f"{e['e_ct']:.4g} J, contact {e['e_contact']:.4g} J, stops {e['e_stop']:.4g} "
                 f"J, motors {e['e_out']:.4g} J ({to}), stored "
                 f"{e['stored_change']:.3g} J (the weight's {e['gravity_change']:.3g} J); "
                 f"residual {e['balance_residual']:.3g} J ({nl['books_relative']:.1e})")
    lin = nl.get("linear")
    if lin:
        lines.append(f"  against the linear model: motors {lin['difference_e_out']:+.4g} J, "
                     f"body_acc_rms {lin['difference_body_acc_rms']:+.4g} m/s^2, peak tire "
                     f"force {lin['difference_tire_force_peak']:+.4g} N"
                     + (f"; the linear tire would have pulled the road with "
                        f"{-lin['tire_force_min']:.4g} N" if lin["pulls_the_road"] else ""))
    return lines
