"""The design verbs on a trip: a measured profile driven along a speed trace, judged by the
trip's periodic steady state in time (regensus.response.periodic.trip_lines). Checked against
the profile at one speed (the same heights met in the same order), an explicit DFT of the road
each wheel meets, computed here from the trace, and a dense sweep of the same objective."""

import json

import numpy as np
import pytest

import regensus
from conftest import _in_process
from regensus.design.excitation import excitation
from regensus.design.objective import Objective
from regensus.io.errors import RegensusInputError
from regensus.response.periodic import periodic_figures, profile_lines, trip_lines
from regensus.roads.profiles import RoadProfile, realise_profile, write_profile_csv

DESIGNS = np.array([[600.0], [1400.0], [2500.0]])


def _trace(path, rows):
    path.write_text("time_s,speed_mps\n" + "".join(f"{t},{v}\n" for t, v in rows))
    return str(path)


@pytest.fixture(scope="module")
def road():
    """A 150 m class C road, two tracks, 5 cm spacing."""
    return realise_profile("C", length=150.0, spacing=0.05, seed=5, tracks=2)


@pytest.fixture(scope="module")
def trace():
    """Away from 4 m/s to 16 m/s in 6 s, then 16 m/s: linear between the samples."""
    return np.array([0.0, 6.0, 30.0]), np.array([4.0, 16.0, 16.0])


def test_a_trip_at_one_speed_is_the_profile_at_that_speed(road):
    """The quarter car on a trip at a constant 15 m/s meets the profile's heights at its
    samples (one sample per spacing), over the same period: every figure equals the
    profile's at 15 m/s. The heights agree to the rounding of the distance (1e-13 m), the
    series are the same FFT: 1e-10 leaves >= 1e3x of the rounding."""
    v = 15.0
    constant = (np.array([0.0, road.length / v]), np.array([v, v]))
    for solver in ("auto", "general"):
        a = Objective("quarter", excitation(road, speed=v), solver=solver).metrics(DESIGNS)
        b = Objective("quarter", excitation(road, speed_trace=constant),
                      solver=solver).metrics(DESIGNS)
        for key, value in a.items():
            assert b[key] == pytest.approx(value, rel=1e-10), (solver, key)


def test_the_rear_wheels_of_a_trip_meet_the_road_after_the_wheelbase():
    """The half car (wheelbase 2.7 m, 54 spacings) on a road flat over its first and last
    5 m: the profile's rear wheels, the front's series delayed, and the trip's, the road met
    behind the front (flat before the start), are the same circular shift of the same
    samples. Equal to the rounding of the series (1e-9 leaves >= 1e3x of it)."""
    base = realise_profile("C", length=120.0, spacing=0.05, seed=9)
    z = np.asarray(base.z, float).copy()
    x = np.asarray(base.distance)
    z[(x <= 5.0) | (x >= base.length - 5.0)] = 0.0
    flat_ends = RoadProfile(x, z, base.tracks, base.lateral, "flat ends", ())
    v = 12.0
    constant = (np.array([0.0, flat_ends.length / v]), np.array([v, v]))
    model = regensus.model("half")
    a = Objective(model, excitation(flat_ends, speed=v)).metrics(DESIGNS)
    b = Objective(model, excitation(flat_ends, speed_trace=constant)).metrics(DESIGNS)
    for key, value in a.items():
        assert b[key] == pytest.approx(value, rel=1e-9), key


def test_the_lines_are_the_series_of_the_road_each_wheel_meets(road, trace):
    """The half car's wheel roads written out here: the distance the exact integral of the
    trace (linear speed: trapezoids), the heights interpolated on each wheel's track behind
    the front, the grade through the ends taken off, and a few lines by an explicit DFT
    sum. Against trip_lines: the same numbers by other code (sums of ~6e4 terms of a 0.1 m
    road, rounding ~1e-12 m; 1e-9 m leaves 1e3x)."""
    lines = trip_lines(road, trace)
    t_s, v_s = trace
    dt = road.spacing / v_s.max()
    x_trace = np.concatenate([[0.0], np.cumsum(np.diff(t_s) * (v_s[1:] + v_s[:-1]) / 2)])
    t_end = np.interp(road.length, x_trace, t_s) if x_trace[-1] > road.length else t_s[-1]
    t = dt * np.arange(int(np.floor(t_end / dt + 1e-9)) + 1)
    x = np.interp(t, t_s, x_trace)
    assert lines.period == pytest.approx(t.size * dt, rel=1e-15)
    model = regensus.model("half")
    U = lines.inputs(model)
    behind = (0.0, model.values["a"] + model.values["b"])
    for i, b in enumerate(behind):
        u = np.interp(x - b, road.distance, road.z[:, 0])  # both wheels on the track at 0 m
        u = u - u[0] - np.arange(u.size) / (u.size - 1) * (u[-1] - u[0])
        for j in (0, lines.index.size // 2, lines.index.size - 1):
            k = lines.index[j]
            dft = 2.0 / u.size * np.sum(u * np.exp(-2j * np.pi * k * np.arange(u.size) / u.size))
            assert abs(U[j, i] - dft) < 1e-9, (i, j)
        assert lines.frequency[j] == pytest.approx(k / lines.period, rel=1e-14)
    # and the figures of a trip keep balanced books: the road's power is the dissipation
    r = periodic_figures(model.replace(c_s=900.0), lines)
    assert float(r["p_in"]) == pytest.approx(sum(float(p) for p in r["power"].values()),
                                             rel=1e-10)


def test_a_trip_optimum_is_where_a_dense_sweep_has_its_minimum(road, trace):
    """The exact optimum of the half car's dampers on the trip against the same objective on
    300 dampers: within one step of the sweep's best, and no better than it (1e-12, the
    objective's rounding). The tire limit is raised to 4.5 kN: at 3 kN no damper in the
    bounds holds the rear tires on this rough road."""
    limits = regensus.Constraints(tire_load_peak=4500.0)
    res = regensus.optimize("half", road, speed_trace=trace, method="exact",
                            constraints=limits)
    assert res.excitation["kind"] == "profile" and res.excitation["duration_s"] > 0
    lo, hi = res.bounds["c_s"]
    grid = np.linspace(lo, hi, 300)
    J, violation = Objective("half", excitation(road, speed_trace=trace),
                             constraints=limits)(grid[:, None])
    ok = violation <= 0
    assert ok.any() and res.feasible
    assert abs(res.x_opt[0] - grid[ok][np.argmin(J[ok])]) <= grid[1] - grid[0]
    assert res.objective <= np.min(J[ok]) * (1 + 1e-12)
    front = regensus.pareto_front("half", road, speed_trace=trace, constraints=limits,
                                  points=101)
    assert front.eta.size > 0


def test_optimize_on_a_trip_through_the_command(tmp_path, road, trace):
    """``optimize --road FILE --speed-trace FILE``: the verb's optimum on the same files (equal
    but for the JSON's decimal, 1e-12), and the figure written."""
    path = write_profile_csv(road, tmp_path / "road.csv")
    speeds = _trace(tmp_path / "trace.csv", zip(*trace))
    status, out, err = _in_process(["optimize", "--model", "half", "--road", path,
                                    "--speed-trace", speeds, "--method", "exact", "--json",
                                    "--out", tmp_path / "o"])
    assert status == 0, err
    best = json.loads(out)
    # the same computation on the same files: the JSON's decimal rounding only (1e-16)
    direct = regensus.optimize("half", regensus.read_road(path), method="exact",
                               speed_trace=regensus.load_speed_trace(speeds))
    assert best["x_opt"] == pytest.approx(direct.x_opt, rel=1e-12)
    assert best["excitation"]["speed_mean"] == pytest.approx(direct.excitation["speed_mean"])
    assert (tmp_path / "o" / "design_curve.png").exists()
    # the Python names take what the options take: the files' names
    by_name = regensus.optimize("half", path, method="exact", speed_trace=speeds)
    assert np.array_equal(by_name.x_opt, direct.x_opt)
    trip = regensus.drive("half", path, speed_trace=speeds)
    pair = regensus.drive("half", path, speed_trace=regensus.load_speed_trace(speeds))
    assert trip.energy == pair.energy


@pytest.mark.parametrize("args, words", [
    (["--frequency", "2"], "--speed-trace applies with --road"),
    (["--road", "ROAD", "--speed", "10"], "not both"),
    (["--road", "ROAD", "--schedule-speed", "5,10"], "not with a schedule"),
])
def test_a_trip_refused_in_one_line(tmp_path, road, args, words):
    path = write_profile_csv(road, tmp_path / "road.csv")
    speeds = _trace(tmp_path / "trace.csv", [(0, 5), (10, 5)])
    out = tmp_path / "out"
    args = [path if a == "ROAD" else a for a in args]
    status, _, err = _in_process(["optimize", *args, "--speed-trace", speeds, "--out", out])
    assert status == 2
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_the_api_refuses_a_bad_trip(road):
    with pytest.raises(RegensusInputError, match="a pair"):
        excitation(road, speed_trace=5)
    with pytest.raises(RegensusInputError, match="drives a measured profile"):
        excitation("C", speed_trace=([0, 1], [5, 5]))
    with pytest.raises(RegensusInputError, match="not both"):
        excitation(road, speed=5.0, speed_trace=([0, 1], [5, 5]))
    with pytest.raises(RegensusInputError, match="never moves"):
        excitation(road, speed_trace=([0, 1], [0, 0]))
    with pytest.raises(RegensusInputError, match="no wave of it"):
        excitation(road, speed_trace=([0, 0.05], [1, 1]))
    with pytest.raises(RegensusInputError, match="one value each"):
        Objective("half", excitation(road, speed_trace=([0, 10], [10, 10])),
                  variables=("a",)).metrics(np.array([[1.1], [1.3]]))
    assert profile_lines(road, 10.0).frequency.size > 0


@pytest.mark.parametrize("variable", ["track_front", "a"])
def test_a_wheel_position_as_a_design_variable_on_a_measured_road_is_refused(road, variable):
    """The wheels' positions on a measured road (at a speed or along a trace) are one value
    each; as design variables they had raised NumPy's shape errors from the solve."""
    for kw in ({"speed": 20.0}, {"speed_trace": ([0.0, 5.0], [10.0, 10.0])}):
        with pytest.raises(RegensusInputError, match="one value each") as info:
            regensus.optimize("full", road, variables=(variable,), method="exact", **kw)
        assert len(str(info.value).splitlines()) == 1
