"""The model commands: harmonic, sweep, params, tire-fit."""

from __future__ import annotations

import numpy as np

from .. import params as params_mod
from ..errors import RegensusInputError
from ._common import (
    MAX_SWEEP_POINTS,
    add_params_options,
    emit,
    load_params,
    output_path,
    parse_values,
)


# --- harmonic --------------------------------------------------------------------------------
def _cmd_harmonic(args):
    from ..harmonic import harmonic_response

    p = load_params(args)
    if args.cs is not None:
        p = p.replace(c_s=args.cs)
    res = harmonic_response(p, args.freq, amplitude=args.amplitude, policy=args.tire_policy)
    d = res.to_dict()
    lines = [f"harmonic response at f = {args.freq:g} Hz, Z = {args.amplitude:g} m, "
             f"c_s = {p.c_s:g} N·s/m ({p.name})"]
    for k in res.KEYS:
        if k in ("frequency", "amplitude"):
            continue
        lines.append(f"  {k:20s} {d[k]:14.6g}  [{res.UNITS[k]}]")
    emit(args, d, "\n".join(lines))


# --- sweep -----------------------------------------------------------------------------------
def _cmd_sweep(args):
    from ..fileio import write_bytes, write_csv
    from ..harmonic import harmonic_response

    p = load_params(args)
    out = output_path(args.out, (".csv", ".npz"))
    freq = parse_values(args.freq, "--freq", "Hz")
    sweeps: dict[str, np.ndarray] = {}
    for spec in args.vary or []:
        if "=" not in spec:
            raise RegensusInputError(f"--vary {spec!r}: expected KEY=VALUES, e.g. c_s=200:2000:10")
        key, _, values = spec.partition("=")
        key = key.strip()
        if key not in params_mod.FIELD_BY_NAME:
            raise RegensusInputError(
                f"--vary: unknown key {key!r}; valid keys: {', '.join(params_mod.NAMES)}"
            )
        sweeps[key] = parse_values(values, f"--vary {key}", params_mod.FIELD_BY_NAME[key].unit)
    if args.cs is not None:
        sweeps["c_s"] = parse_values(args.cs, "--cs", "N·s/m")
    axes = [freq] + list(sweeps.values())
    points = int(np.prod([a.size for a in axes]))
    if points > MAX_SWEEP_POINTS:
        raise RegensusInputError(
            f"sweep of {points} points is larger than {MAX_SWEEP_POINTS}: split it, or use the "
            "Python API, which broadcasts without writing every point")
    grids = np.meshgrid(*axes, indexing="ij")
    p = p.replace(**{k: g for k, g in zip(sweeps, grids[1:])})
    res = harmonic_response(p, grids[0], amplitude=args.amplitude, policy=args.tire_policy)
    columns = {"frequency [Hz]": grids[0].ravel()}
    for k, g in zip(sweeps, grids[1:]):
        columns[f"{k} [{params_mod.FIELD_BY_NAME[k].unit}]"] = g.ravel()
    for k in res.KEYS:
        if k == "frequency":
            continue
        columns[f"{k} [{res.UNITS[k]}]"] = np.broadcast_to(getattr(res, k), grids[0].shape).ravel()
    if out.suffix.lower() == ".csv":
        write_csv(out, columns, header_comment=[
            f"regensus sweep over {' x '.join(['frequency'] + list(sweeps))}; "
            f"parameter set {p.name}; amplitude {args.amplitude:g} m",
        ])
    else:
        import io

        buf = io.BytesIO()
        np.savez(buf, **{k.split(" ")[0]: np.asarray(v).reshape(grids[0].shape)
                         for k, v in columns.items()},
                 axes=np.array(["frequency"] + list(sweeps)))
        write_bytes(out, buf.getvalue())
    summary = {"file": str(out), "points": int(grids[0].size),
               "axes": {"frequency": freq.size, **{k: v.size for k, v in sweeps.items()}}}
    emit(args, summary, f"wrote {grids[0].size} points to {out}")


# --- params ----------------------------------------------------------------------------------
def _cmd_params(args):
    p = load_params(args)
    if args.action == "show":
        emit(args, {**p.to_dict(), "c_eq": p.c_eq}, p.table())
    elif args.action == "diff":
        if not args.out:
            raise RegensusInputError("params diff needs a second set: params diff OTHER.toml "
                                     "[--params FILE.toml]")
        other = params_mod.load(args.out)
        d = p.diff(other)
        units = {f.name: f.unit for f in params_mod.FIELDS}
        lines = [f"{p.name} against {other.name}: {len(d)} parameter(s) differ"]
        lines += [f"  {k:6s} {a:>12.6g} {b:>12.6g}  [{units[k]}]" for k, (a, b) in d.items()]
        emit(args, {k: {"this": a, "other": b, "unit": units[k]} for k, (a, b) in d.items()},
             "\n".join(lines))
    else:
        if not args.out:
            raise RegensusInputError("params save needs an output file: params save FILE.toml")
        out = output_path(args.out, (".toml",))
        p.save(out)
        emit(args, {"file": str(out)}, f"wrote parameter set {p.name!r} to {out}")


# --- tire law --------------------------------------------------------------------------------
def _cmd_tire_fit(args):
    from ..fileio import read_numeric_columns
    from ..tire import fit_tire_damping

    cols = read_numeric_columns(args.data, "tire data file", ("frequency_hz", "c_t"))
    f, c = cols["frequency_hz"], cols["c_t"]
    fit = fit_tire_damping(f, c)
    emit(args, fit.to_dict(),
         f"c_t = alpha f^beta fitted to {fit.n} points ({fit.f_min:g}-{fit.f_max:g} Hz): "
         f"alpha = {fit.alpha:.6g} ± {fit.alpha_stderr:.3g}, beta = {fit.beta:.5g} ± "
         f"{fit.beta_stderr:.3g}; R² (log-log) {fit.r_squared:.5f}, RMS log error "
         f"{fit.rms_log_error:.3g}, largest relative error {fit.max_rel_error:.3g}\n"
         f"use: --set alpha={fit.alpha:.6g} --set beta={fit.beta:.6g} "
         f"--set f_min={fit.f_min:g} --set f_max={fit.f_max:g}")


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("harmonic", help="steady-state response to a sine road")
    sp.add_argument("--freq", type=float, required=True, help="excitation frequency [Hz]")
    sp.add_argument("--cs", type=float, help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--amplitude", type=float, default=0.015, help="road amplitude [m]")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_harmonic)

    sp = sub.add_parser("sweep", help="evaluate the harmonic model over a grid, write CSV/NPZ")
    sp.add_argument("--freq", required=True, help="frequencies [Hz]: start:stop:count or a,b,c")
    sp.add_argument("--cs", help="damper values [N·s/m]: start:stop:count or a,b,c")
    sp.add_argument("--vary", action="append", metavar="KEY=VALUES",
                    help="sweep any parameter, e.g. k_s=10000:20000:5 (repeatable)")
    sp.add_argument("--amplitude", type=float, default=0.015, help="road amplitude [m]")
    sp.add_argument("--out", required=True, help="output file, .csv or .npz")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_sweep)

    sp = sub.add_parser("params", help="show, save or compare parameter sets")
    sp.add_argument("action", choices=("show", "save", "diff"))
    sp.add_argument("out", nargs="?", metavar="FILE.toml",
                    help="with save: the file to write; with diff: the set to compare with")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_params)

    sp = sub.add_parser("tire-fit", help="fit the tire law c_t = alpha f^beta to measurements")
    sp.add_argument("data", metavar="FILE.csv", help="columns frequency_hz and c_t [N·s/m]")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_tire_fit)
