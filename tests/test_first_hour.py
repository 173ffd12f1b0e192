"""A researcher's first hour, walked through the CLI and the API with their numbers checked:
their own full car in a file, the harvested power on a random road, the best damper for a road
(the exploration's grid store and its Ctrl-C are in test_explore.py)."""

import json

import numpy as np
import pytest

import regensus
from conftest import _in_process
from regensus.design.excitation import excitation
from regensus.design.objective import Objective

SETS = {"m_s": 1450.0, "c_s.front": 1900.0, "c_s.rear": 1700.0, "k_s.rear": 26000.0}


def test_my_own_full_car_from_a_file_is_the_car_given_by_set(tmp_path):
    path = tmp_path / "mycar.toml"
    args = [f"--set={k}={v:g}" for k, v in SETS.items()]
    status, _, err = _in_process(["model", "save", "full", path, *args])
    assert status == 0, err
    from_file = regensus.load_model(path)
    by_set = regensus.model("full", **SETS)
    assert from_file.values == by_set.values
    common = ["random-road", "--road-class", "C", "--speed-kmh", "80", "--json"]
    a = json.loads(_in_process([*common, "--params", path])[1])
    b = json.loads(_in_process([*common, "--model", "full", *args])[1])
    for key in ("p_load", "p_out", "body_acc_wk_rms", "tire_load_rms"):
        assert a[key] == b[key], key  # the same numbers from the same values: bit for bit


@pytest.mark.parametrize("name", ["quarter", "half", "full", "half_seat"])
def test_the_harvested_power_is_every_motors_load_share(name):
    """``p_load`` is in every model's random-road result and is the sum over the motors of
    their mechanical power times k_e / k_f (the electrical share) times R_L / (R_m + R_L)
    (the load's share): a few products, 1e-12 leaves >= 1e3x of their rounding."""
    m = regensus.model(name, R_L=10.0) if name == "quarter" else regensus.model(name)
    r = regensus.random_road(m, "C", speed=20.0, lines=2000)
    v = m.values
    share = 0.0
    for e in m.motors():
        k = e.keys
        share += float(r.power[e.name]) * v[k["k_e"]] / v[k["k_f"]] * v[k["R_L"]] / (
            v[k["R_m"]] + v[k["R_L"]])
    assert float(r.p_load) > 0
    assert float(r.p_load) == pytest.approx(share, rel=1e-12)
    status, out, err = _in_process(["random-road", "--model", name, "--road-class", "C", "--speed",
                                    "20", "--lines", "2000", "--json"]
                                   + (["--set", "R_L=10"] if name == "quarter" else []))
    assert status == 0, err
    assert json.loads(out)["p_load"] == pytest.approx(float(r.p_load), rel=1e-12)


def test_a_random_road_optimum_is_where_a_dense_sweep_has_its_minimum():
    """The exact optimum of one damper on a class C road against the same objective evaluated
    on 400 dampers: the optimum is within one step of the sweep's minimum, and no swept
    damper does better than it (up to the objective's rounding, 1e-12 relative)."""
    car = regensus.model("half")
    res = regensus.optimize(car, "C", speed=22.0, method="exact", lines=200)
    lo, hi = res.bounds["c_s"]
    grid = np.linspace(lo, hi, 400)
    objective = Objective(car, excitation("C", speed=22.0, lines=200))
    J, violation = objective(grid[:, None])
    ok = violation <= 0
    best = grid[ok][np.argmin(J[ok])]
    step = grid[1] - grid[0]
    assert abs(res.x_opt[0] - best) <= step
    assert res.objective <= np.min(J[ok]) * (1 + 1e-12)
