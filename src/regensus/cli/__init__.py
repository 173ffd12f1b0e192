"""The ``regensus`` command: a thin layer over the public API.

Every subcommand validates its input and, on bad input, prints one line to stderr and exits
with status 2 (no traceback, no output file). ``--json`` prints one JSON object on stdout.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
import warnings
from collections.abc import Sequence

from ..io.errors import RegensusInputError
from . import (
    app,
    control,
    explore,
    formats,
    harmonic,
    identify,
    model,
    optimize,
    roads,
    sensitivity,
    simulate,
    study,
)
from ._common import EXIT_BAD_INPUT, Parser


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """argparse's help with each option's default, unless its help already states one."""

    def _get_help_string(self, action):
        text = action.help or ""
        shows = "default" in text or "%(default)" in text
        if (action.option_strings and not shows and action.default not in (None, False)
                and action.default is not argparse.SUPPRESS):
            text += " (default: %(default)s)"
        return text


#: two or three examples of each subcommand, shown under its --help (each pastes into bash)
EXAMPLES = {
    "harmonic": ["regensus harmonic --frequency 1 --cs 400",
                 "regensus harmonic --frequency 10 --cs 500 --json",
                 "regensus harmonic --model half --frequency 1.4 --speed 20 --set c_s.front=2000"],
    "sweep": ["regensus sweep --frequency 0.5:15:1000 --cs 200:2000:10 --out grid.csv",
              "regensus sweep --model full --frequency 1,10 --vary k_s=10000:20000:5 --speed 20 "
              "--out grid.nc"],
    "model": ["regensus model list", "regensus model show half",
              "regensus model save full mycar.toml --set c_s=1800",
              "regensus model export full --out full.mat"],
    "tire-fit": ["regensus tire-fit tire.csv   # columns frequency_hz, c_t"],
    "sensitivity": ["regensus sensitivity --out sens/",
                    "regensus sensitivity --method local --frequency 1,10 --json",
                    "regensus sensitivity --model full --method sobol --speed 20"],
    "optimize": ["regensus optimize --frequency 1 --weights-preset 1hz",
                 "regensus optimize --frequency 10 --method exact --amplitude 0.005 --json",
                 "regensus optimize --model full --road-class C --speed 22 --method exact",
                 "regensus optimize --model half --frequency 1.4 --speed 20 "
                 "--variables c_s.front,c_s.rear",
                 "regensus optimize --model full --road examples/synthetic_class_c.crg --speed 20",
                 "regensus optimize --route examples/route_mixed.toml --method exact"],
    "simulate": ["regensus simulate --road sine:1:0.015:10,sine:10:0.005:5 --cs 400 --out sim/",
                 "regensus simulate --road sine:2:0.01:20 --load supercap:1,0.05,0",
                 "regensus simulate --model half --road bump:round:0.05:1@5 --speed 10",
                 "regensus simulate --model half --road-class C --speed 20 --duration 20 "
                 "--control skyhook:c_sky=800"],
    "bench": ["regensus bench --out bench/",
              "regensus bench --dampers 200,400,1000 --duration 4 --json"],
    "compare": ["regensus compare --measured examples/synthetic_bench_measurements.csv "
                "--out cmp/"],
    "identify": ["regensus identify --measured examples/synthetic_identification.csv "
                 "--fit k_e,k_f,R_m,k_t --noise 1% --out id/",
                 "regensus identify --measured examples/synthetic_identification.csv "
                 "--fit k_e,R_m --fix k_f=77.9 --noise 1% --json"],
    "random-road": ["regensus random-road --road-class C --speed 20",
                    "regensus random-road --road-class D --speed-kmh 50 --json",
                    "regensus random-road --model full --road-class C --speed 20"],
    "route": ["regensus route examples/route.toml --out route/"],
    "reproduce": ["regensus reproduce --out results --seed 0"],
    "road": ["regensus road classify examples/synthetic_class_c.crg --out cls/",
             "regensus road realise synthetic_d.crg --road-class D --length 500 --tracks 2 "
             "--seed 3"],
    "drive": ["regensus drive --road examples/synthetic_class_c.crg --speed 15 --model full "
              "--out trip/",
              "regensus drive --road examples/synthetic_profile.csv --speed-trace "
              "examples/speed_trace.csv --bump round:0.08:0.5@60",
              "regensus drive --road examples/synthetic_class_c.crg --speed 20 --model half "
              "--bump flat:-0.08:0.8:0.4@60 --tire-contact unilateral --set stop_gap=0.05 "
              "--set k_stop=8e4"],
    "explore": ["regensus explore run examples/explore_quarter.toml --out study.zarr "
                "--workers 2",
                "regensus explore summarise study.zarr --objective eta@1:max "
                "--constraint 'body_acc_rms@1<=2' --pareto eta@10:max,body_acc_rms@10:min"],
    "control": ["regensus control compare --model half --road-class C --speed 20 "
                "--laws passive,skyhook,groundhook,lqr --out ctl/",
                "regensus control compare --laws skyhook --gains 'skyhook=100,500,2000' "
                "--speed 20 --seeds 2 --json",
                "regensus control benchmark examples/control_benchmark.toml --out bench/",
                "regensus control laws"],
    "app": ["regensus app", "regensus app study.zarr --port 5007",
            "regensus app study.zarr --port 0 --no-show"],
    "formats": ["regensus formats", "regensus formats protocol",
                "regensus formats route --example > my_route.toml"],
}


def build_parser() -> Parser:
    parser = Parser(prog="regensus", description="Analyse and optimise hybrid energy-"
                    "regenerative suspensions (see README.md). SI units throughout.")
    from ..io.version import __version__

    parser.add_argument("--version", action="version", version=f"regensus {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in (model, harmonic, sensitivity, optimize, identify, simulate, control, roads,
                   study, explore, app, formats):
        module.register(sub)
    for name, sp in sub.choices.items():
        sp.formatter_class = HelpFormatter
        if name in EXAMPLES:
            sp.epilog = "examples:\n" + "\n".join(f"  {e}" for e in EXAMPLES[name])
    return parser


class Stopped(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the process is, so that a run stops as on Ctrl-C:
    its partial outputs are removed on the way out and nothing half-written is left."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _raise_stopped(signum, frame):
    raise Stopped(signum)


@contextlib.contextmanager
def _stop_on_signals():
    """SIGTERM and SIGHUP handled as SIGINT is, while ``main`` runs (in the main thread only:
    elsewhere Python cannot take signals)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _raise_stopped) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (128 + the signal's number when a
    signal stopped it: 130 for Ctrl-C, 143 for SIGTERM, 129 for SIGHUP)."""
    parser = build_parser()
    with warnings.catch_warnings(record=True) as caught, _stop_on_signals():
        warnings.simplefilter("always")
        try:
            words = list(sys.argv[1:] if argv is None else argv)
            _refuse_empty(words)
            args = parser.parse_args(words)
            args.func(args)
            sys.stdout.flush()
            status = 0
        except RegensusInputError as exc:
            print(f"regensus: error: {exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
        except KeyboardInterrupt as exc:
            signum = getattr(exc, "signum", signal.SIGINT)
            note = getattr(exc, "note", "")
            print(f"regensus: interrupted ({signal.Signals(signum).name})"
                  + (f"; {note}" if note else ""), file=sys.stderr)
            status = 128 + int(signum)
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


def _refuse_empty(words) -> None:
    """An empty argument (``--band ''``, ``--band=``) is refused: argparse would take it as
    the option not given, or as a value that means nothing."""
    for i, w in enumerate(words):
        w = str(w)
        if not w.strip() or (w.startswith("--") and w.endswith("=")):
            where = (f"after {words[i - 1]}" if i else "as the command") if not w.strip() \
                else f"in {w!r}"
            raise RegensusInputError(f"an empty value {where}: give a value, or leave the "
                                     "option out")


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
