"""The design verbs over a route: its segments (ISO roads and measured profiles, each at its
speed) weighted by their durations, checked against the route verb and against each segment
on its own."""

import json

import numpy as np
import pytest

import regensus
from conftest import _in_process
from regensus.design.excitation import excitation
from regensus.design.objective import Objective
from regensus.io.errors import RegensusInputError
from regensus.response.route import RouteSegment
from regensus.roads.iso8608 import class_gd0
from regensus.roads.profiles import realise_profile, write_profile_csv

LINES = 300
DESIGNS = np.array([[300.0], [1000.0], [2500.0]])


def iso(name, cls, speed, duration, waviness=2.0):
    return RouteSegment(name, class_gd0(cls), cls, waviness, speed, duration, None)


ROUTE = [iso("town", "C", 12.0, 600.0), iso("motorway", "A", 33.0, 1800.0),
         iso("lane", "D", 15.0, 300.0, waviness=2.5)]


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_a_routes_figures_are_the_route_verbs_totals(name):
    """The objective's figures over an ISO route at three designs against ``regensus.route``
    of the same car with each damper: the same random-road numbers summed in another order
    (rounding, 1e-12; each design alone, so that both integrate on the grid refined at its own
    modes). The efficiency is the ratio of the route's energies."""
    m = regensus.model(name, R_L=10.0) if name == "quarter" else regensus.model(name)
    objective = Objective(m, excitation(ROUTE, lines=LINES))
    for c, in DESIGNS:
        metrics = {k: v[0] for k, v in objective.metrics(np.array([[c]])).items()}
        car = m.replace(**{e.keys["c"]: c for e in m.suspension_dampers()})
        r = regensus.route(car, ROUTE, lines=LINES)
        total, rows = r["total"], r["segments"]
        assert metrics["p_load"] == pytest.approx(total["mean_p_load"], rel=1e-12)
        assert metrics["body_acc_rms"] == pytest.approx(total["body_acc_rms"], rel=1e-12)
        assert metrics["tire_load_rms"] == pytest.approx(total["tire_load_rms"], rel=1e-12)
        energy = [(row["p_out"], row["p_cs"] + row["p_ct"] + row["p_out"], row["duration_s"])
                  for row in rows]
        eta = sum(p * T for p, _, T in energy) / sum(q * T for _, q, T in energy)
        assert metrics["eta"] == pytest.approx(eta, rel=1e-12)


def test_a_route_of_one_segment_is_that_road(tmp_path):
    """One ISO segment, and one measured segment, give the figures of their own excitation
    (the same numbers, weighted by one: rounding, 1e-14)."""
    m = regensus.model("full")
    alone = Objective(m, excitation("C", speed=20.0, lines=LINES)).metrics(DESIGNS)
    route = Objective(m, excitation([iso("c", "C", 20.0, 60.0)], lines=LINES)).metrics(DESIGNS)
    for key, value in alone.items():
        assert route[key] == pytest.approx(value, rel=1e-14), key
    path = write_profile_csv(realise_profile("C", 120.0, 0.05, seed=2, tracks=2),
                             tmp_path / "road.csv")
    alone = Objective(m, excitation(path, speed=15.0)).metrics(DESIGNS)
    segment = RouteSegment("measured", float("nan"), None, float("nan"), 15.0, 8.0, None,
                           str(path))
    route = Objective(m, excitation([segment])).metrics(DESIGNS)
    for key, value in alone.items():
        assert route[key] == pytest.approx(value, rel=1e-14), key


def test_the_optimum_over_a_route_file_through_the_command(tmp_path):
    """``optimize --route FILE`` gives the verb's optimum on the same file (the JSON's
    decimal rounding, 1e-12), over ISO and measured segments."""
    route = tmp_path / "route.toml"
    write_profile_csv(realise_profile("C", 100.0, 0.05, seed=4), tmp_path / "street.csv")
    route.write_text('[[segment]]\nname = "road"\nclass = "B"\nspeed_kmh = 80\n'
                     'distance_km = 2\n\n[[segment]]\nname = "street"\nprofile = "street.csv"\n'
                     'speed_kmh = 30\n', encoding="utf-8")
    status, out, err = _in_process(["optimize", "--route", route, "--method", "exact",
                                    "--lines", str(LINES), "--json"])
    assert status == 0, err
    best = json.loads(out)
    direct = regensus.optimize("quarter", str(route), method="exact", lines=LINES)
    assert best["x_opt"] == pytest.approx(direct.x_opt, rel=1e-12)
    assert [s["name"] for s in best["excitation"]["segments"]] == ["road", "street"]
    assert best["feasible"] and best["excitation"]["kind"] == "route"


@pytest.mark.parametrize("args, words", [
    (["--speed", "20"], "drop --speed"),
    (["--schedule-speed", "10,20"], "a schedule"),
    (["--road-class", "C"], "one of"),
])
def test_a_route_refused_in_one_line(tmp_path, args, words):
    route = tmp_path / "route.toml"
    route.write_text('[[segment]]\nclass = "C"\nspeed = 20\nduration_s = 60\n',
                     encoding="utf-8")
    out = tmp_path / "out"
    status, _, err = _in_process(["optimize", "--route", route, *args, "--out", out])
    assert status == 2
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_a_segment_that_sets_the_dampers_is_refused():
    """A design chooses the dampers on every segment: a segment's own ``c_s`` would overrule
    it, so it is refused by name."""
    with pytest.raises(RegensusInputError, match="'country lane' sets c_s"):
        regensus.optimize("quarter", "examples/route.toml", method="exact")


def test_a_schedule_over_a_route_is_refused_in_one_line():
    with pytest.raises(RegensusInputError, match="a route sets its own"):
        regensus.schedule("quarter", "examples/route_mixed.toml", speed=[10.0, 20.0])
