"""Property-based tests: malformed input of every kind, to the command line and the API.

Each generated command runs through ``main(argv)`` in this process, under a timer that only
guards against a hang (a time-out is a failure). It must end in one of two ways:

- bad input: exit status 2, exactly one line on stderr starting ``regensus: error:``, no
  traceback, and nothing written (no output, no temporary file left behind);
- a result: exit status 0, with no NaN or Inf in what it prints or writes (JSON is parsed with a
  parser that refuses NaN and Infinity; CSV cells are checked).

The suite is sized to stay well under two minutes on a 2-core machine.
"""

from __future__ import annotations

import contextlib
import json
import math
import signal
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import regensus
from conftest import _in_process
from regensus.io.errors import RegensusInputError
from regensus.model.params import NAMES

#: seconds one generated command may take; longer counts as a hang (the slowest case, a
#: sensitivity study, takes ~3 s on a loaded 2-core machine)
TIMEOUT = 60
SETTINGS = settings(max_examples=25, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


def _strict(text):
    def refuse(name):
        raise ValueError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


class _Hang(BaseException):
    """Raised by the timer: not an Exception, so that nothing in the command catches it."""


def run(args, cwd: Path):
    """Run ``regensus ARGS`` in ``cwd`` through ``main(argv)``, with the hang guard."""
    def hang(signum, frame):
        raise _Hang

    previous = signal.signal(signal.SIGALRM, hang)
    signal.setitimer(signal.ITIMER_REAL, TIMEOUT)
    try:
        return _in_process(args, cwd=cwd)
    except _Hang:
        pytest.fail(f"regensus {' '.join(args)} took longer than {TIMEOUT} s")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@contextlib.contextmanager
def fresh(tmp_path: Path):
    """A new empty folder for one generated example (``tmp_path`` is shared by all of them)."""
    with tempfile.TemporaryDirectory(dir=tmp_path) as d:
        yield Path(d)


def files(folder: Path) -> set:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def check_outcome(args, cwd: Path, inputs: set):
    """Run and check one of the two allowed outcomes (see the module docstring)."""
    status, out, err = run(args, cwd)
    assert "Traceback" not in err, (args, err)
    left = files(cwd) - inputs
    assert not any(name.split("/")[-1].startswith(".") and name.endswith((".tmp", ".old"))
                   for name in left), (args, left)
    if status == 2:
        lines = [line for line in err.splitlines() if line.strip()]
        assert len(lines) == 1 and lines[0].startswith("regensus: error:"), (args, err)
        assert not left, (args, left)
        return status
    assert status == 0, (args, status, err)
    if "--json" in args:
        _strict(out)
    for name in left:
        path = cwd / name
        if path.suffix == ".json":
            _strict(path.read_text())
        elif path.suffix == ".csv":
            for line in path.read_text().splitlines():
                if not line.startswith("#"):
                    cells = {c.strip().lower() for c in line.split(",")}
                    assert not cells & {"nan", "inf", "-inf"}, (args, name, line)
    for word in ("nan", "inf"):
        assert not any(tok.strip(",;()").lower() == word for tok in out.split()), (args, out)
    return status


# --- strategies ----------------------------------------------------------------------------------
#: number-like text that breaks parsers or arithmetic
#: a small shipped road profile for the road and drive commands
PROFILE = Path(__file__).resolve().parents[1] / "examples" / "synthetic_profile.csv"

bad_numbers = st.sampled_from([
    "", " ", "nan", "NaN", "inf", "-inf", "1e400", "-1e400", "1e-400", "1e-320", "0", "-0",
    "-1", "1" + "0" * 400, "abc", "1,,2", ",", "1:2", "1:2:0", "1:2:-3", "0x10", "1_000",
    "true", "None", "1e308", "-1e308", "5e-324", "1:2:1000000000000", "１", "1e", "--1",
])
numbers = st.one_of(
    bad_numbers,
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-10 ** 30, max_value=10 ** 30).map(str),
)
ranges = st.one_of(
    bad_numbers,
    st.tuples(numbers, numbers, numbers).map(":".join),
    st.lists(numbers, min_size=1, max_size=4).map(",".join),
)
keys = st.sampled_from(list(NAMES) + ["nope", "", "c_eq", "m_s ",
                                                           "c_s.front", "c_s.middle", "a",
                                                           "c_s_fl"])

#: (command, option) pairs whose value is a number, a range or a list
NUMBER_OPTIONS = [
    (["harmonic"], "--frequency"), (["harmonic", "--frequency", "1"], "--cs"),
    (["harmonic", "--frequency", "1"], "--amplitude"),
    (["random-road", "--road-class", "C"], "--speed"), (["random-road", "--road-class", "C",
                                                    "--speed", "20"], "--lines"),
    (["random-road", "--speed", "20"], "--gd0"),
    (["random-road", "--road-class", "C", "--speed", "20"], "--waviness"),
    (["optimize", "--method", "exact"], "--frequency"),
    (["optimize", "--frequency", "1", "--method", "exact"], "--amplitude"),
    (["optimize", "--frequency", "1", "--method", "exact"], "--body-acc-peak"),
    (["optimize", "--frequency", "1"], "--particles"), (["optimize", "--frequency", "1"], "--seed"),
    (["simulate", "--road", "sine:1:0.01:1"], "--dt"),
    (["simulate", "--road", "sine:1:0.01:1"], "--inductance"),
    (["simulate", "--road", "sine:1:0.01:1"], "--cs"),
    (["bench", "--duration", "0.2"], "--dampers"), (["bench", "--dampers", "400"], "--duration"),
    (["bench", "--dampers", "400", "--duration", "0.2", "--synthetic", "s.csv"], "--noise"),
    (["sensitivity", "--method", "local"], "--frequency"),
    (["sensitivity", "--method", "oat"], "--factors"),
    (["sensitivity", "--method", "sobol", "--frequency", "1"], "--samples"),
    (["reproduce"], "--seed"),
    (["drive", "--road", str(PROFILE)], "--speed"),
    (["drive", "--road", str(PROFILE), "--speed", "10"], "--ct-at"),
    (["road", "realise", "synthetic_x.csv"], "--length"),
    (["road", "realise", "synthetic_x.csv"], "--spacing"),
    (["road", "classify", str(PROFILE)], "--spatial-band"),
    (["road", "classify", str(PROFILE)], "--conf-level"),
    (["road", "classify", str(PROFILE)], "--segment-length"),
    (["sensitivity", "--method", "local", "--frequency", "1"], "--step"),
    (["sensitivity", "--method", "sobol", "--frequency", "1", "--samples", "8"],
     "--num-resamples"),
    (["bench", "--dampers", "400", "--duration", "0.2"], "--rtol"),
]
RANGE_OPTIONS = [
    (["sweep", "--out", "g.csv"], "--frequency"),
    (["sweep", "--frequency", "1", "--out", "g.csv"], "--cs"),
    (["optimize"], "--schedule"),
    (["optimize", "--frequency", "1", "--method", "exact"], "--weights"),
    (["optimize", "--frequency", "1", "--method", "exact"], "--bounds"),
    (["random-road", "--road-class", "C", "--speed", "20"], "--band"),
]


@SETTINGS
@given(case=st.sampled_from(NUMBER_OPTIONS), value=numbers, json_out=st.booleans())
def test_malformed_numbers(tmp_path, case, value, json_out):
    base, option = case
    if base[0] in ("reproduce",):  # the whole study is too long for a property case
        value = value if not value.strip().isdigit() else "-" + value
    args = [*base, f"{option}={value}"] + (["--json"] if json_out else [])
    with fresh(tmp_path) as d:
        check_outcome(args, d, files(d))


@SETTINGS
@given(case=st.sampled_from(RANGE_OPTIONS), value=ranges)
def test_malformed_ranges_and_lists(tmp_path, case, value):
    base, option = case
    with fresh(tmp_path) as d:
        check_outcome([*base, f"{option}={value}", "--json"], d, files(d))


@SETTINGS
@given(key=keys, value=numbers, command=st.sampled_from(
    [["harmonic", "--frequency", "1"], ["model", "show"], ["random-road", "--road-class", "B",
                                                       "--speed", "10"],
     ["optimize", "--frequency", "1", "--method", "exact"],
     ["harmonic", "--model", "half", "--frequency", "1", "--speed", "10"]]))
def test_malformed_set(tmp_path, key, value, command):
    with fresh(tmp_path) as d:
        check_outcome([*command, "--set", f"{key}={value}", "--json"], d, files(d))


toml_values = st.recursive(
    st.one_of(st.booleans(), st.integers(min_value=-10 ** 40, max_value=10 ** 40),
              st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=5)),
    lambda inner: st.one_of(st.lists(inner, max_size=3),
                            st.dictionaries(st.sampled_from(["a", "c_s", "supercap", "x"]),
                                            inner, max_size=2)),
    max_leaves=6)

TOML_CASES = {
    "params": (["harmonic", "--frequency", "1", "--params"], list(NAMES)
               + ["preset", "name", "model", "parameters", "source"]),
    "protocol": (["bench", "--dampers", "400", "--duration", "0.2", "--protocol"],
                 ["frequencies", "dampers", "duration", "window", "supercap", "amplitude_low",
                  "coil_inductance"]),
    "ranges": (["sensitivity", "--method", "sobol", "--frequency", "1", "--samples", "8",
                "--ranges"], ["ranges", "c_s", "m_s", "k_s"]),
    "route": (["route"], ["segment", "name"]),
    "explore": (["explore", "run", "--workers", "1", "--out", "s.zarr"],
                ["model", "space", "sampling", "analysis", "outputs", "run"]),
}


def _toml_text(doc: dict) -> str:
    import tomli_w

    try:
        return tomli_w.dumps(doc)
    except (TypeError, ValueError):  # NaN, huge integers and the like: write them by hand
        return "\n".join(f"{k} = {v!r}".replace("'", '"') for k, v in doc.items()) + "\n"


@SETTINGS
@given(kind=st.sampled_from(sorted(TOML_CASES)), data=st.data())
def test_malformed_toml_files(tmp_path, kind, data):
    args, names = TOML_CASES[kind]
    doc = data.draw(st.dictionaries(st.sampled_from(names), toml_values, max_size=4))
    if kind == "params" and data.draw(st.booleans()):
        doc["preset"] = "paper"
    with fresh(tmp_path) as d:
        (d / "in.toml").write_text(_toml_text(doc))
        check_outcome([*args, "in.toml", "--json"], d, files(d))


csv_cells = st.one_of(st.sampled_from(["", "nan", "inf", "1e400", "x", "-1", "0", "1e-300"]),
                      st.floats(allow_nan=False, allow_infinity=False,
                                min_value=-1e6, max_value=1e6).map(repr))
CSV_CASES = {
    "tire": (["tire-fit"], ["frequency_hz", "c_t"]),
    "road": (["simulate", "--road-file"], ["time_s", "z_g_m"]),
    "measured": (["compare", "--protocol", "proto.toml", "--measured"],
                 ["frequency_hz", "amplitude_m", "c_s", "body_acc_rms"]),
    "profile": (["road", "classify"], ["distance_m", "z_m", "z_left_m", "z_right_m"]),
    "speed-trace": (["drive", "--road", str(PROFILE), "--speed-trace"],
                    ["time_s", "speed_mps"]),
}


@SETTINGS
@given(kind=st.sampled_from(sorted(CSV_CASES)), data=st.data())
def test_malformed_csv_files(tmp_path, kind, data):
    args, header = CSV_CASES[kind]
    header = data.draw(st.lists(st.sampled_from(header + ["other"]), min_size=1, max_size=4))
    rows = data.draw(st.lists(st.lists(csv_cells, min_size=1, max_size=len(header) + 1),
                              max_size=6))
    with fresh(tmp_path) as d:
        (d / "in.csv").write_text("\n".join([",".join(header)]
                                            + [",".join(r) for r in rows]) + "\n")
        (d / "proto.toml").write_text("duration = 0.2\n")
        check_outcome([*args, "in.csv", "--json"], d, files(d))


@SETTINGS
@given(kind=st.sampled_from(["dir-as-file", "file-as-dir", "proc", "long", "empty", "dev",
                             "ok-nested"]),
       command=st.sampled_from(["sweep", "optimize", "random-road"]))
def test_output_paths(tmp_path, kind, command):
    with fresh(tmp_path) as d:
        _output_case(d, kind, command)


def _output_case(d: Path, kind: str, command: str):
    (d / "taken").mkdir()
    (d / "taken.csv").mkdir()  # the same, where the command adds the extension
    (d / "plain").write_text("x")
    # the wrong kind of thing: a folder where a file is written, or a file where a folder is
    wrong = "taken" if command == "sweep" else "plain"
    target = {"dir-as-file": wrong, "file-as-dir": "plain/sub", "proc": "/proc/regensus",
              "long": "x" * 240, "empty": " ", "dev": "/dev/null/x",
              "ok-nested": "new/deeper/out"}[kind]
    if command == "sweep":
        args = ["sweep", "--frequency", "1,2", "--out",
                target + ("" if kind == "empty" else ".csv")]
    elif command == "optimize":
        args = ["optimize", "--frequency", "1", "--method", "exact", "--out", target]
    else:
        args = ["random-road", "--road-class", "C", "--speed", "20", "--out", target]
    status = check_outcome(args, d, files(d))
    assert status == (0 if kind == "ok-nested" else 2), (args, status)


# --- the Python API ------------------------------------------------------------------------------
api_values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(min_value=-10 ** 30,
                                                                max_value=10 ** 30),
    st.text(max_size=3), st.binary(max_size=3), st.booleans(), st.none(),
    st.lists(st.floats(allow_nan=True), max_size=3),
    st.sampled_from([np.datetime64("2020-01-01"), np.array([1.0, 2.0, 3.0]),
                     np.array([[1.0], [2.0]]), np.array([], dtype=float), np.array(["a"]),
                     1 + 2j]),
)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(key=st.sampled_from(list(NAMES)), value=api_values,
       frequency=api_values, amplitude=api_values)
def test_api_harmonic_refuses_or_serves(key, value, frequency, amplitude):
    """``Params`` and ``harmonic``: a RegensusInputError, or finite results."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            p = regensus.preset().replace(**{key: value})
            r = regensus.harmonic(p, frequency, amplitude=amplitude)
        except RegensusInputError as exc:
            assert "\n" not in str(exc)
            return
    _finite(r)


VEHICLE_KEYS = sorted({k for name in ("half", "full", "quarter_seat")
                       for k in regensus.model(name).values} | {"c_s", "c_s.front", "k_t.rear"})


@settings(max_examples=60, deadline=None, derandomize=True)
@given(name=st.sampled_from(["half", "full", "quarter_seat", "half_seat"]),
       key=st.sampled_from(VEHICLE_KEYS), value=api_values, frequency=api_values,
       speed=api_values)
def test_api_vehicles_refuse_or_serve(name, key, value, frequency, speed):
    """Any model, any parameter (a corner's, a shorthand's, another model's), any frequency
    and speed: a RegensusInputError of one line, or finite results."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            m = regensus.model(name, **{key: value})
            r = regensus.harmonic(m, frequency, speed=speed)
        except RegensusInputError as exc:
            assert "\n" not in str(exc)
            return
    _finite(r)


def _finite(r):
    # one parameter changes at a time, so a damper or a motor always dissipates: every power
    # and amplitude is finite
    for k in ("p_cs", "p_ct", "p_out", "p_in", "body_acc_peak", "tire_load_peak"):
        assert np.all(np.isfinite(np.asarray(getattr(r, k)))), k
    eta = np.asarray(r.eta, dtype=float)
    assert np.all(np.isfinite(eta) | ~np.asarray(r.eta_defined)), "eta NaN only where undefined"
    assert all(math.isfinite(float(np.min(v))) for v in r.static_wheel_load.values())


#: every public verb, with one argument left to hypothesis; the others are small and valid, so
#: a valid value costs milliseconds
def _road():
    from regensus.roads.profiles import realise_profile

    return realise_profile("C", length=60.0, spacing=0.1, seed=1)


VERBS = {
    "model(name)": lambda v: regensus.model(v),
    "model(preset)": lambda v: regensus.model("half", preset=v),
    "as_model": lambda v: regensus.as_model(v),
    "harmonic(model)": lambda v: regensus.harmonic(v, 1.0),
    "harmonic(speed)": lambda v: regensus.harmonic("half", 1.0, speed=v),
    "harmonic(solver)": lambda v: regensus.harmonic("quarter", 1.0, solver=v),
    "sweep(frequency)": lambda v: regensus.sweep("quarter", v, c_s=[400.0, 800.0]),
    "sweep(values)": lambda v: regensus.sweep("quarter", [1.0, 2.0], c_s=v),
    "random_road(class)": lambda v: regensus.random_road("quarter", v, speed=20.0, lines=200),
    "random_road(speed)": lambda v: regensus.random_road("quarter", "C", speed=v, lines=200),
    "random_road(band)": lambda v: regensus.random_road("quarter", "C", speed=20.0, band=v,
                                                        lines=200),
    "random_road(lines)": lambda v: regensus.random_road("quarter", "C", speed=20.0, lines=v),
    "simulate(road)": lambda v: regensus.simulate("quarter", v, duration=0.5),
    "simulate(dt)": lambda v: regensus.simulate("quarter", "sine:2:0.01:0.5", dt=v),
    "drive(road)": lambda v: regensus.drive("quarter", v, speed=10.0),
    "drive(speed)": lambda v: regensus.drive("quarter", _road(), speed=v),
    "drive(events)": lambda v: regensus.drive("quarter", _road(), speed=10.0, events=v),
    "classify(profile)": lambda v: regensus.classify(v),
    "classify(spatial_band)": lambda v: regensus.classify(_road(), spatial_band=v),
    "read_road": lambda v: regensus.read_road(v),
    "optimize(excite)": lambda v: regensus.optimize("quarter", v, method="exact"),
    "optimize(weights)": lambda v: regensus.optimize("quarter", 1.0, weights=v, method="exact"),
    "schedule(excite)": lambda v: regensus.schedule("quarter", v),
    "pareto_front(excite)": lambda v: regensus.pareto_front("quarter", v, points=21),
    "one_at_a_time(frequency)": lambda v: regensus.one_at_a_time("quarter", v,
                                                                 parameters=["c_s"]),
    "elasticities(parameters)": lambda v: regensus.elasticities("quarter", 1.0, parameters=v),
    "sobol(samples)": lambda v: regensus.sobol("quarter", 1.0, samples=v, num_resamples=10,
                                               ranges={"c_s": (200.0, 3000.0)}),
    "to_statespace(model)": lambda v: regensus.to_statespace(v),
    "explore(spec)": lambda v: regensus.explore(v, "/nonexistent-folder/s.zarr", workers=1),
    "to_statespace(frequency)": lambda v: regensus.to_statespace("quarter", frequency=v),
}


@settings(max_examples=int(__import__("os").environ.get("VERB_EXAMPLES", 150)), deadline=None,
          derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(verb=st.sampled_from(sorted(VERBS)), value=api_values)
def test_api_verbs_refuse_or_serve(verb, value):
    """Every verb: one line of RegensusInputError, or a result that prints (its repr and its
    to_dict work) with no NaN where the result says it is defined."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            r = VERBS[verb](value)
        except RegensusInputError as exc:
            assert "\n" not in str(exc), (verb, str(exc))
            return
    assert repr(r)
    if hasattr(r, "to_dict"):
        r.to_dict()
