"""The ``regensus`` command: a thin layer over the public API.

Every subcommand validates its input and, on bad input, prints one line to stderr and exits
with status 2 (no traceback, no output file). ``--json`` prints one JSON object on stdout.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import params as params_mod
from .errors import RegensusInputError
from .fileio import staged_directory, to_json

EXIT_BAD_INPUT = 2
#: the largest grid ``regensus sweep`` writes (about 2 GB of CSV)
MAX_SWEEP_POINTS = 10_000_000


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):  # argparse API
        raise RegensusInputError(f"{self.prog}: {message}")


# --- shared option parsing -------------------------------------------------------------------
def parse_values(text: str, what: str, unit: str) -> np.ndarray:
    """Parse ``start:stop:count`` (inclusive, evenly spaced), ``a,b,c`` or a single number."""
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            values = np.linspace(start, stop, max(count, 0))
        else:
            values = np.array([float(v) for v in text.split(",") if v.strip() != ""])
    except ValueError:
        raise RegensusInputError(
            f"{what} {text!r} [{unit}]: expected start:stop:count, a,b,c or a number"
        ) from None
    if ":" in text and values.size == 0:
        raise RegensusInputError(
            f"{what} {text!r}: count must be >= 1 (start:stop:count, [{unit}])"
        )
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise RegensusInputError(f"{what} {text!r} [{unit}]: values must be finite numbers")
    return values


def load_params(args) -> params_mod.Params:
    """The parameter set of ``--params FILE`` (or the paper preset) with ``--set`` applied."""
    p = params_mod.load(args.params) if getattr(args, "params", None) else params_mod.preset()
    changes = dict(params_mod.parse_assignment(s) for s in (getattr(args, "set", None) or []))
    if changes:
        p = p.replace(**changes, name=f"{p.name} with " + ", ".join(
            f"{k}={v:g}" for k, v in changes.items()))
    return p


def add_params_options(sp):
    sp.add_argument("--params", metavar="FILE.toml", help="parameter set (default: the paper)")
    sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="override one parameter, SI units (repeatable)")
    sp.add_argument("--tire-policy", default="warn", choices=("warn", "error", "clamp"),
                    help="tire damping law outside its fitted band (default: warn)")


def emit(args, obj, text: str):
    """Print ``obj`` as JSON with ``--json``, otherwise ``text``."""
    if getattr(args, "json", False):
        print(to_json(obj))
    else:
        print(text)


def output_path(text: str, allowed: Sequence[str]) -> Path:
    path = Path(text)
    if path.suffix.lower() not in allowed:
        raise RegensusInputError(
            f"output file {text!r}: extension must be one of {', '.join(allowed)}"
        )
    if path.exists() and path.is_dir():
        raise RegensusInputError(f"output file {text!r} is a directory")
    return path


# --- harmonic --------------------------------------------------------------------------------
def _cmd_harmonic(args):
    from .harmonic import harmonic_response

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
    from .fileio import write_bytes, write_csv
    from .harmonic import harmonic_response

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


# --- sensitivity -----------------------------------------------------------------------------
def _cmd_sensitivity(args):
    from . import sensitivity as sens
    from .fileio import write_csv

    p = load_params(args)
    if args.samples is not None and args.samples < 8:
        raise RegensusInputError(f"--samples {args.samples}: must be >= 8 (base samples N)")
    ranges = sens.load_ranges(args.ranges) if args.ranges else None
    freq = parse_values(args.freq, "--freq", "Hz") if args.freq else None
    if freq is not None:
        from .tire import check_frequency

        check_frequency(freq, "--freq")
    methods = ("oat", "local", "sobol") if args.method == "all" else (args.method,)
    out = Path(args.out) if args.out else None
    result: dict = {}
    text = []
    oat = local = None
    factors = (0.6, 0.8, 1.0, 1.2, 1.4)
    if args.factors:
        factors = tuple(parse_values(args.factors, "--factors", "1"))
    levels = {}
    for spec in args.levels or []:
        name, sep, vals = spec.partition("=")
        if not sep:
            raise RegensusInputError(f"--levels {spec!r}: expected NAME=v1,v2,... (SI units)")
        levels[name.strip()] = parse_values(vals, f"--levels {name.strip()}", "SI")
    if "oat" in methods or args.method == "all":
        names = tuple(dict.fromkeys(sens.FIG3_PARAMETERS + tuple(levels)))
        oat = sens.one_at_a_time(p, freq, parameters=names, factors=factors, values=levels,
                                 policy=args.tire_policy)
        result["oat"] = oat.to_dict()
        text.append(f"one-at-a-time: {', '.join(oat.levels)} at "
                    f"{', '.join(str(len(v)) for v in oat.levels.values())} levels, "
                    f"{oat.frequency.size} frequencies")
    if "local" in methods or args.method == "all":
        local = sens.local_elasticities(p, freq, policy=args.tire_policy)
        result["local"] = local.to_dict()
        text.append("local elasticities of eta (mean over 0.5-2 Hz | 8-12 Hz):")
        f = local.frequency
        for name, v in local.elasticity["eta"].items():
            lo = np.mean(v[(f >= 0.5) & (f <= 2)]) if np.any((f >= 0.5) & (f <= 2)) else np.nan
            hi = np.mean(v[(f >= 8) & (f <= 12)]) if np.any((f >= 8) & (f <= 12)) else np.nan
            text.append(f"  {name:6s} {lo:+9.4f} | {hi:+9.4f}")
    if "sobol" in methods:
        sob = sens.sobol_indices(p, ranges, freq, samples=args.samples or 1024, seed=args.seed,
                                 band_average=args.band_average, policy=args.tire_policy)
        result["sobol"] = sob.to_dict()
        text.append(f"Sobol total indices of eta (N = {sob.samples}, seed {sob.seed}):")
        for j, lab in enumerate(sob.labels):
            cells = " ".join(f"{n}={sob.ST['eta'][j, i]:.3f}" for i, n in enumerate(sob.names))
            text.append(f"  {lab if isinstance(lab, str) else f'{lab:.3g} Hz'}: {cells}")
    if oat is not None and local is not None:
        result["claims"] = sens.paper_claims(oat, local)
        text.append("the paper's claims, as computed:")
        for c in result["claims"]["claims"].values():
            text.append(f"  [{'true ' if c['holds'] else 'FALSE'}] {c['claim']}")
    if out is not None:
        with staged_directory(out) as stage:
            from . import plots

            if oat is not None:
                write_csv(stage / "sensitivity_oat.csv", oat.columns())
                plots.save(plots.oat_figure(oat), stage / "fig3_oat.png")
            if local is not None:
                write_csv(stage / "sensitivity_local.csv", local.columns())
                for output, name in (("eta", "elasticity_heatmap.png"),
                                     ("body_acc_rms", "elasticity_heatmap_body_acc.png"),
                                     ("tire_load_rms", "elasticity_heatmap_tire_load.png")):
                    plots.save(plots.elasticity_heatmap(local, output), stage / name)
            if "sobol" in result:
                write_csv(stage / "sensitivity_sobol.csv", sob.columns(),
                          header_comment=[f"seed {sob.seed}, N {sob.samples}"])
                plots.save(plots.sobol_figure(sob), stage / "sobol_indices.png")
            text.append(f"wrote CSV and figures to {out}")
    if args.json and len(methods) == 1:
        result = {**result[methods[0]], **({"claims": result["claims"]} if "claims" in result
                                           else {})}
    emit(args, result, "\n".join(text))


# --- optimize --------------------------------------------------------------------------------
def _parse_bounds(texts) -> dict:
    """``--bounds LO:HI`` (for c_s) or ``--bounds NAME=LO:HI`` (any design variable)."""
    from .objective import DESIGN_VARIABLES, check_bounds

    out = {}
    for text in texts:
        name, _, rng = text.rpartition("=")
        name = name.strip() or "c_s"
        if name not in DESIGN_VARIABLES:
            raise RegensusInputError(f"--bounds {text!r}: unknown design variable {name!r}; "
                                     f"available: {', '.join(DESIGN_VARIABLES)}")
        try:
            lo, hi = (float(x) for x in rng.split(":"))
        except ValueError:
            raise RegensusInputError(f"--bounds {text!r}: expected LO:HI or NAME=LO:HI "
                                     "(SI units)") from None
        out[name] = check_bounds((lo, hi), name)
    return out


def _cmd_optimize(args):
    from . import objective as objm
    from . import optimize as opt
    from .fileio import write_csv

    p = load_params(args)
    if args.weights and args.preset:
        raise RegensusInputError("give either --weights or --preset, not both")
    limits = objm.Constraints(
        body_acc_peak=None if args.max_body_acc == 0 else args.max_body_acc,
        tire_load_peak=None if args.max_tire_load == 0 else args.max_tire_load)
    variables = tuple(v.strip() for v in args.vars.split(",") if v.strip())
    bounds = _parse_bounds(args.bounds) if args.bounds else None
    out = Path(args.out) if args.out else None
    if args.schedule:
        from .tire import check_frequency

        f = check_frequency(parse_values(args.schedule, "--schedule", "Hz"), "--schedule")
        w = _weights(args, objm, default=(1.0, 1.0, 1.0))
        sched = opt.damping_schedule(p, f, w, args.form, bounds,
                                     None if args.amplitude is None else args.amplitude,
                                     limits, policy=args.tire_policy)
        text = [f"optimal damper by frequency (weights {w}, form {args.form}):",
                f"{'f [Hz]':>8s} {'c_s* [N·s/m]':>13s} {'eta':>7s} {'a_rms':>8s} "
                f"{'F_rms':>8s} feasible"]
        step = max(1, f.size // 30)
        for i in range(0, f.size, step):
            text.append(f"{f[i]:8.3g} {sched.c_s_opt[i]:13.1f} {sched.eta[i]:7.3f} "
                        f"{sched.body_acc_rms[i]:8.3f} {sched.tire_load_rms[i]:8.1f} "
                        f"{'yes' if sched.feasible[i] else 'NO'}"
                        f"{' (at bound)' if sched.at_bound[i] else ''}")
        if out is not None:
            with staged_directory(out) as stage:
                from . import plots

                write_csv(stage / "damping_schedule.csv", sched.columns())
                plots.save(plots.schedule_figure(sched), stage / "damping_schedule.png")
        emit(args, sched.to_dict(), "\n".join(text))
        return
    if args.freq is None:
        raise RegensusInputError("optimize needs --freq F (or --schedule LO:HI:N)")
    from .tire import check_frequency

    f = check_frequency(parse_values(args.freq, "--freq", "Hz"), "--freq")
    amplitude = 0.015 if args.amplitude is None else args.amplitude
    w = _weights(args, objm, default=objm.WEIGHT_PRESETS["1hz" if f.mean() < 5.5 else "10hz"])
    if args.pareto:
        from . import pareto

        if variables == ("c_s",):
            front = pareto.pareto_front_1d(p, f, (bounds or {}).get("c_s", (50.0, 3000.0)),
                                           amplitude=amplitude, constraints=limits,
                                           policy=args.tire_policy)
        else:
            front = pareto.pareto_front_nsga2(p, f, variables, bounds, seed=args.seed,
                                              generations=args.iterations or 100,
                                              population=args.particles or 100,
                                              amplitude=amplitude, constraints=limits,
                                              policy=args.tire_policy)
        if out is not None:
            with staged_directory(out) as stage:
                from . import plots

                write_csv(stage / "pareto_front.csv", front.columns())
                plots.save(plots.pareto_figure(front), stage / "pareto_front.png")
        emit(args, front.to_dict(),
             f"Pareto front over {', '.join(variables)} at {args.freq} Hz: {front.eta.size} "
             f"non-dominated designs of {front.candidates}; eta {front.eta.min():.3f}-"
             f"{front.eta.max():.3f}" if front.eta.size else "Pareto front: no feasible design")
        return
    settings = {k: v for k, v in (("particles", args.particles),
                                  ("iterations", args.iterations)) if v is not None}
    res = opt.optimize(p, f if f.size > 1 else float(f[0]), w, args.form, args.method, bounds,
                       args.seed, amplitude, limits, variables, args.efficiency,
                       args.tire_policy, **settings)
    text = [f"{res.method} optimum at {args.freq} Hz, Z = {amplitude:g} m",
            f"  objective: {res.objective_text}",
            "  " + ", ".join(f"{v} = {x:.6g}" for v, x in zip(res.variables, res.x_opt))]
    if res.x_exact is not None and res.method == "pso":
        text.append(f"  exact optimum {res.x_exact[0]:.6g}; relative gap in J {res.gap:.2e}")
    text += [f"  eta = {res.eta:.4f}, body_acc_rms = {res.body_acc_rms:.4g} m/s^2, "
             f"tire_load_rms = {res.tire_load_rms:.4g} N, J = {res.objective:.6g}",
             "  feasible: " + ("yes" if res.feasible else
                               "NO - no design in the bounds meets the constraints; least "
                               "violation") + " "
             f"(body_acc_peak {res.body_acc_peak:.3g} m/s^2, tire_load_peak "
             f"{res.tire_load_peak:.4g} N; violation {res.violation:.3g})",
             f"  evaluations: {res.evaluations}, seed: {res.seed}"]
    if out is not None:
        _optimum_figure(p, f, amplitude, res, w, out, args.tire_policy)
        text.append(f"  wrote optimum.json, damper_curve.csv and damper_curve.png to {out}")
    emit(args, res.to_dict(), "\n".join(text))


def _optimum_figure(p, f, amplitude, res, weights, out, policy):
    """Fig. 4 for one case: eta and the weighted comfort / road-holding metric against c_s."""
    from . import plots
    from .fileio import write_csv, write_json
    from .harmonic import harmonic_response

    lo, hi = res.bounds.get("c_s", (50.0, 3000.0))
    cs = np.linspace(lo, hi, 600)
    fixed = {v: x for v, x in zip(res.variables, res.x_opt) if v != "c_s"}
    if "c_eq" in fixed:  # the motor damping as a design variable: the R_L that gives it
        fixed["R_L"] = max(0.0, p.k_e * p.k_f / fixed.pop("c_eq") - p.R_m)
    q = p.replace(**fixed)
    r = harmonic_response(q.replace(c_s=cs[:, None]), f[None, :], amplitude, policy=policy)
    eta = r.eta.mean(axis=1)
    road = weights[2] > weights[1]
    metric = (r.tire_load_rms if road else r.body_acc_rms).mean(axis=1)
    key = "tire_load_rms" if road else "body_acc_rms"
    limit = (res.constraints["tire_load_peak"] if road else res.constraints["body_acc_peak"])
    label = "RMS tire dynamic load [N]" if road else "RMS body acceleration [m/s²]"
    cols = {"c_s [N·s/m]": cs, "eta [1]": eta, f"{key} [{r.UNITS[key]}]": metric}
    with staged_directory(out) as stage:
        write_csv(stage / "damper_curve.csv", cols)
        write_json(stage / "optimum.json", res.to_dict())
        fig = plots.fig4_figure([dict(
            c_s=cs, eta=eta, metric=metric, metric_label=label,
            limit_rms=None if limit is None else limit / np.sqrt(2),
            limit_label="constraint (peak limit / √2)",
            c_opt=res.c_s_exact if res.feasible else None, c_pso=res.c_s_opt,
            title=f"{', '.join(f'{x:g}' for x in f)} Hz, Z = {amplitude:g} m, "
                  f"{res.form} form" + ("" if res.feasible else " - infeasible"))])
        plots.save(fig, stage / "damper_curve.png")


def _weights(args, objm, default):
    if args.preset:
        return objm.weights_for(args.preset)
    if args.weights:
        try:
            values = [float(x) for x in args.weights.split(",")]
        except ValueError:
            raise RegensusInputError(
                f"--weights {args.weights!r}: expected r1,r2,r3 (three numbers >= 0)") from None
        return objm.check_weights(values)
    return default


# --- simulate / bench / compare ---------------------------------------------------------------
def _parse_load(text):
    """``short``, ``resistor:R`` (Ω) or ``supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]]``."""
    from .harvester import Supercap

    kind, _, rest = text.partition(":")
    if kind == "short" and not rest:
        return "short", None
    if kind == "resistor":
        try:
            r = float(rest)
        except ValueError:
            r = float("nan")
        if not (np.isfinite(r) and r >= 0):
            raise RegensusInputError(f"--load {text!r}: expected resistor:R with R >= 0 Ω")
        return "resistor", r
    if kind == "supercap":
        return "supercap", Supercap.parse(rest)
    raise RegensusInputError(f"--load {text!r}: use short, resistor:R or "
                             "supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]]")


def _cmd_simulate(args):
    from . import road as road_mod
    from . import timedomain as td
    from .fileio import write_csv

    p = load_params(args)
    if args.cs is not None:
        p = p.replace(c_s=args.cs)
    kind, load = _parse_load(args.load)
    if not (np.isfinite(args.dt) and args.dt > 0):
        raise RegensusInputError(f"--dt {args.dt:g} s must be > 0")
    if (args.road is None) == (args.road_file is None):
        raise RegensusInputError("give one road: --road SPEC or --road-file FILE.csv")
    if args.road:
        road = road_mod.parse_road(args.road, args.dt)
    else:
        road = road_mod.load_road_csv(args.road_file)
    inductance = args.inductance
    if not (np.isfinite(inductance) and inductance >= 0):
        raise RegensusInputError(f"--inductance {inductance:g} H must be >= 0")
    if kind == "resistor":
        p = p.replace(R_L=load)
    out = Path(args.out) if args.out else None
    if kind == "supercap":
        from .harvester import simulate_supercap_road

        result = simulate_supercap_road(p, road, load, args.dt, args.ct_rule, args.tire_policy,
                                        progress=not args.json, inductance=inductance)
        series = result.pop("series")
        result["load"] = args.load
        if out is not None:
            with staged_directory(out) as stage:
                write_csv(stage / "segments.csv", _segment_columns(result["segments"]))
                write_csv(stage / "time_series.csv", {
                    "t [s]": series["t"], "body_acc [m/s^2]": series["body_acc"],
                    "tire_load [N]": series["tire_load"],
                    "cap_voltage [V]": series["cap_voltage"], "current [A]": series["current"]})
        emit(args, result, _segments_text(result))
        return
    if isinstance(road, list):
        sim = td.simulate_segments(p, road, args.dt, inductance, policy=args.tire_policy)
    else:
        sim = td.simulate_signal(p, road, args.ct_rule, inductance, policy=args.tire_policy)
    energy = sim.energy_totals()
    segs = [{k: v for k, v in s.items()} for s in sim.segments]
    result = {"method": sim.method, "c_s": p.c_s, "load": args.load, "dt": float(sim.t[1] -
                                                                                 sim.t[0]),
              "segments": segs, "energy": energy,
              "energy_balance_relative": energy["balance_residual"] / energy["e_in"]
              if energy["e_in"] else None}
    if out is not None:
        with staged_directory(out) as stage:
            from . import plots

            cols = {"t [s]": sim.t, "z_g [m]": sim.z_g, "z_s [m]": sim.z_s, "z_t [m]": sim.z_t,
                    "body_acc [m/s^2]": sim.body_acc, "tire_load [N]": sim.tire_load,
                    "stroke [m]": sim.stroke, "stroke_velocity [m/s]": sim.stroke_velocity,
                    "p_cs [W]": sim.p_cs, "p_ct [W]": sim.p_ct, "p_out [W]": sim.p_out,
                    "p_in [W]": sim.p_in}
            write_csv(stage / "time_series.csv", cols)
            write_csv(stage / "segments.csv", _segment_columns(segs))
            plots.save(plots.fig5_figure(sim), stage / "fig5_time_domain.png")
    emit(args, result, _segments_text(result))


def _segment_columns(segs):
    keys = [k for k in segs[0] if not isinstance(segs[0][k], (list, dict))]
    return {k: [s[k] for s in segs] for k in keys}


def _segments_text(result):
    lines = [f"{len(result['segments'])} segment(s), {result.get('method', '')}"]
    for s in result["segments"]:
        extra = ""
        if "cap_voltage_rms" in s:
            extra = f", cap_voltage_rms {s['cap_voltage_rms']:.4g} V"
        lines.append(f"  {s['frequency']:.4g} Hz, {1000 * s['amplitude']:.3g} mm: body_acc_rms "
                     f"{s['body_acc_rms']:.4g} m/s^2, tire_load_rms {s['tire_load_rms']:.4g} N, "
                     f"p_out {s['p_out']:.4g} W, eta {s['eta']:.4f}{extra}")
    e = result.get("energy", {})
    if "e_in" in e:
        lines.append(f"  energy: in {e['e_in']:.4g} J, damper {e['e_cs']:.4g} J, tire "
                     f"{e['e_ct']:.4g} J, motor {e['e_out']:.4g} J, residual "
                     f"{e['balance_residual']:.3g} J")
    return "\n".join(lines)


def _cmd_bench(args):
    from . import bench as bench_mod
    from .fileio import write_csv

    p = load_params(args)
    protocol = bench_mod.load_protocol(args.protocol) if args.protocol else bench_mod.Protocol()
    if args.dampers:
        d = parse_values(args.dampers, "--dampers", "N·s/m")
        if np.any(d < 0):
            raise RegensusInputError(f"--dampers: {d.min():g} N·s/m must be >= 0")
        protocol = protocol.with_dampers(d)
    if args.duration is not None:
        from dataclasses import replace

        protocol = replace(protocol, duration=args.duration)
    res = bench_mod.run_bench(p, protocol, policy=args.tire_policy, progress=not args.json)
    out = Path(args.out) if args.out else None
    if out is not None:
        with staged_directory(out) as stage:
            from . import plots

            write_csv(stage / "bench.csv", res.columns())
            plots.save(plots.fig7_figure(res), stage / "fig7_bench.png")
            rows = res.fig8_rows()
            plots.save(plots.fig8_figure(rows), stage / "fig8_linear_vs_bench.png")
    if args.synthetic:
        from .measured import synthetic_measurements

        syn = synthetic_measurements(res, args.seed, args.noise)
        write_csv(args.synthetic, {k: [r[k] for r in syn] for k in syn[0]}, header_comment=[
            f"SYNTHETIC data made by regensus {__import__('regensus').__version__}: the "
            f"simulated bench times exp(N(0, {args.noise:g})), seed {args.seed}; not a "
            "measurement"])
    f = res.findings()
    text = [f"bench: {len(res.rows)} points ({len(protocol.frequencies)} frequencies x "
            f"{len(protocol.dampers)} dampers), {protocol.duration:g} s each; worst energy-book "
            f"residual {res.energy_balance:.1e}",
            f"{'f [Hz]':>7s} {'c_s':>6s} {'BA [m/s2]':>10s} {'TDL [N]':>9s} {'CV [V]':>8s}"]
    for r in res.rows:
        text.append(f"{r['frequency']:7.3g} {r['c_s']:6.0f} {r['body_acc_rms']:10.4g} "
                    f"{r['tire_load_rms']:9.4g} {r['cap_voltage_rms']:8.4g}")
    text.append(f"capacitor voltage falls as the damper grows: "
                f"{'yes' if f['cap_voltage_falls_with_damper'] else 'no'} "
                f"({100 * f['cap_voltage_falls_share']:.0f} % of frequencies)")
    text.append(f"damper balancing the three across the band: {f['balanced_damper']:g} N·s/m "
                f"(scores {f['balance_score']})")
    emit(args, res.to_dict(), "\n".join(text))


def _cmd_compare(args):
    from . import bench as bench_mod
    from . import measured
    from .fileio import write_csv

    p = load_params(args)
    protocol = bench_mod.load_protocol(args.protocol) if args.protocol else bench_mod.Protocol()
    meas = measured.load_measured(args.measured, protocol.amplitude, protocol.window)
    res = measured.compare(p, meas, protocol, policy=args.tire_policy)
    out = Path(args.out) if args.out else None
    if out is not None:
        with staged_directory(out) as stage:
            from . import plots

            rows = res["rows"]
            write_csv(stage / "comparison.csv", {k: [r[k] for r in rows] for k in rows[0]})
            plot_rows = [{**r, **{f"{q}_ref": r[f"{q}_sim"] for q in measured.QUANTITIES}}
                         for r in rows]
            plots.save(plots.fig8_figure(plot_rows, "simulation", "measured"),
                       stage / "fig8_simulation_vs_test.png")
    text = [f"{len(res['rows'])} measured points from {res['source']} ({res['kind']})"]
    for q, st in res["statistics"].items():
        if st["n"]:
            mre = "-" if st["mean_relative_error"] is None else f"{st['mean_relative_error']:+.3f}"
            r2 = "-" if st["r2"] is None else f"{st['r2']:.3f}"
            text.append(f"  {q:16s} n={st['n']:3d}  RMSE {st['rmse']:.4g}  mean rel. error "
                        f"{mre}  R² {r2}")
    emit(args, res, "\n".join(text))


# --- random roads ----------------------------------------------------------------------------
def _speed(args):
    if (args.speed is None) == (args.speed_kmh is None):
        raise RegensusInputError("give one of --speed V [m/s] or --speed-kmh V [km/h]")
    return args.speed if args.speed is not None else args.speed_kmh / 3.6


def _band(args):
    from .random_road import DEFAULT_BAND, check_band

    if not args.band:
        return DEFAULT_BAND
    parts = args.band.split(":")
    try:
        lo, hi = (float(x) for x in parts)
    except ValueError:
        raise RegensusInputError(f"--band {args.band!r}: expected LO:HI in Hz") from None
    return check_band((lo, hi))


def _cmd_random_road(args):
    from . import random_road as rr

    p = load_params(args)
    if args.cs is not None:
        p = p.replace(c_s=args.cs)
    if args.gd0 is None and args.road_class is None:
        raise RegensusInputError("give --class A-H or --gd0 G [m^3]")
    res = rr.random_road_response(p, args.road_class, _speed(args), _band(args), args.lines,
                                  args.gd0, args.waviness, policy=args.tire_policy)
    d = res.to_dict()
    units = {"p_cs": "W", "p_ct": "W", "p_out": "W", "p_in": "W", "p_load": "W", "eta": "1",
             "body_acc_rms": "m/s^2", "body_acc_wk_rms": "m/s^2", "tire_load_rms": "N",
             "tire_load_ratio": "1", "stroke_rms": "m"}
    lines = [f"ISO 8608 road, G_d(n0) = {d['gd0']:.4g} m^3, w = {d['waviness']:g}, "
             f"v = {d['speed']:.4g} m/s ({3.6 * d['speed']:.4g} km/h), band "
             f"{d['band'][0]:g}-{d['band'][1]:g} Hz, {d['lines']} lines, c_s = {p.c_s:g} N·s/m"]
    lines += [f"  {k:16s} {d[k]:12.5g}  [{units[k]}]" for k in units]
    if args.out:
        from . import plots
        from .fileio import write_csv

        sm = rr.speed_map(p, band=_band(args), policy=args.tire_policy)
        dm = rr.damper_map(p, speed=_speed(args), band=_band(args), policy=args.tire_policy)
        by_speed, by_cs = rr.map_columns(sm, dm)
        with staged_directory(Path(args.out)) as stage:
            write_csv(stage / "random_road_power_vs_speed.csv", by_speed)
            write_csv(stage / "random_road_vs_cs.csv", by_cs)
            plots.save(plots.power_vs_speed_figure(3.6 * sm["speed"], sm["response"].p_out,
                                                   sm["classes"]),
                       stage / "random_road_power_vs_speed.png")
            plots.save(plots.random_road_cs_figure(dm["c_s"], dm["response"].eta[:, 0],
                                                   dm["response"].p_out.T, dm["classes"],
                                                   3.6 * dm["speed"]),
                       stage / "random_road_vs_cs.png")
        lines.append(f"wrote power against speed (classes A-E) and against c_s to {args.out}")
    emit(args, d, "\n".join(lines))


def _cmd_route(args):
    from . import random_road as rr
    from .fileio import write_csv

    p = load_params(args)
    segs = rr.load_route(args.route)
    res = rr.route_energy(p, segs, _band(args), policy=args.tire_policy)
    out = Path(args.out) if args.out else None
    if out is not None:
        with staged_directory(out) as stage:
            rows = res["segments"]
            write_csv(stage / "route.csv", {k: [r[k] for r in rows] for k in rows[0]})
    t = res["total"]
    lines = [f"{'segment':14s} {'class':>5s} {'km/h':>6s} {'time [s]':>9s} {'P_out [W]':>10s} "
             f"{'E [Wh]':>8s} {'a_wk [m/s2]':>11s} {'F_rms [N]':>9s}"]
    for r in res["segments"]:
        lines.append(f"{r['name'][:14]:14s} {str(r['class'] or '-'):>5s} {r['speed_kmh']:6.1f} "
                     f"{r['duration_s']:9.0f} {r['p_out']:10.4g} {r['energy_motor_wh']:8.4g} "
                     f"{r['body_acc_wk_rms']:11.4g} {r['tire_load_rms']:9.4g}")
    lines.append(f"total: {t['distance_km']:.3g} km in {t['duration_s']:.0f} s, motor energy "
                 f"{t['energy_motor_wh']:.4g} Wh (to the load {t['energy_load_wh']:.4g} Wh), "
                 f"mean power {t['mean_p_out']:.4g} W")
    emit(args, res, "\n".join(lines))


# --- tire law --------------------------------------------------------------------------------
def _cmd_tire_fit(args):
    from .fileio import read_numeric_columns
    from .tire import fit_tire_damping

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


# --- reproduce -------------------------------------------------------------------------------
def _cmd_reproduce(args):
    from .reproduce import reproduce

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


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="regensus", description="Analyse and optimise hybrid energy-"
                     "regenerative suspensions (see README.md). SI units throughout.")
    parser.add_argument("--version", action="version", version="regensus 0.1.0")
    sub = parser.add_subparsers(dest="command", required=True)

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

    sp = sub.add_parser("sensitivity", help="sensitivity of eta: Fig. 3, local, Sobol")
    sp.add_argument("--method", default="all", choices=("oat", "local", "sobol", "all"))
    sp.add_argument("--freq", help="frequencies [Hz]: start:stop:count or a,b,c "
                    "(default 0.5:15:1000, Sobol 0.5:15:30)")
    sp.add_argument("--ranges", metavar="FILE.toml",
                    help="Sobol ranges: name = [low, high] (default ±20 %% of m_s m_t k_s k_t c_s)")
    sp.add_argument("--factors", help="OAT levels as multiples of the base value "
                    "(default 0.6,0.8,1,1.2,1.4)")
    sp.add_argument("--levels", action="append", metavar="NAME=v1,v2,...",
                    help="OAT levels of one parameter as absolute values (repeatable)")
    sp.add_argument("--samples", type=int, help="Sobol base samples N (default 1024)")
    sp.add_argument("--seed", type=int, default=0, help="Sobol seed (default 0)")
    sp.add_argument("--band-average", action="store_true",
                    help="Sobol indices of the band mean instead of each frequency")
    sp.add_argument("--out", metavar="DIR", help="write CSV and figures here")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_sensitivity)

    sp = sub.add_parser("optimize", help="optimal damper: swarm, exact, schedule, Pareto")
    sp.add_argument("--freq", help="excitation frequency [Hz] (a list or range: band mean)")
    g = sp.add_mutually_exclusive_group()
    g.add_argument("--weights", help="r1,r2,r3 (efficiency, comfort, road holding)")
    g.add_argument("--preset", help="Table 2 weights: 1hz or 10hz (default: nearest)")
    sp.add_argument("--form", default="ratio", help="objective form: ratio, deficit, printed")
    sp.add_argument("--method", default="pso", help="pso (default) or exact")
    sp.add_argument("--bounds", action="append", metavar="[NAME=]LO:HI",
                    help="bounds of c_s (default 50:3000 N·s/m) or of another design "
                    "variable, e.g. k_s=8000:24000, R_L=0:50 (repeatable)")
    sp.add_argument("--seed", type=int, default=0, help="swarm / NSGA-II seed (default 0)")
    sp.add_argument("--amplitude", type=float, help="road amplitude [m] (default 0.015; "
                    "with --schedule the bench protocol's 15 mm / 5 mm)")
    sp.add_argument("--vars", default="c_s", help="design variables, e.g. c_s,k_s,R_L")
    sp.add_argument("--particles", type=int, help="swarm size (default 100)")
    sp.add_argument("--iterations", type=int, help="swarm iterations (default 100)")
    sp.add_argument("--max-body-acc", type=float, default=4.0,
                    help="body acceleration peak limit [m/s^2] (0: off; default 4)")
    sp.add_argument("--max-tire-load", type=float, default=3000.0,
                    help="tire dynamic load peak limit [N] (0: off; default 3000)")
    sp.add_argument("--efficiency", default="eta", help="eta (paper) or load (to R_L)")
    sp.add_argument("--schedule", metavar="LO:HI:N", help="optimal c_s at each frequency")
    sp.add_argument("--pareto", action="store_true", help="the Pareto front instead")
    sp.add_argument("--out", metavar="DIR", help="write CSV and figures here")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_optimize)

    sp = sub.add_parser("simulate", help="time-domain simulation (Fig. 5) with a motor load")
    sp.add_argument("--road", help="sine:F:Z:T[,sine:...] | sweep:F0:F1:Z:T | bump:H:L:V:T")
    sp.add_argument("--road-file", metavar="FILE.csv", help="road with columns time_s, z_g_m")
    sp.add_argument("--cs", type=float, help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--load", default="short",
                    help="short (paper) | resistor:R (Ω) | "
                    "supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]] (F, Ω, V, V, Ω, V)")
    sp.add_argument("--inductance", type=float, default=0.0,
                    help="coil inductance L [H] (default 0: the motor as c_eq)")
    sp.add_argument("--dt", type=float, default=1e-3, help="output step [s] (default 0.001)")
    sp.add_argument("--ct-rule", default="dominant",
                    help="c_t for sampled roads: dominant | frequency:F | value:C")
    sp.add_argument("--out", metavar="DIR", help="write time series, segments and Fig. 5")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_simulate)

    sp = sub.add_parser("bench", help="the bench test of Sec. 5 with the supercapacitor")
    sp.add_argument("--protocol", metavar="FILE.toml", help="protocol (default: the paper's)")
    sp.add_argument("--dampers", help="dampers [N·s/m], e.g. 200,400,1000")
    sp.add_argument("--duration", type=float, help="simulated seconds per point")
    sp.add_argument("--out", metavar="DIR", help="write bench.csv, Fig. 7 and Fig. 8")
    sp.add_argument("--synthetic", metavar="FILE.csv",
                    help="also write a SYNTHETIC measured table (bench times noise)")
    sp.add_argument("--noise", type=float, default=0.05, help="synthetic noise (log-normal)")
    sp.add_argument("--seed", type=int, default=0, help="seed of the synthetic noise")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_bench)

    sp = sub.add_parser("compare", help="measured bench data against the simulation (Fig. 8)")
    sp.add_argument("--measured", required=True, metavar="FILE.csv")
    sp.add_argument("--protocol", metavar="FILE.toml", help="protocol (supercap, duration)")
    sp.add_argument("--out", metavar="DIR", help="write comparison.csv and Fig. 8")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_compare)

    sp = sub.add_parser("random-road", help="stationary response to an ISO 8608 random road")
    sp.add_argument("--class", dest="road_class", help="ISO 8608 class A-H")
    sp.add_argument("--gd0", type=float, help="G_d(n0) [m^3] instead of a class")
    sp.add_argument("--waviness", type=float, default=2.0, help="ISO 8608 exponent w (2)")
    sp.add_argument("--speed", type=float, help="vehicle speed [m/s]")
    sp.add_argument("--speed-kmh", type=float, help="vehicle speed [km/h]")
    sp.add_argument("--band", help="frequency band LO:HI [Hz] (default 0.5:15, the tire law's)")
    sp.add_argument("--lines", type=int, default=10000, help="spectral lines (default 10000)")
    sp.add_argument("--cs", type=float, help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--out", metavar="DIR",
                    help="also write power against speed (A-E) and against c_s, with CSV")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_random_road)

    sp = sub.add_parser("route", help="harvested energy over a route of random-road segments")
    sp.add_argument("route", metavar="FILE.toml")
    sp.add_argument("--band", help="frequency band LO:HI [Hz] (default 0.5:15)")
    sp.add_argument("--out", metavar="DIR", help="write route.csv")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_route)

    sp = sub.add_parser("reproduce", help="the whole paper study, figures and report")
    sp.add_argument("--out", default="results", help="output folder (default: results)")
    sp.add_argument("--seed", type=int, default=0, help="seed of every random method")
    sp.add_argument("--measured", metavar="FILE.csv",
                    help="measured bench results to compare in Fig. 8")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=_cmd_reproduce)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    parser = build_parser()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            args = parser.parse_args(argv)
            args.func(args)
            status = 0
        except RegensusInputError as exc:
            print(f"regensus: error: {exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("regensus: interrupted", file=sys.stderr)
            status = 130
        except BrokenPipeError:  # output piped into e.g. head: not an error of ours
            sys.stderr.close()
            status = 0
    seen = set()
    for w in caught:
        msg = str(w.message).splitlines()[0]
        if msg not in seen and issubclass(w.category, UserWarning):
            seen.add(msg)
            print(f"regensus: warning: {msg}", file=sys.stderr)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
