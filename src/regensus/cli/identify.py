"""``regensus identify``: a model's named parameters fitted to bench measurements."""

from __future__ import annotations

from ..io.errors import RegensusInputError
from ._common import (
    JSON_HELP,
    add_model_options,
    emit,
    model_from_args,
    only_with,
    output_folder,
    path_type,
    seed_type,
    whole,
)


def _pairs(text, what):
    """``A=1,B=2`` as a dict (values as text: a noise may be a share such as 5%)."""
    out = {}
    for part in filter(None, (p.strip() for p in (text or "").split(","))):
        key, sep, value = part.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise RegensusInputError(f"{what} {part!r}: expected NAME=VALUE, e.g. "
                                     + ("body_acc_rms=0.01" if what == "--noise" else
                                        "k_t=160000"))
        if key.strip() in out:
            raise RegensusInputError(f"{what} {key.strip()} is given twice; give it once")
        out[key.strip()] = value.strip()
    return out


def _road_at(text):
    """``CLASS@SPEED`` of --propagate, e.g. ``C@20`` (m/s)."""
    if text is None:
        return None
    cls, sep, speed = text.partition("@")
    from ..io.limits import SPEED, check_range, parse_number

    if not sep or not cls.strip():
        raise RegensusInputError(f"--propagate {text!r}: expected CLASS@SPEED, e.g. C@20 "
                                 "(an ISO 8608 class at a speed in m/s)")
    v = check_range(parse_number(speed, "--propagate speed", "m/s"), "--propagate speed",
                    "m/s", SPEED)
    return cls.strip(), v


def _cmd_identify(args):
    from ..design.identify import identify, load_bench_points, unit_of
    from ..io.fileio import staged_directory, write_json, write_text
    from ..io.limits import parse_number

    out = output_folder(args.out)
    m = model_from_args(args)
    points = load_bench_points(args.measured)
    fix = {k: parse_number(v, f"--fix {k}", "SI") for k, v in _pairs(args.fix, "--fix").items()}
    noise = None
    if args.noise is not None:
        pairs = _pairs(args.noise, "--noise") if "=" in args.noise else args.noise
        noise = pairs
    fit = tuple(x.strip() for x in args.fit.split(",") if x.strip())
    road = _road_at(args.propagate)
    only_with(args, road is not None, "with --propagate", output=args.output)
    r = identify(m, points, fit=fit, fix=fix, noise=noise, starts=args.starts, seed=args.seed,
                 profile=not args.no_profile)
    d = r.to_dict()
    prop = None
    if road is not None:
        prop = d["propagation"] = r.propagate(road[0], speed=road[1], seed=args.seed,
                                              **({"output": args.output} if args.output
                                                 else {}))
    lines = [f"identified {', '.join(r.fitted)} of the {m.name} model from {points.source} "
             f"({points.size} points; channels {', '.join(points.channels())}; noise "
             f"{'from repeated points' if r.noise_from == 'repeats' else 'given'})",
             f"  chi2 {r.chi2:.4g} for {r.dof} degrees of freedom"
             + (f" (reduced {r.chi2 / r.dof:.3g})" if r.dof > 0 else "")]
    for k, e in r.estimates.items():
        if not e["identified"]:
            lines.append(f"  {k:8s} {e['value']:12.6g} {e['unit']:7s} NOT IDENTIFIED by these "
                         "data")
            continue
        prof = e.get("profile95")
        shown = ("" if prof is None else "  profile [" + ", ".join(
            "open" if v is None else f"{v:.6g}" for v in prof) + "]")
        lines.append(f"  {k:8s} {e['value']:12.6g} {e['unit']:7s} stderr {e['stderr']:.3g}, "
                     f"95 % [{e['ci95'][0]:.6g}, {e['ci95'][1]:.6g}]{shown}")
    idf = r.identifiability
    lines.append(f"  identifiability: rank {idf['rank']} of {idf['parameters']}"
                 + (f", condition {idf['condition']:.3g}" if idf["condition"] else ""))
    for c in idf["determined"]:
        lines.append(f"  only {c['formula']} = {c['value']:.6g} {c['unit']} ({c['combination']})"
                     " is determined of " + ", ".join(idf["free"]))
    for text in idf["would_separate"]:
        lines.append(f"  would separate them: {text}")
    lines.append(f"  starts: {len(r.starts)}, " + ("they agree" if r.agree else
                                                   "they do not all agree"))
    lines.append("  residuals' RMS: " + ", ".join(f"{c} {v:.3g} {unit_of(c)}" for c, v in
                                                   d["residual_rms"].items()))
    if prop is not None:
        lin, smp = prop["linearised"], prop["sampled"]
        lines.append(f"  propagated: {prop['output']} on class {prop['road_class']} at "
                     f"{prop['speed']:g} m/s = {prop['value']:.5g} {prop['unit']}, 95 % "
                     f"[{lin['ci95'][0]:.5g}, {lin['ci95'][1]:.5g}] linearised, "
                     f"[{smp['ci95'][0]:.5g}, {smp['ci95'][1]:.5g}] from {smp['samples']} "
                     f"draws (seed {smp['seed']})")
    lines += [f"  note: {n}" for n in r.notes]
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            write_text(stage / "identified.toml", r.vehicle_file())
            write_json(stage / "identification.json", d)
            write_text(stage / "report.txt", "\n".join(lines) + "\n")
            plots.save(r.plot(), stage / "identification.png")
            shown = "identification.png"
            if r.profiles:
                plots.save(r.plot_profiles(), stage / "profiles.png")
                shown += " and profiles.png"
        lines.append(f"  wrote identified.toml (--params), identification.json, report.txt, "
                     f"{shown} to {out}")
    emit(args, d, "\n".join(lines))


def register(sub):
    """Add ``identify`` to the ``regensus`` parser."""
    sp = sub.add_parser("identify", help="fit a model's parameters to bench measurements, "
                        "with intervals and an identifiability report",
                        description="Fit named parameters of any model to harmonic bench "
                        "points, the rig shaking every wheel in phase (regensus formats "
                        "measured).")
    sp.add_argument("--measured", required=True, type=path_type, metavar="FILE.csv",
                    nargs="+",
                    help="the bench points: a results table (frequency_hz, amplitude_m, c_s "
                    "and R_L per row, optional, and any of body_acc_rms, tire_load_rms, "
                    "stroke_rms, current_rms, voltage_rms, power_mean), or raw time series of "
                    "one point each (regensus formats measured); several files are one set")
    sp.add_argument("--fit", required=True, metavar="NAME,...",
                    help="the parameters to fit, e.g. k_e,k_f,R_m,c_s")
    sp.add_argument("--fix", metavar="NAME=VALUE,...",
                    help="parameters held at given values during the fit [SI]")
    sp.add_argument("--noise", metavar="SIGMA|SHARE%|CHANNEL=SIGMA,...",
                    help="each channel's noise [its unit] or a share of each value (5%%); "
                    "default: estimated from repeated points")
    sp.add_argument("--starts", type=whole(1, 50), default=4,
                    help="starts of the fit: the model's values and seeded draws about them")
    sp.add_argument("--seed", type=seed_type, default=0, help="seed of the starts")
    sp.add_argument("--no-profile", action="store_true",
                    help="skip the profile likelihood's intervals")
    sp.add_argument("--propagate", metavar="CLASS@SPEED",
                    help="carry the fitted uncertainty into a random-road prediction, e.g. "
                    "C@20 (ISO 8608 class at a speed [m/s])")
    sp.add_argument("--output",
                    help="the random road's figure --propagate predicts (the glossary's "
                    "name; default p_load)")
    sp.add_argument("--out", metavar="DIR",
                    help="write identified.toml, identification.json, report.txt and "
                    "identification.png")
    add_model_options(sp, policy=False)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_identify)
