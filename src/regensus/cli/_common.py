"""Shared pieces of the command line: the parser class, option parsing and output."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .. import params as params_mod
from ..errors import RegensusInputError
from ..fileio import to_json

EXIT_BAD_INPUT = 2
#: the largest grid ``regensus sweep`` writes (about 2 GB of CSV)
MAX_SWEEP_POINTS = 10_000_000


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):  # argparse API
        raise RegensusInputError(f"{self.prog}: {message}")


# --- shared option parsing -------------------------------------------------------------------
def parse_values(text: str, what: str, unit: str) -> np.ndarray:
    """Parse ``start:stop:count`` (inclusive, evenly spaced), ``a,b,c`` or a single number."""
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            values = np.linspace(start, stop, max(count, 0))
        else:
            values = np.array([float(v) for v in text.split(",") if v.strip() != ""])
    except ValueError:
        raise RegensusInputError(
            f"{what} {text!r} [{unit}]: expected start:stop:count, a,b,c or a number"
        ) from None
    if ":" in text and values.size == 0:
        raise RegensusInputError(
            f"{what} {text!r}: count must be >= 1 (start:stop:count, [{unit}])"
        )
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise RegensusInputError(f"{what} {text!r} [{unit}]: values must be finite numbers")
    return values


def load_params(args) -> params_mod.Params:
    """The parameter set of ``--params FILE`` (or the paper preset) with ``--set`` applied."""
    p = params_mod.load(args.params) if getattr(args, "params", None) else params_mod.preset()
    changes = dict(params_mod.parse_assignment(s) for s in (getattr(args, "set", None) or []))
    if changes:
        p = p.replace(**changes, name=f"{p.name} with " + ", ".join(
            f"{k}={v:g}" for k, v in changes.items()))
    return p


def add_params_options(sp):
    sp.add_argument("--params", metavar="FILE.toml", help="parameter set (default: the paper)")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="override one parameter, SI units (repeatable)")
    sp.add_argument("--tire-policy", default="warn", choices=("warn", "error", "clamp"),
                    help="tire damping law outside its fitted band (default: warn)")


def emit(args, obj, text: str):
    """Print ``obj`` as JSON with ``--json``, otherwise ``text``."""
    if getattr(args, "json", False):
        print(to_json(obj))
    else:
        print(text)


def output_path(text: str, allowed: Sequence[str]) -> Path:
    path = Path(text)
    if path.suffix.lower() not in allowed:
        raise RegensusInputError(
            f"output file {text!r}: extension must be one of {', '.join(allowed)}"
        )
    if path.exists() and path.is_dir():
        raise RegensusInputError(f"output file {text!r} is a directory")
    return path


