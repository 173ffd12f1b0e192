"""The ``regensus`` command: a thin layer over the public API.

Every subcommand validates its input and, on bad input, prints one line to stderr and exits
with status 2 (no traceback, no output file). ``--json`` prints one JSON object on stdout.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Sequence

from ..errors import RegensusInputError
from . import analysis, dynamics, model, roads, study
from ._common import EXIT_BAD_INPUT, Parser


def build_parser() -> Parser:
    parser = Parser(prog="regensus", description="Analyse and optimise hybrid energy-"
                    "regenerative suspensions (see README.md). SI units throughout.")
    parser.add_argument("--version", action="version", version="regensus 0.1.0")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in (model, analysis, dynamics, roads, study):
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    parser = build_parser()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            args = parser.parse_args(argv)
            args.func(args)
            status = 0
        except RegensusInputError as exc:
            print(f"regensus: error: {exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("regensus: interrupted", file=sys.stderr)
            status = 130
        except BrokenPipeError:  # output piped into e.g. head: not an error of ours
            sys.stderr.close()
            status = 0
    seen = set()
    for w in caught:
        msg = str(w.message).splitlines()[0]
        if msg not in seen and issubclass(w.category, UserWarning):
            seen.add(msg)
            print(f"regensus: warning: {msg}", file=sys.stderr)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
