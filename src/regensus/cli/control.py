"""The controlled suspension's commands: ``control compare`` and ``control laws``, and the
converter's options that ``simulate --control`` shares."""

from __future__ import annotations

import argparse

from ..io.errors import RegensusInputError
from ..io.limits import DURATION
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
    whole,
)

#: the most (power, efficiency) pairs an efficiency curve may have
MAX_EFFICIENCY_PAIRS = 100


def efficiency_type(text: str):
    """An argparse type: the converter's efficiency, a number in (0, 1], or a curve of
    ``POWER:EFFICIENCY`` pairs [W]:[1], ``50:0.8,200:0.9,1000:0.94`` (interpolated linearly
    over each step's mean absolute terminal power, held at its ends)."""
    from ..response.control import Converter

    ratio = real("1", (0.0, 1.0), low_open=True)
    if ":" not in text:
        return ratio(text)
    items = text.split(",")
    if len(items) > MAX_EFFICIENCY_PAIRS:
        raise argparse.ArgumentTypeError(f"{len(items)} pairs, more than the limit of "
                                         f"{MAX_EFFICIENCY_PAIRS}")
    pairs = []
    for item in items:
        parts = item.split(":")
        if len(parts) != 2:
            raise argparse.ArgumentTypeError(f"{item.strip()[:40]!r}: expected POWER:EFFICIENCY "
                                             "pairs [W]:[1], e.g. 50:0.8,200:0.9")
        pairs.append((real("W", (0.0, 1e9))(parts[0]), ratio(parts[1])))
    try:
        Converter(efficiency=pairs)  # the curve's own checks: powers increasing
    except RegensusInputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return pairs


#: the converter's options, each None on the parser when not given, so that ``simulate`` and
#: ``drive`` can refuse one without ``--control``; their defaults are the verbs' and
#: :class:`~regensus.response.control.Converter`'s own
CONVERTER_OPTIONS = ("control_rate", "mode", "i_max", "r_l_min", "efficiency", "power_max",
                     "unstable")


def add_converter_options(sp):
    """``--control-rate``, ``--mode``, ``--i-max``, ``--r-l-min``, ``--efficiency``,
    ``--power-max`` and ``--unstable``: the controller's rate and the converter's limits."""
    sp.add_argument("--control-rate", type=real("Hz", (1.0, 1e6)),
                    help="samples per second of the controller; the currents are held between "
                    "them [Hz] (default 1000)")
    sp.add_argument("--mode", choices=("semi-active", "active"),
                    help="semi-active (the default): the motors only take power (an emulated "
                    "load R_L >= --r-l-min); active: any current, drawn from the storage too")
    sp.add_argument("--i-max", type=real("A", (0.0, 1e6), low_open=True),
                    help="current limit of every motor [A] (default: none)")
    sp.add_argument("--r-l-min", type=real("Ω", (0.0, 1e6)),
                    help="smallest load resistance the semi-active converter emulates [Ω] "
                    "(default 0)")
    sp.add_argument("--efficiency", type=efficiency_type, metavar="ETA or P:ETA,...",
                    help="the converter's efficiency, each way: a number in (0, 1] (default "
                    "1), or a curve of terminal power [W] : efficiency [1] pairs, e.g. "
                    "50:0.8,200:0.9,1000:0.94 (linear between them, held beyond)")
    sp.add_argument("--power-max", type=real("W", (0.0, 1e9), low_open=True),
                    help="terminal power limit of every motor [W] (default: none)")
    sp.add_argument("--unstable", choices=("refuse", "run"),
                    help="an unstable linear closed loop (active mode): refused (the default), "
                    "or run anyway")


def converter_from_args(args):
    """The :class:`~regensus.response.control.Converter` of the converter's options given (its
    own defaults for the others)."""
    from ..response.control.converter import CONVERTER_FIELDS, Converter

    fields = {f: getattr(args, f.lower()) for f in CONVERTER_FIELDS}  # --r-l-min: R_L_min
    return Converter(**{f: v for f, v in fields.items() if v is not None})


def converter_keywords(args) -> dict:
    """The converter and the control rate and ``unstable`` rule given, as keywords of a verb
    (its own defaults for the others)."""
    return {"converter": converter_from_args(args), **given(args, "control_rate", "unstable")}


def control_options(args) -> dict:
    """``simulate``'s and ``drive``'s keywords of ``--control`` and the converter's options;
    without ``--control`` a converter option is refused, as it would mean nothing."""
    if args.control is None:
        only_with(args, False, "with --control LAW", **{k: getattr(args, k)
                                                        for k in CONVERTER_OPTIONS})
        return {}
    return {"control": args.control, **converter_keywords(args)}


def control_lines(sim) -> list:
    """A controlled run's figures as text lines."""
    c, e = sim.control, sim.energy
    law = sim.method.split(": ", 1)[1].split(" (")[0]
    return [
        f"  control {law} converter, efficiency {c['converter']['efficiency']}",
        f"  to the storage {c['e_storage']:.4g} J ({c['p_storage']:.4g} W mean); terminal "
        f"{e['e_electric']:.4g} J, converter loss {e['e_converter']:.4g} J, coils "
        f"{e['e_coil']:.4g} J, conversion {e['e_conversion']:.4g} J",
        f"  body_acc_rms {c['body_acc_rms']:.4g} m/s^2, body_acc_wk_rms "
        f"{c['body_acc_wk_rms']:.4g} m/s^2, worst tire_load_rms {c['tire_load_rms']:.4g} N "
        f"({100 * c['tire_load_ratio']:.3g} % of its static load), stroke_rms "
        f"{1000 * c['stroke_rms']:.4g} mm, stroke_peak {1000 * c['stroke_peak']:.4g} mm",
        f"  peak current {c['peak_current']:.4g} A, peak terminal power "
        f"{c['peak_electric_power']:.4g} W, lowest terminal power at a sample "
        f"{c['min_electric_power']:.4g} W"
        + (f"; a wheel off the road for {c['lift_off_time']:.3g} s" if c["lift_off_time"]
           else ""),
        f"  books: road {e['e_in']:.6g} J = dampers + tires + coils + conversion + converter + "
        f"storage + stored, residual {e['books_residual']:.3g} J",
    ]


def _gains(text, laws):
    """``--gains``: a count or per law ``LAW=a,b,c;LAW=start:stop:count``, as
    :func:`~regensus.response.control.compare.control` takes them (None: not given)."""
    if text is None:
        return {}
    text = text.strip()
    if "=" not in text:
        return {"gains": whole(1, 1000)(text)}
    from ..io.limits import unknown
    from ..response.control.compare import GAIN_RANGES
    from ..response.control.laws import LAWS

    swept = list(dict.fromkeys(["passive"] + list(laws)))  # the reference sweep is always run
    out = {}
    for part in filter(None, (p.strip() for p in text.split(";"))):
        name, _, values = part.partition("=")
        name = name.strip()
        if name not in swept:
            raise unknown("law of --gains", name, swept)
        gain = GAIN_RANGES[name][0]
        if gain is None:
            raise RegensusInputError(f"--gains {name}: the {name} law has no gain to sweep")
        unit, _, bounds, _ = LAWS[name][gain]
        out[name] = list(parse_values(values, f"--gains {name} ({gain})", unit, bounds,
                                      max_values=1000))
    return {"gains": out}


def _fixed(text) -> dict:
    """``--fixed LAW:GAIN=VALUE[,...][;LAW:...]``: each law's other gains, held over its sweep
    (``--control``'s form of a law, each gain checked by it)."""
    from ..response.control.laws import law, parse_gains

    out = {}
    for part in filter(None, (p.strip() for p in (text or "").split(";"))):
        name, gains = parse_gains(part)
        the_law = law(name, **gains)  # the name and each gain checked
        if not gains:
            raise RegensusInputError(f"--fixed {part!r:.60}: give the gains held, e.g. "
                                     "hybrid:c_gnd=300")
        if the_law.name in out:
            raise RegensusInputError(f"--fixed: the {the_law.name} law is given twice")
        out[the_law.name] = {k: the_law.gains[k] for k in gains}
    return out


def _cmd_compare(args):
    from ..io.fileio import staged_directory, write_csv
    from ..response.control.compare import FIGURES, control

    m = model_from_args(args)
    laws = [x.strip() for x in args.laws.split(",") if x.strip()]
    try:
        gains = _gains(args.gains, laws)
    except argparse.ArgumentTypeError as exc:
        raise RegensusInputError(f"--gains: {exc}") from None
    speed = speed_of(args)
    if speed is None:
        raise RegensusInputError("control compare needs --speed [m/s] (or --speed-kmh)")
    try:
        items = args.seeds.split(",")
        if len(items) > 1000:
            raise argparse.ArgumentTypeError(f"{len(items)} seeds, more than 1000")
        seeds = [seed_type(x) for x in items] if len(items) > 1 else whole(1, 1000)(items[0])
    except argparse.ArgumentTypeError as exc:
        raise RegensusInputError(f"--seeds {args.seeds!r:.40}: a count of realisations "
                                 f"(1..1000) or seeds a,b,c ({exc})") from None
    out = output_folder(args.out)
    cmp = control(m, args.road_class, speed=speed, laws=laws, **gains,
                  seeds=seeds, duration=args.duration, **converter_keywords(args),
                  **({"fixed": _fixed(args.fixed)} if args.fixed is not None else {}),
                  policy=args.policy)
    d = cmp.to_dict()
    if not args.runs:
        d.pop("runs")
    lines = [f"control laws on the {m.name} model ({m.describe()}), ISO class "
             f"{args.road_class} at {speed:g} m/s, {args.duration:g} s x "
             f"{len(cmp.road['seeds'])} seed(s), {cmp.control_rate:g} Hz, "
             f"{cmp.converter.mode}",
             f"  {'law':<18} {'gain':<22} {'p_storage W':>12} {'wk_rms m/s^2':>13} "
             f"{'tire_ratio':>10} {'stroke_rms mm':>13} {'peak A':>8}"]
    for p in cmp.points:
        gain = "" if p["gain"] is None else f"{p['gain']}={p['value']:.4g}"
        lines.append(f"  {p['law']:<18} {gain:<22} {p['p_storage']:>12.4g} "
                     f"{p['body_acc_wk_rms']:>13.4g} {p['tire_load_ratio']:>10.4g} "
                     f"{1000 * p['stroke_rms']:>13.4g} {p['peak_current']:>8.4g}")
    lines.append("  at equal comfort (the passive design's, or the nearest both reach):")
    for row in cmp.table:
        if row["body_acc_wk_rms"] is None:
            lines.append(f"    {row['law']:<18} its comfort range does not meet the passive "
                         "curve's")
            continue
        change = None if row["energy_change"] is None else 100 * row["energy_change"]
        lines.append(f"    {row['law']:<18} at {row['body_acc_wk_rms']:.4g} m/s^2: "
                     f"{fmt(row['p_storage'])} W against passive "
                     f"{fmt(row['p_storage_passive'])} W, {fmt(change, '+.3g')} %")
    worst = max(p["books_relative"] for p in cmp.points)
    lines.append(f"  worst relative residual of the books: {worst:.2g}")
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            cols = {"law": [p["law"] for p in cmp.points],
                    "gain": [p["gain"] or "" for p in cmp.points],
                    "value": [p["value"] if p["value"] is not None else "" for p in cmp.points]}
            from ..io.glossary import OUTPUTS

            for k in FIGURES:
                unit = OUTPUTS.get(k, ("",))[0]
                head = f"{k} [{unit}]" if unit else k
                cols[head] = [p[k] for p in cmp.points]
                cols[f"{k}_stderr [{unit}]" if unit else f"{k}_stderr"] = \
                    [p[f"{k}_stderr"] for p in cmp.points]
            write_csv(stage / "points.csv", cols, meta={"model": m.name,
                                                        "road_class": args.road_class,
                                                        "seeds": cmp.road["seeds"]})
            plots.save(cmp.plot(), stage / "control_front.png")
        lines.append(f"  wrote points.csv and control_front.png to {out}")
    emit(args, d, "\n".join(lines))


def _cmd_benchmark(args):
    import sys

    from ..io.fileio import staged_directory, write_csv, write_json
    from ..response.control.benchmark import benchmark, load_case

    case = load_case(args.case)
    out = output_folder(args.out)
    say = None if args.json else (lambda text: print(f"  running {text}", file=sys.stderr,
                                                     flush=True))
    b = benchmark(case, progress=say, policy=args.policy)
    d = b.to_dict()
    lines = [f"control benchmark {case['name']}: {len(case['vehicles'])} vehicle(s) x "
             f"{len(case['classes'])} class(es) x {len(case['speeds'])} speed(s), "
             f"{case['converter'].mode} converter",
             f"  {'model':<8} {'class':<5} {'speed':>6} {'law':<18} {'best p_storage W':>17} "
             f"{'vs passive at equal comfort':>28}"]
    for r in b.rows:
        change = None if r["energy_change"] is None else 100 * r["energy_change"]
        lines.append(f"  {r['model']:<8} {r['road_class']:<5} {r['speed']:>6g} {r['law']:<18} "
                     f"{r['p_storage_best']:>17.4g} {fmt(change, '+.3g'):>26} %")
    if b.bump:
        lines.append("  over the bump (each law at its default gains):")
        for r in b.bump:
            lines.append(f"  {r['model']:<8} {r['law']:<18} to the storage "
                         f"{r['e_storage']:.4g} J, peak current {r['peak_current']:.4g} A, "
                         f"peak power {r['peak_electric_power']:.4g} W, peak body acc "
                         f"{r['body_acc_peak']:.4g} m/s^2, stroke {1000 * r['stroke_peak']:.4g}"
                         " mm" + (f", a wheel off the road {r['lift_off_time']:.3g} s"
                                  if r["lift_off_time"] else ""))
    if out is not None:
        with staged_directory(out) as stage:
            cols = {k: [r[k] if r[k] is not None else "" for r in b.rows]
                    for k in ("model", "road_class", "speed", "law", "p_storage_best",
                              "body_acc_wk_rms", "energy_change")}
            write_csv(stage / "roads.csv", {
                "model": cols["model"], "road_class": cols["road_class"],
                "speed [m/s]": cols["speed"], "law": cols["law"],
                "p_storage_best [W]": cols["p_storage_best"],
                "body_acc_wk_rms [m/s^2]": cols["body_acc_wk_rms"],
                "energy_change [1]": cols["energy_change"]})
            if b.bump:
                keys = list(b.bump[0])
                units = d["units"]
                write_csv(stage / "bump.csv", {
                    (f"{k} [{units[k]}]" if k in units else k): [r[k] for r in b.bump]
                    for k in keys})
            write_json(stage / "benchmark.json", d)
        lines.append(f"  wrote roads.csv{', bump.csv' if b.bump else ''} and benchmark.json "
                     f"to {out}")
    emit(args, d, "\n".join(lines))


def _cmd_laws(args):
    from ..response.control.laws import LAWS

    lines = ["control laws (LAW[:GAIN=VALUE,...]):"]
    for name, gains in LAWS.items():
        lines.append(f"  {name}")
        for key, (unit, default, (lo, hi), what) in gains.items():
            shown = "the model's" if default is None else f"{default:g}"
            lines.append(f"      {key} [{unit}] {what}; default {shown}, {lo:g} to {hi:g}")
    emit(args, {name: {k: {"unit": u, "default": d, "range": list(r), "meaning": w}
                       for k, (u, d, r, w) in g.items()} for name, g in LAWS.items()},
         "\n".join(lines))


def register(sub):
    """Add ``control`` and its subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("control", help="controlled motors: compare control laws on one "
                        "yardstick (compare), list the laws (laws)")
    ssub = sp.add_subparsers(dest="control_command", required=True)
    c = ssub.add_parser("compare", help="every law over its gain sweep on the same seeded "
                        "ISO 8608 roads: energy against comfort, exact books")
    c.add_argument("--road-class", default="C", choices=tuple("ABCDEFGH"),
                   help="ISO 8608 class of the road")
    add_speed(c, "required")
    c.add_argument("--laws", default="passive,skyhook,groundhook,lqr",
                   help="comma-separated laws (regensus control laws)")
    c.add_argument("--gains", help="gains per law: a count (geometric over each law's range, "
                   "default 10) or LAW=a,b,c;LAW=start:stop:count of its swept gain (the other "
                   "laws: 10 each)")
    c.add_argument("--fixed", metavar="LAW:GAIN=VALUE,...[;LAW:...]",
                   help="a law's other gains, held over the sweep of its swept one, e.g. "
                   "hybrid:c_gnd=300 (regensus control laws lists them)")
    c.add_argument("--seeds", default="3", help="road realisations: a count, or seeds a,b,c")
    c.add_argument("--duration", type=real("s", DURATION), default=60.0,
                   help="length of each realisation [s]")
    add_converter_options(c)
    c.add_argument("--runs", action="store_true", help="--json: every run, not only the "
                   "seeds' means")
    c.add_argument("--out", metavar="DIR", help="write points.csv and control_front.png")
    add_model_options(c)
    c.add_argument("--json", action="store_true", help=JSON_HELP)
    c.set_defaults(func=_cmd_compare)
    c.epilog = ("examples:\n  regensus control compare --model half --road-class C --speed 20 "
                "--laws passive,skyhook,groundhook,lqr --out ctl/\n  regensus control compare "
                "--gains 'skyhook=100,500,2000' --laws skyhook --speed 20 --seeds 2 --json")
    c.formatter_class = argparse.RawDescriptionHelpFormatter
    bench = ssub.add_parser("benchmark", help="a benchmark case: every law on each vehicle, "
                            "class and speed of a case file, and over a bump")
    bench.add_argument("case", metavar="FILE.toml", type=path_type,
                       help="the case (regensus formats control; examples/"
                       "control_benchmark.toml)")
    bench.add_argument("--out", metavar="DIR", help="write roads.csv, bump.csv and "
                       "benchmark.json")
    bench.add_argument("--policy", default="warn", choices=("warn", "error", "clamp"),
                       help="tire damping law outside its fitted band")
    bench.add_argument("--json", action="store_true", help=JSON_HELP)
    bench.set_defaults(func=_cmd_benchmark)
    laws = ssub.add_parser("laws", help="the control laws and their gains")
    laws.add_argument("--json", action="store_true", help=JSON_HELP)
    laws.set_defaults(func=_cmd_laws)
