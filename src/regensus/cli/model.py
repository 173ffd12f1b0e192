"""The model commands: harmonic, sweep, params, tire-fit."""

from __future__ import annotations

import numpy as np

from .. import params as params_mod
from ..errors import RegensusInputError
from ..limits import (
    AMPLITUDE,
    DAMPING,
    FREQUENCY,
    MAX_SWEEP_POINTS,
    SWEEP_CHUNK,
    SWEEP_CSV_BYTES_PER_POINT,
    SWEEP_NPZ_BYTES_PER_POINT,
    check_budget,
)
from ._common import (
    add_params_options,
    emit,
    load_params,
    output_path,
    parse_values,
    path_type,
    real,
)


# --- harmonic --------------------------------------------------------------------------------
def _cmd_harmonic(args):
    from ..harmonic import ETA_UNDEFINED, harmonic_response

    p = load_params(args, c_s=("--cs", args.cs))
    res = harmonic_response(p, args.freq, amplitude=args.amplitude, policy=args.tire_policy)
    d = res.to_dict()
    lines = [f"harmonic response at f = {args.freq:g} Hz, Z = {args.amplitude:g} m, "
             f"c_s = {p.c_s:g} N·s/m ({p.name})"]
    for k in res.KEYS:
        if k in ("frequency", "amplitude"):
            continue
        value = f"{d[k]:14.6g}" if np.isfinite(d[k]) else f"{'undefined':>14s}"
        lines.append(f"  {k:20s} {value}  [{res.UNITS[k]}]")
    if not res.eta_defined:
        lines.append(f"  note: {ETA_UNDEFINED}")
    if p.R_L == 0:
        lines.append("  note: R_L = 0, the coil is closed on itself: all of p_electric heats the "
                     "motor's own coil (p_load = 0); set R_L > 0 to harvest")
    if res.lift_off:
        lines.append(f"  WARNING: wheel lift-off: the dynamic tire force peak "
                     f"{res.tire_force_peak:.4g} N reaches the static wheel load "
                     f"{res.static_wheel_load:.4g} N; the linear model no longer holds")
    emit(args, d, "\n".join(lines))


# --- sweep -----------------------------------------------------------------------------------
def _cmd_sweep(args):
    from ..fileio import write_csv_chunks, write_npz
    from ..harmonic import HarmonicResponse, harmonic_response

    p = load_params(args)
    out = output_path(args.out, (".csv", ".npz"))
    freq = parse_values(args.freq, "--freq", "Hz", FREQUENCY)
    sweeps: dict[str, np.ndarray] = {}
    fixed = set()
    for s in args.set or []:
        fixed.add(s.partition("=")[0].strip())
    for spec in args.vary or []:
        if "=" not in spec:
            raise RegensusInputError(f"--vary {spec!r}: expected KEY=VALUES, e.g. c_s=200:2000:10")
        key, _, values = spec.partition("=")
        key = key.strip()
        if key not in params_mod.FIELD_BY_NAME:
            raise RegensusInputError(
                f"--vary: unknown key {key!r}; valid keys: {', '.join(params_mod.NAMES)}"
            )
        if key in sweeps:
            raise RegensusInputError(f"--vary {key} is given twice; give it once")
        sweeps[key] = parse_values(values, f"--vary {key}", params_mod.FIELD_BY_NAME[key].unit)
    if args.cs is not None:
        if "c_s" in sweeps:
            raise RegensusInputError("--cs and --vary c_s both sweep c_s; give one")
        sweeps["c_s"] = parse_values(args.cs, "--cs", "N·s/m")
    both = sorted(fixed & set(sweeps))
    if both:
        raise RegensusInputError(f"--set {both[0]} and a sweep of {both[0]} contradict; give one")
    for k, v in sweeps.items():  # each value validated once, before the work
        p.replace(**{k: v})
    axes = [freq] + list(sweeps.values())
    points = int(np.prod([float(a.size) for a in axes]))
    is_csv = out.suffix.lower() == ".csv"
    per_point = SWEEP_CSV_BYTES_PER_POINT if is_csv else SWEEP_NPZ_BYTES_PER_POINT
    size_gb = MAX_SWEEP_POINTS * per_point / 1e9
    check_budget(points, MAX_SWEEP_POINTS, "sweep points",
                 f"at most {MAX_SWEEP_POINTS} points (about {size_gb:.1f} GB of "
                 f"{'CSV' if is_csv else 'NPZ'}); split the sweep, or use the Python API, "
                 "which broadcasts without writing every point")
    shape = tuple(a.size for a in axes)
    names = ["frequency [Hz]"] + [f"{k} [{params_mod.FIELD_BY_NAME[k].unit}]" for k in sweeps]
    names += [f"{k} [{HarmonicResponse.UNITS[k]}]" for k in HarmonicResponse.KEYS
              if k != "frequency"]

    def chunks():
        for lo in range(0, points, SWEEP_CHUNK):
            idx = np.unravel_index(np.arange(lo, min(points, lo + SWEEP_CHUNK)), shape)
            vals = [a[i] for a, i in zip(axes, idx)]
            q = p.replace(**dict(zip(sweeps, vals[1:]))) if sweeps else p
            r = harmonic_response(q, vals[0], amplitude=args.amplitude, policy=args.tire_policy)
            cols = list(vals)
            cols += [np.broadcast_to(getattr(r, k), vals[0].shape)
                     for k in HarmonicResponse.KEYS if k != "frequency"]
            yield cols

    if is_csv:
        write_csv_chunks(out, names, chunks(), header_comment=[
            f"regensus sweep over {' x '.join(['frequency'] + list(sweeps))}; "
            f"parameter set {p.name}; amplitude {args.amplitude:g} m",
        ])
    else:
        arrays = {n.split(" ")[0]: np.empty(points) for n in names}
        lo = 0
        for cols in chunks():
            n = cols[0].size
            for a, c in zip(arrays.values(), cols):
                a[lo:lo + n] = c
            lo += n
        write_npz(out, {**{k: v.reshape(shape) for k, v in arrays.items()},
                        "axes": np.array(["frequency"] + list(sweeps))})
    summary = {"file": str(out), "points": points,
               "axes": {"frequency": freq.size, **{k: v.size for k, v in sweeps.items()}}}
    emit(args, summary, f"wrote {points} points to {out}")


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

    cols = read_numeric_columns(args.data, "tire data file", ("frequency_hz", "c_t"),
                                aliases={"frequency_hz": ("frequency [Hz]",),
                                         "c_t": ("c_t [N·s/m]", "c_t_Ns_per_m")})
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
    sp.add_argument("--freq", type=real("Hz", FREQUENCY), required=True,
                    help="excitation frequency [Hz]")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING), help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_harmonic)

    sp = sub.add_parser("sweep", help="evaluate the harmonic model over a grid, write CSV/NPZ")
    sp.add_argument("--freq", required=True, help="frequencies [Hz]: start:stop:count or a,b,c")
    sp.add_argument("--cs", help="damper values [N·s/m]: start:stop:count or a,b,c")
    sp.add_argument("--vary", action="append", metavar="KEY=VALUES",
                    help="sweep any parameter, e.g. k_s=10000:20000:5 (repeatable)")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    sp.add_argument("--out", required=True, type=path_type, help="output file, .csv or .npz")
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
    sp.add_argument("data", metavar="FILE.csv", type=path_type,
                    help="columns frequency_hz (or 'frequency [Hz]') and c_t [N·s/m]")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_tire_fit)
