"""The analysis commands: sensitivity and optimize."""

from __future__ import annotations

import argparse

import numpy as np

from ..design import objective as objm
from ..design.objective import FORMS
from ..io.errors import RegensusInputError
from ..io.fileio import staged_directory
from ..io.limits import (
    AMPLITUDE,
    FREQUENCY,
    MAX_ITERATIONS,
    MAX_OAT_LEVELS,
    MAX_OPTIMIZE_EVALUATIONS,
    MAX_OPTIMIZE_FREQUENCIES,
    MAX_PARTICLES,
    MAX_SCHEDULE_FREQUENCIES,
    MAX_SENSITIVITY_FREQUENCIES,
    MAX_SOBOL_EVALUATIONS,
    MAX_SOBOL_SAMPLES,
    SPEED,
    check_budget,
)
from ..model import motor
from ..model import params as params_mod
from ..model.closed_form import SQRT2
from ._common import (
    JSON_HELP,
    add_model_options,
    add_params_options,
    emit,
    load_params,
    load_vehicle,
    output_folder,
    parse_values,
    path_type,
    real,
    seed_type,
    unique,
    whole,
    zero_or,
)


def _oat_levels(args, names, replace, unknown: str):
    """``--factors`` (multiples of the base) and ``--levels NAME=v1,v2,...`` (SI values) of a
    one-at-a-time study over the parameters ``names``; each level is checked by ``replace``
    (the parameter set's or the model's) before any work."""
    from ..model.vehicles import field_of

    factors = (0.6, 0.8, 1.0, 1.2, 1.4)
    if args.factors is not None:
        factors = tuple(unique(parse_values(args.factors, "--factors", "1", (1e-6, 1e6),
                                            max_values=MAX_OAT_LEVELS), "--factors", "x"))
    levels = {}
    for spec in args.levels or []:
        name, sep, vals = spec.partition("=")
        name = name.strip()
        if not sep:
            raise RegensusInputError(f"--levels {spec!r}: expected NAME=v1,v2,... (SI units)")
        if name not in names:
            raise RegensusInputError(f"--levels: {unknown} {name!r}; valid keys: "
                                     f"{', '.join(names)}")
        if name in levels:
            raise RegensusInputError(f"--levels {name} is given twice; give it once")
        unit = field_of(name).unit
        levels[name] = unique(parse_values(vals, f"--levels {name}", unit,
                                           max_values=MAX_OAT_LEVELS), f"--levels {name}", unit)
        replace(**{name: levels[name]})  # each level validated before the work
    return factors, levels


def _sensitivity_vehicle(args):
    """``sensitivity --model NAME [--method oat|local|sobol|all]``: the quarter car's three
    methods on the vehicle's terms."""
    from ..design import sensitivity as sens
    from ..io.fileio import read_toml, write_csv

    m = load_vehicle(args)
    ranges = None
    if args.ranges:
        doc = read_toml(args.ranges, "ranges file")
        ranges = sens.check_model_ranges(m, doc.get("ranges", doc), where=str(args.ranges))
    freq = (parse_values(args.freq, "--freq", "Hz", FREQUENCY,
                         max_values=MAX_SENSITIVITY_FREQUENCIES) if args.freq else None)
    methods = ("oat", "local", "sobol") if args.method == "all" else (args.method,)
    factors, levels = _oat_levels(args, m.values, m.replace,
                                  f"model {m.name!r} has no parameter")
    if m.input_position is not None and len(m.inputs) > 1 and args.speed is None:
        from ..model.general import wheel_delays

        wheel_delays(m, None)  # the one-line error: the wheels need a speed
    out = output_folder(args.out)
    result: dict = {}
    text = [f"sensitivity of the {m.name} car ({m.preset})"
            + (f" at {args.speed:g} m/s" if args.speed else "")]
    oat = local = sob = None
    if "oat" in methods:
        names = tuple(dict.fromkeys(sens.default_model_parameters(m) + tuple(levels)))
        oat = sens.one_at_a_time_model(m, freq, parameters=names, factors=factors,
                                       values=levels, speed=args.speed,
                                       policy=args.tire_policy)
        result["oat"] = oat.to_dict()
        text.append(f"one-at-a-time: {', '.join(oat.levels)} at "
                    f"{', '.join(str(len(v)) for v in oat.levels.values())} levels, "
                    f"{oat.frequency.size} frequencies")
    if "local" in methods:
        local = sens.local_elasticities_model(m, freq, speed=args.speed,
                                              policy=args.tire_policy)
        result["local"] = {**local.to_dict(), "method": local.method}
        text.append(f"local elasticities of eta ({local.method}; mean over 0.5-2 Hz | "
                    "8-12 Hz):")
        f = local.frequency
        for name, v in local.elasticity["eta"].items():
            lo = np.mean(v[(f >= 0.5) & (f <= 2)]) if np.any((f >= 0.5) & (f <= 2)) else np.nan
            hi = np.mean(v[(f >= 8) & (f <= 12)]) if np.any((f >= 8) & (f <= 12)) else np.nan
            text.append(f"  {name:12s} {lo:+9.4f} | {hi:+9.4f}")
    if "sobol" in methods:
        sob = sens.sobol_indices_model(m, ranges, freq, samples=args.samples or 256,
                                       seed=args.seed, band_average=args.band_average,
                                       speed=args.speed, policy=args.tire_policy)
        result["sobol"] = sob.to_dict()
        text.append(f"Sobol total indices, N = {sob.samples}, seed {sob.seed}:")
        for o in sens.MODEL_OUTPUTS:
            text.append(f"  {o}:")
            for j, lab in enumerate(sob.labels):
                cells = " ".join(f"{n}={sob.ST[o][j, i]:.3f}" for i, n in enumerate(sob.names))
                text.append(f"    {lab if isinstance(lab, str) else f'{lab:.3g} Hz'}: {cells}")
    if out is not None:
        with staged_directory(out) as stage:
            from ..output import plots

            if oat is not None:
                write_csv(stage / "sensitivity_oat.csv", oat.columns(),
                          meta={"model": m.name})
                plots.save(plots.oat_figure(oat), stage / "fig3_oat.png")
            if local is not None:
                write_csv(stage / "sensitivity_local.csv", local.columns(),
                          notes=[f"model {m.name}, {local.method}"], meta={"model": m.name})
                for output, name in (("eta", "elasticity_heatmap.png"),
                                     ("body_acc_rms", "elasticity_heatmap_body_acc.png"),
                                     ("tire_load_rms", "elasticity_heatmap_tire_load.png")):
                    plots.save(plots.elasticity_heatmap(local, output), stage / name)
            if sob is not None:
                write_csv(stage / "sensitivity_sobol.csv", sob.columns(),
                          notes=[f"model {m.name}, seed {sob.seed}, N {sob.samples}"],
                          meta={"model": m.name, "seed": sob.seed, "samples": sob.samples})
                plots.save(plots.sobol_figure(sob), stage / "sobol_indices.png")
        text.append(f"wrote CSV and figures to {out}")
    if len(methods) == 1:
        result = result[methods[0]]
    emit(args, {**result, "model": m.name}, "\n".join(text))


# --- sensitivity -----------------------------------------------------------------------------
def _cmd_sensitivity(args):
    from ..design import sensitivity as sens
    from ..io.fileio import write_csv

    if args.model != "quarter" or args.preset is not None:
        return _sensitivity_vehicle(args)
    p = load_params(args)
    ranges = sens.load_ranges(args.ranges) if args.ranges else None
    freq = (parse_values(args.freq, "--freq", "Hz", FREQUENCY,
                         max_values=MAX_SENSITIVITY_FREQUENCIES) if args.freq else None)
    methods = ("oat", "local", "sobol") if args.method == "all" else (args.method,)
    if "sobol" in methods:
        n_freq = 30 if freq is None else freq.size
        n_par = len(ranges) if ranges else len(sens.FIG3_PARAMETERS)
        check_budget(float(args.samples or 1024) * (n_par + 2) * (1 if args.band_average
                                                                   else n_freq),
                     MAX_SOBOL_EVALUATIONS, "model evaluations (N (D + 2) x frequencies)",
                     "lower --samples or the number of frequencies, or use --band-average")
    out = output_folder(args.out)
    result: dict = {}
    text = []
    oat = local = None
    factors, levels = _oat_levels(args, params_mod.NAMES, p.replace, "unknown key")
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
            from ..output import plots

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
                          notes=[f"seed {sob.seed}, N {sob.samples}"],
                          meta={"seed": sob.seed, "samples": sob.samples})
                plots.save(plots.sobol_figure(sob), stage / "sobol_indices.png")
            text.append(f"wrote CSV and figures to {out}")
    if args.json and len(methods) == 1:
        result = {**result[methods[0]], **({"claims": result["claims"]} if "claims" in result
                                           else {})}
    emit(args, result, "\n".join(text))


# --- optimize --------------------------------------------------------------------------------
def _parse_bounds(texts, names=None, default: str | None = "c_s",
                  what: str = "design variable") -> dict:
    """``--bounds LO:HI`` (for ``default``) or ``--bounds NAME=LO:HI``, NAME one of ``names``
    (default: the quarter car's design variables)."""
    from ..design.objective import DESIGN_VARIABLES, check_bounds

    names = DESIGN_VARIABLES if names is None else tuple(names)
    out = {}
    for text in texts or []:
        name, _, rng = text.rpartition("=")
        name = name.strip() or (default or "")
        if name not in names:
            raise RegensusInputError(f"--bounds {text!r}: unknown {what} {name!r}; expected "
                                     f"NAME=LO:HI with NAME one of: {', '.join(names)}")
        try:
            lo, hi = (float(x) for x in rng.split(":"))
        except ValueError:
            raise RegensusInputError(f"--bounds {text!r}: expected LO:HI or NAME=LO:HI "
                                     "(SI units)") from None
        out[name] = check_bounds((lo, hi), name)
    return out


def _constraints(args, objm):
    """Eq. (4.2)'s limits from ``--max-body-acc`` and ``--max-tire-load`` (0: off)."""
    return objm.Constraints(
        body_acc_peak=None if args.max_body_acc == 0 else args.max_body_acc,
        tire_load_peak=None if args.max_tire_load == 0 else args.max_tire_load)


def _vehicle(args):
    """The vehicle of ``optimize --model``: here ``--preset`` is Table 2's weights, and the
    vehicle's preset is ``--vehicle-preset``."""
    return load_vehicle(argparse.Namespace(**{**vars(args), "preset": args.vehicle_preset}))


def _cmd_optimize_vehicle(args, objm, opt):
    """``optimize --model half|full|quarter_seat --vars c_s_front,c_s_rear``."""
    if args.efficiency != "eta":
        raise RegensusInputError("--efficiency load is for the quarter car; with --model the "
                                 "efficiency is the vehicle's eta")
    if args.schedule or args.pareto:
        return _schedule_or_front_vehicle(args, objm, opt)
    if args.freq is None:
        raise RegensusInputError("optimize needs --freq F")
    m = _vehicle(args)
    variables = tuple(v.strip() for v in args.vars.split(","))
    if variables == ("c_s",):
        raise RegensusInputError(f"--vars: give the model's parameters, e.g. "
                                 f"{', '.join(k for k in m.values if k.startswith('c_s'))}")
    bounds = _parse_bounds(args.bounds, m.values, None, f"parameter of the {m.name} model")
    f = unique(parse_values(args.freq, "--freq", "Hz", FREQUENCY,
                            max_values=MAX_OPTIMIZE_FREQUENCIES), "--freq", "Hz")
    w = _weights(args, objm, default=objm.WEIGHT_PRESETS["1hz" if f.mean() < 5.5 else "10hz"])
    limits = _constraints(args, objm)
    settings = {k: v for k, v in (("particles", args.particles),
                                  ("iterations", args.iterations)) if v is not None}
    amplitude = 0.015 if args.amplitude is None else args.amplitude
    check_budget(float(args.particles or 100) * (args.iterations or 100) * f.size
                 * len(m.elements) / 4, MAX_OPTIMIZE_EVALUATIONS / 100,
                 "vehicle evaluations (particles x iterations x frequencies, weighted by the "
                 "model's size)", "lower --particles or --iterations")
    res = opt.optimize_vehicle(m, f if f.size > 1 else float(f[0]), w, args.form, args.method,
                               bounds or None, args.seed, amplitude, limits, variables,
                               args.speed, args.tire_policy, **settings)
    text = [f"{res.method} optimum of the {m.name} car ({m.preset}) at {args.freq} Hz, Z = "
            f"{amplitude:g} m" + (f", v = {args.speed:g} m/s" if args.speed else ""),
            f"  objective: {res.objective_text}",
            "  " + ", ".join(f"{v} = {x:.6g}" for v, x in zip(res.variables, res.x_opt)),
            f"  eta = {res.eta:.4f}, comfort RMS = {res.body_acc_rms:.4g} m/s^2, worst tire RMS "
            f"= {res.tire_load_rms:.4g} N, J = {res.objective:.6g}",
            "  feasible: " + ("yes" if res.feasible else "NO - least violation")
            + f" (violation {res.violation:.3g}); evaluations {res.evaluations}, seed {res.seed}"]
    text += [f"  AT BOUND: {note}" for note in res.bound_notes()]
    if res.lift_off:
        text.append("  WARNING: wheel lift-off: a tire's peak dynamic force reaches its static "
                    "wheel load")
    emit(args, {**res.to_dict(), "model": m.name}, "\n".join(text))


def _write_schedule(out, sched):
    """A schedule's CSV and figure into ``out`` (nothing when None)."""
    if out is None:
        return
    from ..io.fileio import write_csv
    from ..output import plots

    with staged_directory(out) as stage:
        write_csv(stage / "damping_schedule.csv", sched.columns())
        plots.save(plots.schedule_figure(sched), stage / "damping_schedule.png")


def _schedule_or_front_vehicle(args, objm, opt):
    """``optimize --model NAME --vars X --schedule LO:HI:N`` or ``--freq F --pareto``."""
    from ..design import pareto
    from ..io.fileio import write_csv

    m = _vehicle(args)
    variables = tuple(v.strip() for v in args.vars.split(","))
    example = next(k for k in m.values if k.startswith("c_s"))
    if variables == ("c_s",) or (len(variables) != 1 and not args.pareto):
        raise RegensusInputError("with --model, --schedule takes one parameter of the model "
                                 f"in --vars (e.g. --vars {example}); --pareto one or more")
    for v in variables:
        if v not in m.values:
            raise RegensusInputError(f"--vars {v!r} is not a parameter of the model "
                                     f"{m.name!r}: {', '.join(m.values)}")
    if len(set(variables)) != len(variables):
        raise RegensusInputError("--vars: a variable is named twice")
    var = variables[0]
    all_bounds = _parse_bounds(args.bounds, variables, None, "design variable")
    bounds = all_bounds.get(var)
    limits = _constraints(args, objm)
    out = output_folder(args.out)
    if args.schedule:
        if args.pareto or args.freq is not None:
            raise RegensusInputError("give --schedule, or --freq with --pareto")
        f = unique(parse_values(args.schedule, "--schedule", "Hz", FREQUENCY,
                                max_values=MAX_SCHEDULE_FREQUENCIES // 10), "--schedule", "Hz")
        w = _weights(args, objm, default=(1.0, 1.0, 1.0))
        sched = opt.damping_schedule_vehicle(m, f, var, w, args.form, bounds, args.amplitude,
                                             limits, args.speed, args.tire_policy)
        text = [f"optimal {var} of the {m.name} car by frequency (weights {w}, form "
                f"{args.form}):", f"{'f [Hz]':>8s} {var + ' *':>14s} {'eta':>7s} feasible"]
        for i in range(f.size):
            text.append(f"{f[i]:8.3g} {sched.c_s_opt[i]:14.1f} {sched.eta[i]:7.3f} "
                        f"{'yes' if sched.feasible[i] else 'NO'}"
                        f"{' (at bound)' if sched.at_bound[i] else ''}"
                        f"{' LIFT-OFF' if sched.lift_off[i] else ''}")
        _write_schedule(out, sched)
        emit(args, {**sched.to_dict(), "model": m.name}, "\n".join(text))
        return
    if args.freq is None:
        raise RegensusInputError("optimize --pareto needs --freq F")
    f = unique(parse_values(args.freq, "--freq", "Hz", FREQUENCY,
                            max_values=MAX_OPTIMIZE_FREQUENCIES), "--freq", "Hz")
    amplitude = 0.015 if args.amplitude is None else args.amplitude
    if len(variables) > 1:  # NSGA-II over the model's parameters
        front = pareto.pareto_front_nsga2(m, f, variables, all_bounds or None, seed=args.seed,
                                          population=args.particles,
                                          generations=args.iterations, amplitude=amplitude,
                                          constraints=limits, policy=args.tire_policy,
                                          speed=args.speed)
        var = ", ".join(variables)
    else:
        front = pareto.pareto_front_vehicle(m, f, var, bounds, amplitude=amplitude,
                                            constraints=limits, speed=args.speed,
                                            policy=args.tire_policy)
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            write_csv(stage / "pareto_front.csv", front.columns())
            plots.save(plots.pareto_figure(front), stage / "pareto_front.png")
    emit(args, {**front.to_dict(), "model": m.name},
         f"Pareto front of the {m.name} car over {var} at {args.freq} Hz: {front.eta.size} "
         f"non-dominated designs of {front.candidates}"
         + (f"; eta {front.eta.min():.3f}-{front.eta.max():.3f}" if front.eta.size else ""))


def _cmd_optimize(args):
    from ..design import optimize as opt
    from ..io.fileio import write_csv

    if args.model != "quarter" or args.vehicle_preset is not None:
        return _cmd_optimize_vehicle(args, objm, opt)
    p = load_params(args)
    if args.weights is not None and args.preset is not None:
        raise RegensusInputError("give either --weights or --preset, not both")
    if args.preset is not None:
        objm.weights_for(args.preset)
    if args.weights is not None:
        _parse_weights(args.weights, objm)
    limits = _constraints(args, objm)
    variables = tuple(v.strip() for v in args.vars.split(","))
    if not args.vars.strip():
        raise RegensusInputError("--vars '': no design variable given; e.g. c_s or c_s,k_s")
    if any(not v for v in variables):
        raise RegensusInputError(f"--vars {args.vars!r}: an item of the list is empty; e.g. "
                                 "c_s,k_s")
    bounds = _parse_bounds(args.bounds) if args.bounds else None
    out = output_folder(args.out)
    if args.freq is not None and args.schedule:
        raise RegensusInputError("give --freq F or --schedule LO:HI:N, not both")
    if args.schedule:
        if args.pareto:
            raise RegensusInputError("--pareto takes --freq, not --schedule")
        f = unique(parse_values(args.schedule, "--schedule", "Hz", FREQUENCY,
                                max_values=MAX_SCHEDULE_FREQUENCIES), "--schedule", "Hz")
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
                        f"{' (at bound)' if sched.at_bound[i] else ''}"
                        f"{' LIFT-OFF' if sched.lift_off[i] else ''}")
        if sched.at_bound.any():
            text.append(f"  at bound at {int(sched.at_bound.sum())} of {f.size} frequencies "
                        f"(bounds {sched.bounds[0]:g}:{sched.bounds[1]:g} N·s/m)")
        if sched.lift_off.any():
            text.append(f"  WARNING: wheel lift-off at {int(sched.lift_off.sum())} of {f.size} "
                        "frequencies (peak tire force >= static wheel load)")
        _write_schedule(out, sched)
        emit(args, sched.to_dict(), "\n".join(text))
        return
    if args.freq is None:
        raise RegensusInputError("optimize needs --freq F (or --schedule LO:HI:N)")
    f = unique(parse_values(args.freq, "--freq", "Hz", FREQUENCY,
                            max_values=MAX_OPTIMIZE_FREQUENCIES), "--freq", "Hz")
    amplitude = 0.015 if args.amplitude is None else args.amplitude
    runs = (args.particles or 100) * (args.iterations or 100) * f.size
    if args.method == "pso" or args.pareto:
        check_budget(float(runs), MAX_OPTIMIZE_EVALUATIONS,
                     "model evaluations (particles x iterations x frequencies)",
                     "lower --particles, --iterations or the number of frequencies")
    w = _weights(args, objm, default=objm.WEIGHT_PRESETS["1hz" if f.mean() < 5.5 else "10hz"])
    if args.pareto:
        from ..design import pareto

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
                from ..output import plots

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
    text += [f"  AT BOUND: {note}" for note in res.bound_notes()]
    if res.lift_off:
        text.append(f"  WARNING: wheel lift-off: the peak dynamic tire force "
                    f"{res.tire_force_peak:.4g} N reaches the static wheel load "
                    f"{res.static_wheel_load:.4g} N; the linear model no longer holds")
    if out is not None:
        _optimum_figure(p, f, amplitude, res, w, out, args.tire_policy)
        text.append(f"  wrote optimum.json, damper_curve.csv and damper_curve.png to {out}")
    emit(args, res.to_dict(), "\n".join(text))


def _optimum_figure(p, f, amplitude, res, weights, out, policy):
    """Fig. 4 for one case: eta and the weighted comfort / road-holding metric against c_s."""
    from ..io.fileio import write_csv, write_json
    from ..output import plots
    from ..output.units import with_units_map
    from ..response.harmonic import harmonic_response

    lo, hi = res.bounds.get("c_s", (50.0, 3000.0))
    cs = np.linspace(lo, hi, 600)
    fixed = {v: x for v, x in zip(res.variables, res.x_opt) if v != "c_s"}
    if "c_eq" in fixed:  # the motor damping as a design variable: the R_L that gives it
        fixed["R_L"] = max(0.0, motor.load_resistance(fixed.pop("c_eq"), p.k_e, p.k_f, p.R_m))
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
        write_json(stage / "optimum.json", with_units_map(res.to_dict()))
        fig = plots.fig4_figure([dict(
            c_s=cs, eta=eta, metric=metric, metric_label=label,
            limit_rms=None if limit is None else limit / SQRT2,
            limit_label="constraint (peak limit / √2)",
            c_opt=res.c_s_exact if res.feasible else None, c_pso=res.c_s_opt,
            title=f"{', '.join(f'{x:g}' for x in f)} Hz, Z = {amplitude:g} m, "
                  f"{res.form} form" + ("" if res.feasible else " - infeasible"))])
        plots.save(fig, stage / "damper_curve.png")


def _weights(args, objm, default):
    if args.preset is not None:
        return objm.weights_for(args.preset)
    if args.weights is not None:
        return _parse_weights(args.weights, objm)
    return default


def _parse_weights(text, objm):
    items = text.split(",")
    try:
        if any(not x.strip() for x in items):
            raise ValueError
        values = [float(x) for x in items]
    except ValueError:
        raise RegensusInputError(
            f"--weights {text!r}: expected r1,r2,r3 (three numbers >= 0)") from None
    return objm.check_weights(values)


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("sensitivity", help="sensitivity of eta: Fig. 3, local, Sobol")
    sp.add_argument("--method", default="all", choices=("oat", "local", "sobol", "all"),
                    help="one-at-a-time (Fig. 3), exact local elasticities, Sobol indices, "
                         "or all three")
    sp.add_argument("--freq", help="frequencies [Hz]: start:stop:count or a,b,c "
                    "(default 0.5:15:1000, Sobol 0.5:15:30)")
    sp.add_argument("--ranges", metavar="FILE.toml", type=path_type,
                    help="Sobol ranges: name = [low, high] (default ±20 %% of m_s m_t k_s k_t c_s)")
    sp.add_argument("--factors", help="OAT levels as multiples of the base value "
                    "(default 0.6,0.8,1,1.2,1.4)")
    sp.add_argument("--levels", action="append", metavar="NAME=v1,v2,...",
                    help="OAT levels of one parameter as absolute values [its SI unit], "
                         "e.g. c_s=200,400,1000 (repeatable)")
    sp.add_argument("--samples", type=whole(8, MAX_SOBOL_SAMPLES),
                    help="Sobol base samples N (default 1024)")
    sp.add_argument("--seed", type=seed_type, default=0, help="Sobol seed (default 0)")
    sp.add_argument("--band-average", action="store_true",
                    help="Sobol indices of the band mean instead of each frequency")
    sp.add_argument("--out", metavar="DIR", help="write CSV and figures here")
    sp.add_argument("--speed", type=real("m/s", SPEED),
                    help="vehicle speed [m/s] (half and full cars: the wheels' delays)")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_sensitivity)

    sp = sub.add_parser("optimize", help="optimal damper: swarm, exact, schedule, Pareto")
    sp.add_argument("--freq", help="excitation frequency [Hz] (a list or range: band mean)")
    g = sp.add_mutually_exclusive_group()
    g.add_argument("--weights", help="r1,r2,r3 (efficiency, comfort, road holding)")
    g.add_argument("--preset", help="Table 2 weights: 1hz or 10hz (default: nearest)")
    sp.add_argument("--form", default="ratio", choices=FORMS,
                    help="objective form: ratio, deficit, printed")
    sp.add_argument("--method", default="pso", choices=("pso", "exact"),
                    help="pso (default) or exact")
    sp.add_argument("--bounds", action="append", metavar="[NAME=]LO:HI",
                    help="bounds of c_s (default 50:3000 N·s/m) or of another design "
                    "variable, e.g. k_s=8000:24000, R_L=0:50 (repeatable)")
    sp.add_argument("--seed", type=seed_type, default=0,
                    help="swarm / NSGA-II seed (default 0)")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE),
                    help="road amplitude [m] (default 0.015; "
                    "with --schedule the bench protocol's 15 mm / 5 mm)")
    sp.add_argument("--vars", default="c_s", help="design variables, e.g. c_s,k_s,R_L")
    sp.add_argument("--particles", type=whole(1, MAX_PARTICLES),
                    help="swarm size, or NSGA-II population (default 100)")
    sp.add_argument("--iterations", type=whole(1, MAX_ITERATIONS),
                    help="swarm iterations, or NSGA-II generations (default 100)")
    sp.add_argument("--max-body-acc", type=zero_or("m/s^2", objm.Constraints.BOUNDS[
                    "body_acc_peak"]), default=4.0,
                    help="body acceleration peak limit [m/s^2] (0: off; default 4)")
    sp.add_argument("--max-tire-load", type=zero_or("N", objm.Constraints.BOUNDS[
                    "tire_load_peak"]), default=3000.0,
                    help="tire dynamic load peak limit [N] (0: off; default 3000)")
    sp.add_argument("--efficiency", default="eta", choices=("eta", "load"),
                    help="eta (paper) or load (to R_L)")
    sp.add_argument("--schedule", metavar="LO:HI:N",
                    help="the optimal c_s [N·s/m] at each of N frequencies from LO to HI [Hz]")
    sp.add_argument("--pareto", action="store_true", help="the Pareto front instead")
    from ..model import model_names

    sp.add_argument("--model", default="quarter", choices=model_names(),
                    help="vehicle model (default quarter); with another, --vars names its "
                    "parameters, e.g. c_s_front,c_s_rear")
    sp.add_argument("--vehicle-preset", help="preset of --model (default: the model's own)")
    sp.add_argument("--speed", type=real("m/s", SPEED),
                    help="vehicle speed [m/s] (half and full cars: the wheels' delays)")
    sp.add_argument("--out", metavar="DIR", help="write CSV and figures here")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_optimize)
