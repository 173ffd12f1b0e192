"""The time-domain commands: ``simulate``, ``bench`` and ``compare``, on any model."""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError
from ..io.fileio import rows_to_columns, staged_directory, with_units
from ..io.limits import (
    DAMPING,
    DURATION,
    INDUCTANCE,
    MAX_BENCH_POINTS,
    MAX_SAMPLES,
    RTOL,
    TIME_STEP,
    check_budget,
)
from ..io.version import __version__
from ..model.fields import unit_table
from ._common import (
    JSON_HELP,
    add_model_options,
    add_speed,
    add_tire_contact,
    emit,
    fmt,
    given,
    model_from_args,
    nonlinear_lines,
    only_with,
    output_folder,
    output_path,
    parse_values,
    path_type,
    real,
    seed_type,
    speed_of,
    unique,
    with_damper_table,
    zero_or,
)


def _road(args, speed):
    """The road of ``--road``, ``--road-file`` or ``--road-class`` (a seeded realisation)."""
    from ..roads.iso8608 import DEFAULT_BAND, realise
    from ..roads.signals import load_road_csv, parse_road

    if sum(x is not None for x in (args.road, args.road_file, args.road_class)) != 1:
        raise RegensusInputError("give one road: --road SPEC, --road-file FILE.csv or "
                                 "--road-class A-H (a seeded ISO 8608 realisation)")
    if args.road is not None:
        return parse_road(args.road, args.dt, speed=speed, duration=args.duration)
    if args.road_file is not None:
        return load_road_csv(args.road_file)
    if speed is None or args.duration is None:
        raise RegensusInputError("--road-class needs --speed [m/s] and --duration [s]")
    rate = 1.0 / args.dt
    check_budget(args.duration * rate + 1, MAX_SAMPLES, "time samples (duration / dt)")
    return realise(args.road_class, speed, args.duration, max(rate, 20 * DEFAULT_BAND[1]),
                   **given(args, "seed"), random_amplitudes=True)


def _cmd_simulate(args):
    from ..io.fileio import write_csv
    from ..response.timedomain import check_ct_rule, parse_load, simulate

    r_l, cap = (None, None) if args.load is None else parse_load(args.load, "--load")
    bump = args.road is not None and args.road.strip().startswith("bump")
    only_with(args, args.road_class is not None, "with --road-class", seed=args.seed)
    only_with(args, args.road_class is not None or bump, "with a bump road or --road-class",
              duration=args.duration)
    only_with(args, cap is not None, "with --load supercap:...", window=args.window,
              rtol=args.rtol)
    m = with_damper_table(args, model_from_args(args, c_s=("--cs", args.cs),
                                                R_L=("--load", r_l)))
    check_ct_rule(args.ct_at)
    speed = speed_of(args)
    out = output_folder(args.out)
    road = _road(args, speed)
    from .control import control_options

    control = control_options(args)
    if control and (args.load is not None or args.inductance):
        raise RegensusInputError("--control: the converter sets the motors' currents, so "
                                 "there is no --load or --inductance to give with it")
    sim = simulate(m, road, load=cap, inductance=args.inductance, speed=speed, dt=args.dt,
                   ct_at=args.ct_at, tire_contact=args.tire_contact,
                   **given(args, "window", "rtol"), **control, solver=args.solver,
                   policy=args.policy,
                   progress=not args.json)
    s = sim.summary()
    s["load"] = "converter" if args.control is not None else (args.load or "R_L")
    if args.road_class is not None:
        s["road"] = {"class": args.road_class, "seed": road.seed, "duration": args.duration,
                     "lines": int(road.frequency.size)}
    e = sim.energy
    lines = [f"the {m.name} model ({m.describe()}) on {_describe(args, road)}"
             + (f" at {speed:g} m/s" if speed else "") + f"; {sim.method}"]
    for g in sim.segments:
        extra = ""
        if "cap_voltage_rms" in g:
            extra = f", cap_voltage_rms {g['cap_voltage_rms']:.4g} V, p_cap {g['p_cap']:.4g} W"
        lines.append(f"  {g['frequency']:.4g} Hz, {1000 * g['amplitude']:.3g} mm: body_acc_rms "
                     f"{g['body_acc_rms']:.4g} m/s^2, tire_load_rms {g['tire_load_rms']:.4g} N, "
                     f"p_out {g['p_out']:.4g} W, p_load {g['p_load']:.4g} W, eta "
                     f"{fmt(g['eta'])}{extra}"
                     + ("  LIFT-OFF (peak tire force at the static wheel load)"
                        if g.get("lift_off") else ""))
    if sim.control is not None:
        from .control import control_lines

        lines += control_lines(sim)
    else:
        lines.append(f"  over the run: body_acc_rms {s['body_acc_rms']:.4g} m/s^2, worst "
                     f"tire's tire_load_rms {s['tire_load_rms']:.4g} N")
    if sim.nonlinear is not None:
        lines += nonlinear_lines(sim.nonlinear, e)
    elif sim.control is not None:
        pass
    elif cap is None:
        lines.append(f"  energy: from the road {e['e_in']:.4g} J, dampers {e['e_cs']:.4g} J, "
                     f"tires {e['e_ct']:.4g} J, motors {e['e_out']:.4g} J (to the loads "
                     f"{e['e_load']:.4g} J = {e['e_load'] / 3600:.4g} Wh), stored "
                     f"{e['stored_change']:.3g} J; residual {e['balance_residual']:.3g} J")
        if e["e_load"] == 0:
            lines.append("  note: R_L = 0, the coils are closed on themselves: the motors' "
                         "electrical power heats their own coils and nothing is harvested")
    else:
        lines.append(f"  energy: from the road {e['e_in']:.4g} J, motors {e['e_out']:.4g} J, "
                     f"harvested into the capacitors {e['stored_cap']:.4g} J = "
                     f"{e['stored_cap'] / 3600:.4g} Wh; final capacitor voltage "
                     f"{float(np.mean(sim.v_c[-1])):.4g} V; residual "
                     f"{e['balance_residual']:.3g} J")
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            write_csv(stage / "time_series.csv", _series(sim),
                      notes=[lines[0]], meta={"model": m.name, "load": args.load or "R_L",
                                              **({"seed": s["seed"]} if "seed" in s else {})})
            if sim.segments:
                write_csv(stage / "segments.csv", _segment_columns(sim.segments))
            plots.save(plots.fig5_figure(sim), stage / "fig5_time_domain.png")
        lines.append(f"  wrote time_series.csv, segments.csv and fig5_time_domain.png to {out}")
    emit(args, s, "\n".join(lines))


def _describe(args, road):
    if args.road is not None:
        return args.road
    if args.road_file is not None:
        return str(args.road_file)
    return f"an ISO 8608 class {args.road_class} realisation (seed {road.seed})"


def _series(sim) -> dict:
    """The time series of a run as CSV columns, each header with its unit."""
    m = sim.model
    cols = {"t [s]": sim.t}
    for j, w in enumerate(m.inputs):
        cols[f"{w} [m]"] = sim.u[:, j]
    for i, dof in enumerate(m.dofs):
        cols[f"{dof} [{m.dof_units[i]}]"] = sim.q[:, i]
    for i, dof in enumerate(m.dofs):
        cols[f"acceleration.{dof} [{m.dof_units[i]}/s^2]"] = sim.acceleration(dof)
    cols["body_acc [m/s^2]"] = sim.body_acc
    for j, t in enumerate(sim.tires):
        cols[f"tire_load.{t} [N]"] = sim.tire_load[:, j]
    for j, s in enumerate(sim.suspensions):
        cols[f"stroke.{s or 'quarter'} [m]"] = sim.stroke[:, j]
    for k, v in sim.power.items():
        cols[f"power.{k} [W]"] = v
    cols["p_in [W]"] = sim.p_in
    if sim.nonlinear is not None:  # the road's push on each tire, and each stop's force
        for j, t in enumerate(sim.tires):
            cols[f"contact_force.{t} [N]"] = sim.contact_force[:, j]
        for name, force in sim.stop_force.items():
            cols[f"stop_force.{name} [N]"] = force
    for j, e in enumerate(m.motors()):
        if sim.current is not None:
            cols[f"current.{e.name} [A]"] = sim.current[:, j]
        if sim.cap_voltage is not None:
            cols[f"cap_voltage.{e.name} [V]"] = sim.cap_voltage[:, j]
    return cols


#: units of the per-segment summaries (CSV headers carry them)
SEGMENT_UNITS = unit_table("frequency", "amplitude", "c_t", "body_acc_rms", "tire_load_rms",
                      "stroke_rms", "stroke_velocity_rms", "p_cs", "p_ct", "p_out", "p_in",
                      "p_load", "load_recovery", "eta", "cap_voltage_rms", "cap_voltage_end",
                      "tire_force_peak", "lift_off", index="", duration="s", t_start="s",
                      t_end="s", phase="rad", height_jump="m", inductance="H", settled="1",
                      p_cap="W", harmonic_body_acc_rms="m/s^2", harmonic_tire_load_rms="N",
                      harmonic_eta="1", ct_rule="")


def _segment_columns(segs):
    keys = [k for k in segs[0] if not isinstance(segs[0][k], (list, dict))]

    def head(k):
        unit = SEGMENT_UNITS.get(k, "")
        return f"{k} [{unit}]" if unit else k

    return {head(k): ["" if s[k] is None else s[k] for s in segs] for k in keys}


def _protocol(args):
    from dataclasses import replace

    from ..response.protocol import as_protocol

    protocol = as_protocol(args.protocol)
    if getattr(args, "dampers", None) is not None:
        d = unique(parse_values(args.dampers, "--dampers", "N·s/m", DAMPING,
                                max_values=MAX_BENCH_POINTS), "--dampers", "N·s/m")
        protocol = protocol.with_dampers(d)
    if getattr(args, "duration", None) is not None:
        protocol = replace(protocol, duration=args.duration)
    return protocol


def _cmd_bench(args):
    from ..io.fileio import write_csv
    from ..response import bench as bench_mod

    m = model_from_args(args)
    speed = speed_of(args)
    protocol = _protocol(args)
    out = output_folder(args.out)
    only_with(args, args.synthetic is not None, "with --synthetic FILE.csv", noise=args.noise,
              seed=args.seed)
    from ..response.measured import SYNTHETIC_NOISE, SYNTHETIC_SEED, synthetic_measurements

    noise = SYNTHETIC_NOISE if args.noise is None else args.noise
    seed = SYNTHETIC_SEED if args.seed is None else args.seed
    if args.synthetic:
        output_path(args.synthetic, (".csv",))
    bench_mod.check_bench(m, *bench_mod.grid(protocol), protocol, policy=args.policy,
                          tire_contact=args.tire_contact)
    res = bench_mod.bench(m, protocol, speed=speed, tire_contact=args.tire_contact,
                          **given(args, "rtol"), policy=args.policy, progress=not args.json)
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            write_csv(stage / "bench.csv", res.columns())
            plots.save(plots.fig7_figure(res), stage / "fig7_bench.png")
            plots.save(plots.fig8_figure(res.fig8_rows()), stage / "fig8_linear_vs_bench.png")
    if args.synthetic:
        syn = synthetic_measurements(res, seed, noise)
        write_csv(args.synthetic, rows_to_columns(syn), notes=[
            f"SYNTHETIC data made by regensus {__version__}: the "
            f"simulated bench times exp(N(0, {noise:g})), seed {seed}; not a "
            "measurement"], meta={"synthetic": True, "seed": seed, "noise": noise})
    f = res.findings()
    drive = ("every wheel in phase" if speed is None
             else f"driven as a sine road at {speed:g} m/s")
    text = [f"bench of the {m.name} model ({m.describe()}): {len(res.rows)} points "
            f"({len(protocol.frequencies)} frequencies x {len(protocol.dampers)} dampers), "
            f"{protocol.duration:g} s each; worst energy-book residual "
            f"{res.energy_balance:.1e}"]
    if len(m.inputs) > 1:
        text.append(f"a rig shaking every wheel, {drive}; c_s is every suspension damper; "
                    f"acceleration at {m.comfort_dof}, the most loaded tire, the motors' mean "
                    "capacitor voltage")
    text.append(f"{'f [Hz]':>7s} {'c_s [N·s/m]':>12s} {'body acc RMS [m/s^2]':>21s} "
                f"{'tire load RMS [N]':>18s} {'cap. voltage RMS [V]':>21s}")
    for r in res.rows:
        text.append(f"{r['frequency']:7.3g} {r['c_s']:12.0f} {r['body_acc_rms']:21.4g} "
                    f"{r['tire_load_rms']:18.4g} {r['cap_voltage_rms']:21.4g}"
                    + ("  LIFT-OFF" if r["lift_off"] else "")
                    + (f"  in the air {r['air_time']:.3g} s" if r.get("air_time") else ""))
    if "nonlinear_share" in res.rows[0]:
        worst = max(res.rows, key=lambda r: r["nonlinear_share"])
        text.append(f"nonlinear elements ({args.tire_contact} tire contact): outside the linear "
                    f"regime at most {100 * worst['nonlinear_share']:.3g} % of the window "
                    f"({worst['frequency']:g} Hz, {worst['c_s']:g} N·s/m); the *_linear columns "
                    "are the linearised model")
    text.append(f"capacitor voltage falls as the damper grows: "
                f"{'yes' if f['cap_voltage_falls_with_damper'] else 'no'} "
                f"({100 * f['cap_voltage_falls_share']:.0f} % of frequencies)")
    scores = ", ".join(f"{float(d):g} N·s/m: {v:.3f}" for d, v in f["balance_score"].items())
    text.append(f"damper balancing the three across the band: {f['balanced_damper']:g} N·s/m "
                f"(balance scores, lower is better: {scores})")
    if f["uncharged_frequencies"]:
        text.append("the capacitor stays at 0 V at "
                    f"{', '.join(f'{x:g}' for x in f['uncharged_frequencies'])} Hz for a damper "
                    "(the diodes' drop is above the coil's EMF): the scores leave the voltage "
                    "out there")
    emit(args, res.to_dict(), "\n".join(text))


def _cmd_compare(args):
    from ..io.fileio import write_csv
    from ..response import bench as bench_mod
    from ..response import measured
    from ..response.rig import is_rig_table

    m = model_from_args(args)
    speed = speed_of(args)
    protocol = _protocol(args)
    out = output_folder(args.out)
    if is_rig_table(args.measured):
        return _compare_rig(args, m, out)
    meas = measured.load_measured(args.measured, protocol.amplitude, protocol.window)
    bench_mod.check_bench(m, [r["frequency"] for r in meas.rows],
                          [r["c_s"] for r in meas.rows], protocol, policy=args.policy,
                          tire_contact=args.tire_contact)
    res = measured.compare(m, meas, protocol=protocol, speed=speed,
                           tire_contact=args.tire_contact, policy=args.policy)
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            rows = res["rows"]
            write_csv(stage / "comparison.csv",
                      with_units(rows_to_columns(rows), measured.COMPARISON_UNITS))
            plots.save(res.plot(), stage / "fig8_simulation_vs_test.png")
    text = [f"{len(res['rows'])} measured points from {res['source']} ({res['kind']}) against "
            f"the {m.name} model's rig"]
    text += _statistics_lines(res["statistics"])
    emit(args, res, "\n".join(text))


def _statistics_lines(stats: dict, units: dict | None = None, mre: str = "+.3f",
                      r2: str = ".3f") -> list:
    """A comparison's fit statistics, a line per quantity measured."""
    out = []
    for q, st in stats.items():
        if st["n"]:
            m = "-" if st["mean_relative_error"] is None else format(st["mean_relative_error"],
                                                                     mre)
            r = "-" if st["r2"] is None else format(st["r2"], r2)
            unit = f" {units[q]}" if units else ""
            out.append(f"  {q:16s} n={st['n']:3d}  RMSE {st['rmse']:.4g}{unit}  mean rel. "
                       f"error {m}  R² {r}")
    return out


def _compare_rig(args, m, out):
    """``compare`` on a resistive rig's table: every channel against the harmonic model."""
    from ..io.fileio import write_csv
    from ..response import measured

    for flag, is_given in (("--speed", speed_of(args) is not None),
                           ("--tire-contact", args.tire_contact != "linear"),
                           ("--protocol", args.protocol is not None)):
        if is_given:
            raise RegensusInputError(f"{flag}: {args.measured} is a resistive rig's table "
                                     "(R_L or the rig's channels), compared with the harmonic "
                                     "model; the option is for the supercapacitor bench")
    res = measured.compare(m, args.measured)
    rows = res["rows"]
    if out is not None:
        with staged_directory(out) as stage:
            header = {**unit_table("frequency", "amplitude", "c_s", "R_L"), **res["units"],
                      **{f"{c}_sim": u for c, u in res["units"].items()}}
            write_csv(stage / "comparison.csv", with_units(rows_to_columns(rows), header))
            from ..output import plots

            plots.save(res.plot(), stage / "comparison.png")
    text = [f"{len(rows)} measured points from {res['source']} ({res['kind']}) against the "
            f"{m.name} model on a rig with every motor on its R_L"]
    text += _statistics_lines(res["statistics"], res["units"], mre="+.3g", r2=".6f")
    if out is not None:
        text.append(f"wrote comparison.csv and comparison.png to {out}")
    emit(args, res, "\n".join(text))


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("simulate", help="a time history (Fig. 5) with the motors' load, on "
                        "any model")
    sp.add_argument("--road", help="sine:F:Z:T[,sine:...] | sweep:F0:F1:Z:T | "
                    "bump:SHAPE:H:L[:P]@X (with --speed; regensus drive --bump's syntax)")
    sp.add_argument("--road-file", metavar="FILE.csv", type=path_type,
                    help="road with columns time_s [s], z_g_m [m] (regensus formats road)")
    sp.add_argument("--road-class", help="a seeded ISO 8608 realisation of class A-H (with "
                    "--speed and --duration), solved by superposition")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING),
                    help="damper coefficient c_s [N·s/m] (every suspension's)")
    sp.add_argument("--load",
                    help="every motor's load: short (R_L = 0) | resistor:R (Ω) | "
                    "supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]] (F, Ω, V, V, Ω, V) (default: the "
                    "model's R_L; the paper's is 0)")
    sp.add_argument("--inductance", type=zero_or("H", INDUCTANCE), default=0.0,
                    help="every motor's coil inductance L [H] (0: the motor as c_eq)")
    add_speed(sp, "the wheels' delays, a bump's speed, a realisation's")
    sp.add_argument("--duration", type=real("s", DURATION),
                    help="how long a bump road or a realisation lasts [s]")
    sp.add_argument("--seed", type=seed_type,
                    help="with --road-class: the seed of the realisation (default 0)")
    sp.add_argument("--dt", type=real("s", TIME_STEP), default=1e-3,
                    help="sample step of sine segments, sweeps and bumps [s]")
    sp.add_argument("--ct-at", default="dominant",
                    help="the tires' damping on a sampled road: dominant | wheel-hop | "
                    "frequency:F | value:C (sine segments hold the law at each one's own; a "
                    "bump, which has no dominant line, at the wheel hop)")
    add_tire_contact(sp)
    sp.add_argument("--window", type=real("1", (1e-3, 1.0)),
                    help="with a supercapacitor: the share of each segment's end its figures "
                    "are taken over [1] (default 0.5)")
    sp.add_argument("--rtol", type=real("1", RTOL),
                    help="with a supercapacitor: the relative tolerance of its integration "
                    "[1] (default 1e-7)")
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="auto: exact sine segments on a one-input model; general: the "
                    "first-order hold for every road")
    sp.add_argument("--control", metavar="LAW[:GAIN=VALUE,...]",
                    help="control the motors' currents by a law (regensus control laws), e.g. "
                    "skyhook:c_sky=2500; the run is then sampled at --control-rate")
    from .control import add_converter_options

    add_converter_options(sp)
    sp.add_argument("--out", metavar="DIR", help="write time series, segments and Fig. 5")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_simulate)

    sp = sub.add_parser("bench", help="the bench test of Sec. 5 with the supercapacitor, on "
                        "any model's rig")
    sp.add_argument("--protocol", metavar="FILE.toml", type=path_type,
                    help="protocol TOML (regensus formats protocol; default: the paper's Sec. 5)")
    sp.add_argument("--dampers", help="dampers [N·s/m], e.g. 200,400,1000")
    sp.add_argument("--duration", type=real("s", DURATION),
                    help="simulated time per point [s] (default: the protocol's, 10 s)")
    add_speed(sp, "a multi-wheel rig driven as a sine road; default every wheel in phase")
    add_tire_contact(sp, table=False)
    sp.add_argument("--rtol", type=real("1", RTOL),
                    help="relative tolerance of the integration [1] (default 1e-7)")
    sp.add_argument("--out", metavar="DIR", help="write bench.csv, Fig. 7 and Fig. 8")
    sp.add_argument("--synthetic", metavar="FILE.csv", type=path_type,
                    help="also write a SYNTHETIC measured table (bench times noise)")
    sp.add_argument("--noise", type=real("1", (0.0, 1.0)),
                    help="with --synthetic: the noise, the log-normal's sigma [1] (default "
                    "0.05)")
    sp.add_argument("--seed", type=seed_type,
                    help="with --synthetic: the seed of the noise (default 0)")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_bench)

    sp = sub.add_parser("compare", help="measured bench data against the simulation (Fig. 8)")
    sp.add_argument("--measured", required=True, metavar="FILE.csv", type=path_type,
                    help="measured bench results or a time series (regensus formats measured)")
    sp.add_argument("--protocol", metavar="FILE.toml", type=path_type,
                    help="protocol (supercap, duration)")
    add_speed(sp, "a multi-wheel rig driven as a sine road; default every wheel in phase")
    add_tire_contact(sp, table=False)
    sp.add_argument("--out", metavar="DIR", help="write comparison.csv and Fig. 8")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_compare)
