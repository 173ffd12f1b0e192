"""Bad input on the newer surfaces (road files, OpenCRG, exploration stores, events): one
regression test per class of the second hardening campaign."""

from __future__ import annotations

import signal
import warnings

import numpy as np
import pytest

from conftest import _in_process, assert_bad_input
from regensus.io.errors import RegensusInputError
from regensus.roads.crg import read_crg, write_crg
from regensus.roads.profiles import realise_profile


# --- OpenCRG files -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def crg_files(tmp_path_factory):
    """A 20 m class C road, two tracks, as a formatted (LRFI) and a binary (KRBI) file."""
    where = tmp_path_factory.mktemp("crg")
    road = realise_profile("C", length=20.0, spacing=0.1, seed=1, tracks=2)
    return {fmt: write_crg(road, where / f"ok_{fmt}.crg", fmt=fmt) for fmt in ("LRFI", "KRBI")}


def _header_and_data(path):
    raw = path.read_bytes()
    end = raw.index(b"\n", raw.index(b"\n$$$$") + 1) + 1
    return raw[:end].decode(), raw[end:]


def _replace(text, key, value):
    lines = [f"{key:<26}= {value}" if line.startswith(key) else line
             for line in text.split("\n")]
    return "\n".join(lines)


def _swap_lines(text, a, b):
    return text.replace(a, "\0").replace(b, a).replace("\0", b)


CRG_DAMAGE = {
    # name: (format, header edit, data edit, fragment of the one line)
    "trailing text": ("LRFI", None, lambda d: d + b"garbage after the data\n", "lines follow"),
    "trailing bytes": ("KRBI", None, lambda d: d + b"junk", "bytes follow"),
    "unknown format": ("LRFI", lambda h: h.replace("#:LRFI", "#:KXBI"), None, "#:KXBI"),
    "NaN lateral": ("LRFI", lambda h: _replace(h, "long_section_v_right", "nan"), None,
                    "long_section_v_right = 'nan' is not a number"),
    "swapped lateral": ("LRFI", lambda h: _replace(h, "long_section_v_left", "-3.0"), None,
                        "not to the right"),
    "huge lateral": ("LRFI", lambda h: _replace(h, "long_section_v_left", "1e300"), None,
                     "outside ±100 m"),
    "zero increment": ("LRFI", lambda h: _replace(h, "reference_line_increment", "0.0"), None,
                       "reference_line_increment = 0 m"),
    "negative increment": ("LRFI", lambda h: _replace(h, "reference_line_increment", "-0.1"),
                           None, "reference_line_increment = -0.1 m"),
    "NaN increment": ("LRFI", lambda h: _replace(h, "reference_line_increment", "nan"), None,
                      "reference_line_increment = 'nan'"),
    "tiny increment": ("LRFI", lambda h: _replace(h, "reference_line_increment", "1e-12"), None,
                       "reference_line_increment = 1e-12 m"),
    "one channel fewer": ("LRFI", lambda h: h.replace("D:long section at v = 1.25,m\n", ""),
                          None, "has 4 values"),
    "unsorted v": ("LRFI", lambda h: _swap_lines(h, "v = -0.75,m", "v = 0.75,m"), None,
                   "increasing"),
    "NaN v": ("LRFI", lambda h: h.replace("v = -0.75,m", "v = nan,m"), None, "increasing"),
    "truncated text": ("LRFI", None, lambda d: d[:len(d) // 3], "truncated"),
    "truncated binary": ("KRBI", None, lambda d: d[:len(d) // 3], "truncated"),
    "nan spelled out": ("LRFI", None,
                        lambda d: d.replace(d.split(b"\n")[50], b"       nan" * 4), "not a number"),
}


@pytest.mark.parametrize("case", list(CRG_DAMAGE))
def test_damaged_opencrg_files_are_refused_in_one_line(crg_files, tmp_path, case):
    fmt, edit_header, edit_data, fragment = CRG_DAMAGE[case]
    header, data = _header_and_data(crg_files[fmt])
    header = edit_header(header) if edit_header else header
    data = edit_data(data) if edit_data else data
    path = tmp_path / "bad.crg"
    path.write_bytes(header.encode() + data)
    with pytest.raises(RegensusInputError, match="OpenCRG file") as info:
        read_crg(path, lateral=(0.75, -0.75))
    assert fragment in str(info.value) and "\n" not in str(info.value)
    status, out, err = _in_process(["drive", "--road", path, "--speed", "15",
                                    "--out", tmp_path / "trip"])
    assert_bad_input(status, out, err, "OpenCRG file", fragment)
    assert not (tmp_path / "trip").exists()


def test_opencrg_library_messages_stay_off_the_terminal(crg_files, tmp_path, capfd):
    """A damage our checks pass and the library warns of (an end of the reference line that
    its headings do not lead to) reaches the user as our one line, never as its text."""
    header, data = _header_and_data(crg_files["LRFI"])
    path = tmp_path / "end.crg"
    path.write_bytes(_replace(header, "reference_line_end_x", "25.0").encode() + data)
    with pytest.raises(RegensusInputError, match="OpenCRG refuses it: calcRefLine") as info:
        read_crg(path)
    assert "\n" not in str(info.value)
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""


def test_a_valid_curved_opencrg_road_with_nan_borders_reads(tmp_path):
    """What the checks must not refuse: reference line channels, banking and slope, NaN at the
    borders (a road of varying width) that OpenCRG's default modifiers fill."""
    import pycrg

    rng = np.random.default_rng(0)
    z = rng.normal(0.0, 0.003, (300, 5))
    z[:, 0] = np.nan
    z[100:150, 4] = np.nan
    phi = np.linspace(0.0, 0.2, 299)
    for fmt in ("KRBI", "LDFI"):
        path = tmp_path / f"curved_{fmt}.crg"
        pycrg.write(str(path), z, 0.1, [-2.0, -1.0, 0.0, 1.0, 2.0], phi, slope=0.01,
                    banking=0.02, fmt=fmt)
        road = read_crg(path, lateral=(0.75, -0.75))
        assert road.z.shape == (300, 2) and np.all(np.isfinite(road.z))
    # without modifiers the NaN stays, and a wheel path through it is refused
    pycrg.write(str(tmp_path / "raw.crg"), z, 0.1, [-2.0, -1.0, 0.0, 1.0, 2.0], phi, mods={})
    with pytest.raises(RegensusInputError, match="no road height at u = "):
        read_crg(tmp_path / "raw.crg", lateral=(1.9,))


# --- road profiles (CSV) and speed traces ------------------------------------------------------
def _csv(path, header, rows):
    path.write_text(header + "\n" + "\n".join(",".join(map(str, r)) for r in rows) + "\n")
    return path


GOOD = [(0.05 * i, 0.003 * np.sin(0.05 * i)) for i in range(400)]
CSV_DAMAGE = {
    "infinite distance": ("distance_m,z_m", GOOD + [("inf", 0.0)],
                          "distance_m = inf is not finite"),
    "tiny spacing": ("distance_m,z_m", [(i * 1e-300, 0.001 * i) for i in range(10)],
                     "median step of distance_m = 1e-300 m"),
    "huge field": ("distance_m,z_m", GOOD + [("1" * 200_000, 0)], "not a CSV line"),
    "unread column": ("distance_m,z_m,speed", [r + (10,) for r in GOOD], "'speed' is not read"),
    "both layouts": ("distance_m,z_m,z_left_m,z_right_m", [r + r[1:] * 2 for r in GOOD],
                     "names both z_m and z_left_m"),
    "column twice": ("distance_m,z_m,z_m", [r + r[1:] for r in GOOD], "'z_m' is named twice"),
}


@pytest.mark.parametrize("case", list(CSV_DAMAGE))
def test_damaged_csv_profiles_are_refused(tmp_path, case):
    header, rows, fragment = CSV_DAMAGE[case]
    path = _csv(tmp_path / "road.csv", header, rows)
    assert_bad_input(*_in_process(["drive", "--road", path, "--speed", "10"]), fragment)


@pytest.mark.parametrize("rows, fragment", [
    ([(0, 10), (1, 10, 5), (20, 10)], "3 fields, the header has 2"),
    ([(0, 10), (1e12, 10)], "lasts 1e+12 s"),
    ([(0, 10), (1e300, 10)], "lasts 1e+300 s"),
])
def test_bad_speed_traces_are_refused(tmp_path, rows, fragment):
    road = _csv(tmp_path / "road.csv", "distance_m,z_m", GOOD)
    trace = _csv(tmp_path / "trace.csv", "time_s,speed_mps", rows)
    assert_bad_input(*_in_process(["drive", "--road", road, "--speed-trace", trace]), fragment)


@pytest.mark.parametrize("height", [lambda d: 0.0 * d, lambda d: 0.02 * d + 1.0,
                                    lambda d: 1e-9 * np.sin(7 * d)])
def test_a_road_without_roughness_has_no_class(height):
    from regensus.roads.classify import classify
    from regensus.roads.profiles import _profile

    d = np.arange(0.0, 500.0, 0.05)
    with pytest.raises(RegensusInputError, match="has no roughness"):
        classify(_profile(d, height(d), ("centre",), (0.0,), "level"))


def test_a_waviness_outside_any_road_is_said():
    """A fit over a band where the profile does not follow one ISO spectrum (a realisation
    with w = 2 whose long waves were left out, fitted over the band they would fill)."""
    from regensus.roads.classify import classify

    road = realise_profile("C", length=400.0, spacing=0.05, seed=3, n_min=0.5)
    with pytest.warns(UserWarning, match="fitted waviness w = .* is outside the range"):
        c = classify(road, spatial_band=(0.011, 2.0))
    assert not 0.5 <= c.waviness <= 4.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        classify(realise_profile("C", length=400.0, spacing=0.05, seed=3))


# --- events -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["quarter", "half"])
def test_bump_books_follow_the_shape_not_the_grid(name):
    """A 0.5 m round bump at a position off any grid, on a road of 5 cm: the trip's road input
    equals the one on a 0.5 mm grid to 2e-4 (EVENT_TOLERANCE's estimate gives 5e-5 on the
    front wheels, the measured error of the half car's rear wheels adds about as much; on
    the old L/20 grid the two differed by 0.4 % to 2 %)."""
    import regensus
    from regensus.roads.events import EVENT_TOLERANCE, Bump
    from regensus.roads.profiles import RoadProfile

    def road(h):
        d = np.arange(0.0, 30.0 + h / 2, h)
        return RoadProfile(d, np.zeros((d.size, 1)), ("centre",), (0.0,), "level")

    bump = Bump("round", 0.08, 0.5, 20.0123)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fine = regensus.drive(name, road(0.0005), speed=10.0, events=[bump])
        coarse = regensus.drive(name, road(0.05), speed=10.0, events=[bump])
    e_fine, e_coarse = fine.to_dict()["energy"]["e_in"], coarse.to_dict()["energy"]["e_in"]
    assert abs(e_coarse / e_fine - 1) < 2 * EVENT_TOLERANCE
    assert any("slope energy within" in n for n in coarse.to_dict()["notes"])


@pytest.mark.parametrize("first", ["sine:0.5:0.01:10.5", "sine:2.5:0.01:6.1"])
def test_a_segment_ending_on_its_crest_is_followed_by_a_falling_road(first):
    """Both end on a +10 mm crest (5.25 and 15.25 periods): past a crest the road falls."""
    from regensus.roads.signals import parse_road, segment_phases

    segments = parse_road(f"{first},sine:3:0.02:3")
    (_, _), (phase, jump) = segment_phases(segments)
    assert jump == 0.0
    # an arcsine and a sine of 0.5: a few roundings, ~1e-16 relative; 1e-12 leaves >= 1e3x
    assert np.cos(phase) < 0 and np.isclose(0.02 * np.sin(phase), 0.01, rtol=1e-12)


# --- exploration stores, workers and schedulers -----------------------------------------------
def _small_spec(samples=32):
    from regensus.design.explore import spec_from_dict

    return spec_from_dict({
        "model": {"name": "quarter"},
        "space": {"c_s": [200.0, 3000.0], "R_L": [0.0, 20.0]},
        "sampling": {"method": "lhs", "samples": samples, "seed": 1},
        "analysis": {"kind": "harmonic", "frequency": [1.0, 10.0]},
        "outputs": {"keep": ["eta", "p_out"]}, "run": {"chunk": 8}})


@pytest.fixture(scope="module")
def threads():
    """A cluster of one thread: the store's checks are the subject, not the processes."""
    from distributed import Client

    client = Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=":0")
    yield client
    client.close()


@pytest.fixture
def store(threads, tmp_path):
    from regensus.design.explore import explore

    path = tmp_path / "s.zarr"
    assert explore(_small_spec(), path, client=threads).computed == 4
    return path


@pytest.mark.parametrize("doc, fragment", [
    (None, "null is not a manifest"), ([], "[] is not a manifest"),
    ({"done": "all"}, "done = \"all\" is not a list"), ({"chunk": 0}, "chunk = 0 is not"),
    ({"done": [0, 9]}, "done lists chunk 9, outside 0 to 3"), ({"done": [1, 1]}, "twice"),
    ({"points": 31}, "counts 31 points, the spec 32"), ({"spec_hash": 5}, "not a hash"),
])
def test_a_damaged_manifest_is_refused(threads, store, doc, fragment):
    import json

    from regensus.design.explore import explore
    from regensus.design.explore.store import manifest_path

    good = json.loads(manifest_path(store).read_text())
    manifest_path(store).write_text(json.dumps({**good, **doc} if isinstance(doc, dict) else doc))
    with pytest.raises(RegensusInputError, match="manifest") as info:
        explore(_small_spec(), store, client=threads)
    assert fragment in str(info.value)


def test_a_store_that_lost_its_results_is_recomputed_or_refused(threads, store, tmp_path):
    import shutil

    import xarray as xr

    from regensus.design.explore import explore

    whole = xr.open_zarr(store, consolidated=False).load()
    for name in ("eta", "p_out"):  # the Zarr chunk files of chunk 2, gone
        shutil.rmtree(store / name / "c" / "2")
    with pytest.warns(UserWarning, match="1 chunk.* hold no results; they are recomputed"):
        report = explore(_small_spec(), store, client=threads)
    assert report.computed == 1 and report.skipped == 3
    again = xr.open_zarr(store, consolidated=False).load()
    np.testing.assert_array_equal(again["eta"].values, whole["eta"].values)
    shutil.rmtree(store / "eta")
    with pytest.raises(RegensusInputError, match="the array 'eta' is missing"):
        explore(_small_spec(), store, client=threads)
    (store / "zarr.json").unlink()
    with pytest.raises(RegensusInputError, match="cannot be opened as Zarr"):
        explore(_small_spec(), store, client=threads)


@pytest.mark.parametrize("options, fragment", [
    ({"workers": 10_000}, "workers = 10000 is outside the allowed range 1.."),
    ({"workers": 0}, "workers = 0"), ({"workers": 2.5}, "workers"),
    ({"scheduler": ""}, "scheduler = ''"), ({"scheduler": "bogus://x"}, "bogus://x"),
    ({"scheduler": "tcp://127.0.0.1:8786", "workers": 1}, "with a scheduler"),
])
def test_workers_and_schedulers_are_checked_before_any_cluster(tmp_path, options, fragment):
    from regensus.design.explore import explore

    with pytest.raises(RegensusInputError) as info:
        explore(_small_spec(), tmp_path / "s.zarr", **options)
    assert fragment in str(info.value)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_and_sighup_stop_a_run_like_ctrl_c(tmp_path, monkeypatch, signum):
    """The signal arrives mid-write (sent by the run itself at its second chunk, so there is
    no race): exit 128 + the signal, one line, no output and no temporary file left."""
    import os

    from regensus.cli import harmonic as cli_harmonic
    from regensus.response import harmonic as response_harmonic

    calls = []
    original = response_harmonic.harmonic

    def harmonic_then_signal(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            os.kill(os.getpid(), signum)
        return original(*args, **kwargs)

    before = signal.getsignal(signum)
    monkeypatch.setattr(cli_harmonic, "SWEEP_CHUNK", 7)
    monkeypatch.setattr(response_harmonic, "harmonic", harmonic_then_signal)
    status, out, err = _in_process(["sweep", "--frequency", "0.5:15:13", "--cs", "100,400,900",
                                    "--out", tmp_path / "g.csv"])
    assert status == 128 + signum
    assert err.strip() == f"regensus: interrupted ({signal.Signals(signum).name})"
    assert list(tmp_path.iterdir()) == []
    assert signal.getsignal(signum) == before  # main restores the handler it replaced


# --- the Python API and other commands ------------------------------------------------------------
def _api_cases():
    import regensus
    from regensus.roads.classify import class_of, spatial_psd
    from regensus.roads.events import Bump, parse_event

    road = realise_profile("C", length=60.0, spacing=0.1, seed=1)

    def fit(**options):  # a band the 60 m road resolves, unless the case gives its own
        return regensus.classify(road, **{"spatial_band": (0.05, 2.0), **options})

    return {
        "model(['half'])": (lambda: regensus.model(["half"]), "give a model's name"),
        "model(params=5)": (lambda: regensus.model("quarter", params=5), "unknown parameter"),
        "spatial_psd(spacing=0)": (lambda: spatial_psd(np.zeros(100), 0), "profile spacing = 0"),
        "classify(None)": (lambda: regensus.classify(None), "road None"),
        "classify(conf_level='x')": (lambda: fit(conf_level="x"), "conf_level"),
        "classify(conf_level=[1, 1])": (lambda: fit(conf_level=np.ones(2)), "conf_level = array"),
        "classify(conf_level=1)": (lambda: fit(conf_level=1.0), "conf_level = 1"),
        "classify(segment_length=nan)": (lambda: fit(segment_length=np.nan),
                                         "segment_length = nan"),
        "classify(segment_length='x')": (lambda: fit(segment_length="x"), "segment_length"),
        "classify(segment_length=1e308)": (lambda: fit(segment_length=1e308),
                                           "segment length 1e+308 m: between"),
        # a 1e8-value band had been written out whole in its message (500 MB of text)
        "classify(spatial_band=1e8)": (lambda: fit(spatial_band=np.ones(10**8)),
                                       "spatial_band = array([1., 1., 1."),
        "classify(track=array)": (lambda: fit(track=np.ones(3)), "one track's name"),
        "drive(q, None)": (lambda: regensus.drive("quarter", None, speed=10.0), "road None"),
        "parse_event(5)": (lambda: parse_event(5), "bump 5"),
        "Bump(height='0.08')": (lambda: Bump("round", "0.08", 0.5, 10.0), "bump height"),
        "explore(spec, 5)": (lambda: regensus.explore("examples/explore_quarter.toml", 5),
                             "store = 5"),
        "class_of(nan)": (lambda: class_of(float("nan")), "G_d(n0) = nan"),
        "input_delays(0)": (lambda: regensus.model("half").input_delays(0.0), "speed = 0"),
        "height(1e300)": (lambda: road.height(1e300), "off the profile"),
        "height(lateral=[1, 2])": (lambda: road.height(1.0, lateral=[1.0, 2.0]), "one value"),
        "harmonic(3e8 points)": (lambda: regensus.harmonic(  # 3e4 dampers x 1e4 frequencies
            regensus.preset().replace(c_s=np.full((30_000, 1), 400.0)), np.linspace(1, 10, 10_000)),
            "more than the limit"),
        "harmonic([])": (lambda: regensus.harmonic("quarter", []), "is empty"),
        "read_road(0.0)": (lambda: regensus.read_road(0.0), "give the path of a file"),
        "explore(workers=0)": (lambda: regensus.explore("examples/explore_quarter.toml",
                                                        "x.zarr", workers=0), "workers = 0"),
    }


@pytest.mark.parametrize("case", list(_api_cases()))
def test_the_api_refuses_with_one_line(case, monkeypatch):
    """The issue's examples of raw exceptions, NaN answers and silent extrapolation; the
    3e8-point harmonic request is refused before any allocation (numpy's own would be 20 GiB)."""
    from pathlib import Path

    monkeypatch.chdir(Path(__file__).resolve().parents[1])
    call, fragment = _api_cases()[case]
    with pytest.raises(RegensusInputError) as info:
        call()
    assert fragment in str(info.value) and "\n" not in str(info.value)


def test_local_elasticities_average_only_the_bands_the_frequencies_reach():
    status, out, err = _in_process(["sensitivity", "--method", "local", "--frequency", "9:11:3"])
    assert status == 0, err
    assert "nan" not in out and "mean over 8-12 Hz)" in out
