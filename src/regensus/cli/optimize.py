"""The ``optimize`` command: the optimum (swarm or exact), a schedule, or the Pareto front, of
any model, on a harmonic road, an ISO 8608 road or a measured profile at a speed, a trip (a
profile along a speed trace), or a route."""

from __future__ import annotations

import numpy as np

from ..design import objective as objm
from ..io.errors import RegensusInputError
from ..io.fileio import staged_directory
from ..io.limits import (
    AMPLITUDE,
    FREQUENCY,
    GD0,
    MAX_ITERATIONS,
    MAX_LINES,
    MAX_OPTIMIZE_FREQUENCIES,
    MAX_PARTICLES,
    MAX_SCHEDULE_FREQUENCIES,
    SPEED,
)
from ._common import (
    JSON_HELP,
    add_model_options,
    add_speed,
    emit,
    fmt,
    given,
    model_from_args,
    only_with,
    output_folder,
    parse_values,
    path_type,
    real,
    seed_type,
    speed_of,
    unique,
    whole,
    zero_or,
)


def _parse_bounds(texts, variables) -> dict:
    """``--bounds LO:HI`` (of the one variable) or ``--bounds NAME=LO:HI``."""
    out = {}
    for text in texts or []:
        name, sep, rng = text.rpartition("=")
        name = name.strip() if sep else (variables[0] if len(variables) == 1 else "")
        if name not in variables:
            raise RegensusInputError(f"--bounds {text!r}: expected NAME=LO:HI with NAME one of "
                                     f"the design variables {', '.join(variables)}")
        parts = rng.split(":")
        if len(parts) != 2:
            raise RegensusInputError(f"--bounds {text!r}: expected LO:HI or NAME=LO:HI (SI "
                                     "units)")
        from ..io.limits import parse_number

        lo, hi = (parse_number(x, f"--bounds {name}", "SI") for x in parts)
        out[name] = objm.check_bounds((lo, hi), name)
    return out


def _weights(args, f_mean):
    if args.weights_preset is not None:
        return objm.weights_for(args.weights_preset)
    if args.weights is not None:
        from ..io.limits import parse_number

        items = args.weights.split(",")
        if len(items) != 3 or any(not x.strip() for x in items):
            raise RegensusInputError(f"--weights {args.weights!r}: expected r1,r2,r3 (three "
                                     "numbers >= 0)")
        return objm.check_weights([parse_number(x, "--weights", "1") for x in items])
    if f_mean is None:  # an ISO road: equal weights on the normalised terms
        return (1.0, 1.0, 1.0)
    return objm.WEIGHT_PRESETS["1hz" if f_mean < 5.5 else "10hz"]


def _check_method(args) -> None:
    """``--method``: the optimum's (pso, exact) or, with ``--pareto``, the front's."""
    from ..design.optimize import METHODS
    from ..design.pareto import METHODS as FRONT_METHODS

    if args.method is None:
        return
    if args.pareto and args.method not in FRONT_METHODS:
        raise RegensusInputError(f"--method {args.method} with --pareto: a front's method is "
                                 f"one of {', '.join(FRONT_METHODS)}")
    if not args.pareto and args.method not in METHODS:
        raise RegensusInputError(f"--method {args.method}: an optimum's method is one of "
                                 f"{', '.join(METHODS)} ({', '.join(FRONT_METHODS)} are "
                                 "--pareto's)")


def _roads(args) -> int:
    """How many of ``--frequency``, ``--road-class``, ``--gd0``, ``--road`` and ``--route`` are
    given."""
    return sum(x is not None for x in (args.frequency, args.road_class, args.gd0, args.road,
                                       args.route))


def _profile(args):
    """The measured profile of ``--road``, read once."""
    from ..roads.profiles import read_road

    return read_road(args.road)


def _excitation(args, m):
    """``(excite, description, f_mean)``: the frequencies of ``--frequency``, the ISO class of
    ``--road-class`` at ``--speed``, or the measured profile of ``--road`` at ``--speed``."""
    speed = speed_of(args)
    if _roads(args) != 1:
        raise RegensusInputError("give the road, one of: --frequency F (a harmonic road; a list or "
                                 "range: its band mean), --road-class A-H or --gd0 G with --speed, "
                                 "--road FILE.crg|FILE.csv with --speed, or --route FILE.toml")
    if args.route is not None:
        if speed is not None:
            raise RegensusInputError("--route sets each segment's speed: drop --speed")
        from ..response.route import load_route

        return load_route(args.route), f"the route {args.route}", None
    if args.road is not None:
        if args.speed_trace is not None:
            if speed is not None:
                raise RegensusInputError("give --speed or --speed-trace, not both")
            return (_profile(args), f"the trip on {args.road} along {args.speed_trace}",
                    None)
        if speed is None:
            raise RegensusInputError("--road needs the speed: --speed V [m/s], --speed-kmh or "
                                     "--speed-trace FILE.csv")
        return _profile(args), f"the measured road {args.road} at {speed:g} m/s", None
    if args.frequency is not None:
        f = unique(parse_values(args.frequency, "--frequency", "Hz", FREQUENCY,
                                max_values=MAX_OPTIMIZE_FREQUENCIES), "--frequency", "Hz")
        return (f if f.size > 1 else float(f[0])), f"{args.frequency} Hz", float(f.mean())
    if args.gd0 is not None:
        if speed is None:
            raise RegensusInputError("--gd0 needs the speed: --speed V [m/s] or --speed-kmh")
        return None, f"an ISO 8608 road of G_d(n0) = {args.gd0:g} m^3 at {speed:g} m/s", None
    from ..roads.iso8608 import class_gd0

    class_gd0(args.road_class)
    if speed is None:
        raise RegensusInputError("--road-class needs the speed: --speed V [m/s] or --speed-kmh")
    return args.road_class, f"an ISO 8608 class {args.road_class} road at {speed:g} m/s", None


def _cmd_optimize(args):
    from ..design import optimize as opt

    m = model_from_args(args)
    variables = tuple(v.strip() for v in args.variables.split(","))
    if not args.variables.strip() or any(not v for v in variables):
        raise RegensusInputError(f"--variables {args.variables!r}: give the design variables, "
                                 "e.g. c_s or c_s,k_s (the model's parameters; c_s sets every "
                                 "corner's)")
    for v in variables:
        m.keys_of(v)
    bounds = _parse_bounds(args.bounds, variables) or None
    limits = objm.Constraints(**{k: None if v == 0 else v for k, v in  # 0: the limit off
                                 given(args, "body_acc_peak", "tire_load_peak").items()})
    out = output_folder(args.out)
    speed = speed_of(args)
    schedules = [x for x in (args.schedule, args.schedule_speed, args.schedule_class) if x]
    if len(schedules) > 1:
        raise RegensusInputError("give one of --schedule, --schedule-speed, --schedule-class")
    only_with(args, args.road is not None and not schedules,
              "with --road (a trip along the trace; not with a schedule)",
              speed_trace=args.speed_trace)
    only_with(args, args.frequency is not None or args.schedule is not None,
              "with --frequency or --schedule (a harmonic road)", amplitude=args.amplitude)
    only_with(args, any(x is not None for x in (args.road_class, args.gd0, args.route,
                                                args.schedule_class)),
              "with an ISO road (--road-class, --gd0, --schedule-class or --route)",
              lines=args.lines)
    only_with(args, not schedules, "without a schedule (a schedule's ISO road is "
              "--road-class or --schedule-class)", gd0=args.gd0, method=args.method)
    only_with(args, args.pareto, "with --pareto", points=args.points,
              population=args.population, generations=args.generations)
    only_with(args, not args.pareto and not schedules, "to the swarm (a --pareto front "
              "takes --population and --generations)", particles=args.particles,
              iterations=args.iterations)
    _check_method(args)
    if schedules:
        return _schedule(args, m, variables, bounds, limits, out, speed)
    excite, where, f_mean = _excitation(args, m)
    w = _weights(args, f_mean)
    from ..design.excitation import excitation
    from ..response.trip_road import load_speed_trace

    trace = None if args.speed_trace is None else load_speed_trace(args.speed_trace)
    # the road read once, and its lines (a measured road's, a trip's) taken once
    excite = excitation(excite, speed=speed, speed_trace=trace,
                        **given(args, "amplitude", "lines", "gd0"))  # else the verb's own
    common = dict(constraints=limits, bounds=bounds, speed=speed, solver=args.solver,
                  policy=args.policy)
    if args.pareto:
        from ..design.pareto import pareto_front

        front = pareto_front(m, excite, variables=variables, seed=args.seed,
                             **given(args, "method", "points", "population", "generations"),
                             progress=not args.json,
                             **common)
        if out is not None:
            from ..io.fileio import write_csv
            from ..output import plots

            with staged_directory(out) as stage:
                write_csv(stage / "pareto_front.csv", front.columns())
                plots.save(plots.pareto_figure(front), stage / "pareto_front.png")
        emit(args, front.to_dict(),
             f"Pareto front of the {m.name} model over {', '.join(variables)} on {where}: "
             f"{front.eta.size} non-dominated designs of {front.candidates}"
             + (f"; eta {front.eta.min():.3f}-{front.eta.max():.3f}" if front.eta.size
                else "; no feasible design"))
        return
    settings = given(args, "particles", "iterations")
    res = opt.optimize(m, excite, variables=variables, weights=w, form=args.form,
                       efficiency=args.efficiency, **given(args, "method"), seed=args.seed,
                       progress=not args.json, **common, **settings)
    text = [f"{res.method} optimum of the {m.name} model on {where}"
            + (f", Z = {float(np.ravel(excite.amplitude)[0]):g} m" if f_mean is not None
               else ""),
            f"  objective: {res.objective_text}",
            "  " + ", ".join(f"{v} = {x:.6g}" for v, x in zip(res.variables, res.x_opt))]
    if res.x_exact is not None and res.method == "pso":
        text.append(f"  exact optimum {res.x_exact[0]:.6g}; relative gap in J {res.gap:.2e}")
    text += [f"  eta = {res.eta:.4f}, p_load = {res.p_load:.4g} W, body_acc_rms = "
             f"{res.body_acc_rms:.4g} m/s^2, "
             f"tire_load_rms = {res.tire_load_rms:.4g} N, J = {res.objective:.6g}",
             "  feasible: " + ("yes" if res.feasible else
                               "NO - no design in the bounds meets the constraints; least "
                               "violation") + " "
             f"(body_acc_peak {res.body_acc_peak:.3g} m/s^2, tire_load_peak "
             f"{res.tire_load_peak:.4g} N; violation {res.violation:.3g})",
             f"  evaluations: {res.evaluations}"
             + (f", seed: {res.seed}" if res.seed is not None else "")]
    text += [f"  AT BOUND: {note}" for note in res.bound_notes()]
    if res.lift_off:
        text.append(f"  WARNING: wheel lift-off: the peak dynamic tire force "
                    f"{res.tire_force_peak:.4g} N reaches the static wheel load "
                    f"{res.static_wheel_load:.4g} N; the linear model no longer holds")
    if out is not None:
        _optimum_figure(res, out)
        text.append(f"  wrote optimum.json, design_curve.csv and design_curve.png to {out}")
    emit(args, res.to_dict(), "\n".join(text))


def _schedule(args, m, variables, bounds, limits, out, speed):
    from ..design.schedule import schedule

    if args.pareto:
        raise RegensusInputError("--pareto takes --frequency, --road-class or --road, not a "
                                 "schedule")
    if len(variables) != 1:
        raise RegensusInputError("a schedule optimises one design variable (--variables NAME)")
    if args.frequency is not None:
        raise RegensusInputError("give --frequency F or a schedule, not both")
    if args.route is not None:
        raise RegensusInputError("--route sets each segment's speed and road: a schedule "
                                 "runs over --schedule's frequencies or on one road")
    v = variables[0]
    if args.schedule:
        if args.road_class is not None or args.road is not None:
            raise RegensusInputError("--schedule is over frequencies; on an ISO road use "
                                     "--schedule-speed or --schedule-class, on a measured "
                                     "one --schedule-speed")
        excite = unique(parse_values(args.schedule, "--schedule", "Hz", FREQUENCY,
                                     max_values=MAX_SCHEDULE_FREQUENCIES), "--schedule", "Hz")
        kw = {"amplitude": args.amplitude, "speed": speed}
        over = "f [Hz]"
    elif args.schedule_speed:
        if (args.road_class is None) == (args.road is None):
            raise RegensusInputError("--schedule-speed needs the road: --road-class A-H or "
                                     "--road FILE.crg|FILE.csv")
        excite = args.road_class if args.road is None else _profile(args)
        kw = {"speed": unique(parse_values(args.schedule_speed, "--schedule-speed", "m/s",
                                           SPEED, max_values=1000), "--schedule-speed", "m/s")}
        over = "v [m/s]"
    else:
        if args.road is not None:
            raise RegensusInputError("--schedule-class is over ISO classes; on a measured "
                                     "road use --schedule-speed")
        excite = [c.strip() for c in args.schedule_class.split(",")]
        if speed is None:
            raise RegensusInputError("--schedule-class needs the speed: --speed V [m/s]")
        kw = {"speed": speed}
        over = "class"
    w = _weights(args, None)  # equal weights on the normalised terms unless given
    sched = schedule(m, excite, variable=v, weights=w, form=args.form,
                         efficiency=args.efficiency, constraints=limits,
                         bounds=None if bounds is None else bounds[v], **given(args, "lines"),
                         solver=args.solver, policy=args.policy, **kw)
    text = [f"the optimal {v} of the {m.name} model, {sched.over} by {sched.over} (weights "
            f"{w}, form {args.form}):",
            f"{over:>8s} {v + '*':>13s} {'eta':>7s} {'a_rms':>8s} {'F_rms':>8s} feasible"]
    step = max(1, len(sched.values) // 30)
    for i in range(0, len(sched.values), step):
        x = sched.values[i]
        text.append(f"{x if isinstance(x, str) else f'{x:8.3g}':>8s} {sched.x_opt[i]:13.1f} "
                    f"{fmt(sched.eta[i], '7.3f'):>7s} {sched.body_acc_rms[i]:8.3f} "
                    f"{sched.tire_load_rms[i]:8.1f} {'yes' if sched.feasible[i] else 'NO'}"
                    f"{' (at bound)' if sched.at_bound[i] else ''}"
                    f"{' LIFT-OFF' if sched.lift_off[i] else ''}")
    if sched.at_bound.any():
        from ..model.fields import unit_of

        text.append(f"  at a bound at {int(sched.at_bound.sum())} of {len(sched.values)} "
                    f"points (bounds {sched.bounds[0]:g}:{sched.bounds[1]:g} {unit_of(v)}): "
                    "the optimum may lie beyond it")
    if sched.lift_off.any():
        text.append(f"  WARNING: wheel lift-off at {int(sched.lift_off.sum())} of "
                    f"{len(sched.values)} points (peak tire force >= static wheel load)")
    if out is not None:
        from ..io.fileio import write_csv
        from ..output import plots

        with staged_directory(out) as stage:
            write_csv(stage / "schedule.csv", sched.columns())
            plots.save(plots.schedule_figure(sched), stage / "schedule.png")
        text.append(f"  wrote schedule.csv and schedule.png to {out}")
    emit(args, sched.to_dict(), "\n".join(text))


def _optimum_figure(res, out):
    """Fig. 4 of the optimum (its design curve) and the optimum, written to ``out``."""
    from ..io.fileio import write_csv, write_json
    from ..io.glossary import unit
    from ..model.fields import unit_of
    from ..output import plots
    from ..output.units import with_units_map

    curve = res.design_curve()
    v, key = curve["variable"], curve["metric"]
    cols = {f"{v} [{unit_of(v)}]": curve[v], "eta [1]": curve["eta"],
            f"{key} [{unit(key)}]": curve[key]}
    with staged_directory(out) as stage:
        write_csv(stage / "design_curve.csv", cols)
        write_json(stage / "optimum.json", with_units_map(res.to_dict()))
        plots.save(res.plot(), stage / "design_curve.png")


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("optimize", help="optimal design: swarm, exact, schedule, Pareto front")
    sp.add_argument("--frequency", help="excitation frequency [Hz] (a list or range: band mean)")
    sp.add_argument("--road-class", help="an ISO 8608 class A-H at --speed, instead of --frequency")
    sp.add_argument("--gd0", type=real("m^3", GD0),
                    help="an ISO 8608 road by its G_d(n0) [m^3] at --speed, instead of a class")
    sp.add_argument("--road", metavar="FILE.crg|FILE.csv",
                    help="a measured road at --speed (OpenCRG or a CSV profile: regensus "
                    "formats profile), instead of --frequency: its periodic steady state, line by "
                    "line in 0.5-15 Hz; the limits then bound the history's own peaks")
    sp.add_argument("--route", metavar="FILE.toml",
                    help="a route (regensus formats route): each segment at its speed, "
                    "weighted by its duration; the design judged over the whole route")
    sp.add_argument("--variables", default="c_s", help="design variables: the model's parameters, "
                    "e.g. c_s (every corner's), c_s.front,c_s.rear, k_s, R_L")
    g = sp.add_mutually_exclusive_group()
    g.add_argument("--weights", help="r1,r2,r3 (efficiency, comfort, road holding)")
    g.add_argument("--weights-preset", choices=tuple(objm.WEIGHT_PRESETS),
                   help="Table 2's weights (default: the nearest to --frequency; equal weights on "
                   "an ISO road)")
    sp.add_argument("--form", default="ratio", choices=objm.FORMS,
                    help="objective form: ratio, deficit, printed")
    sp.add_argument("--efficiency", default="eta", choices=("eta", "load"),
                    help="eta (the paper's, all of the motors' power) or load (the share "
                    "reaching R_L)")
    from ..design.optimize import METHODS
    from ..design.pareto import METHODS as FRONT_METHODS

    sp.add_argument("--method", choices=METHODS + FRONT_METHODS,
                    help="the optimum's: pso (the default, the paper's swarm) or exact; with "
                    "--pareto, the front's: auto (the default), grid or nsga2")
    sp.add_argument("--bounds", action="append", metavar="[NAME=]LO:HI",
                    help="bounds of a design variable [SI] (default: a damper 0.05-3x its base, "
                    "the paper's 50:3000 N·s/m; a spring ±50 %%; R_L 0:100 Ω) (repeatable)")
    sp.add_argument("--seed", type=seed_type, default=0, help="swarm / NSGA-II seed")
    sp.add_argument("--amplitude", type=real("m", AMPLITUDE),
                    help="road amplitude of a harmonic road [m] (default 0.015; with "
                    "--schedule the bench protocol's 15 mm / 5 mm)")
    add_speed(sp, "half and full cars: the wheels' delays; an ISO road's speed")
    sp.add_argument("--speed-trace", type=path_type, metavar="FILE.csv",
                    help="drive --road along this speed trace (columns time_s, speed_mps: "
                    "regensus formats speed-trace) instead of at --speed: the design judged on "
                    "the trip's periodic steady state")
    sp.add_argument("--particles", type=whole(1, MAX_PARTICLES),
                    help="swarm size (default 100)")
    sp.add_argument("--iterations", type=whole(1, MAX_ITERATIONS),
                    help="swarm iterations (default 100)")
    sp.add_argument("--population", type=whole(4, MAX_PARTICLES),
                    help="NSGA-II population of --pareto (default 100)")
    sp.add_argument("--generations", type=whole(1, MAX_ITERATIONS),
                    help="NSGA-II generations of --pareto (default 100)")
    sp.add_argument("--body-acc-peak", type=zero_or("m/s^2", objm.Constraints.BOUNDS[
                    "body_acc_peak"]),
                    help="the limit of the comfort acceleration's peak [m/s^2] (0: off; "
                    "default 4)")
    sp.add_argument("--tire-load-peak", type=zero_or("N", objm.Constraints.BOUNDS[
                    "tire_load_peak"]),
                    help="the limit of the worst tire's dynamic load peak [N] (0: off; "
                    "default 3000)")
    sp.add_argument("--schedule", metavar="FREQUENCIES",
                    help="the optimum at each frequency [Hz]: LO:HI:N or a,b,c")
    sp.add_argument("--schedule-speed", metavar="SPEEDS",
                    help="the optimum at each speed [m/s] on --road-class or --road: "
                    "LO:HI:N or a,b,c")
    sp.add_argument("--schedule-class", metavar="A,B,...",
                    help="the optimum on each ISO 8608 class at --speed")
    sp.add_argument("--pareto", action="store_true", help="the Pareto front instead")
    sp.add_argument("--points", type=whole(2, 10_000_000),
                    help="with --pareto and one design variable: the candidates of its grid "
                    "(default 2001)")
    sp.add_argument("--lines", type=whole(10, MAX_LINES),
                    help="spectral lines of an ISO road (default 2000)")
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="the model's fast path or the general solve")
    sp.add_argument("--out", metavar="DIR", help="write CSV and figures here")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_optimize)
