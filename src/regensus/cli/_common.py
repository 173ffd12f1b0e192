"""Shared pieces of the command line: the parser class, option parsing and output."""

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
from ..model import params as params_mod

EXIT_BAD_INPUT = 2
#: the help of every command's --json flag
JSON_HELP = "print one strict JSON object, with a units map, instead of the table"


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):  # argparse API
        prefix = "" if self.prog == "regensus" else f"{self.prog}: "
        # the option types say "= VALUE UNIT ...": name the option in front, "--freq = -1 Hz ..."
        message = re.sub(r"^argument ([^:]+): = ", r"\1 = ", message)
        raise RegensusInputError(f"{prefix}{message}")


# --- option types: every option is validated when parsed, whether it is used or not -----------
def real(unit: str, bounds, *, low_open: bool = False):
    """An argparse type: a finite number [unit] inside ``bounds``."""
    lo, hi = bounds
    shown = "" if unit == "1" else f" {unit}"  # a ratio needs no unit after each number

    def number(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number [{unit}]") from None
        if not (math.isfinite(v) and v <= hi and (v > lo if low_open else v >= lo)):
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
            if float(text) == 0:
                return 0.0
        except ValueError:
            pass
        return inside(text)

    return number


def whole(low: int, high: int):
    """An argparse type: a whole number in ``[low, high]``."""

    def count(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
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
        try:
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise RegensusInputError(f"{what} {text!r}: {form}") from None
        if not 1 <= count <= max_values:
            raise RegensusInputError(
                f"{what} {text!r}: count {count} is outside the allowed range 1..{max_values}")
        if not (math.isfinite(start) and math.isfinite(stop)):
            raise RegensusInputError(f"{what} {text!r} [{unit}]: values must be finite numbers")
        values = np.linspace(start, stop, count)
    else:
        items = text.split(",")
        if len(items) > max_values:
            raise RegensusInputError(
                f"{what}: {len(items)} values, more than the limit of {max_values}")
        if any(not v.strip() for v in items):
            raise RegensusInputError(f"{what} {text!r}: an item of the list is empty; {form}")
        try:
            values = np.array([float(v) for v in items])
        except ValueError:
            raise RegensusInputError(f"{what} {text!r}: {form}") from None
    if not np.all(np.isfinite(values)):
        raise RegensusInputError(f"{what} {text!r} [{unit}]: values must be finite numbers")
    if bounds is not None:
        limits.check_range(values, what, unit, bounds)
    return values


def unique(values: np.ndarray, what: str, unit: str) -> np.ndarray:
    """``values`` unchanged, after checking that none repeats."""
    u, counts = np.unique(values, return_counts=True)
    if np.any(counts > 1):
        raise RegensusInputError(f"{what}: {u[counts > 1][0]:g} {unit} is given more than once")
    return values


def load_params(args, **options) -> params_mod.Params:
    """The parameter set of ``--params FILE`` (or the paper preset) with ``--set`` applied.

    ``options`` are the command's own options that set a parameter, as
    ``key=(option_name, value)`` (``value`` None when not given): giving one of them and a
    ``--set`` of the same key, or the same key twice in ``--set``, is a contradiction and an error.
    """
    p = params_mod.load(args.params) if getattr(args, "params", None) else params_mod.preset()
    changes: dict = {}
    for s in getattr(args, "set", None) or []:
        k, v = params_mod.parse_assignment(s)
        if k in changes:
            raise RegensusInputError(f"--set {k} is given twice ({changes[k]:g} and {v:g}); "
                                     "give it once")
        changes[k] = v
    for key, (option, value) in options.items():
        if value is None:
            continue
        if key in changes:
            raise RegensusInputError(
                f"{option} {value:g} and --set {key}={changes[key]:g} both set {key}; give one")
        changes[key] = value
    if changes:
        p = p.replace(**changes, name=f"{p.name} with " + ", ".join(
            f"{k}={v:g}" for k, v in changes.items()))
    return p


def load_vehicle(args, **options):
    """The vehicle model of ``--model NAME [--preset P]`` with ``--set`` applied (keys are the
    model's parameter names); the quarter car takes ``--params`` and ``--set`` as always."""
    from ..model import model

    name = getattr(args, "model", "quarter") or "quarter"
    preset = getattr(args, "preset", None)
    if name == "quarter" and preset is None:
        return model("quarter", params=load_params(args, **options))
    if getattr(args, "params", None):
        raise RegensusInputError("--params is a quarter-car parameter set; for --model "
                                 f"{name} give --preset and --set KEY=VALUE")
    changes: dict = {}
    for text in getattr(args, "set", None) or []:
        key, sep, raw = text.partition("=")
        key = key.strip()
        try:
            if not sep:
                raise ValueError
            value = float(raw)
        except ValueError:
            raise RegensusInputError(f"--set {text!r}: expected KEY=VALUE with a number, e.g. "
                                     "c_s_front=1500") from None
        if key in changes:
            raise RegensusInputError(f"--set {key} is given twice; give it once")
        changes[key] = value
    for key, (option, value) in options.items():
        if value is not None:
            raise RegensusInputError(f"{option} sets the quarter car's {key}; for --model "
                                     f"{name} use --set (e.g. --set {key}_front=...)")
    return model(name, preset=preset, **changes)


def add_model_options(sp):
    """``--model`` and ``--preset``: which vehicle."""
    from ..model import model_names

    sp.add_argument("--model", default="quarter", choices=model_names(),
                    help="vehicle model (default quarter: the paper's)")
    sp.add_argument("--preset", help="preset of the model (regensus model show NAME lists "
                    "its parameters; default: the model's own)")


def add_params_options(sp):
    sp.add_argument("--params", metavar="FILE.toml", type=path_type,
                    help="parameter set (default: the paper)")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="override one parameter, SI units (repeatable)")
    sp.add_argument("--tire-policy", default="warn", choices=("warn", "error", "clamp"),
                    help="tire damping law outside its fitted band (default: warn)")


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
    if path.suffix.lower() not in allowed:
        raise RegensusInputError(
            f"output file {text!r}: extension must be one of {', '.join(allowed)}"
        )
    check_output(path, "file")
    return path


def output_folder(text: str | None) -> Path | None:
    """An ``--out`` folder, checked writable before any work; None when not given."""
    if text is None:
        return None
    return check_output(text, "folder")
