"""The model commands: ``model list|show|save|diff|export`` and ``tire-fit``."""

from __future__ import annotations

from ..io.errors import RegensusInputError
from ..io.limits import FREQUENCY
from ..model.fields import unit_table
from ._common import (
    JSON_HELP,
    add_model_options,
    emit,
    model_from_args,
    output_path,
    path_type,
    real,
)


def _shorthands(m) -> list:
    """The shorthand keys ``--set`` takes on a model: a corner parameter's base name and its
    axles'."""
    from ..model.vehicles import _PLACES

    bases = sorted({k.rsplit("_", 1)[0] for k in m.values
                    if k.endswith(tuple(f"_{p}" for p in _PLACES))})
    out = []
    for b in bases:
        out.append(b)
        if any(k.endswith(("_fl", "_fr", "_rl", "_rr")) for k in m.keys_of(b)):
            out += [f"{b}.front", f"{b}.rear"]
    return out


def _cmd_list(args):
    from ..model import model_names
    from ..model.presets import preset_names

    rows = [{"model": n, "presets": list(preset_names(n))} for n in model_names()]
    emit(args, {"models": rows},
         "\n".join(f"  {r['model']:13s} presets: {', '.join(r['presets'])}" for r in rows))


def _model_of(args):
    if args.name is not None:
        if args.model is not None and args.model != args.name:
            raise RegensusInputError(f"model {args.name} and --model {args.model}: give one")
        args.model = args.name
    return model_from_args(args)


def _cmd_show(args):
    m = _model_of(args)
    fields = m.fields()
    d = {"model": m.name, "title": m.title, "preset": m.preset, "vehicle": m.vehicle,
         "source": m.source, "dofs": list(m.dofs), "inputs": list(m.inputs),
         "comfort_dof": m.comfort_dof,
         "parameters": {k: {"value": v, "unit": fields[k].unit,
                            "description": fields[k].description,
                            "allowed": list(fields[k].bounds),
                            "source": m.sources.get(k, "")} for k, v in m.values.items()},
         "shorthands": {s: m.keys_of(s) for s in _shorthands(m)}}
    from ..model.motor import electric_share, load_share

    v = m.values
    d["motors"] = {e.name: {"c_eq": float(m.coefficient(e)[1]),
                            "electric_share": float(electric_share(v[e.keys["k_e"]],
                                                                   v[e.keys["k_f"]])),
                            "load_share": float(load_share(v[e.keys["R_m"]],
                                                           v[e.keys["R_L"]]))}
                   for e in m.motors()}
    d["motors_units"] = unit_table("c_eq", electric_share="1", load_share="1")
    fn, zeta = m.modes()
    d["modes"] = {"frequency": fn.tolist(), "damping_ratio": zeta.tolist(),
                  "units": unit_table("frequency", damping_ratio="1")}
    text = [m.table(), m.sketch, "  modes: " + ", ".join(
        f"{a:.3g} Hz (zeta {b:.2f})" for a, b in zip(fn, zeta))]
    text += [f"  {k}: c_eq = k_e k_f / (R_m + R_L) = {v['c_eq']:.6g} N·s/m; "
             f"{v['electric_share']:.3g} of its power electric, {v['load_share']:.3g} of that "
             "to R_L"
             for k, v in d["motors"].items()]
    if d["shorthands"]:
        text.append("  --set also takes: " + ", ".join(
            f"{s} ({', '.join(k)})" for s, k in d["shorthands"].items()))
    d["nonlinear"] = _nonlinear_keys(m)
    text.append("  nonlinear elements (the time-domain commands; --set per suspension, or by "
                "the base name for all): " + ", ".join(
                    f"{b} [{e['unit']}]" for b, e in d["nonlinear"].items()))
    emit(args, d, "\n".join(text))


def _nonlinear_keys(m) -> dict:
    """The nonlinear elements' parameters the model takes: each base name's unit, meaning,
    allowed range, its keys and the values given (:mod:`regensus.model.nonlinear`)."""
    from ..model.fields import NONLINEAR_FIELDS
    from ..model.nonlinear import nonlinear_keys

    keys = nonlinear_keys(m)
    out = {}
    for base, f in NONLINEAR_FIELDS.items():
        mine = [k for k in keys if k == base or k[len(base) + 1:] in
                {e.suspension for e in m.suspension_dampers()} and k.startswith(base + "_")]
        given = {k: (v.describe() if hasattr(v, "describe") else v)
                 for k, v in m.nonlinear.items() if k in mine}
        out[base] = {"unit": f.unit, "description": f.description,
                     "allowed": list(f.bounds) if f.rule != "table" else "a CSV table",
                     "keys": mine, "given": given}
    return out


def _cmd_save(args):
    from ..io.fileio import write_text
    from ..model.catalogue import vehicle_file_text

    m = _model_of(args)
    out = output_path(args.file, (".toml",))
    write_text(out, vehicle_file_text(m))
    emit(args, {"file": str(out), "model": m.name, "preset": m.preset},
         f"wrote the {m.name} model ({m.preset} and the values that differ) to {out}")


def _cmd_diff(args):
    from ..model.catalogue import load_model

    a, b = load_model(args.first), load_model(args.second)
    if a.name != b.name:
        raise RegensusInputError(f"{args.first} is a {a.name} model and {args.second} a "
                                 f"{b.name} model: their parameters differ in kind")
    fields = a.fields()
    d = {k: {"this": a.values[k], "other": b.values[k], "unit": fields[k].unit}
         for k in a.values if a.values[k] != b.values[k]}
    lines = [f"{args.first} against {args.second}: {len(d)} parameter(s) differ"]
    lines += [f"  {k:14s} {v['this']:>12.6g} {v['other']:>12.6g}  [{v['unit']}]"
              for k, v in d.items()]
    emit(args, d, "\n".join(lines))


def _cmd_export(args):
    from ..model.statespace import export

    m = _model_of(args)
    out = output_path(args.out, (".npz", ".mat"))
    if args.format is not None and out.suffix.lower() != f".{args.format}":
        raise RegensusInputError(f"--out {args.out!r} with --format {args.format}: give the "
                                 f"file the extension .{args.format}")
    export(m, out, args.format, frequency=args.frequency, inputs=args.inputs,
           policy=args.policy)
    emit(args, {"file": str(out), "model": m.name},
         f"wrote the state space of {m.name} ({m.preset}; c_t held at {args.frequency:g} Hz) "
         f"to {out}")


def _cmd_tire_fit(args):
    from ..model.tire import fit_tire_damping, load_tire_data

    f, c = load_tire_data(args.data)
    fit = fit_tire_damping(f, c)
    emit(args, fit.to_dict(),
         f"c_t = alpha f^beta fitted to {fit.n} points ({fit.f_min:g}-{fit.f_max:g} Hz): "
         f"alpha = {fit.alpha:.6g} ± {fit.alpha_stderr:.3g}, beta = {fit.beta:.5g} ± "
         f"{fit.beta_stderr:.3g}; R² (log-log) {fit.r_squared:.5f}, RMS log error "
         f"{fit.rms_log_error:.3g}, largest relative error {fit.max_rel_error:.3g}\n"
         f"use: --set alpha={fit.alpha:.6g} --set beta={fit.beta:.6g} "
         f"--set f_min={fit.f_min:g} --set f_max={fit.f_max:g}")


def register(sub):
    """Add this module's subcommands to the ``regensus`` parser."""
    from ..model import model_names

    sp = sub.add_parser("model", help="the vehicle models: list, show, save, diff, export")
    actions = sp.add_subparsers(dest="action", required=True, metavar="ACTION")
    a = actions.add_parser("list", help="the models and their presets")
    a.add_argument("--json", action="store_true", help=JSON_HELP)
    a.set_defaults(func=_cmd_list)
    for action, helptext, func in (
            ("show", "a model's parameters, units, sources, sketch and modes", _cmd_show),
            ("save", "write a vehicle file: the model, its preset and the values that differ",
             _cmd_save),
            ("export", "the state space A, B, C, D for MATLAB (.mat) or NumPy (.npz)",
             _cmd_export)):
        a = actions.add_parser(action, help=helptext)
        a.add_argument("name", nargs="?", choices=model_names(), metavar="NAME",
                       help=f"the model: {', '.join(model_names())} (default quarter)")
        if action == "save":
            a.add_argument("file", metavar="FILE.toml", type=path_type,
                           help="the vehicle file to write")
        if action == "export":
            a.add_argument("--out", required=True, type=path_type, metavar="FILE.npz|FILE.mat",
                           help="the file to write")
            a.add_argument("--format", choices=("npz", "mat"),
                           help="export format (default: the file's extension)")
            a.add_argument("--frequency", type=real("Hz", FREQUENCY), default=10.0,
                           help="frequency at which the tire law is held in the state space "
                           "[Hz]")
            a.add_argument("--inputs", choices=("road", "road+motor"), default="road",
                           help="road+motor: each motor's current [A] an input too, the "
                           "plant to design a controller of the motors on")
        add_model_options(a)
        a.add_argument("--json", action="store_true", help=JSON_HELP)
        a.set_defaults(func=func)
    a = actions.add_parser("diff", help="the parameters two vehicle files set differently")
    a.add_argument("first", metavar="A.toml", type=path_type)
    a.add_argument("second", metavar="B.toml", type=path_type)
    a.add_argument("--json", action="store_true", help=JSON_HELP)
    a.set_defaults(func=_cmd_diff)

    sp = sub.add_parser("tire-fit", help="fit the tire law c_t = alpha f^beta to measurements")
    sp.add_argument("data", metavar="FILE.csv", type=path_type,
                    help="columns frequency_hz (or 'frequency [Hz]') and c_t [N·s/m]")
    sp.add_argument("--json", action="store_true", help=JSON_HELP)
    sp.set_defaults(func=_cmd_tire_fit)
