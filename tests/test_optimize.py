import json

import numpy as np
import pytest

from conftest import assert_bad_input
from regensus import harmonic_response
from regensus.design import optimize as opt
from regensus.design import pareto
from regensus.design.objective import WEIGHT_PRESETS, Constraints, Objective, check_weights
from regensus.io.errors import RegensusInputError

W1, W10 = WEIGHT_PRESETS["1hz"], WEIGHT_PRESETS["10hz"]


def test_table_2_presets():
    assert W1 == (6.3e4, 3.4e4, 0.0) and W10 == (7.8e4, 0.0, 4.8e4)


def test_objective_forms_match_their_definition(paper):
    cs = np.array([[300.0], [1000.0], [2000.0]])
    ref = harmonic_response(paper.replace(c_s=1000.0), 1.0, 0.015)
    r = harmonic_response(paper.replace(c_s=cs[:, 0]), 1.0, 0.015)
    for form, e in (("ratio", (ref.eta / r.eta) ** 2),
                    ("deficit", ((1 - r.eta) / (1 - ref.eta)) ** 2)):
        J, v = Objective(paper, 1.0, (2.0, 3.0, 5.0), form)(cs)
        expected = (2 * e + 3 * (r.body_acc_rms / ref.body_acc_rms) ** 2
                    + 5 * (r.tire_load_rms / ref.tire_load_rms) ** 2)
        np.testing.assert_allclose(J, expected, rtol=1e-12)
    # at the reference damper every normalised term is 1
    J, _ = Objective(paper, 1.0, (1.0, 1.0, 1.0))(np.array([[1000.0]]))
    assert J[0] == pytest.approx(3.0, rel=1e-12)
    # the literal Eq. (4.1) rewards a *low* efficiency: its optimum lowers eta
    printed = opt.optimize(paper, 1.0, W1, "printed", "exact")
    ratio = opt.optimize(paper, 1.0, W1, "ratio", "exact")
    assert printed.eta < ratio.eta


def test_exact_optimum_at_1hz_and_swarm_gap(paper):
    ex = opt.optimize(paper, 1.0, W1, method="exact")
    assert ex.feasible and ex.c_s_exact == ex.c_s_opt
    # our reading gives about 390 N·s/m (the paper, 400): pinned to 0.01 N·s/m
    assert ex.c_s_opt == pytest.approx(392.1516, abs=0.01)
    # to 1e-6 relative: the objective is no lower anywhere on a fine grid near it
    obj = Objective(paper, 1.0, W1)
    xs = ex.c_s_opt * (1 + np.linspace(-1e-3, 1e-3, 2001))
    J, _ = obj(xs[:, None])
    assert ex.objective <= J.min() * (1 + 1e-12)
    assert abs(xs[np.argmin(J)] / ex.c_s_opt - 1) < 2e-6
    sw = opt.optimize(paper, 1.0, W1, method="pso", seed=3)
    assert sw.settings == {"particles": 100, "iterations": 100, "c1": 2.0, "c2": 2.0,
                           "inertia": 0.8}
    assert sw.seed == 3 and sw.evaluations == 100 * 101
    assert sw.gap < 1e-8 and sw.c_s_opt == pytest.approx(ex.c_s_opt, rel=1e-4)
    again = opt.optimize(paper, 1.0, W1, method="pso", seed=3)
    assert again.x_opt == sw.x_opt


def test_exact_optimum_on_an_active_constraint(paper):
    res = opt.optimize(paper, 1.0, W1, method="exact", constraints=Constraints(1.2, None))
    assert res.feasible
    # the unconstrained optimum (392) violates a 1.2 m/s² limit: the optimum sits on it
    assert res.body_acc_peak == pytest.approx(1.2, rel=1e-7)
    assert res.body_acc_peak <= 1.2


def test_infeasible_is_reported_not_hidden(paper):
    # reading 4 of docs/model.md: at 10 Hz and 15 mm no damper meets Eq. (4.2)
    res = opt.optimize(paper, 10.0, W10, method="exact", amplitude=0.015)
    assert not res.feasible and res.violation > 0
    grid = harmonic_response(paper.replace(c_s=np.linspace(50, 3000, 500)), 10.0, 0.015)
    assert np.all(grid.tire_load_peak > 3000) and np.all(grid.body_acc_peak > 4)
    sw = opt.optimize(paper, 10.0, W10, method="pso", amplitude=0.015)
    assert not sw.feasible and not sw.to_dict()["feasible"]
    ok = opt.optimize(paper, 10.0, W10, method="exact", amplitude=0.005)
    assert ok.feasible and 50 < ok.c_s_opt < 3000


def test_normalised_forms_do_not_depend_on_amplitude(paper):
    a = opt.optimize(paper, 1.0, W1, method="exact", amplitude=0.015)
    b = opt.optimize(paper, 1.0, W1, method="exact", amplitude=0.005)
    assert a.c_s_opt == pytest.approx(b.c_s_opt, rel=1e-6)


def test_more_design_variables(paper):
    res = opt.optimize(paper, 1.0, W1, method="pso", variables=("c_s", "k_s", "R_L"),
                       efficiency="load", iterations=60)
    assert res.variables == ("c_s", "k_s", "R_L") and len(res.x_opt) == 3
    assert res.x_exact is None and res.feasible
    # the swarm's best is at least as good as the base design
    obj = Objective(paper, 1.0, W1, variables=("c_s", "k_s", "R_L"), efficiency="load")
    J0, _ = obj(np.array([[1000.0, 16000.0, 10.16]]))
    assert res.objective <= J0[0]
    with pytest.raises(RegensusInputError, match="both set the motor damping"):
        Objective(paper, 1.0, W1, variables=("R_L", "c_eq"))


def test_schedule(paper):
    f = np.linspace(0.5, 15, 30)
    s = opt.damping_schedule(paper, f, W1)
    assert s.c_s_opt.shape == (30,)
    i = int(np.argmin(np.abs(f - 1.0)))
    one = opt.optimize(paper, f[i], W1, method="exact", amplitude=0.015)
    assert s.c_s_opt[i] == pytest.approx(one.c_s_opt, rel=1e-5)
    assert np.all(s.amplitude[f <= 7] == 0.015) and np.all(s.amplitude[f >= 8] == 0.005)


def test_pareto_front_is_non_dominated(paper):
    front = pareto.pareto_front_1d(paper, 10.0, points=301, amplitude=0.005)
    assert front.eta.size > 0
    c = np.column_stack([-front.eta, front.body_acc_rms, front.tire_load_rms])
    for i in range(len(c)):
        dominated = np.all(c <= c[i], axis=1) & np.any(c < c[i], axis=1)
        assert not dominated.any()
    nd = pareto.non_dominated(np.array([[1, 2, 3], [0, 2, 3], [2, 1, 3], [3, 3, 3.0]]))
    assert nd.tolist() == [False, True, True, False]
    multi = pareto.pareto_front_nsga2(paper, 1.0, ("c_s", "k_s"), population=40,
                                      generations=15, seed=1)
    assert multi.x.shape[1] == 2 and multi.seed == 1
    again = pareto.pareto_front_nsga2(paper, 1.0, ("c_s", "k_s"), population=40,
                                      generations=15, seed=1)
    np.testing.assert_array_equal(multi.x, again.x)


@pytest.mark.parametrize("w", [(0, 0, 0), (-1, 1, 1), (1, 2), (np.inf, 1, 1)])
def test_bad_weights(w):
    with pytest.raises(RegensusInputError):
        check_weights(w)


def test_cli_optimize_json(run_cli):
    status, out, err = run_cli("optimize", "--freq", "1", "--preset", "1hz", "--json")
    assert status == 0, err
    d = json.loads(out)
    for key in ("c_s_opt", "c_s_exact", "eta", "body_acc_rms", "tire_load_rms", "objective",
                "feasible", "evaluations", "method", "form", "seed"):
        assert key in d
    assert d["method"] == "pso" and d["form"] == "ratio" and d["feasible"] is True
    assert d["c_s_opt"] == pytest.approx(392.15, abs=0.05)
    status, out, _ = run_cli("optimize", "--freq", "10", "--method", "exact", "--json")
    d = json.loads(out)
    assert status == 0 and d["feasible"] is False


def test_cli_bounds_of_several_variables(run_cli):
    status, out, err = run_cli("optimize", "--freq", "1", "--vars", "c_s,k_s",
                               "--bounds", "300:500", "--bounds", "k_s=15000:17000",
                               "--iterations", "30", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["bounds"] == {"c_s": [300.0, 500.0], "k_s": [15000.0, 17000.0]}
    assert 300 <= d["x_opt"][0] <= 500 and 15000 <= d["x_opt"][1] <= 17000


def test_cli_schedule_and_pareto(run_cli, tmp_path):
    status, out, err = run_cli("optimize", "--schedule", "0.5:15:12", "--out", tmp_path)
    assert status == 0, err
    assert (tmp_path / "damping_schedule.png").exists()
    status, out, err = run_cli("optimize", "--freq", "1", "--pareto", "--json")
    assert status == 0 and json.loads(out)["size"] > 10


@pytest.mark.parametrize("args, fragment", [
    (["--freq", "1", "--weights", "0,0,0"], "at least one of r1, r2, r3"),
    (["--freq", "1", "--weights=-1,2,3"], "must be finite and >= 0"),
    (["--freq", "1", "--weights", "1,2"], "expected three numbers"),
    (["--freq", "1", "--bounds", "3000:50"], "need 0 < LO < HI"),
    (["--freq", "1", "--bounds", "0:50"], "need 0 < LO < HI"),
    (["--freq", "1", "--bounds", "m_s=1:2"], "unknown design variable 'm_s'"),
    (["--freq", "1", "--vars", "c_s,R_L", "--bounds", "R_L=-1:5"], "need 0 <= LO < HI"),
    (["--freq", "0"], "0 Hz"),
    (["--freq", "1", "--form", "guess"], "argument --form: invalid choice: 'guess'"),
    (["--freq", "1", "--method", "ga"], "argument --method: invalid choice: 'ga'"),
    (["--freq", "1", "--preset", "5hz"], "unknown weight preset"),
    (["--schedule", "0.5:15:0"], "count 0 is outside the allowed range 1.."),
    ([], "needs --freq"),
    (["--freq", "1", "--vars", ""], "no design variable given"),
    (["--freq", "1", "--vars", "c_s,c_s"], "more than once"),
])
def test_cli_optimize_bad_input(run_cli, args, fragment):
    assert_bad_input(*run_cli("optimize", *args), fragment)


def test_cli_optimize_out_writes_the_curve(run_cli, tmp_path):
    status, out, err = run_cli("optimize", "--freq", "1", "--method", "exact", "--out", tmp_path)
    assert status == 0, err
    saved = json.loads((tmp_path / "optimum.json").read_text())
    assert saved["c_s_opt"] == pytest.approx(392.15, abs=0.01)
    lines = (tmp_path / "damper_curve.csv").read_text().splitlines()
    assert lines[0] == "c_s [N·s/m],eta [1],body_acc_rms [m/s^2]" and len(lines) == 601
    assert (tmp_path / "damper_curve.png").stat().st_size > 10000


def test_load_efficiency_needs_a_load(paper):
    with pytest.raises(RegensusInputError, match="R_L = 0 Ω delivers nothing"):
        Objective(paper, 1.0, W1, efficiency="load")
