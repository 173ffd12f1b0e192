"""The time-domain commands: simulate, bench, compare."""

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
    SPEED,
    TIME_STEP,
    check_budget,
)
from ._common import (
    JSON_HELP,
    add_model_options,
    add_params_options,
    emit,
    load_params,
    load_vehicle,
    output_folder,
    output_path,
    parse_values,
    path_type,
    real,
    seed_type,
    unique,
    zero_or,
)


# --- simulate / bench / compare ---------------------------------------------------------------
def _parse_load(text):
    """``short``, ``resistor:R`` (Ω) or ``supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]]``."""
    from ..response.harvester import Supercap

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


def _simulate_vehicle(args):
    """``simulate --model NAME --road-class C --speed V --duration T``: a seeded ISO 8608
    realisation through any vehicle model, exact by superposition."""
    from ..io.fileio import write_csv
    from ..response import random_road as rr
    from ..response.timedomain_vehicle import multisine_history

    if args.road or args.road_file:
        return _simulate_vehicle_sampled(args)
    if args.road_class is None or args.speed is None or args.duration is None:
        raise RegensusInputError("simulate --model needs --road-class A-H, --speed [m/s] and "
                                 "--duration [s]")
    if args.load != "short" or args.inductance:
        raise RegensusInputError("with --model on a random road, --load and --inductance are "
                                 "for sampled roads (--road sweep:...|bump:..., --road-file); "
                                 "here each motor works into its R_L (set by --set)")
    m = load_vehicle(args, c_s=("--cs", args.cs))
    rate = 1.0 / args.dt
    check_budget(args.duration * rate + 1, MAX_SAMPLES, "time samples (duration / dt)")
    real = rr.realise(args.road_class, args.speed, args.duration, max(rate, 20 * 15.0),
                      seed=args.seed, random_amplitudes=True)
    t = np.linspace(0.0, args.duration, int(round(args.duration * rate)) + 1)
    out = output_folder(args.out)
    hist = multisine_history(m, real.frequency, real.amplitude, real.phase, t,
                             speed=args.speed, policy=args.tire_policy)
    mean = hist.mean_power()
    T = args.duration
    motors = sum(v for k, v in mean.items() if k.startswith("motor"))
    comfort = hist.acceleration[:, m.dofs.index(m.comfort_dof)]
    result = {"model": m.name, "preset": m.preset, "road_class": args.road_class,
              "speed": args.speed, "duration": T, "seed": args.seed, "lines":
              int(real.frequency.size), "mean_power": mean, "energy": {k: v * T for k, v in
                                                                         mean.items()},
              "p_motor": motors, "energy_motor_wh": motors * T / 3600,
              "p_in": hist.mean_road_power(),
              "comfort_acceleration_rms": float(np.sqrt(np.trapezoid(comfort ** 2, t) / T)),
              "units": {"speed": "m/s", "duration": "s", "mean_power": "W", "energy": "J",
                        "p_motor": "W", "energy_motor_wh": "Wh", "p_in": "W",
                        "comfort_acceleration_rms": "m/s^2"}}
    lines = [f"{m.name} ({m.preset}) on an ISO 8608 class {args.road_class} realisation "
             f"(seed {args.seed}, {real.frequency.size} lines) at {args.speed:g} m/s for "
             f"{T:g} s, exact by superposition"]
    lines += [f"  {k:16s} mean {v:10.4g} W, energy {v * T:10.4g} J" for k, v in mean.items()]
    lines.append(f"  motors {motors:.4g} W ({motors * T / 3600:.4g} Wh over the run); from the "
                 f"road {result['p_in']:.4g} W; comfort RMS at {m.comfort_dof} "
                 f"{result['comfort_acceleration_rms']:.4g} m/s^2")
    if out is not None:
        cols = {"t [s]": t}
        for i, dof in enumerate(m.dofs):
            cols[f"acc_{dof} [{m.dof_units[i]}/s^2]"] = hist.acceleration[:, i]
        for j, name in enumerate(m.inputs):
            cols[f"{name} [m]"] = hist.road[:, j]
        cols.update({f"{k} [W]": v for k, v in hist.power.items()})
        with staged_directory(out) as stage:
            write_csv(stage / "time_series.csv", cols, notes=[
                f"regensus simulate --model {m.name}: class {args.road_class}, "
                f"{args.speed:g} m/s, seed {args.seed}"],
                meta={"model": m.name, "seed": args.seed, "road_class": args.road_class,
                      "speed_m_per_s": args.speed})
        lines.append(f"  wrote time_series.csv to {out}")
    emit(args, result, "\n".join(lines))


def _simulate_vehicle_sampled(args):
    """``simulate --model NAME --road bump:...|sweep:... | --road-file F --speed V``."""
    from ..response import timedomain as td
    from ..response.timedomain_vehicle import simulate_sampled
    from ..roads import signals as road_mod

    if args.road_class is not None:
        raise RegensusInputError("give one road: --road, --road-file or --road-class")
    kind, cap = _parse_load(args.load)
    if kind == "resistor":
        raise RegensusInputError("with --model, --load takes short or supercap:...; set each "
                                 "motor's resistor by --set (e.g. R_L_front=10)")
    if args.inductance and kind != "supercap":
        raise RegensusInputError(f"--inductance {args.inductance:g} H: with --model the coil "
                                 "inductance is for --load supercap:... (the linear models "
                                 "take each motor as c_eq)")
    m = load_vehicle(args, c_s=("--cs", args.cs))
    out = output_folder(args.out)
    road = (road_mod.parse_road(args.road, args.dt) if args.road
            else road_mod.load_road_csv(args.road_file))
    segments = road if isinstance(road, list) else None
    if segments is not None:
        if kind == "supercap":
            raise RegensusInputError("with --model, --load supercap takes a sampled road "
                                     "(sweep, bump or --road-file); sine segments run with "
                                     "each motor on its own R_L")
        if args.ct_rule != "dominant":
            raise RegensusInputError("sine segments hold the tire law at each segment's own "
                                     "frequency: --ct-rule is for sampled roads")
        from ..response.timedomain_vehicle import simulate_segments_vehicle

        sim = simulate_segments_vehicle(m, segments, speed=args.speed, dt=args.dt,
                                        policy=args.tire_policy)
        label = ", ".join(f"{s.frequency:g} Hz {1000 * s.amplitude:g} mm {s.duration:g} s"
                          for s in segments)
        return _vehicle_result(args, m, sim, f"sine segments ({label})",
                               "first-order hold, c_t the law at each segment's frequency",
                               out)
    rule, _, value = args.ct_rule.partition(":")
    if rule == "value":
        raise RegensusInputError("--ct-rule value:C is for the quarter car; with --model use "
                                 "dominant or frequency:F (the law held at F Hz)")
    td.check_ct_rule(args.ct_rule)
    ct_frequency = float(value) if rule == "frequency" else road.dominant_frequency()
    if not ct_frequency > 0:
        raise RegensusInputError("ct rule 'dominant': the road has no oscillating content; "
                                 "give --ct-rule frequency:F")
    if kind == "supercap":
        return _harvest_vehicle(args, m, road, cap, ct_frequency, out)
    sim = simulate_sampled(m, road.t, road.z_g, speed=args.speed, c_t_frequency=ct_frequency,
                           policy=args.tire_policy)
    _vehicle_result(args, m, sim, road.label, f"first-order hold, c_t held at {sim.c_t:.4g} "
                    f"N·s/m (the law at {ct_frequency:.3g} Hz)", out)


def _vehicle_result(args, m, sim, label, how, out):
    """Report a vehicle model's simulation: energy per element, books, comfort; CSV."""
    from ..io.fileio import write_csv

    e = sim.energy
    comfort = sim.acceleration(m.comfort_dof)
    result = {"model": m.name, "preset": m.preset, "road": label, "speed": args.speed,
              "c_t": sim.c_t, "energy": e, "comfort_acceleration_peak":
              float(np.max(np.abs(comfort))), "energy_balance_relative":
              e["residual"] / e["e_in"] if e["e_in"] else None,
              "units": {"speed": "m/s", "c_t": "N·s/m", "energy": "J",
                        "comfort_acceleration_peak": "m/s^2", "energy_balance_relative": "1"}}
    lines = [f"{m.name} ({m.preset}) on {label}, driven at {args.speed:g} m/s"
             if args.speed else f"{m.name} ({m.preset}) on {label}"]
    lines[0] += f"; {how}"
    lines += [f"  {k:16s} {v:12.5g} J" for k, v in e.items()
              if k not in ("e_in", "stored_change", "residual")]
    lines.append(f"  from the road {e['e_in']:.5g} J, stored {e['stored_change']:.3g} J, "
                 f"residual {e['residual']:.3g} J; peak comfort acceleration at "
                 f"{m.comfort_dof} {result['comfort_acceleration_peak']:.4g} m/s^2")
    if out is not None:
        cols = {"t [s]": sim.t}
        for i, dof in enumerate(m.dofs):
            cols[f"{dof} [{m.dof_units[i]}]"] = sim.q[:, i]
        for j, name in enumerate(m.inputs):
            cols[f"{name} [m]"] = sim.road[:, j]
        with staged_directory(out) as stage:
            write_csv(stage / "time_series.csv", cols)
        lines.append(f"  wrote time_series.csv to {out}")
    emit(args, result, "\n".join(lines))


def _harvest_vehicle(args, m, road, cap, ct_frequency, out):
    """The rectifier and supercapacitor on every motor of a vehicle model."""
    from ..io.fileio import write_csv
    from ..response.timedomain_vehicle import harvest_sampled

    h = harvest_sampled(m, road.t, road.z_g, cap, speed=args.speed,
                        c_t_frequency=ct_frequency, policy=args.tire_policy,
                        inductance=args.inductance)
    e = h.energy
    harvested = h.harvested()
    result = {"model": m.name, "preset": m.preset, "road": road.label, "speed": args.speed,
              "supercap": cap.to_dict(), "inductance": args.inductance, "energy": e,
              "harvested_energy": harvested,
              "harvested_total": sum(harvested.values()),
              "final_cap_voltage": dict(zip(harvested, h.cap_voltage[-1].tolist())),
              "energy_balance_relative": e["residual"] / e["e_in"] if e["e_in"] else None,
              "units": {"speed": "m/s", "inductance": "H", "energy": "J",
                        "harvested_energy": "J", "harvested_total": "J", "final_cap_voltage": "V",
                        "energy_balance_relative": "1"}}
    lines = [f"{m.name} ({m.preset}) on {road.label}"
             + (f", driven at {args.speed:g} m/s" if args.speed else "")
             + f"; a rectifier and a {cap.capacitance:g} F supercapacitor on every motor"]
    for name, v in harvested.items():
        lines.append(f"  {name:14s} harvested {v:10.4g} J ({v / 3600:.4g} Wh), final voltage "
                     f"{result['final_cap_voltage'][name]:.4g} V")
    lines.append(f"  from the road {e['e_in']:.5g} J, to the motors {e['e_motors']:.5g} J; "
                 f"books residual {e['residual']:.3g} J")
    if out is not None:
        cols = {"t [s]": h.t}
        for j, name in enumerate(harvested):
            cols[f"{name} cap_voltage [V]"] = h.cap_voltage[:, j]
        with staged_directory(out) as stage:
            write_csv(stage / "time_series.csv", cols)
        lines.append(f"  wrote time_series.csv to {out}")
    emit(args, result, "\n".join(lines))


def _cmd_simulate(args):
    from ..io.fileio import write_csv
    from ..response import timedomain as td
    from ..roads import signals as road_mod

    if args.model != "quarter" or args.preset is not None:
        return _simulate_vehicle(args)
    kind, load = _parse_load(args.load)
    p = load_params(args, c_s=("--cs", args.cs),
                    R_L=("--load resistor:R_L", load if kind == "resistor" else None))
    td.check_ct_rule(args.ct_rule)
    if (args.road is None) == (args.road_file is None):
        raise RegensusInputError("give one road: --road SPEC or --road-file FILE.csv")
    out = output_folder(args.out)
    if args.road:
        road = road_mod.parse_road(args.road, args.dt)
    else:
        road = road_mod.load_road_csv(args.road_file)
    inductance = args.inductance
    if kind == "supercap":
        from ..response.harvester import simulate_supercap_road

        result = simulate_supercap_road(p, road, load, args.dt, args.ct_rule, args.tire_policy,
                                        progress=not args.json, inductance=inductance)
        series = result.pop("series")
        result["load"] = args.load
        result["units"] = {"energy_books": "J", "harvested_energy": "J", "c_s": "N·s/m",
                           "inductance": "H", "recovery_efficiency_to_capacitor": "1"}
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
    result = {"method": sim.method, "c_s": p.c_s, "R_L": p.R_L, "load": args.load,
              "dt": float(sim.t[1] - sim.t[0]), "segments": segs, "energy": energy,
              "energy_balance_relative": energy["balance_residual"] / energy["e_in"]
              if energy["e_in"] else None,
              "units": {"c_s": "N·s/m", "R_L": "Ω", "dt": "s", "energy": "J",
                        "energy_balance_relative": "1"}}
    if out is not None:
        with staged_directory(out) as stage:
            from ..output import plots

            cols = {"t [s]": sim.t, "z_g [m]": sim.z_g, "z_s [m]": sim.z_s, "z_t [m]": sim.z_t,
                    "body_acc [m/s^2]": sim.body_acc, "tire_load [N]": sim.tire_load,
                    "stroke [m]": sim.stroke, "stroke_velocity [m/s]": sim.stroke_velocity,
                    "p_cs [W]": sim.p_cs, "p_ct [W]": sim.p_ct, "p_out [W]": sim.p_out,
                    "p_in [W]": sim.p_in}
            write_csv(stage / "time_series.csv", cols)
            write_csv(stage / "segments.csv", _segment_columns(segs))
            plots.save(plots.fig5_figure(sim), stage / "fig5_time_domain.png")
    emit(args, result, _segments_text(result))


#: units of the per-segment summaries (CSV headers carry them)
SEGMENT_UNITS = {"index": "", "frequency": "Hz", "amplitude": "m", "duration": "s",
                 "t_start": "s", "t_end": "s", "phase": "rad", "height_jump": "m", "c_t": "N·s/m",
                 "inductance": "H", "settled": "bool", "body_acc_rms": "m/s^2",
                 "tire_load_rms": "N",
                 "stroke_rms": "m", "stroke_velocity_rms": "m/s", "p_cs": "W", "p_ct": "W",
                 "p_out": "W", "p_in": "W", "p_load": "W", "p_cap": "W", "load_recovery": "1",
                 "eta": "1", "harmonic_body_acc_rms": "m/s^2", "harmonic_tire_load_rms": "N",
                 "harmonic_eta": "1", "cap_voltage_rms": "V", "cap_voltage_end": "V",
                 "ct_rule": "", "tire_force_peak": "N", "lift_off": "bool"}


def _segment_columns(segs):
    keys = [k for k in segs[0] if not isinstance(segs[0][k], (list, dict))]

    def head(k):
        unit = SEGMENT_UNITS.get(k, "")
        return f"{k} [{unit}]" if unit else k

    return {head(k): ["" if s[k] is None else s[k] for s in segs] for k in keys}


def _segments_text(result):
    lines = [f"{len(result['segments'])} segment(s), {result.get('method', '')}"]
    for s in result["segments"]:
        extra = ""
        if "cap_voltage_rms" in s:
            extra = (f", cap_voltage_rms {s['cap_voltage_rms']:.4g} V, p_cap "
                     f"{s['p_cap']:.4g} W")
        eta = "undefined" if s["eta"] is None or not np.isfinite(s["eta"]) else \
            f"{s['eta']:.4f}"
        load = f", p_load {s['p_load']:.4g} W" if "p_load" in s else ""
        lines.append(f"  {s['frequency']:.4g} Hz, {1000 * s['amplitude']:.3g} mm: body_acc_rms "
                     f"{s['body_acc_rms']:.4g} m/s^2, tire_load_rms {s['tire_load_rms']:.4g} N, "
                     f"p_out {s['p_out']:.4g} W{load}, eta {eta}{extra}"
                     + ("  LIFT-OFF (peak tire force at the static wheel load)"
                        if s.get("lift_off") else ""))
    e = result.get("energy", {})
    if "e_in" in e:
        lines.append(f"  energy: in {e['e_in']:.4g} J, damper {e['e_cs']:.4g} J, tire "
                     f"{e['e_ct']:.4g} J, motor {e['e_out']:.4g} J (to the load "
                     f"{e['e_load']:.4g} J = {e['e_load'] / 3600:.4g} Wh), residual "
                     f"{e['balance_residual']:.3g} J")
        if result.get("R_L") == 0:
            lines.append("  note: R_L = 0, the coil is closed on itself: the motor's electrical "
                         "power heats its own coil and nothing is harvested")
    if "harvested_energy" in result:
        b = result["energy_books"]
        lines.append(f"  energy: in {b['e_in']:.4g} J, motor {b['w_motor']:.4g} J, harvested "
                     f"(stored in the capacitor) {result['harvested_energy']:.4g} J = "
                     f"{result['harvested_energy'] / 3600:.4g} Wh; final capacitor voltage "
                     f"{result['segments'][-1]['cap_voltage_end']:.4g} V")
    return "\n".join(lines)


def _rig(args):
    """What stands on the rig: ``(True, model)`` for ``--model NAME`` (every wheel shaken, a
    speed checked against its range), ``(False, Params)`` for the quarter car's one wheel."""
    if args.model != "quarter" or args.preset is not None:
        m = load_vehicle(args)
        if args.speed is not None:
            from ..model.general import wheel_delays

            wheel_delays(m, args.speed)  # the speed's range, before any work
        return True, m
    if args.speed is not None:
        raise RegensusInputError(f"--speed {args.speed:g} m/s is for a vehicle model's rig "
                                 "(--model half|full|...); the quarter car's rig has one wheel")
    return False, load_params(args)


def _cmd_bench(args):
    from ..io.fileio import write_csv
    from ..response import bench as bench_mod

    vehicle, p = _rig(args)
    protocol = bench_mod.load_protocol(args.protocol) if args.protocol else bench_mod.Protocol()
    if args.dampers is not None:
        d = unique(parse_values(args.dampers, "--dampers", "N·s/m", DAMPING,
                                max_values=MAX_BENCH_POINTS), "--dampers", "N·s/m")
        protocol = protocol.with_dampers(d)
    if args.duration is not None:
        from dataclasses import replace

        protocol = replace(protocol, duration=args.duration)
    out = output_folder(args.out)
    if args.synthetic:
        output_path(args.synthetic, (".csv",))
    if vehicle:
        bench_mod.check_bench_vehicle(p, *bench_mod.grid(protocol), protocol,
                                      policy=args.tire_policy)
    else:
        bench_mod.check_protocol_work(p, protocol, policy=args.tire_policy)
    res = bench_mod.run_bench(p, protocol, policy=args.tire_policy, progress=not args.json,
                              speed=args.speed)
    if out is not None:
        with staged_directory(out) as stage:
            from ..output import plots

            write_csv(stage / "bench.csv", res.columns())
            plots.save(plots.fig7_figure(res), stage / "fig7_bench.png")
            rows = res.fig8_rows()
            plots.save(plots.fig8_figure(rows), stage / "fig8_linear_vs_bench.png")
    if args.synthetic:
        from ..response.measured import synthetic_measurements

        syn = synthetic_measurements(res, args.seed, args.noise)
        write_csv(args.synthetic, rows_to_columns(syn), notes=[
            f"SYNTHETIC data made by regensus {__import__('regensus').__version__}: the "
            f"simulated bench times exp(N(0, {args.noise:g})), seed {args.seed}; not a "
            "measurement"], meta={"synthetic": True, "seed": args.seed, "noise": args.noise})
    f = res.findings()
    text = [f"bench: {len(res.rows)} points ({len(protocol.frequencies)} frequencies x "
            f"{len(protocol.dampers)} dampers), {protocol.duration:g} s each; worst energy-book "
            f"residual {res.energy_balance:.1e}"]
    if vehicle:
        drive = ("every wheel in phase" if args.speed is None
                 else f"driven as a sine road at {args.speed:g} m/s")
        text.append(f"model {p.name} ({p.preset}) on a rig shaking every wheel, {drive}; c_s "
                    f"is every suspension damper; acceleration at {p.comfort_dof}, the most "
                    "loaded tire, the motors' mean capacitor voltage")
    text.append(f"{'f [Hz]':>7s} {'c_s [N·s/m]':>12s} {'body acc RMS [m/s^2]':>21s} "
                f"{'tire load RMS [N]':>18s} {'cap. voltage RMS [V]':>21s}")
    for r in res.rows:
        text.append(f"{r['frequency']:7.3g} {r['c_s']:12.0f} {r['body_acc_rms']:21.4g} "
                    f"{r['tire_load_rms']:18.4g} {r['cap_voltage_rms']:21.4g}"
                    + ("  LIFT-OFF" if r["lift_off"] else ""))
    text.append(f"capacitor voltage falls as the damper grows: "
                f"{'yes' if f['cap_voltage_falls_with_damper'] else 'no'} "
                f"({100 * f['cap_voltage_falls_share']:.0f} % of frequencies)")
    scores = ", ".join(f"{float(d):g} N·s/m: {v:.3f}" for d, v in f["balance_score"].items())
    text.append(f"damper balancing the three across the band: {f['balanced_damper']:g} N·s/m "
                f"(balance scores, lower is better: {scores})")
    emit(args, res.to_dict(), "\n".join(text))


def _cmd_compare(args):
    from ..io.fileio import write_csv
    from ..response import bench as bench_mod
    from ..response import measured

    vehicle, p = _rig(args)
    protocol = bench_mod.load_protocol(args.protocol) if args.protocol else bench_mod.Protocol()
    out = output_folder(args.out)
    meas = measured.load_measured(args.measured, protocol.amplitude, protocol.window)
    if vehicle:
        f = [r["frequency"] for r in meas.rows]
        bench_mod.check_bench_vehicle(p, f, [r["c_s"] for r in meas.rows], protocol,
                                      policy=args.tire_policy)
    res = measured.compare(p, meas, protocol, policy=args.tire_policy, speed=args.speed)
    if out is not None:
        with staged_directory(out) as stage:
            from ..output import plots

            rows = res["rows"]
            write_csv(stage / "comparison.csv",
                      with_units(rows_to_columns(rows), measured.COMPARISON_UNITS))
            plot_rows = [{**r, **{f"{q}_ref": r[f"{q}_sim"] for q in measured.QUANTITIES}}
                         for r in rows]
            plots.save(plots.fig8_figure(plot_rows, "simulation", "measured",
                                              voltage_reference=None),
                       stage / "fig8_simulation_vs_test.png")
    text = [f"{len(res['rows'])} measured points from {res['source']} ({res['kind']})"]
    for q, st in res["statistics"].items():
        if st["n"]:
            mre = "-" if st["mean_relative_error"] is None else f"{st['mean_relative_error']:+.3f}"
            r2 = "-" if st["r2"] is None else f"{st['r2']:.3f}"
            text.append(f"  {q:16s} n={st['n']:3d}  RMSE {st['rmse']:.4g}  mean rel. error "
                        f"{mre}  R² {r2}")
    emit(args, res, "\n".join(text))


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("simulate", help="time-domain simulation (Fig. 5) with a motor load")
    sp.add_argument("--road", help="sine:F:Z:T[,sine:...] | sweep:F0:F1:Z:T | bump:H:L:V:T")
    sp.add_argument("--road-file", metavar="FILE.csv", type=path_type,
                    help="road with columns time_s [s], z_g_m [m] (regensus formats road)")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING), help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--load", default="short",
                    help="short (paper) | resistor:R (Ω) | "
                    "supercap:C,ESR,V0[,VD[,LEAK[,VMAX]]] (F, Ω, V, V, Ω, V)")
    sp.add_argument("--inductance", type=zero_or("H", INDUCTANCE), default=0.0,
                    help="coil inductance L [H] (default 0: the motor as c_eq)")
    sp.add_argument("--dt", type=real("s", TIME_STEP), default=1e-3,
                    help="output step [s] (default 0.001)")
    sp.add_argument("--ct-rule", default="dominant",
                    help="c_t for sampled roads: dominant | frequency:F | value:C")
    sp.add_argument("--out", metavar="DIR", help="write time series, segments and Fig. 5")
    sp.add_argument("--road-class", help="with --model: an ISO 8608 class A-H realisation")
    sp.add_argument("--speed", type=real("m/s", SPEED), help="with --model: speed [m/s]")
    sp.add_argument("--duration", type=real("s", DURATION), help="with --model: time [s]")
    sp.add_argument("--seed", type=seed_type, default=0,
                    help="with --model: seed of the road realisation (default 0)")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_simulate)

    sp = sub.add_parser("bench", help="the bench test of Sec. 5 with the supercapacitor")
    sp.add_argument("--protocol", metavar="FILE.toml", type=path_type,
                    help="protocol TOML (regensus formats protocol; default: the paper's Sec. 5)")
    sp.add_argument("--dampers", help="dampers [N·s/m], e.g. 200,400,1000")
    sp.add_argument("--duration", type=real("s", DURATION),
                    help="simulated time per point [s] (default: the protocol's, 10 s)")
    sp.add_argument("--out", metavar="DIR", help="write bench.csv, Fig. 7 and Fig. 8")
    sp.add_argument("--synthetic", metavar="FILE.csv", type=path_type,
                    help="also write a SYNTHETIC measured table (bench times noise)")
    sp.add_argument("--noise", type=real("1", (0.0, 1.0)), default=0.05,
                    help="synthetic noise, the log-normal's sigma [1] (default 0.05)")
    sp.add_argument("--seed", type=seed_type, default=0, help="seed of the synthetic noise")
    sp.add_argument("--speed", type=real("m/s", SPEED),
                    help="with --model: drive the rig as a sine road at this speed [m/s] "
                         "(default: every wheel in phase)")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_bench)

    sp = sub.add_parser("compare", help="measured bench data against the simulation (Fig. 8)")
    sp.add_argument("--measured", required=True, metavar="FILE.csv", type=path_type,
                    help="measured bench results or a time series (regensus formats measured)")
    sp.add_argument("--protocol", metavar="FILE.toml", type=path_type,
                    help="protocol (supercap, duration)")
    sp.add_argument("--out", metavar="DIR", help="write comparison.csv and Fig. 8")
    sp.add_argument("--speed", type=real("m/s", SPEED),
                    help="with --model: the rig driven as a sine road at this speed [m/s] "
                         "(default: every wheel in phase)")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_compare)
