"""The random-road commands: random-road and route."""

from __future__ import annotations

from ..errors import RegensusInputError
from ..fileio import rows_to_columns, staged_directory, with_units
from ..limits import DAMPING, GD0, MAX_LINES, SPEED, WAVINESS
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
    whole,
)


# --- random roads ----------------------------------------------------------------------------
def _speed(args):
    if (args.speed is None) == (args.speed_kmh is None):
        raise RegensusInputError("give one of --speed V [m/s] or --speed-kmh V [km/h]")
    return args.speed if args.speed is not None else args.speed_kmh / 3.6


def _band(args):
    from ..random_road import DEFAULT_BAND, check_band

    if not args.band:
        return DEFAULT_BAND
    parts = args.band.split(":")
    try:
        lo, hi = (float(x) for x in parts)
    except ValueError:
        raise RegensusInputError(f"--band {args.band!r}: expected LO:HI in Hz") from None
    return check_band((lo, hi))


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
    from .. import random_road as rr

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
        from .. import plots
        from ..fileio import write_csv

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
    from .. import random_road as rr
    from ..fileio import write_csv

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
