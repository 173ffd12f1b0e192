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
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"regensus {__version__}")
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
            sys.stdout.flush()
            status = 0
        except RegensusInputError as exc:
            print(f"regensus: error: {exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("regensus: interrupted", file=sys.stderr)
            status = 130
        except BrokenPipeError:  # output piped into e.g. head: not an error of ours
            _discard_stdout()
            sys.stderr.close()
            status = 0
        except OSError as exc:  # the machine refused a read or write (disk full, /dev/full...)
            what = (f"cannot write or read {exc.filename}" if getattr(exc, "filename", None)
                    else "cannot write the output")
            _discard_stdout()
            print(f"regensus: error: {what}: {exc.strerror or exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
    seen = set()
    for w in caught:
        msg = str(w.message).splitlines()[0]
        if msg not in seen and issubclass(w.category, UserWarning):
            seen.add(msg)
            print(f"regensus: warning: {msg}", file=sys.stderr)
    return status


def _discard_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's last flush cannot fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # pragma: no cover - stdout replaced
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
