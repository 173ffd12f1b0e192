"""The road commands: random-road, route, road (classify, realise) and drive."""

from __future__ import annotations

from ..io.errors import RegensusInputError
from ..io.fileio import rows_to_columns, staged_directory, with_units
from ..io.limits import DAMPING, FREQUENCY, GD0, MAX_LINES, SPEED, WAVINESS
from ._common import (
    JSON_HELP,
    add_model_options,
    add_params_options,
    emit,
    load_params,
    load_vehicle,
    output_folder,
    path_type,
    real,
    seed_type,
    whole,
)


# --- random roads ----------------------------------------------------------------------------
def _speed(args):
    if (args.speed is None) == (args.speed_kmh is None):
        raise RegensusInputError("give one of --speed V [m/s] or --speed-kmh V [km/h]")
    return args.speed if args.speed is not None else args.speed_kmh / 3.6


def _band(args):
    from ..roads.iso8608 import DEFAULT_BAND, check_band

    if not args.band:
        return DEFAULT_BAND
    return check_band(_pair(args.band, "--band", "Hz"))


def _coherence(text):
    if text in ("isotropic", "independent"):
        return text
    try:
        c = float(text)
    except ValueError:
        c = float("nan")
    if not 0.0 <= c <= 1.0:
        raise RegensusInputError(f"--coherence {text!r}: use isotropic, independent or a "
                                 "number in [0, 1]")
    return c


def _random_road_vehicle(args):
    """``random-road --model half|full|quarter_seat``: the multi-input spectral solution."""
    from ..model import random_road_general

    if args.out:
        raise RegensusInputError("--out (the speed and damper maps) is for the quarter car")
    m = load_vehicle(args, c_s=("--cs", args.cs))
    r = random_road_general(m, args.road_class, _speed(args), _band(args), args.lines,
                            args.gd0, args.waviness, _coherence(args.coherence),
                            policy=args.tire_policy)
    d = r.to_dict()
    lines = [f"ISO 8608 road, G_d(n0) = {d['gd0']:.4g} m^3, v = {d['speed']:.4g} m/s, "
             f"coherence {d['coherence']}: model {m.name} ({m.preset})",
             f"  {'element':16s} {'mean power [W]':>15s}"]
    for e in m.elements:
        if e.kind != "spring":
            lines.append(f"  {e.name:16s} {d['power'][e.name]:15.6g}")
    lines.append(f"  motors {d['p_motor']:.6g} W, hydraulic dampers {d['p_damper']:.6g} W, "
                 f"tires {d['p_tire']:.6g} W; from the road {d['p_in']:.6g} W; "
                 f"eta {d['eta']:.4f}")
    lines.append(f"  comfort at {m.comfort_dof}: RMS {d['acceleration_rms'][m.comfort_dof]:.4g}"
                 f" m/s^2, W_k-weighted {d['comfort_wk_rms']:.4g} m/s^2")
    for dof in ("theta", "phi"):
        if dof in d["acceleration_rms"]:
            lines.append(f"  RMS {'pitch' if dof == 'theta' else 'roll'} acceleration "
                         f"{d['acceleration_rms'][dof]:.4g} rad/s^2")
    for t in m.tires():
        lines.append(f"  {t.name:16s} RMS dynamic load {d['tire_load_rms'][t.name]:9.4g} N, "
                     f"lift-off probability {d['lift_off_probability'][t.name]:.3g}")
    emit(args, d, "\n".join(lines))


def _cmd_random_road(args):
    from ..response import random_road as rr

    if args.model != "quarter" or args.preset is not None:
        if (args.gd0 is None) == (args.road_class is None):
            raise RegensusInputError("give one of --class A-H or --gd0 G [m^3], not both")
        return _random_road_vehicle(args)
    p = load_params(args, c_s=("--cs", args.cs))
    if (args.gd0 is None) == (args.road_class is None):
        raise RegensusInputError("give one of --class A-H or --gd0 G [m^3], not both")
    out = output_folder(args.out)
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
    if p.R_L == 0:
        lines.append("  note: R_L = 0, the coil is closed on itself: p_out heats the motor's own "
                     "coil and p_load is 0; set R_L > 0 to harvest")
    lines.append(f"  wheel lift-off probability (Gaussian tire force): "
                 f"{d['lift_off_probability']:.3g}")
    if out is not None:
        from ..io.fileio import write_csv
        from ..output import plots

        sm = rr.speed_map(p, band=_band(args), policy=args.tire_policy)
        dm = rr.damper_map(p, speed=_speed(args), band=_band(args), policy=args.tire_policy)
        by_speed, by_cs = rr.map_columns(sm, dm)
        with staged_directory(out) as stage:
            write_csv(stage / "random_road_power_vs_speed.csv", by_speed)
            write_csv(stage / "random_road_vs_cs.csv", by_cs)
            plots.save(plots.power_vs_speed_figure(3.6 * sm["speed"], sm["response"].p_out,
                                                   sm["classes"], shorted=p.R_L == 0),
                       stage / "random_road_power_vs_speed.png")
            plots.save(plots.random_road_cs_figure(dm["c_s"], dm["response"].eta[:, 0],
                                                   dm["response"].p_out.T, dm["classes"],
                                                   3.6 * dm["speed"]),
                       stage / "random_road_vs_cs.png")
        lines.append(f"wrote power against speed (classes A-E) and against c_s to {args.out}")
    emit(args, d, "\n".join(lines))


def _cmd_route(args):
    from ..io.fileio import write_csv
    from ..response import random_road as rr

    out = output_folder(args.out)
    segs = rr.load_route(args.route)
    if args.model != "quarter" or args.preset is not None:
        m = load_vehicle(args)
        res = rr.route_energy_model(m, segs, _band(args), coherence=_coherence(args.coherence),
                                    policy=args.tire_policy)
    else:
        res = rr.route_energy(load_params(args), segs, _band(args), policy=args.tire_policy)
    if out is not None:
        with staged_directory(out) as stage:
            rows = res["segments"]
            write_csv(stage / "route.csv", with_units(rows_to_columns(rows), rr.ROUTE_UNITS))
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


# --- measured roads ----------------------------------------------------------------------------
def _pair(text, what, unit):
    parts = (text or "").split(":")
    try:
        lo, hi = (float(x) for x in parts)
    except ValueError:
        raise RegensusInputError(f"{what} {text!r}: expected LO:HI in {unit}") from None
    return lo, hi


def _load_road(path, m=None, track_width=1.5, path_v=None):
    """A profile from ``--road FILE.crg|FILE.csv``: a CRG surface is sampled along the
    model's wheel paths; a one-track model (quarter, half car) follows the wheel path at
    ``path_v`` (default the left one, half a track width left of the reference line)."""
    import numpy as np

    from ..roads.profiles import read_road

    lateral = None
    if m is not None and str(path).lower().endswith(".crg"):
        lat = tuple(float(np.asarray(v)) for v in m.input_lateral(m.values)) \
            if m.input_lateral is not None else (0.0,)
        if all(v == 0 for v in lat):
            lateral = (track_width / 2 if path_v is None else path_v,)
        else:
            lateral = tuple(sorted(set(lat), reverse=True))
    return read_road(path, lateral=lateral, track_width=track_width)


def _ct_at(text):
    import argparse

    from ..response.trip import CT_RULES

    if text in CT_RULES:
        return text
    try:
        return real("Hz", FREQUENCY)(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"{text!r}: use {', '.join(CT_RULES)} or a frequency "
                                         f"in [{FREQUENCY[0]:g}, {FREQUENCY[1]:g}] Hz") from None


def _cmd_road(args):
    if args.action == "classify":
        return _road_classify(args)
    return _road_realise(args)


def _road_classify(args):
    from ..roads.classify import ISO_BAND, classify

    if args.file is None:
        raise RegensusInputError("road classify needs a road file: regensus road classify "
                                 "FILE.crg|FILE.csv")
    out = output_folder(args.out)
    band = _pair(args.band, "--band", "cycles/m") if args.band else ISO_BAND
    prof = _load_road(args.file, track_width=args.track_width)
    res = classify(prof, band=band, smoothing=args.smoothing, track=args.track)
    d = res.to_dict()
    lo, hi = res.gd0_ci
    lines = [f"{prof.source}: {prof.length:g} m at {prof.spacing:g} m, "
             f"track(s) {', '.join(res.tracks)}",
             f"  ISO 8608 class {res.road_class}: G_d(n0) = {res.gd0:.4g} m^3 "
             f"({int(100 * res.conf_level)} % interval {lo:.4g} to {hi:.4g}), "
             f"waviness w = {res.waviness:.3f} ({res.waviness_ci[0]:.3f} to "
             f"{res.waviness_ci[1]:.3f})",
             f"  with w fixed at 2: G_d(n0) = {res.gd0_w2:.4g} m^3, class {d['class_w2']}",
             f"  fit over {band[0]:g}-{band[1]:g} cycles/m, {res.band_n.size} "
             f"{res.smoothing} bands, Welch segments of {res.segment} samples"]
    lines += [f"  note: {n}" for n in prof.notes]
    if out is not None:
        from ..io.fileio import write_csv, write_json
        from ..output import plots

        with staged_directory(out) as stage:
            write_json(stage / "classification.json", d)
            write_csv(stage / "psd.csv", {"n [cycles/m]": res.n, "G_d [m^3]": res.psd},
                      meta={"source": prof.source})
            plots.save(res.plot(), stage / "psd.png")
        lines.append(f"  wrote classification.json, psd.csv and psd.png to {out}")
    emit(args, d, "\n".join(lines))


def _road_realise(args):
    from pathlib import Path

    from ..roads.profiles import CRG_FORMATS, realise_profile, write_crg, write_profile_csv

    if args.file is None:
        raise RegensusInputError("road realise needs an output file: regensus road realise "
                                 "OUT.crg|OUT.csv --class C")
    path = Path(args.file)
    suffix = path.suffix.lower()
    if suffix not in (".crg", ".csv"):
        raise RegensusInputError(f"road realise {args.file!r}: write a .crg or a .csv")
    if args.format not in CRG_FORMATS:
        raise RegensusInputError(f"--format {args.format!r}: one of {', '.join(CRG_FORMATS)}")
    from ..io.fileio import check_output

    check_output(path, "file")
    if not path.name.lower().startswith("synthetic"):
        raise RegensusInputError(f"{path.name}: a realisation is synthetic; name the file "
                                 "synthetic_... so that it says so")
    prof = realise_profile(args.road_class if args.gd0 is None else None, args.length,
                           args.spacing, args.seed, args.gd0, args.waviness, args.tracks,
                           args.track_width)
    comment = [f"SYNTHETIC road: {prof.source}; made by regensus road realise; "
               "not a measurement"]
    if suffix == ".crg":
        write_crg(prof, path, fmt=args.format, comment=comment)
    else:
        write_profile_csv(prof, path, notes=comment)
    emit(args, {"file": str(path), "length": prof.length, "spacing": prof.spacing,
                "tracks": list(prof.tracks), "source": prof.source, "seed": args.seed},
         f"wrote {prof.source} ({prof.length:g} m at {prof.spacing:g} m, "
         f"{len(prof.tracks)} track(s)) to {path}")


def _cmd_drive(args):
    from ..response.trip import drive, load_speed_trace
    from ..roads.events import parse_event

    out = output_folder(args.out)
    if (args.speed is None) == (args.speed_trace is None):
        raise RegensusInputError("give one of --speed V [m/s] or --speed-trace FILE.csv")
    events = [parse_event(b) for b in args.bump or []]
    m = load_vehicle(args)
    prof = _load_road(args.road, m, path_v=args.path_v)
    trace = load_speed_trace(args.speed_trace) if args.speed_trace else None
    trip = drive(m, prof, speed=args.speed, speed_trace=trace, events=events,
                 c_t_at=args.ct_at, policy=args.tire_policy)
    s = trip.summary()
    lines = [f"{m.name} car on {prof.source}: {s['distance']:.1f} m in {s['duration']:.2f} s "
             f"(mean {s['mean_speed']:.2f} m/s); tires' damping held at {s['c_t']:.1f} N·s/m "
             f"(the law at {s['c_t_frequency']:.3g} Hz)",
             f"  motors: {s['energy_motor']:.4g} J ({s['energy_motor_wh']:.4g} Wh), mean "
             f"{s['mean_motor_power']:.4g} W, peak {s['peak_motor_power']:.4g} W; to the loads "
             f"{s['energy_load']:.4g} J ({s['energy_load_wh']:.4g} Wh)",
             f"  comfort at {s['comfort_dof']}: RMS {s['comfort_rms']:.4g} m/s^2, W_k-weighted "
             f"{s['comfort_wk_rms']:.4g} m/s^2, VDV {s['vdv']:.4g} m/s^1.75, crest factor "
             f"{s['crest_factor']:.3g}"
             + ("  (above 9: report the VDV, ISO 2631-1)" if s["vdv_recommended"] else "")]
    for name, tt in s["tires"].items():
        lines.append(f"  {name:10s} load {tt['load_min']:9.4g} to {tt['load_max']:9.4g} N, "
                     f"force up to {tt['force_max']:.4g} N of a static {tt['static_load']:.4g} N"
                     + (f"  LIFT-OFF for {tt['lift_off_time']:.3g} s" if tt["lift_off"] else ""))
    for name, st in s["strokes"].items():
        lines.append(f"  stroke {name:8s} {1000 * st['min']:8.2f} to {1000 * st['max']:8.2f} mm")
    lines.append(f"  energy books: residual {s['energy_balance']:.1e} of the road's input")
    if m.name == "quarter" and all(v == 0 for v in s["harvested"].values()):
        lines.append("  note: R_L = 0, the coil is closed on itself: the motor's electrical "
                     "power heats its own coil; set R_L > 0 to harvest")
    lines += [f"  note: {n}" for n in s["notes"]]
    if out is not None:
        from ..io.fileio import write_csv, write_json
        from ..output import plots

        cols = {"time [s]": trip.t, "position [m]": trip.position, "speed [m/s]": trip.speed}
        for j, w in enumerate(m.inputs):
            cols[f"{w} [m]"] = trip.road[:, j]
        cols["motor_power [W]"] = trip.motor_power()
        cols["load_power [W]"] = trip.harvested_power()
        cols[f"acc_{m.comfort_dof} [m/s^2]"] = trip.comfort
        cols[f"acc_{m.comfort_dof}_wk [m/s^2]"] = trip.comfort_weighted
        for k, v in trip.power.items():
            cols[f"{k} [W]"] = v
        for k, v in trip.tire_force.items():
            cols[f"{k}_force [N]"] = v
        with staged_directory(out) as stage:
            write_csv(stage / "trip.csv", cols, notes=[lines[0]],
                      meta={"model": m.name, "road": str(args.road),
                            "bumps": [e.describe() for e in events]})
            write_json(stage / "summary.json", s)
            plots.save(plots.profile_figure(trip.profile), stage / "road.png")
            plots.save(trip.plot(), stage / "trip.png")
        lines.append(f"  wrote trip.csv, summary.json, road.png and trip.png to {out}")
    emit(args, s, "\n".join(lines))


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("random-road", help="stationary response to an ISO 8608 random road")
    sp.add_argument("--class", dest="road_class", help="ISO 8608 class A-H")
    sp.add_argument("--gd0", type=real("m^3", GD0), help="G_d(n0) [m^3] instead of a class")
    sp.add_argument("--waviness", type=real("1", WAVINESS), default=2.0,
                    help="ISO 8608 exponent w [1]")
    sp.add_argument("--speed", type=real("m/s", SPEED), help="vehicle speed [m/s]")
    sp.add_argument("--speed-kmh", type=real("km/h", (3.6 * SPEED[0], 3.6 * SPEED[1])),
                    help="vehicle speed [km/h]")
    sp.add_argument("--band", help="frequency band LO:HI [Hz] (default 0.5:15, the tire law's)")
    sp.add_argument("--lines", type=whole(10, MAX_LINES), default=10000,
                    help="spectral lines of the base grid (default 10000; lines are added "
                    "around each mode)")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING), help="damper coefficient c_s [N·s/m]")
    sp.add_argument("--coherence", default="isotropic",
                    help="left-right coherence of the wheel tracks (half, full): isotropic "
                    "(Kamash and Robson 1978), a number in [0, 1], or independent (every wheel "
                    "its own road: a check of theory)")
    sp.add_argument("--out", metavar="DIR",
                    help="also write power against speed (A-E) and against c_s, with CSV")
    add_model_options(sp)
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_random_road)

    sp = sub.add_parser("route", help="harvested energy over a route of random-road segments")
    sp.add_argument("route", metavar="FILE.toml", type=path_type)
    sp.add_argument("--band", help="frequency band LO:HI [Hz] (default 0.5:15)")
    sp.add_argument("--coherence", default="isotropic",
                    help="left-right coherence of the tracks (full car): isotropic or [0, 1]")
    add_model_options(sp)
    sp.add_argument("--out", metavar="DIR", help="write route.csv")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_route)

    from ..roads.classify import SMOOTHING
    from ..roads.profiles import SPACING

    sp = sub.add_parser("road", help="measured roads: ISO 8608 classification, synthetic "
                        "profiles")
    sp.add_argument("action", choices=("classify", "realise"),
                    help="classify FILE (.crg or .csv), or realise OUT.crg|OUT.csv")
    sp.add_argument("file", nargs="?", type=path_type,
                    help="the road file to classify, or the file to write")
    sp.add_argument("--band", help="fit band LO:HI [cycles/m] (default 0.011:2.83, ISO 8608)")
    sp.add_argument("--smoothing", default="third-octave", choices=tuple(SMOOTHING),
                    help="band averaging of the PSD before the fit")
    sp.add_argument("--track", help="classify one track (left, right, centre); default all, "
                    "their PSDs averaged")
    sp.add_argument("--track-width", type=real("m", (0.1, 5.0)), default=1.5,
                    help="distance of the two tracks [m]: CRG wheel paths at ±half of it")
    sp.add_argument("--class", dest="road_class", default="C",
                    help="realise: ISO 8608 class A-H")
    sp.add_argument("--gd0", type=real("m^3", GD0), help="realise: G_d(n0) [m^3] instead")
    sp.add_argument("--waviness", type=real("1", WAVINESS), default=2.0,
                    help="realise: ISO 8608 exponent w [1]")
    sp.add_argument("--length", type=real("m", (1.0, 1e6)), default=500.0,
                    help="realise: length [m]")
    sp.add_argument("--spacing", type=real("m", SPACING), default=0.05,
                    help="realise: sample spacing [m]")
    sp.add_argument("--tracks", type=whole(1, 2), default=1,
                    help="realise: 1 track, or 2 (left and right, isotropic coherence)")
    sp.add_argument("--seed", type=seed_type, default=0, help="realise: seed of the phases")
    sp.add_argument("--format", default="KRBI",
                    help="realise: OpenCRG data format KRBI, KDBI, LRFI or LDFI")
    sp.add_argument("--out", metavar="DIR", help="classify: write the fit, the PSD and "
                    "its figure here")
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_road)

    sp = sub.add_parser("drive", help="a vehicle along a measured road: trip energy, "
                        "comfort (VDV), tire loads")
    sp.add_argument("--road", required=True, type=path_type, metavar="FILE.crg|FILE.csv",
                    help="the road: an OpenCRG file or a CSV profile (regensus formats "
                    "profile)")
    sp.add_argument("--speed", type=real("m/s", SPEED), help="constant speed [m/s]")
    sp.add_argument("--speed-trace", type=path_type, metavar="FILE.csv",
                    help="speed trace, columns time_s, speed_mps (regensus formats "
                    "speed-trace)")
    sp.add_argument("--bump", action="append", metavar="SHAPE:H:L[:P]@X",
                    help="a bump (round, flat, sine; negative H: a pothole), height, length, "
                    "plateau and position [m], e.g. round:0.08:0.5@120 (repeatable)")
    sp.add_argument("--ct-at", default="wheel-hop", type=_ct_at,
                    help="hold the tires' damping law c_t = alpha f^beta at: wheel-hop (the "
                    "model's highest mode), dominant (the road's dominant frequency, a sine "
                    "profile's own) or a frequency F [Hz]")
    sp.add_argument("--path-v", type=real("m", (-20.0, 20.0)),
                    help="OpenCRG road: the lateral position v of the wheel path a one-track "
                    "model (quarter, half car) follows [m], + left (default 0.75, the left "
                    "wheel path); the full car's wheels follow their own tracks")
    add_model_options(sp)
    sp.add_argument("--out", metavar="DIR", help="write trip.csv, summary.json and figures")
    add_params_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_drive)
