"""The harmonic commands: ``harmonic`` (one frequency) and ``sweep`` (a grid, to a file)."""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError
from ..io.glossary import OUTPUTS
from ..io.limits import (
    AMPLITUDE,
    DAMPING,
    FREQUENCY,
    MAX_LABELLED_SWEEP_POINTS,
    MAX_SWEEP_POINTS,
    SWEEP_CHUNK,
    SWEEP_CSV_BYTES_PER_POINT,
    check_budget,
)
from ._common import (
    JSON_HELP,
    add_model_options,
    add_speed,
    emit,
    fmt,
    model_from_args,
    output_path,
    parse_values,
    path_type,
    real,
    speed_of,
)


def _cmd_harmonic(args):
    from ..response.harmonic import ETA_UNDEFINED, KEYS, harmonic

    m = model_from_args(args, c_s=("--cs", args.cs))
    speed = speed_of(args)
    r = harmonic(m, args.frequency, amplitude=args.amplitude, speed=speed, solver=args.solver,
                 policy=args.policy)
    d = r.to_dict()
    lines = [f"harmonic road at f = {args.frequency:g} Hz, Z = {args.amplitude:g} m"
             + (f", v = {speed:g} m/s" if speed else "")
             + f": the {m.name} model ({m.describe()}; {r.method})"]
    for k in KEYS:
        lines.append(f"  {k:20s} {fmt(d[k], '14.6g'):>14s}  [{OUTPUTS[k][0]}]")
    if len(r.power) > 3:
        lines.append(f"  {'element':20s} {'mean power [W]':>14s}")
        lines += [f"  {k:20s} {v:14.6g}" for k, v in d["power"].items()]
    for t in m.tires():
        static = d["static_wheel_load"][t.name]
        lift = d["tire_force"][t.name] >= static
        lines.append(f"  {t.name:20s} dynamic load {d['tire_load'][t.name]:10.4g} N, force "
                     f"{d['tire_force'][t.name]:10.4g} N of a static {static:.4g} N"
                     + ("  LIFT-OFF: the linear model no longer holds" if lift else ""))
    if not r.eta_defined:
        lines.append(f"  note: {ETA_UNDEFINED}")
    if np.all(np.asarray(d["p_load"]) == 0):
        lines.append("  note: R_L = 0, the coils are closed on themselves: all of p_electric "
                     "heats the motors' own coils (p_load = 0); set R_L > 0 to harvest")
    emit(args, d, "\n".join(lines))


def _axes(args, m):
    """The sweep's axes: ``--frequency`` first, then ``--cs`` and each ``--vary``, each checked
    against the model before any work."""
    freq = parse_values(args.frequency, "--frequency", "Hz", FREQUENCY)
    sweeps: dict = {}
    specs = [("c_s", args.cs, "--cs")] if args.cs is not None else []
    for spec in args.vary or []:
        key, sep, values = spec.partition("=")
        if not sep:
            raise RegensusInputError(f"--vary {spec!r}: expected KEY=VALUES, e.g. "
                                     "c_s=200:2000:10")
        specs.append((key.strip(), values, f"--vary {key.strip()}"))
    fixed = {s.partition("=")[0].strip() for s in args.set or []}
    for key, values, option in specs:
        keys = m.keys_of(key)  # the model's parameter (or a shorthand), or refused
        if key in sweeps:
            raise RegensusInputError(f"{option}: {key} is swept twice; give it once")
        if key in fixed or set(keys) & fixed:
            raise RegensusInputError(f"--set {key} and a sweep of {key} contradict; give one")
        unit = m.fields()[keys[0]].unit
        sweeps[key] = parse_values(values, option, unit)
        m.replace(**{key: sweeps[key]})  # each value validated before the work
    return freq, sweeps


def _columns(m):
    """The sweep's output columns: the glossary's totals, then each element's power and,
    where there are several, each tire's load."""
    from ..response.harmonic import KEYS

    cols = [(k, OUTPUTS[k][0]) for k in KEYS]
    cols += [(f"power.{e.name}", "W") for e in m.elements if e.kind != "spring"]
    if len(m.tires()) > 1:
        cols += [(f"tire_load.{t.name}", "N") for t in m.tires()]
    return cols


def _values(r, key, shape):
    if key.startswith("power."):
        return np.broadcast_to(r.power[key.split(".", 1)[1]], shape)
    if key.startswith("tire_load."):
        return np.broadcast_to(r.tire_load(key.split(".", 1)[1]), shape)
    return np.broadcast_to(getattr(r, key), shape)


def _cmd_sweep(args):
    from ..io.fileio import write_csv_chunks, write_npz
    from ..model import quarter
    from ..response.harmonic import harmonic, sweep

    m = model_from_args(args)
    out = output_path(args.out, (".csv", ".npz", ".nc", ".parquet"))
    freq, sweeps = _axes(args, m)
    speed = speed_of(args)
    axes = [freq] + list(sweeps.values())
    points = int(np.prod([float(a.size) for a in axes]))
    weight = 1.0 if quarter.fast(m, args.solver) else (len(m.dofs) / 2.0) ** 2
    if out.suffix.lower() in (".nc", ".parquet"):
        check_budget(points * weight, MAX_LABELLED_SWEEP_POINTS, "sweep points (weighted by "
                     "the model's size)", f"at most {MAX_LABELLED_SWEEP_POINTS} in NetCDF or "
                     "Parquet (the labelled grid is held in memory); use .csv, which is written "
                     "in chunks")
        r = sweep(m, freq, amplitude=args.amplitude, speed=speed, solver=args.solver,
                  policy=args.policy, **sweeps)
        from ..io.fileio import write_netcdf, write_parquet

        if out.suffix.lower() == ".nc":
            ds = r.to_xarray()
            ds.attrs["regensus_command"] = "sweep"
            write_netcdf(out, ds)
        else:
            write_parquet(out, r.to_dataframe())
    else:
        size_gb = MAX_SWEEP_POINTS * SWEEP_CSV_BYTES_PER_POINT / 1e9
        check_budget(points * weight, MAX_SWEEP_POINTS, "sweep points (weighted by the "
                     "model's size)", f"at most {MAX_SWEEP_POINTS} (about {size_gb:.1f} GB of "
                     "CSV); split the sweep, or use the Python API, which broadcasts without "
                     "writing every point")
        shape = tuple(a.size for a in axes)
        cols = _columns(m)
        units = {k: m.fields()[m.keys_of(k)[0]].unit for k in sweeps}
        names = ["frequency [Hz]"] + [f"{k} [{units[k]}]" for k in sweeps] + \
            [f"{k} [{u}]" for k, u in cols]
        step = max(1, int(SWEEP_CHUNK / weight))

        def chunks():
            for lo in range(0, points, step):
                idx = np.unravel_index(np.arange(lo, min(points, lo + step)), shape)
                vals = [a[i] for a, i in zip(axes, idx)]
                q = m.replace(**dict(zip(sweeps, vals[1:])))
                r = harmonic(q, vals[0], amplitude=args.amplitude, speed=speed,
                             solver=args.solver, policy=args.policy)
                yield list(vals) + [_values(r, k, vals[0].shape) for k, _ in cols]

        meta = {"model": m.name, "preset": m.preset, "parameters": dict(m.values),
                "amplitude_m": args.amplitude, "speed_m_per_s": speed,
                "axes": ["frequency"] + list(sweeps)}
        if out.suffix.lower() == ".csv":
            write_csv_chunks(out, names, chunks(), notes=[
                f"regensus sweep of the {m.name} model ({m.describe()}) over "
                f"{' x '.join(['frequency'] + list(sweeps))}; amplitude {args.amplitude:g} m"
                + (f", speed {speed:g} m/s" if speed else "")], meta=meta)
        else:
            arrays = {n.split(" ")[0]: np.empty(points) for n in names}
            lo = 0
            for part in chunks():
                n = part[0].size
                for a, c in zip(arrays.values(), part):
                    a[lo:lo + n] = c
                lo += n
            write_npz(out, {**{k: v.reshape(shape) for k, v in arrays.items()},
                            "axes": np.array(["frequency"] + list(sweeps))})
    summary = {"file": str(out), "points": points, "model": m.name,
               "axes": {"frequency": freq.size, **{k: v.size for k, v in sweeps.items()}}}
    emit(args, summary, f"wrote {points} points of the {m.name} model to {out}")


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("harmonic", help="steady-state response to a sine road")
    sp.add_argument("--frequency", type=real("Hz", FREQUENCY), required=True,
                    help="excitation frequency [Hz]")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING),
                    help="damper coefficient c_s [N·s/m] (of every suspension)")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    add_speed(sp)
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="the model's fast path (the quarter car's closed form) or the general "
                    "solve")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_harmonic)

    sp = sub.add_parser("sweep", help="the harmonic response over a grid, written to a file")
    sp.add_argument("--frequency", required=True,
                    help="frequencies [Hz]: start:stop:count or a,b,c")
    sp.add_argument("--cs", help="dampers [N·s/m] (every suspension's): start:stop:count or "
                    "a,b,c")
    sp.add_argument("--vary", action="append", metavar="KEY=VALUES",
                    help="sweep any parameter over values in its SI unit, e.g. k_s=10000:20000:5 "
                    "[N/m] (repeatable)")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    add_speed(sp)
    sp.add_argument("--out", required=True, type=path_type,
                    help="output file: .csv (with a .csv.json sidecar), .npz, .nc (NetCDF) "
                    "or .parquet")
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="the model's fast path or the general solve")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_sweep)
