"""The whole study: reproduce."""

from __future__ import annotations

from ._common import (
    add_params_options,
    emit,
    load_params,
)


# --- reproduce -------------------------------------------------------------------------------
def _cmd_reproduce(args):
    from ..reproduce import reproduce

    p = load_params(args)
    summary = reproduce(args.out, p, seed=args.seed, quiet=args.json, measured=args.measured)
    if args.json:
        emit(args, summary, "")
        return
    lines = [f"wrote {len(summary['files'])} files to {args.out} in {summary['run_time_s']:.1f} s",
             f"{'quantity':18s} {'paper':>10s} {'computed':>12s} {'unit':>8s}"]
    for k, v in summary["headline"].items():
        paper = "-" if v["paper"] is None else f"{v['paper']:.4g}"
        lines.append(f"{k:18s} {paper:>10s} {v['computed']:12.5g} {v['unit']:>8s}")
    print("\n".join(lines))


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("reproduce", help="the whole paper study, figures and report")
    sp.add_argument("--out", default="results", help="output folder (default: results)")
    sp.add_argument("--seed", type=int, default=0, help="seed of every random method")
    sp.add_argument("--measured", metavar="FILE.csv",
                    help="measured bench results to compare in Fig. 8")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_reproduce)
