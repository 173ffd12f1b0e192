"""The explore command: design-space exploration on Dask into a Zarr store, and its summary."""

from __future__ import annotations

from pathlib import Path

from ..io.errors import RegensusInputError
from ._common import JSON_HELP, emit, output_folder, path_type, whole


def _run(args):
    from ..design.explore import explore, load_spec

    spec_path = Path(args.spec)
    out = Path(args.out)
    if out.suffix != ".zarr":
        raise RegensusInputError(f"--out {args.out!r}: a Zarr store, NAME.zarr")
    if out.exists() and not out.is_dir():
        raise RegensusInputError(f"--out {args.out!r} is a file; a store is a folder")
    spec = load_spec(spec_path)
    try:
        r = explore(spec, out, scheduler=args.scheduler, workers=args.workers, chunk=args.chunk,
                    progress=not args.json).to_dict()
    except KeyboardInterrupt as exc:
        if out.exists():
            exc.note = f"{out} keeps the chunks written so far: rerun the same command to resume"
        raise
    lines = [f"{spec.analysis} of the {spec.model} model over {', '.join(spec.names)}: "
             f"{r['points']} points in {r['chunks']} chunks of {r['chunk']}"]
    if r["dashboard"]:
        lines.append(f"  dashboard: {r['dashboard']}")
    if r["computed"] == 0:
        lines.append(f"  the store {out} is complete: nothing to compute")
    else:
        rate = r["computed"] * r["chunk"] / r["seconds"] if r["seconds"] else float("nan")
        lines.append(f"  computed {r['computed']} chunks ({r['skipped']} already in the store) "
                     f"in {r['seconds']:.1f} s, about {rate:.3g} points/s")
    if r["errors"]:
        from ..design.explore.store import errors_path

        lines.append(f"  {r['errors']} points failed: NaN in the store, their errors in "
                     f"{errors_path(out)}")
    lines.append(f"  store: {out} (regensus explore summarise {out})")
    emit(args, r, "\n".join(lines))


def _summarise(args):
    from ..design.explore import summarise

    store = Path(args.store)
    pareto = [p for p in args.pareto.split(",")] if args.pareto else None
    s = summarise(store, objective=args.objective, constraints=args.constraint or [],
                  pareto=pareto, top=args.top)
    out = output_folder(args.out_summary) if args.out_summary else None
    name, sense = s.objective
    lines = [f"{store}: {s.points} design points"
             + ("" if s.complete else " (INCOMPLETE: rerun explore to finish)")
             + (f", {len(s.failed)} failed" if s.failed else "")]
    cons = " and ".join(f"{n} {op} {lim:g}" for n, op, lim in s.constraints)
    lines.append(f"  best by {name} ({sense})" + (f" with {cons}" if cons else "") + ":")
    for b in s.best:
        design = ", ".join(f"{p} = {b[p]:.5g}" for p in s.names)
        lines.append(f"    #{b['point']:<6d} {design}: {name} = {b[name]:.5g}")
    if not s.best:
        lines.append("    no design meets the constraints")
    if s.pareto_outputs:
        lines.append(f"  Pareto set of {', '.join(f'{n} ({d})' for n, d in s.pareto_outputs)}: "
                     f"{len(s.pareto)} designs")
    for o, per in s.sobol.items():
        cells = ", ".join(f"{p} {v['ST']:.2f}" for p, v in per.items())
        lines.append(f"  Sobol total indices of {o}: {cells}")
    if out is not None:
        from ..io.fileio import staged_directory, write_json
        from ..output import plots

        with staged_directory(out) as stage:
            write_json(stage / "summary.json", s.to_dict())
            plots.save(s.plot(), stage / "main_effects.png")
            if s.pareto_outputs:
                plots.save(s.plot(kind="pareto"), stage / "pareto.png")
        lines.append("  wrote summary.json, main_effects.png"
                     + (" and pareto.png" if s.pareto_outputs else "") + f" to {out}")
    emit(args, s.to_dict(), "\n".join(lines))


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("explore", help="design-space exploration on Dask into a Zarr store, "
                        "and its summary")
    actions = sp.add_subparsers(dest="action", required=True, metavar="ACTION")
    a = actions.add_parser("run", help="explore a spec into a store (resumed if it holds the "
                           "same spec)")
    a.add_argument("spec", metavar="SPEC.toml", type=path_type,
                   help="an exploration spec (regensus formats explore)")
    a.add_argument("--out", required=True, type=path_type, metavar="STORE.zarr",
                   help="the Zarr store")
    a.add_argument("--scheduler", metavar="tcp://HOST:8786",
                   help="an existing dask.distributed scheduler (default "
                   "DASK_SCHEDULER_ADDRESS, else a local cluster)")
    a.add_argument("--workers", type=whole(1, 1024),
                   help="worker processes of the local cluster (default and at most: the "
                   "machine's cores)")
    a.add_argument("--chunk", type=whole(1, 1_000_000),
                   help="points per task (default: by the analysis, about 0.2 s of work)")
    a.add_argument("--json", action="store_true", help=JSON_HELP)
    a.set_defaults(func=_run)
    a = actions.add_parser("summarise", aliases=["summarize"],
                           help="the best designs, the Pareto set, main effects and Sobol "
                           "indices of a store")
    a.add_argument("store", metavar="STORE.zarr", type=path_type)
    a.add_argument("--objective", help="NAME:max or NAME:min (NAME@F: at frequency F [Hz]), "
                   "e.g. eta@1:max")
    a.add_argument("--constraint", action="append", metavar="'NAME<=LIMIT'",
                   help="a constraint, e.g. 'body_acc_rms@1<=2' (quoted: < and > are the "
                   "shell's) (repeatable)")
    a.add_argument("--pareto", metavar="A:max,B:min[,C:min]",
                   help="the Pareto set of two or three outputs")
    a.add_argument("--top", type=whole(1, 10000), default=10, help="how many best designs")
    a.add_argument("--out", dest="out_summary", metavar="DIR",
                   help="write summary.json and the figures here")
    a.add_argument("--json", action="store_true", help=JSON_HELP)
    a.set_defaults(func=_summarise)
