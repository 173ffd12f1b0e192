"""The analyses' signatures: ``verb(model, excitation, *, options)``, the options in one order
across the library, and the Python names the command line's.

Each command's options are read from the parser and each verb's keywords from its signature;
the names on one side only are listed below with the reason, so that a new option on one side
without the other, or a rename on one side, fails here.
"""

import argparse
import dataclasses
import inspect

import pytest

import regensus
from regensus.cli import build_parser
from regensus.design.objective import Constraints
from regensus.response.control.converter import CONVERTER_FIELDS

#: each command and the verbs it calls
COMMANDS = {
    "harmonic": ("harmonic",),
    "sweep": ("sweep",),
    "sensitivity": ("one_at_a_time", "elasticities", "sobol"),
    "optimize": ("optimize", "schedule", "pareto_front"),
    "identify": ("identify",),
    "simulate": ("simulate",),
    "bench": ("bench",),
    "compare": ("compare",),
    "control compare": ("control",),
    "random-road": ("random_road",),
    "route": ("route",),
    "road classify": ("classify",),
    "drive": ("drive",),
    "model export": ("to_statespace",),
    "explore run": ("explore",),
}

#: every verb: its leading positional arguments (the model, then the excitation)
VERBS = {
    "harmonic": ("model", "frequency"), "sweep": ("model", "frequency"),
    "random_road": ("model", "road_class"), "route": ("model", "segments"),
    "simulate": ("model", "road"), "drive": ("model", "profile"),
    "bench": ("model", "protocol"), "compare": ("model", "measured"),
    "control": ("model", "road_class"), "identify": ("model", "measured"),
    "optimize": ("model", "excite"), "schedule": ("model", "excite"),
    "pareto_front": ("model", "excite"), "one_at_a_time": ("model", "frequency"),
    "elasticities": ("model", "frequency"), "sobol": ("model", "frequency"),
    "read_road": ("path",), "classify": ("profile",), "to_statespace": ("model",),
    "explore": ("spec", "store"),
}

#: on every command that builds a model, and the output switches
EVERYWHERE = {"model", "preset", "params", "set", "json", "out", "speed_kmh"}

#: a command's options that are not keywords of its verbs, and why
CLI_ONLY = {
    "harmonic": {"cs": "c_s of the model"},
    "sweep": {"cs": "c_s of the model", "vary": "the verb's **values"},
    "sensitivity": {"method": "which verb"},
    "optimize": {
        "road_class": "the excitation", "road": "the excitation", "route": "the excitation",
        "frequency": "the excitation",
        "body_acc_peak": "Constraints", "tire_load_peak": "Constraints",
        "particles": "the swarm's settings", "iterations": "the swarm's settings",
        "weights_preset": "Table 2's weights",
        "schedule": "schedule's excitation", "schedule_speed": "schedule's speeds",
        "schedule_class": "schedule's classes", "pareto": "which verb"},
    "identify": {"no_profile": "profile=False", "propagate": "a random road after the fit",
                 "output": "the figure --propagate predicts"},
    "simulate": {"cs": "c_s of the model", "damper_table": "the model's dampers",
                 "road_file": "the excitation", "road_class": "the excitation",
                 "seed": "the ISO road's seed",
                 **{f.lower(): "Converter" for f in CONVERTER_FIELDS}},
    "bench": {"dampers": "the protocol's", "duration": "the protocol's",
              "synthetic": "a table written from the run", "noise": "--synthetic's",
              "seed": "--synthetic's"},
    "compare": {},
    "control compare": {"runs": "--json: every run",
                        **{f.lower(): "Converter" for f in CONVERTER_FIELDS}},
    "random-road": {"cs": "c_s of the model"},
    "route": {"route": "the excitation"},
    "road classify": {"file": "the excitation", "track_width": "read_road's"},
    "drive": {"road": "the excitation", "bump": "events", "damper_table": "the model's "
              "dampers", "path_v": "read_road's lateral",
              **{f.lower(): "Converter" for f in CONVERTER_FIELDS}},
    "model export": {"name": "the model", "format": "the file's"},
    "explore run": {},
}

#: a verb's keywords that no option of its command gives, and why
PYTHON_ONLY = {
    "harmonic": {"delays": "per-wheel delays, an array"},
    "sweep": {"values": "--cs, --vary"},
    "optimize": {"constraints": "its fields", "pso_settings": "--particles, --iterations",
                 "progress": "the command's own"},
    "schedule": {"variable": "--variables", "constraints": "its fields"},
    "pareto_front": {"constraints": "its fields", "progress": "the command's own"},
    "simulate": {"converter": "its options", "controller": "a Python callable",
                 "progress": "the command's own"},
    "bench": {"progress": "the command's own"},
    "control": {"converter": "its options"},
    "drive": {"converter": "its options", "controller": "a Python callable",
              "events": "--bump"},
    "identify": {"profile": "--no-profile"},
    "explore": {"progress": "the command's own", "stop_after": "tests' resuming",
                "client": "a dask client", "on_chunk": "a Python callable"},
}

#: the converter's and the constraints' options are their fields' names, lower case
FIELDS = {**{f.lower(): f for f in CONVERTER_FIELDS},
          **{f.name: f.name for f in dataclasses.fields(Constraints)}}


def _commands():
    out = {}

    def walk(name, parser):
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if subs:
            for n, p in subs[0].choices.items():
                walk(f"{name} {n}".strip(), p)
        else:
            out[name] = {a.dest: a for a in parser._actions if a.dest != "help"}

    walk("", build_parser())
    return out


CLI = _commands()


def _keywords(verb):
    return inspect.signature(getattr(regensus, verb)).parameters


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_a_verb_takes_the_model_and_the_excitation_then_options_by_name(verb):
    params = list(_keywords(verb).values())
    leading = tuple(p.name for p in params
                    if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD))
    assert leading == VERBS[verb]
    assert all(p.kind in (p.KEYWORD_ONLY, p.VAR_KEYWORD) for p in params[len(leading):])


def test_the_options_stand_in_one_order_across_the_library():
    """Two options that two verbs share stand in the same order in both: the verbs' orders
    are one order's parts (the graph of "comes before" has no cycle)."""
    after = {}
    for verb in VERBS:
        names = [p.name for p in _keywords(verb).values() if p.kind == p.KEYWORD_ONLY]
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                after.setdefault(a, {})[b] = verb
    clashes = [(a, b, after[a][b], after[b][a]) for a in after for b in after[a]
               if a in after.get(b, {})]
    assert clashes == []


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_the_python_names_are_the_command_lines(command):
    options = set(CLI[command]) - EVERYWHERE
    keywords = set()
    for verb in COMMANDS[command]:
        keywords |= set(_keywords(verb)) - {"model"}
    cli_only = options - keywords
    assert cli_only == set(CLI_ONLY[command]), "an option that no verb takes"
    python_only = {(v, k) for v in COMMANDS[command] for k in _keywords(v)
                   if k not in options and k not in VERBS[v]}
    listed = {(v, k) for v in COMMANDS[command] for k in PYTHON_ONLY.get(v, {})}
    assert python_only == listed, "a keyword that no option gives"


#: an option whose flag is not its name, and why
FLAG_IS_NOT_NAME = {("explore summarise", "out_summary"): "--out, a folder of its own files"}


@pytest.mark.parametrize("command", sorted(CLI))
def test_an_options_flag_is_its_name(command):
    """``--road-class`` is ``road_class``: the flag a user types is the keyword's name with
    dashes (``random-road --class`` had stood beside ``--road-class`` elsewhere)."""
    for dest, action in CLI[command].items():
        flags = [o for o in action.option_strings if o.startswith("--")]
        if flags and ("--" + dest.replace("_", "-")) not in flags:
            assert (command, dest) in FLAG_IS_NOT_NAME or \
                (command.replace("summarize", "summarise"), dest) in FLAG_IS_NOT_NAME, \
                (command, dest, flags)


def test_the_converters_and_constraints_options_are_their_fields():
    for command, names in CLI_ONLY.items():
        for name, why in names.items():
            if why in ("Converter", "Constraints"):
                assert name in FIELDS and name in CLI[command]
    assert {"body_acc_peak", "tire_load_peak"} <= set(CLI["optimize"])


#: options whose default differs between the verbs that share them, and why
DEFAULTS_DIFFER = {
    "amplitude": "schedule's None: Table 2's amplitude at each frequency",
    "lines": "each analysis's accuracy against its time (10000, 4000, 2000)",
    "duration": "simulate's None: the road's own length",
    "ct_at": "simulate's dominant line of the road, drive's wheel hop",
    "method": "optimize's pso or exact, pareto_front's auto, grid or nsga2",
}


def test_a_shared_options_default_is_one_unless_said():
    defaults = {}
    for verb in VERBS:
        for p in _keywords(verb).values():
            if p.kind == p.KEYWORD_ONLY:
                defaults.setdefault(p.name, set()).add(repr(p.default))
    assert {k for k, v in defaults.items() if len(v) > 1} == set(DEFAULTS_DIFFER)


def _parsed(action):
    """An option's default as the command passes it: text through the option's type."""
    v = action.default
    if isinstance(v, str) and action.type is not None:
        return action.type(v)
    return v


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_an_options_default_is_its_verbs(command):
    """Where a command writes a default beside its verb's, the two are equal (a list's text
    split at its commas), so that the command line and Python give the same run."""
    for dest, action in CLI[command].items():
        for verb in COMMANDS[command]:
            p = _keywords(verb).get(dest)
            if p is None or action.default is None or p.default is inspect.Parameter.empty:
                continue
            got, want = _parsed(action), p.default
            if isinstance(want, tuple) and isinstance(got, str):
                got = tuple(x.strip() for x in got.split(","))
            if isinstance(want, int) and isinstance(got, str):
                got = int(got)
            assert got == want, f"{command} --{dest.replace('_', '-')} against {verb}({dest}=)"


EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples"

#: an option given on the command line, and the keyword its verb receives:
#: (argv, module, verb, keyword, value)
REACHES = [
    (["sensitivity", "--method", "sobol", "--frequency", "1", "--samples", "8",
      "--conf-level", "0.9", "--num-resamples", "20"],
     "regensus.design.sensitivity", "sobol", "num_resamples", 20),
    (["sensitivity", "--method", "sobol", "--frequency", "1", "--samples", "8",
      "--conf-level", "0.9"], "regensus.design.sensitivity", "sobol", "conf_level", 0.9),
    (["sensitivity", "--method", "local", "--frequency", "1", "--step", "1e-20"],
     "regensus.design.sensitivity", "elasticities", "step", 1e-20),
    (["road", "classify", str(EXAMPLES / "synthetic_profile.csv"), "--conf-level", "0.9",
      "--spatial-band", "0.05:2", "--segment-length", "40"],
     "regensus.roads.classify", "classify", "segment_length", 40.0),
    (["simulate", "--road", "sine:2:0.01:1", "--load", "supercap:0.5,0.05,0", "--rtol",
      "1e-6"], "regensus.response.timedomain", "simulate", "rtol", 1e-6),
    (["bench", "--dampers", "400", "--duration", "0.2", "--rtol", "1e-6"],
     "regensus.response.bench", "bench", "rtol", 1e-6),
    (["control", "compare", "--speed", "20", "--laws", "skyhook", "--gains", "2", "--seeds",
      "1", "--duration", "1"], "regensus.response.control.compare", "control", "gains", 2),
    (["control", "compare", "--speed", "20", "--laws", "hybrid", "--gains", "2", "--seeds",
      "1", "--duration", "1", "--fixed", "hybrid:c_gnd=300"],
     "regensus.response.control.compare", "control", "fixed", {"hybrid": {"c_gnd": 300.0}}),
    (["optimize", "--frequency", "1", "--pareto", "--points", "51"],
     "regensus.design.pareto", "pareto_front", "points", 51),
    (["optimize", "--frequency", "1", "--pareto", "--method", "grid", "--points", "51"],
     "regensus.design.pareto", "pareto_front", "method", "grid"),
    (["optimize", "--frequency", "1", "--pareto", "--variables", "c_s,k_s", "--population",
      "8"], "regensus.design.pareto", "pareto_front", "population", 8),
    (["optimize", "--frequency", "1", "--pareto", "--variables", "c_s,k_s", "--generations",
      "3"], "regensus.design.pareto", "pareto_front", "generations", 3),
    (["optimize", "--frequency", "1", "--method", "exact", "--body-acc-peak", "0"],
     "regensus.design.optimize", "optimize", "constraints",
     Constraints(body_acc_peak=None)),
]


@pytest.mark.parametrize("argv, module, verb, keyword, value", REACHES,
                         ids=[f"{c[0][0]} {c[3]}" for c in REACHES])
def test_an_option_given_reaches_its_verb(monkeypatch, tmp_path, capsys, argv, module, verb,
                                          keyword, value):
    """The command runs to its end with the verb itself, which receives the option's value."""
    import importlib

    from regensus.cli import main

    mod = importlib.import_module(module)
    real, seen = getattr(mod, verb), {}

    def spy(*args, **kwargs):
        seen.update(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(mod, verb, spy)
    monkeypatch.chdir(tmp_path)
    assert main([*argv, "--json"]) == 0, capsys.readouterr().err
    assert seen[keyword] == value


def test_model_export_takes_the_plants_inputs(tmp_path):
    """``--inputs road+motor`` writes the plant with each motor's current as an input."""
    import numpy as np

    from regensus.cli import main

    assert main(["model", "export", "quarter", "--out", str(tmp_path / "p.npz"), "--inputs",
                 "road+motor", "--json"]) == 0
    inputs = list(np.load(tmp_path / "p.npz")["inputs"])
    assert inputs == list(regensus.to_statespace("quarter", inputs="road+motor").input_labels)
    assert len(inputs) == 2


# --- the exploration spec: a third surface of the same names ----------------------------------
#: an analysis's settings that are not keywords of its verb, and why
SPEC_ONLY = {
    "timedomain": {"supercap": "the fields of simulate's load=Supercap(...), as a table"},
    "control": {"law": "one law, whose gains may be design variables (control compares laws)"},
}
#: a spec default that differs from its verb's, and why
SPEC_DEFAULTS = {"policy": "clamp: a design space reaches past the tire law's band, and a "
                           "warning at every point would bury the run"}
#: the smallest valid [analysis] of each kind (its required settings)
SPEC_REQUIRED = {
    "harmonic": {"frequency": [1.0]}, "random_road": {"road_class": "C", "speed": 20.0},
    "timedomain": {"road": "sine:2:0.01:1"}, "bench": {"protocol": "protocol.toml"},
    "trip": {"profile": "synthetic_profile.csv", "speed": 15.0},
    "control": {"speed": 20.0},
}


def _verb_of(analysis):
    import importlib

    module, name = analysis.verb.split(":")
    return getattr(importlib.import_module(module), name)


@pytest.mark.parametrize("kind", sorted(SPEC_REQUIRED))
def test_an_explorations_settings_are_its_verbs_options_with_its_defaults(kind):
    """Each spec key is its verb's keyword (or listed with its reason), and each setting not
    given takes the verb's own default: a spec, a command and a Python call of the same study
    give the same numbers."""
    from pathlib import Path

    from regensus.design.explore.analyses import ANALYSES, check_settings
    from regensus.io.limits import check_seeds

    analysis = ANALYSES[kind]
    verb = _verb_of(analysis)
    params = inspect.signature(verb).parameters
    alone = set(analysis.keys) - set(params) - {"policy"}
    assert alone == set(SPEC_ONLY.get(kind, {})), (kind, alone)
    examples = Path(__file__).resolve().parents[1] / "examples"
    settings = check_settings(kind, dict(SPEC_REQUIRED[kind]), regensus.model("quarter"),
                              examples)
    for key in set(analysis.keys) - set(SPEC_REQUIRED[kind]) - set(SPEC_ONLY.get(kind, {})):
        default = params[key].default
        if key in SPEC_DEFAULTS or key not in settings or default in (None,
                                                                     inspect.Parameter.empty):
            continue  # a reason stated, a setting left to the verb, or none to take
        expected = check_seeds(default) if key == "seeds" else default
        assert settings[key] == expected, (kind, key, settings[key], default)
    assert settings["policy"] == "clamp"


@pytest.mark.parametrize("kind, missing", [
    ("harmonic", "frequency"), ("random_road", "speed"), ("timedomain", "road"),
    ("trip", "speed"), ("control", "speed")])
def test_an_explorations_required_setting_is_named_when_missing(kind, missing):
    """What the verb needs (the speed on a road over distance, the road, the frequencies) has
    no default in the spec either: its absence is one line naming it."""
    from pathlib import Path

    from regensus.design.explore.analyses import check_settings
    from regensus.io.errors import RegensusInputError

    given = {k: v for k, v in SPEC_REQUIRED[kind].items() if k != missing}
    with pytest.raises(RegensusInputError) as err:
        check_settings(kind, given, regensus.model("quarter"),
                       Path(__file__).resolve().parents[1] / "examples")
    assert missing in str(err.value) and "\n" not in str(err.value)
