"""The ``sensitivity`` command: one at a time (Fig. 3), local elasticities and Sobol indices,
on any model."""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError
from ..io.fileio import staged_directory
from ..io.limits import FREQUENCY, MAX_OAT_LEVELS, MAX_SENSITIVITY_FREQUENCIES, MAX_SOBOL_SAMPLES
from ._common import (
    JSON_HELP,
    add_model_options,
    add_speed,
    emit,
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
)


def _names(text, m):
    if text is None:
        return None
    names = [n.strip() for n in text.split(",")]
    if any(not n for n in names):
        raise RegensusInputError(f"--parameters {text!r}: an item of the list is empty")
    for n in names:
        m.keys_of(n)  # the model's parameter (or a shorthand), or refused
    return tuple(names)


def _oat_levels(args, m):
    """``--factors`` (multiples of the base; None: the verb's) and ``--values NAME=v1,v2,...``
    (SI values), each level checked against the model before any work."""
    factors = None
    if args.factors is not None:
        factors = tuple(unique(parse_values(args.factors, "--factors", "1", (1e-6, 1e6),
                                            max_values=MAX_OAT_LEVELS), "--factors", "x"))
    levels = {}
    for spec in args.values or []:
        name, sep, vals = spec.partition("=")
        name = name.strip()
        if not sep:
            raise RegensusInputError(f"--values {spec!r}: expected NAME=v1,v2,... (SI units)")
        if name not in m.values:
            from ..io.limits import unknown

            raise unknown("parameter", name, list(m.values), "--values")
        if name in levels:
            raise RegensusInputError(f"--values {name} is given twice; give it once")
        unit = m.fields()[name].unit
        levels[name] = unique(parse_values(vals, f"--values {name}", unit,
                                           max_values=MAX_OAT_LEVELS), f"--values {name}", unit)
        m.replace(**{name: levels[name]})  # each level validated before the work
    return factors, levels


#: the bands over which the local elasticities are averaged in the text [Hz]: the body's and
#: the wheel's modes
BANDS = ((0.5, 2.0), (8.0, 12.0))


def _band_means(local) -> tuple[str, list]:
    """The bands the frequencies reach (else all the frequencies) and each parameter's mean
    elasticity of eta over them."""
    f = local.frequency
    bands = [(f"{lo:g}-{hi:g} Hz", (f >= lo) & (f <= hi)) for lo, hi in BANDS
             if np.any((f >= lo) & (f <= hi))]
    if not bands:
        bands = [(f"{f.min():g}-{f.max():g} Hz", np.ones(f.shape, bool))]
    rows = [f"  {name:14s} " + " | ".join(f"{np.mean(v[sel]):+9.4f}" for _, sel in bands)
            for name, v in local.elasticity["eta"].items()]
    return " | ".join(label for label, _ in bands), rows


def _cmd_sensitivity(args):
    from ..design import sensitivity as sens
    from ..io.fileio import write_csv

    m = model_from_args(args)
    speed = speed_of(args)
    if speed is None:
        from ..model.solve import wheel_delays

        wheel_delays(m, None)  # a multi-wheel model needs a speed: refused in one line
    methods = ("oat", "local", "sobol") if args.method == "all" else (args.method,)
    only_with(args, "sobol" in methods, "to --method sobol (or all)", outputs=args.outputs,
              samples=args.samples, seed=args.seed, ranges=args.ranges,
              band_average=args.band_average or None, conf_level=args.conf_level,
              num_resamples=args.num_resamples)
    only_with(args, "oat" in methods, "to --method oat (or all)", factors=args.factors,
              values=args.values)
    only_with(args, "local" in methods, "to --method local (or all)", step=args.step)
    freq = (parse_values(args.frequency, "--frequency", "Hz", FREQUENCY,
                         max_values=MAX_SENSITIVITY_FREQUENCIES) if args.frequency else None)
    if freq is not None:
        unique(freq, "--frequency", "Hz")
    ranges = sens.load_ranges(args.ranges, m) if args.ranges else None
    names = _names(args.parameters, m)
    factors, levels = _oat_levels(args, m)
    outputs = tuple(o.strip() for o in args.outputs.split(",")) if args.outputs else None
    out = output_folder(args.out)
    common = dict(amplitude=args.amplitude, speed=speed, solver=args.solver,
                  policy=args.policy)
    result, text = {}, [f"sensitivity of the {m.name} model ({m.describe()})"
                        + (f" at {speed:g} m/s" if speed else "")]
    oat = local = sob = None
    if "sobol" in methods:  # the costliest and the most likely refused: checked first
        sob = sens.sobol(m, freq, ranges=ranges, band_average=args.band_average,
                         **given(args, "samples", "seed", "conf_level", "num_resamples"),
                         **({"outputs": outputs} if outputs else {}), **common)
    if "oat" in methods:
        studied = None if names is None and not levels else \
            tuple(dict.fromkeys((names or sens.default_parameters(m)) + tuple(levels)))
        oat = sens.one_at_a_time(m, freq, parameters=studied, values=levels,
                                 **({} if factors is None else {"factors": factors}), **common)
        result["oat"] = oat.to_dict()
        text.append(f"one-at-a-time: {', '.join(oat.levels)} at "
                    f"{', '.join(str(len(v)) for v in oat.levels.values())} levels, "
                    f"{oat.frequency.size} frequencies")
    if "local" in methods:
        local = sens.elasticities(m, freq, parameters=names, **given(args, "step"), **common)
        result["local"] = local.to_dict()
        bands, rows = _band_means(local)
        text.append(f"local elasticities of eta ({local.method}; mean over {bands}):")
        text += rows
    if sob is not None:
        result["sobol"] = sob.to_dict()
        text.append(f"Sobol total indices, N = {sob.samples}, seed {sob.seed}:")
        for o in sob.ST:
            text.append(f"  {o}:")
            for j, lab in enumerate(sob.labels):
                cells = " ".join(f"{n}={sob.ST[o][j, i]:.3f}" for i, n in enumerate(sob.names))
                text.append(f"    {lab if isinstance(lab, str) else f'{lab:.3g} Hz'}: {cells}")
    claims = oat is not None and local is not None and all(
        p in local.elasticity["eta"] and p in oat.eta for p in sens.oat.FIG3_PARAMETERS)
    if claims:  # the paper's statements, where the study has the paper's parameters
        result["claims"] = sens.paper_claims(oat, local)
        text.append("the paper's claims, as computed:")
        for c in result["claims"]["claims"].values():
            text.append(f"  [{'true ' if c['holds'] else 'FALSE'}] {c['claim']}")
    if out is not None:
        from ..output import plots

        with staged_directory(out) as stage:
            if oat is not None:
                write_csv(stage / "sensitivity_oat.csv", oat.columns(), meta={"model": m.name})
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
        result = {**result[methods[0]], **({"claims": result["claims"]} if claims else {})}
    emit(args, {**result, "model": m.name}, "\n".join(text))


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    sp = sub.add_parser("sensitivity", help="sensitivity of eta: Fig. 3, local, Sobol")
    sp.add_argument("--method", default="all", choices=("oat", "local", "sobol", "all"),
                    help="one-at-a-time (Fig. 3), local elasticities (exact on the quarter car), "
                    "Sobol indices, or all three")
    sp.add_argument("--frequency", help="frequencies [Hz]: start:stop:count or a,b,c "
                    "(default 0.5:15:1000, Sobol 0.5:15:30)")
    sp.add_argument("--parameters", metavar="A,B,...",
                    help="the parameters of the one-at-a-time and local studies (default: "
                    "Fig. 3's m_s, m_t, c_s, k_s, k_t at every corner, and every parameter for "
                    "the elasticities)")
    sp.add_argument("--ranges", metavar="FILE.toml", type=path_type,
                    help="Sobol ranges: name = [low, high] (default ±20 %% of Fig. 3's)")
    sp.add_argument("--factors", help="OAT levels as multiples of the base value "
                    "(default 0.6,0.8,1,1.2,1.4)")
    sp.add_argument("--values", action="append", metavar="NAME=v1,v2,...",
                    help="OAT levels of one parameter as absolute values [its SI unit], "
                    "e.g. c_s=200,400,1000 (repeatable)")
    sp.add_argument("--samples", type=whole(8, MAX_SOBOL_SAMPLES),
                    help="Sobol base samples N, a power of two (default 1024)")
    sp.add_argument("--seed", type=seed_type, help="Sobol seed (default 0)")
    sp.add_argument("--outputs", metavar="A,B,...",
                    help="Sobol outputs (default eta,body_acc_rms,tire_load_rms; also p_out, "
                    "p_load)")
    sp.add_argument("--band-average", action="store_true",
                    help="Sobol indices of the band mean instead of each frequency")
    sp.add_argument("--conf-level", type=real("1", (1e-6, 1 - 1e-6)),
                    help="Sobol: confidence level of the bootstrap intervals [1] (default 0.95)")
    sp.add_argument("--num-resamples", type=whole(2, 100_000),
                    help="Sobol: bootstrap resamples (default 100)")
    sp.add_argument("--step", type=real("1", (0.0, 1e-2), low_open=True),
                    help="local: the relative step h/|p| [1] of the complex step (default "
                    "1e-30, at most 1e-10) or, with --solver general, of the central "
                    "differences (default 1e-5, in [1e-8, 1e-2])")
    from ..io.limits import AMPLITUDE

    sp.add_argument("--amplitude", type=real("m", AMPLITUDE), default=0.015,
                    help="road amplitude [m]")
    add_speed(sp)
    sp.add_argument("--solver", default="auto", choices=("auto", "general"),
                    help="the model's fast path (closed form, complex step) or the general "
                    "solve (central differences)")
    sp.add_argument("--out", metavar="DIR", help="write CSV and figures here")
    add_model_options(sp)
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_sensitivity)
