"""The whole study: reproduce."""

from __future__ import annotations

from ..io.errors import RegensusInputError
from ._common import JSON_HELP, emit, output_folder, path_type, seed_type


# --- reproduce -------------------------------------------------------------------------------
def _cmd_reproduce(args):
    from ..output.reproduce import reproduce

    p = _paper_set(args)
    output_folder(args.out)
    summary = reproduce(args.out, p, seed=args.seed, quiet=args.json, measured=args.measured)
    if args.json:
        emit(args, summary, "")
        return
    head = summary["headline"]
    width = max(len("quantity"), *(len(k) for k in head))
    lines = [f"wrote {len(summary['files'])} files to {args.out} in {summary['run_time_s']:.1f} s",
             f"{'quantity':{width}s} {'paper':>10s} {'computed':>12s}  unit"]
    for k, v in head.items():
        # the paper's number as the paper prints it; ours to six significant digits
        paper = "-" if v["paper"] is None else f"{v['paper']:g}"
        computed = "-" if v["computed"] is None else f"{v['computed']:.6g}"
        lines.append(f"{k:{width}s} {paper:>10s} {computed:>12s}  {v['unit']}")
    print("\n".join(lines))


def _paper_set(args):
    """The study's quarter car: the paper's Table 1, or ``--params FILE`` (a quarter car's),
    with ``--set`` applied."""
    from ..model import params as params_mod

    p = params_mod.load(args.params) if args.params else params_mod.preset()
    changes = {}
    for text in args.set or []:
        k, v = params_mod.parse_assignment(text)
        if k in changes:
            raise RegensusInputError(f"--set {k} is given twice; give it once")
        changes[k] = v
    if changes:
        p = p.replace(**changes, name=f"{p.name} with " + ", ".join(
            f"{k}={v:g}" for k, v in changes.items()))
    return p


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("reproduce", help="the whole paper study, figures and report")
    sp.add_argument("--out", default="results", type=path_type,
                    help="output folder (default: results)")
    sp.add_argument("--seed", type=seed_type, default=0, help="seed of every random method")
    sp.add_argument("--measured", metavar="FILE.csv", type=path_type,
                    help="measured bench results to compare in Fig. 8")
    sp.add_argument("--params", metavar="FILE.toml", type=path_type,
                    help="the quarter car to study (regensus formats params; default: the "
                    "paper's Table 1)")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="change one of its parameters [SI] (repeatable)")
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_reproduce)
