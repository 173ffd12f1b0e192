"""The model commands: harmonic, sweep, params, tire-fit."""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import (
    AMPLITUDE,
    DAMPING,
    FREQUENCY,
    MAX_LABELLED_SWEEP_POINTS,
    MAX_SWEEP_POINTS,
    SPEED,
    SWEEP_CHUNK,
    SWEEP_CSV_BYTES_PER_POINT,
    SWEEP_NPZ_BYTES_PER_POINT,
    check_budget,
)
from ..model import params as params_mod
from ._common import (
    JSON_HELP,
    add_model_options,
    add_params_options,
    emit,
    load_params,
    load_vehicle,
    output_path,
    parse_values,
    path_type,
    real,
)


# --- harmonic --------------------------------------------------------------------------------
def _cmd_harmonic(args):
    from ..response.harmonic import ETA_UNDEFINED, harmonic_response

    if args.model != "quarter" or args.preset is not None:
        return _harmonic_vehicle(args)
    p = load_params(args, c_s=("--cs", args.cs))
    res = harmonic_response(p, args.freq, amplitude=args.amplitude, policy=args.tire_policy,
                            solver=args.solver)
    d = res.to_dict()
    d["solver"] = args.solver
    lines = [f"harmonic response at f = {args.freq:g} Hz, Z = {args.amplitude:g} m, "
             f"c_s = {p.c_s:g} N·s/m ({p.name}; {args.solver} solver)"]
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


def _harmonic_vehicle(args):
    """``harmonic --model half|full|quarter_seat``: the general solver, per element."""
    from ..model import harmonic_general
    from ..model.general import static_wheel_load

    m = load_vehicle(args, c_s=("--cs", args.cs))
    r = harmonic_general(m, args.freq, args.amplitude, speed=args.speed,
                         policy=args.tire_policy)
    d = r.to_dict()
    d["static_wheel_load"] = {t.name: static_wheel_load(m, t) for t in m.tires()}
    d["lift_off"] = {t.name: bool(r.tire_force(t.name) >= d["static_wheel_load"][t.name])
                     for t in m.tires()}
    lines = [f"harmonic road wave at f = {args.freq:g} Hz, Z = {args.amplitude:g} m"
             + (f", v = {args.speed:g} m/s" if args.speed else "")
             + f": model {m.name} ({m.preset})"]
    lines.append(f"  {'element':16s} {'mean power [W]':>15s}")
    for e in m.elements:  # springs store energy and dissipate none: not listed
        if e.kind != "spring":
            lines.append(f"  {e.name:16s} {d['power'][e.name]:15.6g}")
    lines += [f"  motors {d['p_motor']:.6g} W, hydraulic dampers {d['p_damper']:.6g} W, tires "
              f"{d['p_tire']:.6g} W; from the road {d['p_in']:.6g} W; eta {d['eta']:.4f}",
              f"  comfort: acceleration amplitude at {m.comfort_dof} "
              f"{d['comfort_acceleration']:.4g} m/s^2"]
    for t in m.tires():
        static = d["static_wheel_load"][t.name]
        lines.append(f"  {t.name:16s} dynamic load {d['tire_load'][t.name]:10.4g} N, "
                     f"force {d['tire_force'][t.name]:10.4g} N of a static {static:.4g} N"
                     + ("  LIFT-OFF" if d["lift_off"][t.name] else ""))
    emit(args, d, "\n".join(lines))


# --- sweep -----------------------------------------------------------------------------------
def _sweep_vehicle(args):
    """``sweep --model NAME``: the general solver over frequency x the model's parameters."""
    from ..io.fileio import write_csv_chunks
    from ..model import harmonic_general

    m = load_vehicle(args)
    out = output_path(args.out, (".csv", ".nc", ".parquet"))
    if args.cs is not None:
        raise RegensusInputError(f"--cs sweeps the quarter car's c_s; for --model {m.name} use "
                                 "--vary c_s_front=... (or the corner's name)")
    freq = parse_values(args.freq, "--freq", "Hz", FREQUENCY)
    sweeps: dict = {}
    for spec in args.vary or []:
        key, sep, values = spec.partition("=")
        key = key.strip()
        if not sep or key not in m.values:
            raise RegensusInputError(f"--vary {spec!r}: expected KEY=VALUES with KEY a "
                                     f"parameter of the {m.name} model: {', '.join(m.values)}")
        if key in sweeps:
            raise RegensusInputError(f"--vary {key} is given twice; give it once")
        sweeps[key] = parse_values(values, f"--vary {key}", "SI")
        m.replace(**{key: sweeps[key]})  # each value validated before the work
    axes = [freq] + list(sweeps.values())
    points = int(np.prod([float(a.size) for a in axes]))
    size_gb = MAX_SWEEP_POINTS * SWEEP_CSV_BYTES_PER_POINT / 1e9
    check_budget(points, MAX_SWEEP_POINTS / 10, "sweep points of a vehicle model",
                 f"at most {MAX_SWEEP_POINTS // 10} (about {size_gb / 10:.1f} GB of CSV)")
    if out.suffix.lower() in (".nc", ".parquet"):
        limit = MAX_LABELLED_SWEEP_POINTS // 10
        check_budget(points, limit, "sweep points of a vehicle model",
                     f"at most {limit} points in NetCDF or Parquet (the labelled grid, every "
                     "element and DOF, is held in memory); use .csv, which is written in chunks")
        n = len(axes)
        grid = [a.reshape((-1,) + (1,) * (n - 1 - i)) for i, a in enumerate(axes)]
        q = m.replace(**dict(zip(sweeps, grid[1:]))) if sweeps else m
        r = harmonic_general(q, grid[0], args.amplitude, speed=args.speed,
                             policy=args.tire_policy)
        return _write_labelled(args, r, out, points, {"frequency": freq.size,
                                                      **{k: v.size for k, v in sweeps.items()}})
    shape = tuple(a.size for a in axes)
    tires = [t.name for t in m.tires()]
    dissipative = [e.name for e in m.elements if e.kind != "spring"]
    names = (["frequency [Hz]"] + [f"{k} [{m.fields()[k].unit}]" for k in sweeps]
             + [f"{e} [W]" for e in dissipative]
             + ["p_motor [W]", "p_damper [W]", "p_tire [W]", "p_in [W]", "eta [1]",
                "comfort_acc_peak [m/s^2]"] + [f"{t}_load_peak [N]" for t in tires])
    chunk = max(1, SWEEP_CHUNK // 16)

    def chunks():
        for lo in range(0, points, chunk):
            idx = np.unravel_index(np.arange(lo, min(points, lo + chunk)), shape)
            vals = [a[i] for a, i in zip(axes, idx)]
            q = m.replace(**dict(zip(sweeps, vals[1:]))) if sweeps else m
            r = harmonic_general(q, vals[0], args.amplitude, speed=args.speed,
                                 policy=args.tire_policy)
            n = vals[0].shape
            cols = list(vals) + [np.broadcast_to(r.power[e], n) for e in dissipative]
            cols += [np.broadcast_to(x, n) for x in (r.p_motor, r.p_damper, r.p_tire, r.p_in,
                                                     r.eta, r.acceleration(m.comfort_dof))]
            cols += [np.broadcast_to(r.tire_load(t), n) for t in tires]
            yield cols

    write_csv_chunks(out, names, chunks(), notes=[
        f"regensus sweep of the {m.name} car ({m.preset}) over "
        f"{' x '.join(['frequency'] + list(sweeps))}; amplitude {args.amplitude:g} m"
        + (f", speed {args.speed:g} m/s" if args.speed else "")],
        meta={"model": m.name, "preset": m.preset, "parameters": dict(m.values),
              "amplitude_m": args.amplitude, "speed_m_per_s": args.speed,
              "axes": ["frequency"] + list(sweeps)})
    emit(args, {"file": str(out), "points": points, "model": m.name},
         f"wrote {points} points of the {m.name} car to {out}")


def _cmd_sweep(args):
    from ..io.fileio import write_csv_chunks, write_npz
    from ..response.harmonic import HarmonicResponse, harmonic_response

    if args.model != "quarter" or args.preset is not None:
        return _sweep_vehicle(args)
    p = load_params(args)
    out = output_path(args.out, (".csv", ".npz", ".nc", ".parquet"))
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
    if out.suffix.lower() in (".nc", ".parquet"):
        check_budget(points, MAX_LABELLED_SWEEP_POINTS, "sweep points",
                     f"at most {MAX_LABELLED_SWEEP_POINTS} points in NetCDF or Parquet (the "
                     "labelled grid is held in memory); use .csv, which is written in chunks")
        return _sweep_labelled(args, p, freq, sweeps, out, points)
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
        write_csv_chunks(out, names, chunks(), notes=[
            f"regensus sweep over {' x '.join(['frequency'] + list(sweeps))}; "
            f"parameter set {p.name}; amplitude {args.amplitude:g} m",
        ], meta={"model": "quarter", "parameters": p.to_dict(), "amplitude_m": args.amplitude,
                 "axes": ["frequency"] + list(sweeps)})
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


def _sweep_labelled(args, p, freq, sweeps, out, points):
    """``sweep --out FILE.nc|FILE.parquet``: the labelled grid, through xarray or pandas."""
    from ..response.harmonic import sweep

    r = sweep(p, freq, amplitude=args.amplitude, policy=args.tire_policy, **sweeps)
    _write_labelled(args, r, out, points, {"frequency": freq.size,
                                           **{k: v.size for k, v in sweeps.items()}})


def _write_labelled(args, result, out, points, axes):
    """Write a labelled result as NetCDF (its dataset) or Parquet (its tidy frame)."""
    from ..io.fileio import write_netcdf, write_parquet

    if out.suffix.lower() == ".nc":
        ds = result.to_xarray()
        ds.attrs["regensus_command"] = "sweep"
        write_netcdf(out, ds)
    else:
        write_parquet(out, result.to_dataframe())
    emit(args, {"file": str(out), "points": points, "axes": axes},
         f"wrote {points} points to {out}")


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
    from ..model.tire import fit_tire_damping, load_tire_data

    f, c = load_tire_data(args.data)
    fit = fit_tire_damping(f, c)
    emit(args, fit.to_dict(),
         f"c_t = alpha f^beta fitted to {fit.n} points ({fit.f_min:g}-{fit.f_max:g} Hz): "
         f"alpha = {fit.alpha:.6g} ± {fit.alpha_stderr:.3g}, beta = {fit.beta:.5g} ± "
         f"{fit.beta_stderr:.3g}; R² (log-log) {fit.r_squared:.5f}, RMS log error "
         f"{fit.rms_log_error:.3g}, largest relative error {fit.max_rel_error:.3g}\n"
         f"use: --set alpha={fit.alpha:.6g} --set beta={fit.beta:.6g} "
         f"--set f_min={fit.f_min:g} --set f_max={fit.f_max:g}")


# --- model -----------------------------------------------------------------------------------
def _cmd_model(args):
    from ..model import model_names
    from ..model.vehicles import preset_names

    if args.action == "list":
        rows = [{"model": n, "presets": list(preset_names(n))} for n in model_names()]
        emit(args, {"models": rows},
             "\n".join(f"  {r['model']:13s} presets: {', '.join(r['presets'])}" for r in rows))
        return
    if args.name is None:
        raise RegensusInputError(f"model {args.action} needs a model name: "
                                 f"{', '.join(model_names())}")
    args.model = args.name
    m = load_vehicle(args)
    if args.action == "show":
        fields = m.fields()
        d = {"model": m.name, "title": m.title, "preset": m.preset, "source": m.source,
             "dofs": list(m.dofs), "inputs": list(m.inputs), "comfort_dof": m.comfort_dof,
             "parameters": {k: {"value": v, "unit": fields[k].unit,
                                "description": fields[k].description,
                                "allowed": list(fields[k].bounds),
                                "source": m.sources.get(k, "")} for k, v in m.values.items()}}
        fn, zeta = m.modes()
        d["modes"] = {"frequency": fn.tolist(), "damping_ratio": zeta.tolist(),
                      "units": {"frequency": "Hz", "damping_ratio": "1"}}
        text = m.table() + "\n" + m.sketch + "\n  modes: " + ", ".join(
            f"{a:.3g} Hz (zeta {b:.2f})" for a, b in zip(fn, zeta))
        emit(args, d, text)
        return
    from ..model.statespace import export

    if not args.out:
        raise RegensusInputError("model export needs --out FILE.npz or FILE.mat")
    out = output_path(args.out, (".npz", ".mat"))
    export(m, out, args.format, frequency=args.ct_frequency, policy=args.tire_policy)
    emit(args, {"file": str(out), "model": m.name},
         f"wrote the state space of {m.name} ({m.preset}; c_t held at {args.ct_frequency:g} Hz) "
         f"to {out}")


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("model", help="the vehicle models: list, show a model, export A B C D")
    sp.add_argument("action", choices=("list", "show", "export"))
    sp.add_argument("name", nargs="?", help="quarter, quarter_seat, half or full")
    sp.add_argument("--preset", help="a preset of the model (default: its own)")
    sp.add_argument("--out", type=path_type, help="with export: FILE.npz or FILE.mat")
    sp.add_argument("--format", choices=("npz", "mat"), help="export format (default: the "
                    "file's extension)")
    sp.add_argument("--ct-frequency", type=real("Hz", FREQUENCY), default=10.0,
                    help="frequency at which the tire law is held in the state space "
                    "[Hz] (default 10)")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_model)

    sp = sub.add_parser("harmonic", help="steady-state response to a sine road")
    sp.add_argument("--freq", type=real("Hz", FREQUENCY), required=True,
                    help="excitation frequency [Hz]")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING), help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    sp.add_argument("--solver", default="closed", choices=("closed", "general"),
                    help="the quarter car's closed form or the general solver (default closed)")
    sp.add_argument("--speed", type=real("m/s", SPEED),
                    help="vehicle speed [m/s]: the rear wheels see the road later (half, full)")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_harmonic)

    sp = sub.add_parser("sweep", help="evaluate the harmonic model over a grid, write CSV/NPZ")
    sp.add_argument("--freq", required=True, help="frequencies [Hz]: start:stop:count or a,b,c")
    sp.add_argument("--cs", help="damper values [N·s/m]: start:stop:count or a,b,c")
    sp.add_argument("--vary", action="append", metavar="KEY=VALUES",
                    help="sweep any parameter over values in its SI unit, e.g. k_s=10000:20000:5 "
                         "[N/m] (repeatable)")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    sp.add_argument("--out", required=True, type=path_type,
                    help="output file: .csv (with a .csv.json sidecar), .npz, .nc (NetCDF) "
                         "or .parquet")
    sp.add_argument("--speed", type=real("m/s", SPEED),
                    help="vehicle speed [m/s] (half and full cars)")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_sweep)

    sp = sub.add_parser("params", help="show, save or compare parameter sets")
    sp.add_argument("action", choices=("show", "save", "diff"))
    sp.add_argument("out", nargs="?", metavar="FILE.toml",
                    help="with save: the file to write; with diff: the set to compare with")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_params)

    sp = sub.add_parser("tire-fit", help="fit the tire law c_t = alpha f^beta to measurements")
    sp.add_argument("data", metavar="FILE.csv", type=path_type,
                    help="columns frequency_hz (or 'frequency [Hz]') and c_t [N·s/m]")
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_tire_fit)
