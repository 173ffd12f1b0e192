"""Bad input through the Python API, one regression test per class that tools/campaign_api.py
found: each is refused with RegensusInputError in one line, before any large copy."""

import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import regensus
from regensus.io.errors import RegensusInputError

EX = Path(__file__).resolve().parents[1] / "examples"
ROAD = str(EX / "synthetic_profile.csv")
#: a 1e8-point view: 800 MB if anything copies it
HUGE = np.broadcast_to(1.0, (10 ** 8,))


def refused(call, match=None):
    with pytest.raises(RegensusInputError, match=match) as info:
        call()
    assert len(str(info.value).strip().splitlines()) == 1, str(info.value)
    return str(info.value)


@pytest.mark.parametrize("verb, args, key", [
    ("optimize", ("quarter", 1.0), "method"),
    ("optimize", ("quarter", 1.0), "form"),
    ("optimize", ("quarter", 1.0), "efficiency"),
    ("pareto_front", ("quarter", 1.0), "method"),
    ("schedule", ("quarter", [1.0, 2.0]), "form"),
    ("simulate", ("quarter", "sine:2:0.01:1"), "ct_at"),
    ("simulate", ("quarter", "sine:2:0.01:1"), "tire_contact"),
    ("drive", ("quarter", ROAD), "ct_at"),
    ("drive", ("quarter", ROAD), "tire_contact"),
    ("random_road", ("half", "C"), "coherence"),
    ("to_statespace", ("half",), "inputs"),
])
@pytest.mark.parametrize("bad", [np.array([]), np.ones((2, 2, 2))])
def test_a_choice_given_an_array_is_refused(verb, args, key, bad):
    """A choice (a method, a form, a rule) given an array had raised numpy's 'truth value of
    an array is ambiguous'."""
    kw = {"speed": 15.0} if verb == "drive" else {}
    refused(lambda: getattr(regensus, verb)(*args, **kw, **{key: bad}))


def test_unknown_names_an_array_on_one_line():
    text = refused(lambda: regensus.model("half", preset=np.ones((2, 2, 2))))
    assert "\n" not in text


@pytest.mark.parametrize("trace", [5.0, "abc", [], [np.nan], {"x": 1}, HUGE])
def test_a_speed_trace_that_is_not_a_pair_is_refused(trace):
    refused(lambda: regensus.drive("quarter", ROAD, speed_trace=trace), "speed trace")
    refused(lambda: regensus.optimize("quarter", ROAD, speed_trace=trace, method="exact"),
            "speed trace")


def test_a_speed_trace_of_1e8_samples_is_refused_before_it_is_copied():
    refused(lambda: regensus.drive("quarter", ROAD, speed_trace=5.0))  # the imports, first
    tracemalloc.start()
    try:
        refused(lambda: regensus.drive("quarter", ROAD, speed_trace=(HUGE, HUGE)), "limit")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 100e6  # the trace is 800 MB: nothing of its size was allocated


@pytest.mark.parametrize("variables", [None, 1.5, [np.nan], np.ones((2, 2)), object()])
def test_design_variables_that_are_not_names_are_refused(variables):
    refused(lambda: regensus.optimize("quarter", 1.0, variables=variables), "design variables")
    refused(lambda: regensus.pareto_front("quarter", 1.0, variables=variables),
            "design variables")
    refused(lambda: regensus.schedule("quarter", [1.0, 2.0], variable=variables), "variable")


def test_one_design_variable_may_be_a_name():
    a = regensus.optimize("quarter", 1.0, variables="c_s", method="exact")
    b = regensus.optimize("quarter", 1.0, variables=("c_s",), method="exact")
    assert a.x_opt == b.x_opt


@pytest.mark.parametrize("key, bad", [
    ("conf_level", ""), ("conf_level", 1.5), ("num_resamples", ""), ("num_resamples", 0.5),
    ("band_average", np.nan), ("band_average", [np.nan]), ("outputs", 1 + 1j),
    ("outputs", [3]),
])
def test_sobol_options_are_checked(key, bad):
    refused(lambda: regensus.sobol("quarter", [1.0, 2.0], samples=32, **{key: bad}))


@pytest.mark.parametrize("kw", [{"values": "C"}, {"values": 1.0}, {"values": {"c_s": "x"}},
                                {"factors": ""}, {"factors": HUGE}])
def test_oat_levels_are_checked(kw):
    refused(lambda: regensus.one_at_a_time("quarter", [1.0, 2.0], **kw))


@pytest.mark.parametrize("kw", [{"amplitude": None}, {"amplitude": "abc"}, {"amplitude": 0},
                                {"amplitude": np.nan}, {"amplitude": -0.0},
                                {"amplitude": np.ones(3)}, {"step": "abc"},
                                {"step": np.ones(3)}, {"step": 1 + 1j}])
def test_elasticity_options_are_checked(kw):
    """A zero or NaN amplitude had given NaN elasticities, a text or an array a raw error."""
    refused(lambda: regensus.elasticities("quarter", [1.0, 2.0], **kw))


@pytest.mark.parametrize("kw", [{"inductance": []}, {"inductance": np.ones(3)},
                                {"speed": np.nan}, {"speed": np.inf}, {"speed": [np.nan]}])
def test_simulate_options_are_checked(kw):
    """A NaN speed had been recorded as the run's speed (NaN in to_dict)."""
    refused(lambda: regensus.simulate("quarter", "sine:2:0.01:1", **kw))


@pytest.mark.parametrize("kw", [{"waviness": np.ones(3)}, {"coherence": np.ones(3)},
                                {"gd0": HUGE}, {"speed": HUGE}])
def test_random_road_options_are_checked(kw):
    refused(lambda: regensus.random_road("half", "C", **{"speed": 20.0, "lines": 100, **kw}))


@pytest.mark.parametrize("speed", [np.ones(3), np.ones((2, 2, 2))])
def test_a_design_speed_is_one_value(speed):
    refused(lambda: regensus.optimize("half", 1.0, speed=speed))
    refused(lambda: regensus.pareto_front("half", 1.0, speed=speed))


@pytest.mark.slow
def test_the_api_campaign_finds_nothing_on_its_fast_verbs(tmp_path, monkeypatch, capsys):
    """tools/campaign_api.py itself, on three fast verbs and the rig's and the control laws'
    four: every case refused in one line or accepted (and it writes its report where it was
    started)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
    try:
        import campaign_api
    finally:
        sys.path.pop(0)
    monkeypatch.chdir(tmp_path)
    assert campaign_api.main(["model", "tire_damping", "harmonic", "bench", "compare",
                              "control", "identify"]) == 0
    out = capsys.readouterr().out
    assert "raw" not in out and "nan " not in out and "hang" not in out, out
    assert (tmp_path / "campaign_api.json").exists()


def test_weights_of_1e8_values_are_refused_at_once():
    """A 1e8-value weights array had been read value by value (over 30 s)."""
    refused(lambda: regensus.optimize("quarter", 1.0, weights=HUGE), "three numbers")
    refused(lambda: regensus.optimize("quarter", 1.0, weights=np.array(5.0)), "three numbers")


@pytest.mark.parametrize("verb, args, kw", [
    ("simulate", ("quarter", "sine:2:0.01:1"), {"control_rate": "abc"}),
    ("simulate", ("quarter", "sine:2:0.01:1"), {"unstable": 0}),
    ("simulate", ("quarter", "sine:2:0.01:1"), {"rtol": -1}),
    ("simulate", ("quarter", "sine:2:0.01:1"), {"duration": "abc"}),
    ("simulate", ("quarter", "sine:2:0.01:1"), {"converter": "abc"}),
    ("drive", ("quarter", ROAD), {"speed": 15.0, "control_rate": 0}),
    ("optimize", ("quarter", 1.0), {"lines": "abc"}),
    ("optimize", ("quarter", 1.0), {"gd0": 1e-6}),
    ("optimize", ("quarter", "C"), {"speed": 20.0, "amplitude": "abc"}),
    ("optimize", ("quarter", 1.0), {"method": "exact", "seed": "abc"}),
    ("pareto_front", ("quarter", 1.0), {"population": "abc"}),
    ("pareto_front", ("quarter", 1.0), {"generations": 0}),
    ("schedule", ("quarter", [1.0, 2.0]), {"lines": "abc"}),
    ("schedule", ("quarter", [1.0, 2.0]), {"speed": HUGE}),
    ("elasticities", ("quarter", [1.0, 2.0]), {"speed": "abc"}),
])
def test_an_option_the_run_does_not_read_is_still_checked(verb, args, kw):
    """An option that the run did not read (a control rate without control, the lines of a
    harmonic road, NSGA-II's settings on a grid front) had been accepted whatever it was."""
    refused(lambda: getattr(regensus, verb)(*args, **kw))


@pytest.mark.parametrize("kw", [{"track_width": "abc"}, {"track_width": -1.0},
                                {"track_width": HUGE}, {"lateral": [0.5, -0.5]}])
def test_read_road_checks_its_options_on_a_csv(kw):
    """On a one-track CSV the options had not been read, so anything passed."""
    refused(lambda: regensus.read_road(ROAD, **kw))


FAST = regensus.Protocol(frequencies=(2.0,), dampers=(300.0,), duration=0.5)
MEASURED = str(EX / "synthetic_bench_measurements.csv")
RIG = str(EX / "synthetic_identification.csv")


@pytest.mark.parametrize("call, words", [
    # raw TypeErrors, NaN answers and hangs that the campaign found on these four verbs
    (lambda: regensus.bench("quarter", FAST, rtol=0.0), "rtol = 0 is outside"),
    # an ISO road is a spectrum over distance: no speed, no road in time (as the command says)
    (lambda: regensus.random_road("quarter", "C"), "random_road needs the speed"),
    (lambda: regensus.control("quarter", "C"), "control needs the speed"),
    # a ragged list of seeds had raised numpy's ValueError (inhomogeneous shape)
    (lambda: regensus.control("quarter", "C", speed=20.0, seeds=[[1, 2], [3]]),
     "must be a whole number"),
    # the road helpers below the verbs assume no speed either (they had assumed 20 m/s)
    (lambda: __import__("regensus.roads.iso8608", fromlist=["realise"]).realise("C"),
     "realise needs the speed"),
    (lambda: __import__("regensus.response.control.spectral", fromlist=["x"]
                        ).closed_loop_spectral("quarter", "C"), "closed_loop_spectral needs"),
    (lambda: __import__("regensus.roads.iso8608", fromlist=["realise"]).realise(
        "C", speed=[10.0, 20.0]), "one value"),
    # a swarm of 1e8 evaluations per frequency ran for hours; the verb counts it first
    (lambda: regensus.optimize("full", 1.0, speed=20.0, particles=10_000, iterations=10_000),
     "model evaluations (particles x iterations x frequencies)"),
    (lambda: regensus.bench("quarter", FAST, rtol="abc"), "rtol = 'abc'"),
    (lambda: regensus.bench("quarter", FAST, rtol=np.ones(3)), "rtol = array"),
    (lambda: regensus.bench("quarter", FAST, speed=np.nan), "speed = nan m/s"),
    (lambda: regensus.bench("quarter", FAST, speed="C"), "speed = 'C'"),
    (lambda: regensus.compare("quarter", None, protocol=FAST), "measured = None: a measured"),
    (lambda: regensus.compare("quarter", MEASURED, protocol=FAST, speed=np.inf), "speed = inf"),
    (lambda: regensus.compare("quarter", MEASURED, protocol=7), "protocol = 7"),
    (lambda: regensus.control("quarter", "C", speed=20.0, laws=None), "laws = None: names"),
    (lambda: regensus.control("quarter", "C", speed=20.0, laws=np.ones(2)), "laws = array"),
    (lambda: regensus.control("quarter", "C", speed=20.0, gains=np.nan),
     "gains = nan must be a whole number; or law -> values"),
    (lambda: regensus.control("quarter", "C", speed=20.0, fixed=np.ones(2)), "fixed = array"),
    (lambda: regensus.control("quarter", "C", speed=20.0, seeds=HUGE),
     "the number of seeds = 100000000"),
    (lambda: regensus.control("quarter", "C", speed=np.ones(3)), "speed = array"),
    (lambda: regensus.control("quarter", "C", speed=20.0, gains=True), "gains = True"),
    # --unstable had been taken by the command and dropped: the verb had no such option
    (lambda: regensus.control("quarter", "C", speed=20.0, unstable="maybe"),
     "unknown unstable 'maybe'"),
    (lambda: regensus.identify("quarter", 5), "measured = 5: a rig table"),
    (lambda: regensus.identify("quarter", RIG, fit=None), "fit = None: names"),
    (lambda: regensus.identify("quarter", RIG, fix="abc"), "fix = 'abc': a dict"),
    (lambda: regensus.identify("quarter", RIG, profile=np.ones(2)), "profile = array"),
    (lambda: regensus.identify("quarter", RIG, fit="k_e", starts=True), "starts = True"),
])
def test_the_rig_and_control_verbs_check_their_options(call, words):
    refused(call, match=words.replace("(", r"\(").replace(")", r"\)"))


def test_one_seed_of_a_control_comparison_has_no_standard_error():
    """With one road realisation the standard error over the seeds is undefined: None in the
    dict (as in the JSON), never NaN."""
    import json

    cmp = regensus.control("quarter", "C", speed=20.0, laws="skyhook", gains=2, seeds=1,
                           duration=2.0)
    d = cmp.to_dict()
    json.dumps(d, allow_nan=False)
    assert all(p["body_acc_rms_stderr"] is None for p in d["points"])


@pytest.mark.parametrize("make, words", [
    # the objects the verbs take, given what the campaign gives the verbs: each had raised a
    # raw TypeError or ValueError, or (a protocol's supercap) failed only when printed
    (lambda bad: regensus.Protocol(window=bad), "protocol window"),
    (lambda bad: regensus.Protocol(duration=bad), "protocol duration"),
    (lambda bad: regensus.Protocol(low_amplitude_up_to=bad), "protocol low_amplitude_up_to"),
    (lambda bad: regensus.Protocol(supercap=bad), "protocol supercap"),
    (lambda bad: regensus.Converter(mode=bad), "converter mode"),
    (lambda bad: regensus.Constraints(body_acc_peak=bad), "constraint body_acc_peak"),
])
@pytest.mark.parametrize("bad", ["abc", np.ones((2, 2, 2)), [np.nan], HUGE])
def test_the_options_objects_check_their_fields(make, words, bad):
    refused(lambda: make(bad), words)


@pytest.mark.parametrize("lateral", [np.ones((2, 2, 2)), HUGE])
def test_wheel_paths_are_counted_before_they_are_read(lateral):
    """``read_road(crg, lateral=...)`` given a 3-D array had raised a TypeError, and 1e8
    values were copied (800 MB) before they were checked."""
    crg = str(EX / "synthetic_class_c.crg")
    tracemalloc.start()
    try:
        refused(lambda: regensus.read_road(crg, lateral=lateral), "wheel path v = array")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 100e6


def test_a_message_quotes_a_long_value_by_its_head():
    """A value of millions of items is quoted by its head, and no message passes
    ``MAX_MESSAGE`` characters: the line keeps what is allowed at its end."""
    from regensus.io.errors import MAX_MESSAGE

    with pytest.raises(regensus.RegensusInputError) as err:
        regensus.control("quarter", "C", speed=20.0, gains=[1] * 1_000_000)
    assert len(str(err.value)) < 200 and str(err.value).startswith("gains = [1, 1, 1")
    long = regensus.RegensusInputError("x" * 10 * MAX_MESSAGE + " allowed: 1..3")
    assert len(str(long)) <= MAX_MESSAGE and str(long).endswith("allowed: 1..3")
