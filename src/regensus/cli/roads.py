"""The road commands: ``random-road``, ``route``, ``road classify|realise`` and ``drive``, on
any model."""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError
from ..io.fileio import rows_to_columns, staged_directory, with_units
from ..io.glossary import OUTPUTS
from ..io.limits import DAMPING, FREQUENCY, GD0, MAX_LINES, WAVINESS, parse_number
from ._common import (
    JSON_HELP,
    add_model_options,
    add_speed,
    emit,
    fmt,
    given,
    model_from_args,
    output_folder,
    path_type,
    real,
    seed_type,
    speed_of,
    whole,
)


def _pair(text, what, unit):
    parts = (text or "").split(":")
    if len(parts) != 2:
        raise RegensusInputError(f"{what} {text!r}: expected LO:HI in {unit}")
    return tuple(parse_number(x, what, unit) for x in parts)


def _band(args):
    from ..roads.iso8608 import DEFAULT_BAND, check_band

    return check_band(_pair(args.band, "--band", "Hz")) if args.band else DEFAULT_BAND


def _coherence(text):
    if text in ("isotropic", "independent"):
        return text
    c = parse_number(text, "--coherence", "1")
    if not 0.0 <= c <= 1.0:
        raise RegensusInputError(f"--coherence {text!r}: use isotropic, independent or a "
                                 "number in [0, 1]")
    return c


def _cmd_random_road(args):
    from ..response.random_road import KEYS, random_road

    if (args.gd0 is None) == (args.road_class is None):
        raise RegensusInputError("give one of --road-class A-H or --gd0 G [m^3], not both")
    speed = speed_of(args)
    if speed is None:
        raise RegensusInputError("random-road needs the speed: --speed V [m/s] or --speed-kmh")
    m = model_from_args(args, c_s=("--cs", args.cs))
    out = output_folder(args.out)
    common = dict(band=_band(args), lines=args.lines, coherence=_coherence(args.coherence),
                  solver=args.solver, policy=args.policy)
    r = random_road(m, args.road_class, speed=speed, gd0=args.gd0, waviness=args.waviness,
                    **common)
    d = r.to_dict()
    lines = [f"ISO 8608 road, G_d(n0) = {d['gd0']:.4g} m^3, w = {d['waviness']:g}, v = "
             f"{speed:.4g} m/s ({3.6 * speed:.4g} km/h), band {d['band'][0]:g}-"
             f"{d['band'][1]:g} Hz, {d['lines']} lines: the {m.name} model ({m.preset}; "
             f"{r.method})"]
    lines += [f"  {k:20s} {fmt(d[k], '12.5g'):>12s}  [{OUTPUTS[k][0]}]" for k in KEYS]
    if len(r.power) > 3:
        lines += [f"  {k:20s} {v:12.5g}  [W]" for k, v in d["power"].items()]
        for t in m.tires():
            lines.append(f"  {t.name:20s} RMS dynamic load {r.tire_load_rms_of(t.name):9.4g} "
                         f"N, lift-off probability {r.lift_off_probability_of(t.name):.3g}")
    if d["p_load"] == 0:
        lines.append("  note: R_L = 0, the coils are closed on themselves: p_out heats the "
                     "motors' own coils and p_load is 0; set R_L > 0 to harvest")
    if out is not None:
        _maps(m, speed, out, common)
        lines.append(f"wrote power against speed (classes A-E) and against c_s to {out}")
    emit(args, d, "\n".join(lines))


def _maps(m, speed, out, common):
    """Power against speed (classes A-E) and eta and power against ``c_s`` (every
    suspension's), as CSV and figures."""
    from ..io.fileio import write_csv
    from ..output import plots
    from ..response.random_road import random_road
    from ..roads.iso8608 import CLASSES

    classes = list("ABCDE")
    gd0 = np.array([CLASSES[c] for c in classes])
    v = np.linspace(10 / 3.6, 130 / 3.6, 40)
    sm = random_road(m, None, speed=v[None, :], gd0=gd0[:, None], **common)
    cs = np.linspace(100.0, 3000.0, 120)
    dm = random_road(m.replace(c_s=cs), None, speed=speed, gd0=gd0, **common)
    shorted = bool(np.all(np.asarray(sm.p_load) == 0))
    with staged_directory(out) as stage:
        write_csv(stage / "random_road_power_vs_speed.csv", {
            "speed [km/h]": np.tile(3.6 * v, len(classes)),
            "class": np.repeat(classes, v.size), "p_out [W]": sm.p_out.ravel(),
            "p_load [W]": np.broadcast_to(sm.p_load, sm.p_out.shape).ravel(),
            "eta [1]": np.broadcast_to(sm.eta, sm.p_out.shape).ravel(),
            "body_acc_wk_rms [m/s^2]": sm.body_acc_wk_rms.ravel(),
            "tire_load_rms [N]": sm.tire_load_rms.ravel()}, meta={"model": m.name})
        write_csv(stage / "random_road_vs_cs.csv", {
            "c_s [N·s/m]": np.repeat(cs, len(classes)), "class": np.tile(classes, cs.size),
            "eta [1]": dm.eta.ravel(), "p_out [W]": dm.p_out.ravel(),
            "body_acc_wk_rms [m/s^2]": dm.body_acc_wk_rms.ravel()}, meta={"model": m.name})
        plots.save(plots.power_vs_speed_figure(3.6 * v, sm.p_out, classes, shorted=shorted),
                   stage / "random_road_power_vs_speed.png")
        plots.save(plots.random_road_cs_figure(cs, dm.eta[:, 0], dm.p_out.T, classes,
                                               3.6 * speed),
                   stage / "random_road_vs_cs.png")


def _cmd_route(args):
    from ..io.fileio import write_csv
    from ..response.route import ROUTE_UNITS, load_route, route

    out = output_folder(args.out)
    segs = load_route(args.route)
    m = model_from_args(args)
    res = route(m, segs, band=_band(args), lines=args.lines,
                coherence=_coherence(args.coherence), solver=args.solver,
                policy=args.policy)
    if out is not None:
        with staged_directory(out) as stage:
            rows = res["segments"]
            write_csv(stage / "route.csv", with_units(rows_to_columns(rows), ROUTE_UNITS))
    t = res["total"]
    width = max(14, *(len(r["name"]) for r in res["segments"]))
    lines = [f"route of the {m.name} model ({m.describe()})",
             f"{'segment':{width}s} {'class':>8s} {'km/h':>6s} {'time [s]':>9s} "
             f"{'p_out [W]':>10s} {'p_load [W]':>10s} {'E [Wh]':>8s} {'a_wk [m/s2]':>11s} "
             f"{'F_rms [N]':>9s}"]
    for r in res["segments"]:
        lines.append(f"{r['name']:{width}s} {str(r['class'] or '-'):>8s} {r['speed_kmh']:6.1f} "
                     f"{r['duration_s']:9.0f} {r['p_out']:10.4g} {r['p_load']:10.4g} "
                     f"{r['energy_motor_wh']:8.4g} {r['body_acc_wk_rms']:11.4g} "
                     f"{r['tire_load_rms']:9.4g}")
    lines.append(f"total: {t['distance_km']:.3g} km in {t['duration_s']:.0f} s, motor energy "
                 f"{t['energy_motor_wh']:.4g} Wh (to the loads {t['energy_load_wh']:.4g} Wh), "
                 f"mean power {t['mean_p_out']:.4g} W")
    emit(args, res, "\n".join(lines))


def _load_road(path, m=None, track_width=1.5, path_v=None):
    """A profile from ``--road FILE.crg|FILE.csv``: a CRG surface is sampled along the
    model's wheel paths; a one-track model (quarter, half car) follows the wheel path at
    ``path_v`` (default the left one, half a track width left of the reference line)."""
    from ..roads.profiles import read_road

    is_crg = str(path).lower().endswith(".crg")
    if path_v is not None and not is_crg:
        raise RegensusInputError("--path-v is the lateral position on an OpenCRG surface; a "
                                 "CSV profile has its tracks")
    lateral = None
    if m is not None and is_crg:
        lat = tuple(float(np.asarray(v)) for v in m.input_lateral(m.values)) \
            if m.input_lateral is not None else (0.0,)
        if all(v == 0 for v in lat):
            lateral = (track_width / 2 if path_v is None else path_v,)
        else:
            if path_v is not None:
                raise RegensusInputError(f"--path-v is for a one-track model; the {m.name} "
                                         "model's wheels follow their own tracks")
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


def _cmd_classify(args):
    from ..roads.classify import classify

    out = output_folder(args.out)
    band = {} if args.spatial_band is None else {
        "spatial_band": _pair(args.spatial_band, "--spatial-band", "cycles/m")}
    prof = _load_road(args.file, track_width=args.track_width)
    res = classify(prof, **band, smoothing=args.smoothing, track=args.track,
                   **given(args, "conf_level", "segment_length"))
    d = res.to_dict()
    lo, hi = res.gd0_ci
    lines = [f"{prof.source}: {prof.length:g} m at {prof.spacing:g} m, "
             f"track(s) {', '.join(res.tracks)}",
             f"  ISO 8608 class {res.road_class}: G_d(n0) = {res.gd0:.4g} m^3 "
             f"({int(100 * res.conf_level)} % interval {lo:.4g} to {hi:.4g}), "
             f"waviness w = {res.waviness:.3f} ({res.waviness_ci[0]:.3f} to "
             f"{res.waviness_ci[1]:.3f})",
             f"  with w fixed at 2: G_d(n0) = {res.gd0_w2:.4g} m^3, class {d['class_w2']}",
             f"  fit over {res.spatial_band[0]:g}-{res.spatial_band[1]:g} cycles/m, "
             f"{res.band_n.size} "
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


def _cmd_realise(args):
    from pathlib import Path

    from ..io.fileio import check_output
    from ..roads.crg import write_crg
    from ..roads.profiles import realise_profile, write_profile_csv

    path = Path(args.file)
    suffix = path.suffix.lower()
    if suffix not in (".crg", ".csv"):
        raise RegensusInputError(f"road realise {args.file!r}: write a .crg or a .csv")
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
    from ..response.trip import drive
    from ..response.trip_road import load_speed_trace
    from ..roads.events import parse_event

    out = output_folder(args.out)
    speed = speed_of(args)
    if (speed is None) == (args.speed_trace is None):
        raise RegensusInputError("give one of --speed V [m/s] or --speed-trace FILE.csv")
    events = [parse_event(b) for b in args.bump or []]
    from ._common import with_damper_table

    m = with_damper_table(args, model_from_args(args))
    prof = _load_road(args.road, m, path_v=args.path_v)
    trace = load_speed_trace(args.speed_trace) if args.speed_trace else None
    from .control import control_options

    control = control_options(args)
    trip = drive(m, prof, speed=speed, speed_trace=trace, events=events, ct_at=args.ct_at,
                 tire_contact=args.tire_contact, **control, policy=args.policy)
    s = trip.summary()
    lines = [f"the {m.name} model on {prof.source}: {s['distance']:.1f} m in "
             f"{s['duration']:.2f} s (mean {s['mean_speed']:.2f} m/s); tires' damping held at "
             f"{s['c_t']:.1f} N·s/m (the law at {s['c_t_frequency']:.3g} Hz)",
             f"  motors: {s['energy_motor']:.4g} J ({s['energy_motor_wh']:.4g} Wh), mean "
             f"{s['mean_motor_power']:.4g} W, peak {s['peak_motor_power']:.4g} W; to the "
             f"{'storage' if trip.control is not None else 'loads'} "
             f"{s['energy_load']:.4g} J ({s['energy_load_wh']:.4g} Wh)",
             f"  comfort at {s['comfort_dof']}: RMS {s['body_acc_rms']:.4g} m/s^2, W_k-weighted "
             f"{s['body_acc_wk_rms']:.4g} m/s^2, VDV {s['vdv']:.4g} m/s^1.75, crest factor "
             f"{s['crest_factor']:.3g}"
             + ("  (above 9: report the VDV, ISO 2631-1)" if s["vdv_recommended"] else "")]
    for name, tt in s["tires"].items():
        lines.append(f"  {name:10s} load {tt['load_min']:9.4g} to {tt['load_max']:9.4g} N, "
                     f"force up to {tt['force_max']:.4g} N of a static {tt['static_load']:.4g} N"
                     + (f"  LIFT-OFF for {tt['lift_off_time']:.3g} s" if tt["lift_off"] else ""))
    for name, st in s["strokes"].items():
        lines.append(f"  stroke {name:8s} {1000 * st['min']:8.2f} to {1000 * st['max']:8.2f} mm")
    if trip.nonlinear is not None:
        from ._common import nonlinear_lines

        lines += nonlinear_lines(trip.nonlinear, trip.energy)
    else:
        lines.append(f"  energy books: residual {s['energy_balance']:.1e} of the road's input")
    if trip.control is not None:
        c = trip.control
        lines.append(f"  control {args.control} at {c['control_rate']:g} Hz, "
                     f"{c['converter']['mode']}: to the storage {c['e_storage']:.4g} J "
                     f"({c['p_storage']:.4g} W mean), peak current {c['peak_current']:.4g} A, "
                     f"lowest terminal power at a sample {c['min_electric_power']:.4g} W; "
                     f"books residual {c['books_residual']:.3g} J")
    elif all(v == 0 for v in s["harvested"].values()):
        lines.append("  note: R_L = 0, the coils are closed on themselves: the motors' "
                     "electrical power heats their own coils; set R_L > 0 to harvest")
    lines += [f"  note: {n}" for n in s["notes"]]
    if out is not None:
        from ..io.fileio import write_csv, write_json
        from ..output import plots

        # the histories at a record step of about RECORD_STEP (the summary is of every step)
        every = max(1, int(RECORD_STEP / float(trip.t[1] - trip.t[0])))
        pick = slice(None, None, every)
        cols = {"time [s]": trip.t[pick], "position [m]": trip.position[pick],
                "speed [m/s]": trip.speed[pick]}
        for j, w in enumerate(m.inputs):
            cols[f"{w} [m]"] = trip.road[pick, j]
        cols["motor_power [W]"] = trip.motor_power()[pick]
        stored = "storage_power [W]" if trip.control is not None else "load_power [W]"
        cols[stored] = trip.harvested_power()[pick]
        cols["body_acc [m/s^2]"] = trip.body_acc[pick]
        cols["body_acc_wk [m/s^2]"] = trip.body_acc_wk[pick]
        for k, v in trip.power.items():
            cols[f"power.{k} [W]"] = v[pick]
        for k, v in trip.tire_force.items():
            cols[f"tire_force.{k} [N]"] = v[pick]
        step = every * float(trip.t[1] - trip.t[0])
        record = ([f"histories every {every} steps of the trip ({step:.3g}"
                   " s); its figures are of every step"] if every > 1 else [])
        with staged_directory(out) as stage:
            write_csv(stage / "trip.csv", cols, notes=[lines[0]] + record,
                      meta={"model": m.name, "road": str(args.road),
                            "bumps": [e.describe() for e in events]})
            write_json(stage / "summary.json", s)
            plots.save(plots.profile_figure(trip.profile), stage / "road.png")
            plots.save(trip.plot(), stage / "trip.png")
        lines.append(f"  wrote trip.csv, summary.json, road.png and trip.png to {out}")
    emit(args, s, "\n".join(lines))


#: the time step at which ``drive --out`` writes a trip's histories, at least [s]: the W_k
#: weighting ends at 100 Hz, and a bump's grid may make the trip's own step much finer
RECORD_STEP = 1e-3


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("random-road", help="stationary response to an ISO 8608 random road")
    sp.add_argument("--road-class", help="ISO 8608 class A-H")
    sp.add_argument("--gd0", type=real("m^3", GD0), help="G_d(n0) [m^3] instead of a class")
    sp.add_argument("--waviness", type=real("1", WAVINESS), default=2.0,
                    help="ISO 8608 exponent w [1]")
    add_speed(sp, "required")
    sp.add_argument("--band", help="frequency band LO:HI [Hz] (default 0.5:15, the tire law's)")
    sp.add_argument("--lines", type=whole(10, MAX_LINES), default=10000,
                    help="spectral lines of the base grid (lines are added around each "
                    "lightly damped mode)")
    sp.add_argument("--cs", type=real("N·s/m", DAMPING),
                    help="damper coefficient c_s [N·s/m] (every suspension's)")
    sp.add_argument("--coherence", default="isotropic",
                    help="left-right coherence of the wheel tracks: isotropic (Kamash and "
                    "Robson 1978), a number in [0, 1], or independent (every wheel its own "
                    "road: a check of theory)")
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="the model's fast path or the general solve")
    sp.add_argument("--out", metavar="DIR",
                    help="also write power against speed (A-E) and against c_s, with CSV")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_random_road)

    sp = sub.add_parser("route", help="harvested energy over a route of road segments")
    sp.add_argument("route", metavar="FILE.toml", type=path_type,
                    help="the route (regensus formats route)")
    sp.add_argument("--band", help="frequency band LO:HI [Hz] (default 0.5:15)")
    sp.add_argument("--lines", type=whole(10, MAX_LINES), default=4000,
                    help="spectral lines of each ISO segment's base grid (lines are added "
                    "around each lightly damped mode)")
    sp.add_argument("--coherence", default="isotropic",
                    help="left-right coherence of the tracks: isotropic or [0, 1]")
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="the model's fast path or the general solve")
    sp.add_argument("--out", metavar="DIR", help="write route.csv")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_route)

    from ..roads.classify import SMOOTHING
    from ..roads.crg import CRG_FORMATS
    from ..roads.profiles import SPACING

    sp = sub.add_parser("road", help="measured roads: ISO 8608 classification, synthetic "
                        "profiles")
    actions = sp.add_subparsers(dest="action", required=True, metavar="ACTION")
    a = actions.add_parser("classify", help="the ISO 8608 class of a road profile")
    a.add_argument("file", type=path_type, metavar="FILE.crg|FILE.csv",
                   help="the road (regensus formats profile)")
    a.add_argument("--spatial-band", metavar="LO:HI",
                   help="the fit's band of spatial frequency [cycles/m] (default 0.011:2.83, "
                   "ISO 8608's)")
    a.add_argument("--smoothing", default="third-octave", choices=tuple(SMOOTHING),
                   help="band averaging of the PSD before the fit")
    a.add_argument("--track", help="classify one track (left, right, centre); default all, "
                   "their PSDs averaged")
    a.add_argument("--track-width", type=real("m", (0.1, 5.0)), default=1.5,
                   help="distance of the two tracks [m]: CRG wheel paths at ±half of it")
    a.add_argument("--conf-level", type=real("1", (0.5, 1.0)),
                   help="confidence level of the intervals of G_d(n0) and the waviness [1], "
                   "in [0.5, 1) (default 0.95)")
    a.add_argument("--segment-length", type=real("m", (0.0, 1e6), low_open=True),
                   help="Welch segment length [m] (default: four of the band's longest "
                   "wavelengths, at most half the profile)")
    a.add_argument("--out", metavar="DIR", help="write the fit, the PSD and its figure here")
    a.add_argument("--json", action="store_true", help=JSON_HELP)
    a.set_defaults(func=_cmd_classify)
    a = actions.add_parser("realise", help="a seeded synthetic ISO 8608 road profile")
    a.add_argument("file", type=path_type, metavar="synthetic_NAME.crg|.csv",
                   help="the file to write (its name says it is synthetic)")
    a.add_argument("--road-class", default="C", help="ISO 8608 class A-H")
    a.add_argument("--gd0", type=real("m^3", GD0), help="G_d(n0) [m^3] instead of a class")
    a.add_argument("--waviness", type=real("1", WAVINESS), default=2.0,
                   help="ISO 8608 exponent w [1]")
    a.add_argument("--length", type=real("m", (1.0, 1e6)), default=500.0, help="length [m]")
    a.add_argument("--spacing", type=real("m", SPACING), default=0.05,
                   help="sample spacing [m]")
    a.add_argument("--tracks", type=whole(1, 2), default=1,
                   help="1 track, or 2 (left and right, isotropic coherence)")
    a.add_argument("--track-width", type=real("m", (0.1, 5.0)), default=1.5,
                   help="distance of the two tracks [m]")
    a.add_argument("--seed", type=seed_type, default=0, help="seed of the phases")
    a.add_argument("--format", default="KRBI", choices=CRG_FORMATS,
                   help="OpenCRG data format")
    a.add_argument("--json", action="store_true", help=JSON_HELP)
    a.set_defaults(func=_cmd_realise)

    sp = sub.add_parser("drive", help="a vehicle along a measured road: trip energy, "
                        "comfort (VDV), tire loads")
    sp.add_argument("--road", required=True, type=path_type, metavar="FILE.crg|FILE.csv",
                    help="the road: an OpenCRG file or a CSV profile (regensus formats "
                    "profile)")
    add_speed(sp, "constant")
    sp.add_argument("--speed-trace", type=path_type, metavar="FILE.csv",
                    help="speed trace, columns time_s, speed_mps (regensus formats "
                    "speed-trace)")
    sp.add_argument("--bump", action="append", metavar="SHAPE:H:L[:P]@X",
                    help="a bump (round, flat, sine; negative H: a pothole), height, length, "
                    "plateau and position [m], e.g. round:0.08:0.5@120 (repeatable)")
    sp.add_argument("--ct-at", default="wheel-hop", type=_ct_at,
                    help="hold the tires' damping law c_t = alpha f^beta at: wheel-hop (the "
                    "model's highest mode), dominant (the road's dominant frequency) or a "
                    "frequency F [Hz]")
    from ._common import add_tire_contact

    add_tire_contact(sp)
    sp.add_argument("--path-v", type=real("m", (-20.0, 20.0)),
                    help="OpenCRG road: the lateral position v of the wheel path a one-track "
                    "model (quarter, half car) follows [m], + left (default 0.75, the left "
                    "wheel path)")
    sp.add_argument("--control", metavar="LAW[:GAIN=VALUE,...]",
                    help="control the motors' currents by a law (regensus control laws); the "
                    "trip is then sampled at --control-rate")
    from .control import add_converter_options

    add_converter_options(sp)
    sp.add_argument("--out", metavar="DIR", help="write trip.csv, summary.json and figures")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_drive)
