"""The whole study: reproduce."""

from __future__ import annotations

from ._common import (
    JSON_HELP,
    add_params_options,
    emit,
    load_params,
    output_folder,
    path_type,
    seed_type,
)


# --- reproduce -------------------------------------------------------------------------------
def _cmd_reproduce(args):
    from ..output.reproduce import reproduce

    p = load_params(args)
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


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("reproduce", help="the whole paper study, figures and report")
    sp.add_argument("--out", default="results", type=path_type,
                    help="output folder (default: results)")
    sp.add_argument("--seed", type=seed_type, default=0, help="seed of every random method")
    sp.add_argument("--measured", metavar="FILE.csv", type=path_type,
                    help="measured bench results to compare in Fig. 8")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_reproduce)
