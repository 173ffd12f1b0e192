import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus.design import pareto
from regensus.design.objective import WEIGHT_PRESETS, Constraints, Objective, check_weights
from regensus.io.errors import RegensusInputError

W1, W10 = WEIGHT_PRESETS["1hz"], WEIGHT_PRESETS["10hz"]


def test_table_2_presets():
    assert W1 == (6.3e4, 3.4e4, 0.0) and W10 == (7.8e4, 0.0, 4.8e4)
    assert check_weights("1hz") == W1
    with pytest.raises(RegensusInputError, match="unknown weight preset '5hz'"):
        check_weights("5hz")


@pytest.mark.parametrize("base_cs", [1000.0, 400.0])
def test_objective_forms_match_their_definition(paper, base_cs):
    """J from its definition, each term normalised by the base design's own (whatever its
    damper): the same closed form, so to rounding (1e-12)."""
    base = paper.replace(c_s=base_cs)
    cs = np.array([[300.0], [1000.0], [2000.0]])
    ref = regensus.harmonic(base, 1.0, amplitude=0.015)
    r = regensus.harmonic(paper.replace(c_s=cs[:, 0]), 1.0, amplitude=0.015)
    for form, e in (("ratio", (ref.eta / r.eta) ** 2),
                    ("deficit", ((1 - r.eta) / (1 - ref.eta)) ** 2)):
        J, v = Objective(base, 1.0, (2.0, 3.0, 5.0), form)(cs)
        expected = (2 * e + 3 * (r.body_acc_rms / ref.body_acc_rms) ** 2
                    + 5 * (r.tire_load_rms / ref.tire_load_rms) ** 2)
        np.testing.assert_allclose(J, expected, rtol=1e-12)
    # at the base design every normalised term is 1
    J, _ = Objective(base, 1.0, (1.0, 1.0, 1.0))(np.array([[base_cs]]))
    assert J[0] == pytest.approx(3.0, rel=1e-12)


def test_the_printed_form_rewards_a_low_efficiency(paper):
    """The literal Eq. (4.1) rewards a *low* efficiency: its optimum lowers eta."""
    printed = regensus.optimize(paper, 1.0, weights=W1, form="printed", method="exact")
    ratio = regensus.optimize(paper, 1.0, weights=W1, form="ratio", method="exact")
    assert printed.eta < ratio.eta


def test_exact_optimum_at_1hz_and_swarm_gap(paper):
    ex = regensus.optimize(paper, 1.0, weights="1hz", method="exact")
    assert ex.feasible and ex.c_s_exact == ex.c_s_opt
    # our reading gives about 390 N·s/m (the paper, 400): pinned to 0.01 N·s/m (Brent's
    # bracket is closed to 1e-10 relative)
    assert ex.c_s_opt == pytest.approx(392.1516, abs=0.01)
    # to 1e-6 relative: the objective is no lower anywhere on a fine grid near it
    obj = Objective(paper, 1.0, W1)
    xs = ex.c_s_opt * (1 + np.linspace(-1e-3, 1e-3, 2001))
    J, _ = obj(xs[:, None])
    # the exact optimum against a grid of the same objective: the grid's minimum can only be
    # larger, up to rounding of the objective, ~1e-15; 1 + 1e-12 leaves >= 1e2x
    assert ex.objective <= J.min() * (1 + 1e-12)
    assert abs(xs[np.argmin(J)] / ex.c_s_opt - 1) < 2e-6
    sw = regensus.optimize(paper, 1.0, weights=W1, method="pso", seed=3)
    assert sw.settings == {"particles": 100, "iterations": 100, "c1": 2.0, "c2": 2.0,
                           "inertia": 0.8}
    assert sw.seed == 3 and sw.evaluations == 100 * 101
    assert sw.gap < 1e-8 and sw.c_s_opt == pytest.approx(ex.c_s_opt, rel=1e-4)
    again = regensus.optimize(paper, 1.0, weights=W1, method="pso", seed=3)
    assert again.x_opt == sw.x_opt


def test_the_swarms_progress_bar_shows_on_a_terminal_and_changes_nothing(monkeypatch):
    """The swarm's progress bar is drawn on a terminal's stderr (and nowhere else), and the
    optimum and its history are those of the run without it, bit for bit."""
    import io
    import sys

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    quiet = regensus.optimize("half", 1.5, speed=20.0, particles=8, iterations=4)
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    shown = regensus.optimize("half", 1.5, speed=20.0, particles=8, iterations=4,
                              progress=True)
    assert "swarm" in terminal.getvalue() and "/4 " in terminal.getvalue()  # of 4 iterations
    assert shown.x_opt == quiet.x_opt and shown.history == quiet.history
    not_a_terminal = io.StringIO()
    monkeypatch.setattr(sys, "stderr", not_a_terminal)
    regensus.optimize("half", 1.5, speed=20.0, particles=8, iterations=4, progress=True)
    assert not_a_terminal.getvalue() == ""


def test_nsga2_progress_bar_shows_on_a_terminal_and_changes_nothing(monkeypatch):
    """NSGA-II's progress bar likewise: on a terminal's stderr, and the same front."""
    import io
    import sys

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    kwargs = dict(variables=("c_s", "k_s"), method="nsga2", population=8, generations=3)
    quiet = regensus.pareto_front("quarter", 1.0, **kwargs)
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    shown = regensus.pareto_front("quarter", 1.0, progress=True, **kwargs)
    assert "NSGA-II" in terminal.getvalue() and "/3 " in terminal.getvalue()
    np.testing.assert_array_equal(shown.x, quiet.x)


def test_exact_optimum_on_an_active_constraint(paper):
    res = regensus.optimize(paper, 1.0, weights=W1, method="exact",
                            constraints=Constraints(1.2, None))
    assert res.feasible
    # the unconstrained optimum (392) violates a 1.2 m/s² limit: the optimum sits on it
    assert res.body_acc_peak == pytest.approx(1.2, rel=1e-7)
    assert res.body_acc_peak <= 1.2


def test_infeasible_is_reported_not_hidden(paper):
    # reading 4 of docs/model.md: at 10 Hz and 15 mm no damper meets Eq. (4.2)
    res = regensus.optimize(paper, 10.0, weights=W10, method="exact", amplitude=0.015)
    assert not res.feasible and res.violation > 0
    grid = regensus.harmonic(paper.replace(c_s=np.linspace(50, 3000, 500)), 10.0,
                             amplitude=0.015)
    assert np.all(grid.tire_load_peak > 3000) and np.all(grid.body_acc_peak > 4)
    sw = regensus.optimize(paper, 10.0, weights=W10, method="pso", amplitude=0.015)
    assert not sw.feasible and not sw.to_dict()["feasible"]
    ok = regensus.optimize(paper, 10.0, weights=W10, method="exact", amplitude=0.005)
    assert ok.feasible and 50 < ok.c_s_opt < 3000


def test_normalised_forms_do_not_depend_on_amplitude(paper):
    a = regensus.optimize(paper, 1.0, weights=W1, method="exact", amplitude=0.015)
    b = regensus.optimize(paper, 1.0, weights=W1, method="exact", amplitude=0.005)
    assert a.c_s_opt == pytest.approx(b.c_s_opt, rel=1e-6)


def test_more_design_variables(paper):
    res = regensus.optimize(paper, 1.0, weights=W1, method="pso",
                            variables=("c_s", "k_s", "R_L"), efficiency="load", iterations=60)
    assert res.variables == ("c_s", "k_s", "R_L") and len(res.x_opt) == 3
    assert res.x_exact is None and res.feasible
    # the swarm's best is at least as good as the base design's
    obj = Objective(paper, 1.0, W1, variables=("c_s", "k_s", "R_L"), efficiency="load")
    J0, _ = obj(np.array([[1000.0, 16000.0, 10.16]]))
    assert res.objective <= J0[0]


def test_the_quarter_fast_path_and_the_general_objective_agree(paper):
    """The objective through the closed form and through the general solve: the same numbers
    to rounding (1e-10: both exact; the general one a pivoted 2x2 LU)."""
    x = np.linspace(50.0, 3000.0, 41)[:, None]
    for f, w in ((1.0, W1), ([8.0, 10.0, 12.0], W10)):
        a = Objective(paper, f, w, amplitude=0.005)
        b = Objective(paper, f, w, amplitude=0.005, solver="general")
        (Ja, va), (Jb, vb) = a(x), b(x)
        np.testing.assert_allclose(Jb, Ja, rtol=1e-10)
        np.testing.assert_allclose(vb, va, rtol=1e-10, atol=1e-12)


def test_schedule(paper):
    f = np.linspace(0.5, 15, 30)
    s = regensus.schedule(paper, f, weights=W1)
    assert s.x_opt.shape == (30,) and s.variable == "c_s"
    i = int(np.argmin(np.abs(f - 1.0)))
    one = regensus.optimize(paper, f[i], weights=W1, method="exact", amplitude=0.015)
    assert s.x_opt[i] == pytest.approx(one.c_s_opt, rel=1e-5)
    assert np.all(s.amplitude[f <= 7] == 0.015) and np.all(s.amplitude[f >= 8] == 0.005)


@pytest.mark.parametrize("name", ["quarter", "half"])
def test_the_design_verbs_on_an_iso_road(name):
    """An ISO road as the excitation of every design verb: the optimum's figures are the
    random-road response of the design it names (the same spectral integral: 1e-12), the
    schedule over speeds has one optimum each, the front is non-dominated."""
    m = regensus.model(name)
    lines = 1000 if name == "quarter" else 100
    res = regensus.optimize(m, "C", speed=20.0, method="exact", lines=lines)
    assert res.feasible is not None and res.frequency is None
    best = m.replace(c_s=res.x_opt[0])
    r = regensus.random_road(best, "C", speed=20.0, lines=lines)
    # the verb returns the figures of the same evaluation at its optimum: rounding of a copy
    # through one more solve, ~1e-15; 1e-12 leaves >= 1e3x
    assert res.eta == pytest.approx(float(r.eta), rel=1e-12)
    assert res.body_acc_rms == pytest.approx(float(r.body_acc_rms), rel=1e-12)
    s = regensus.schedule(m, "C", speed=[20.0, 30.0], lines=lines)
    assert res.settings["grid"] == 61  # an ISO road: each evaluation a spectral integral
    assert s.over == "speed" and s.x_opt.shape == (2,)
    assert s.x_opt[0] == pytest.approx(res.x_opt[0], rel=1e-6)
    front = regensus.pareto_front(m, "C", speed=20.0, points=21, lines=lines)
    costs = np.column_stack([-front.eta, front.body_acc_rms, front.tire_load_rms])
    assert front.eta.size >= 2 and pareto.non_dominated(costs).all()


def test_pareto_front_is_non_dominated(paper):
    front = regensus.pareto_front(paper, 10.0, points=301, amplitude=0.005)
    assert front.eta.size > 0 and front.method == "grid"
    c = np.column_stack([-front.eta, front.body_acc_rms, front.tire_load_rms])
    for i in range(len(c)):
        dominated = np.all(c <= c[i], axis=1) & np.any(c < c[i], axis=1)
        assert not dominated.any()
    nd = pareto.non_dominated(np.array([[1, 2, 3], [0, 2, 3], [2, 1, 3], [3, 3, 3.0]]))
    assert nd.tolist() == [False, True, True, False]
    multi = regensus.pareto_front(paper, 1.0, variables=("c_s", "k_s"), population=40,
                                  generations=15, seed=1)
    assert multi.method == "nsga2" and multi.x.shape[1] == 2 and multi.seed == 1
    again = regensus.pareto_front(paper, 1.0, variables=("c_s", "k_s"), population=40,
                                  generations=15, seed=1)
    np.testing.assert_array_equal(multi.x, again.x)


def test_nsga2_over_a_vehicles_parameters():
    """NSGA-II on the half car: every design of the front inside the bounds (the default
    damper bounds, 0.05-3x the base) and non-dominated."""
    half = regensus.model("half")
    f = regensus.pareto_front(half, 1.4, variables=("c_s.front", "c_s.rear"), population=30,
                              generations=15, seed=1, speed=20.0)
    assert f.eta.size >= 5 and f.variables == ("c_s.front", "c_s.rear")
    base = np.array([half.values["c_s_front"], half.values["c_s_rear"]])
    # the bounds themselves times (1 -/+ 1e-12): a clip at a bound is exact, the products round by
    # 1 eps; 1e-12 leaves >= 1e3x
    assert np.all(f.x >= 0.05 * base * (1 - 1e-12)) and np.all(f.x <= 3 * base * (1 + 1e-12))
    costs = np.column_stack([-f.eta, f.body_acc_rms, f.tire_load_rms])
    assert pareto.non_dominated(costs).all()


@pytest.mark.parametrize("w", [(0, 0, 0), (-1, 1, 1), (1, 2), (np.inf, 1, 1)])
def test_bad_weights(w):
    with pytest.raises(RegensusInputError):
        check_weights(w)


def test_load_efficiency_needs_a_load(paper):
    with pytest.raises(RegensusInputError, match="R_L = 0 Ω delivers nothing"):
        Objective(paper, 1.0, W1, efficiency="load")


@pytest.mark.parametrize("kwargs, fragment", [
    (dict(variables=("c_s_mid",)), "unknown parameter 'c_s_mid'"),
    (dict(variables=("f_min",)), "not a design variable"),
    (dict(method="exact", variables=("c_s.front", "c_s.rear")), "one design variable"),
    (dict(bounds={"c_s_front": (5.0, 1.0)}, variables=("c_s_front",)), "0 < LO < HI"),
])
def test_optimize_bad_input_on_a_vehicle(kwargs, fragment):
    with pytest.raises(RegensusInputError, match=fragment):
        regensus.optimize("half", 1.4, speed=20.0, **kwargs)


def test_cli_optimize_json(run_cli):
    status, out, err = run_cli("optimize", "--frequency", "1", "--weights-preset", "1hz", "--json")
    assert status == 0, err
    d = json.loads(out)
    for key in ("c_s_opt", "c_s_exact", "eta", "body_acc_rms", "tire_load_rms", "objective",
                "feasible", "evaluations", "method", "form", "seed"):
        assert key in d
    assert d["method"] == "pso" and d["form"] == "ratio" and d["feasible"] is True
    assert d["c_s_opt"] == pytest.approx(392.15, abs=0.05)
    status, out, _ = run_cli("optimize", "--frequency", "10", "--weights-preset", "10hz",
                             "--method", "exact", "--json")
    d = json.loads(out)
    assert status == 0 and d["feasible"] is False


def test_cli_optimize_a_vehicle(run_cli):
    status, out, err = run_cli("optimize", "--model", "half", "--frequency", "1.4", "--speed", "20",
                               "--variables", "c_s.front,c_s.rear", "--particles", "12",
                               "--iterations", "8", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["model"] == "half" and d["variables"] == ["c_s.front", "c_s.rear"]
    assert set(d["at_bound"]) == {"c_s.front", "c_s.rear"} and d["feasible"] in (True, False)
    status, out, err = run_cli("optimize", "--model", "half", "--road-class", "C", "--speed",
                               "22", "--method", "exact", "--lines", "300", "--json")
    assert status == 0, err
    d = json.loads(out)
    ref = regensus.optimize("half", "C", speed=22.0, method="exact", lines=300)
    # the CLI prints repr-exact JSON of the same computation: rounding 0 (up to 1 eps); 1e-12
    # leaves >= 1e3x
    assert d["x_opt"] == pytest.approx(ref.x_opt, rel=1e-12)


def test_cli_bounds_of_several_variables(run_cli):
    status, out, err = run_cli("optimize", "--frequency", "1", "--variables", "c_s,k_s",
                               "--bounds", "c_s=300:500", "--bounds", "k_s=15000:17000",
                               "--iterations", "30", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert d["bounds"] == {"c_s": [300.0, 500.0], "k_s": [15000.0, 17000.0]}
    assert 300 <= d["x_opt"][0] <= 500 and 15000 <= d["x_opt"][1] <= 17000


def test_cli_schedule_and_pareto(run_cli, tmp_path):
    status, out, err = run_cli("optimize", "--schedule", "0.5:15:12", "--out", tmp_path)
    assert status == 0, err
    assert (tmp_path / "schedule.png").exists()
    status, out, err = run_cli("optimize", "--frequency", "1", "--pareto", "--json")
    assert status == 0 and json.loads(out)["size"] > 10
    status, out, err = run_cli("optimize", "--model", "half", "--variables", "c_s_rear",
                               "--schedule", "1:12:4", "--speed", "20", "--json",
                               "--out", tmp_path / "s")
    assert status == 0, err
    assert json.loads(out)["variable"] == "c_s_rear"
    assert (tmp_path / "s" / "schedule.png").exists()
    status, out, err = run_cli("optimize", "--model", "half", "--frequency", "1.4", "--speed", "20",
                               "--pareto", "--variables", "c_s_front,c_s_rear", "--population",
                               "20", "--generations", "10", "--json", "--out", tmp_path / "p")
    assert status == 0, err
    d = json.loads(out)
    assert d["method"] == "nsga2" and set(d["x"]) == {"c_s_front", "c_s_rear"}
    assert (tmp_path / "p" / "pareto_front.png").is_file()


@pytest.mark.parametrize("args, fragment", [
    (["--frequency", "1", "--weights", "0,0,0"], "at least one of r1, r2, r3"),
    (["--frequency", "1", "--weights=-1,2,3"], "must be finite and >= 0"),
    (["--frequency", "1", "--weights", "1,2"], "expected r1,r2,r3 (three numbers >= 0)"),
    (["--frequency", "1", "--bounds", "3000:50"], "need 0 < LO < HI"),
    (["--frequency", "1", "--bounds", "0:50"], "need 0 < LO < HI"),
    (["--frequency", "1", "--bounds", "m_s=1:2"], "m_s"),
    (["--frequency", "1", "--variables", "c_s,k_s", "--bounds", "300:500"], "expected NAME=LO:HI"),
    (["--frequency", "1", "--variables", "c_s,R_L", "--bounds", "R_L=-1:5"], "need 0 <= LO < HI"),
    (["--frequency", "0"], "0 Hz"),
    (["--frequency", "1", "--form", "guess"],
     "--form: invalid choice: 'guess' (choose from 'ratio'"),
    (["--frequency", "1", "--method", "ga"], "--method: invalid choice: 'ga' (choose"),
    (["--frequency", "1", "--weights-preset", "5hz"], "invalid choice: '5hz' (choose from '1hz'"),
    (["--frequency", "1", "--weights-preset", "1hz", "--weights", "1,1,1"], "not allowed with"),
    (["--schedule", "0.5:15:0"], "count 0 is outside the allowed range 1.."),
    ([], "--frequency"),
    (["--frequency", "1", "--variables", ""], "an empty value after --variables"),
    (["--frequency", "1", "--variables", "c_s,c_s"], "more than once"),
    (["--model", "half", "--frequency", "1.4", "--speed", "20", "--variables", "c_s_mid"],
     "unknown parameter 'c_s_mid'"),
    (["--model", "half", "--frequency", "1.4", "--speed", "20", "--variables", "c_s_front,c_s_rear",
      "--schedule", "1:2:3"], "a schedule optimises one design variable"),
    (["--road-class", "C"], "speed"),
    # options that had been accepted where they mean nothing, and dropped
    (["--frequency", "1", "--lines", "300"], "--lines applies with an ISO road"),
    (["--road-class", "C", "--speed", "20", "--amplitude", "0.01"],
     "--amplitude applies with --frequency or --schedule"),
    (["--frequency", "1", "--points", "51"], "--points applies with --pareto"),
    (["--frequency", "1", "--population", "20"], "--population applies with --pareto"),
    (["--frequency", "1", "--pareto", "--particles", "20"], "--particles applies to the swarm"),
    (["--schedule", "1:2:3", "--iterations", "20"], "--iterations applies to the swarm"),
    (["--frequency", "1", "--pareto", "--population", "3"], "--population = 3 is outside"),
    (["--frequency", "1", "--method", "grid"], "--method grid: an optimum's method is one of"),
    (["--frequency", "1", "--pareto", "--method", "pso"], "a front's method is one of auto"),
    (["--schedule", "1:2:3", "--method", "exact"], "--method applies without a schedule"),
    (["--gd0", "2.56e-4"], "--gd0 needs the speed"),
    (["--gd0", "2.56e-4", "--road-class", "C", "--speed", "20"], "give the road, one of"),
    (["--gd0", "1000", "--speed", "20"], "--gd0 = 1000 m^3"),
    (["--gd0", "2.56e-4", "--schedule-class", "C,D", "--speed", "20"],
     "--gd0 applies without a schedule"),
])
def test_cli_optimize_bad_input(run_cli, args, fragment):
    assert_bad_input(*run_cli("optimize", *args), fragment)


def test_cli_optimize_on_a_road_by_its_level(run_cli):
    """``--gd0 G`` is the ISO road of that level: class C's G_d(n0) gives class C's optimum
    (the same spectral lines, bit for bit), as ``optimize(..., gd0=)`` does in Python."""
    by_class = json.loads(run_cli("optimize", "--road-class", "C", "--speed", "20", "--method",
                                  "exact", "--lines", "300", "--json")[1])
    by_level = json.loads(run_cli("optimize", "--gd0", "2.56e-4", "--speed", "20", "--method",
                                  "exact", "--lines", "300", "--json")[1])
    assert by_level["x_opt"] == by_class["x_opt"] and by_level["eta"] == by_class["eta"]
    assert by_level["excitation"]["gd0"] == 2.56e-4
    py = regensus.optimize("quarter", None, gd0=2.56e-4, speed=20.0, method="exact", lines=300)
    assert py.x_opt == by_level["x_opt"]


def test_cli_optimize_out_writes_the_curve(run_cli, tmp_path):
    status, out, err = run_cli("optimize", "--frequency", "1", "--weights-preset", "1hz",
                               "--method", "exact", "--out", tmp_path)
    assert status == 0, err
    saved = json.loads((tmp_path / "optimum.json").read_text())
    assert saved["c_s_opt"] == pytest.approx(392.15, abs=0.01)
    lines = (tmp_path / "design_curve.csv").read_text().splitlines()
    assert lines[0].startswith("c_s [N·s/m],eta [1],body_acc_rms [m/s^2]") and len(lines) == 401
    assert (tmp_path / "design_curve.png").stat().st_size > 10000


@pytest.mark.parametrize("excite, kw", [
    (1.0, {"points": 501}), ("C", {"speed": 20.0, "lines": 100, "points": 101}), (10.0, {})])
def test_the_pareto_figure_labels_sit_beside_the_front(excite, kw):
    """Each ``c_s = ...`` label's box holds none of the front's points (on fronts of other
    shapes: falling and rising, a knee), the layout check finds nothing, and a front with no
    feasible design (10 Hz at the default limits) says so instead of an empty panel."""
    from figure_layout import problems
    from regensus.output import plots

    front = regensus.pareto_front("quarter", excite, **kw)
    fig = plots.pareto_figure(front)
    assert problems(fig) == []
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    points = ax.transData.transform(np.column_stack([front.body_acc_rms, 100 * front.eta]))
    texts = [t for t in ax.texts if t.get_text().startswith("c_s = ")]
    for t in texts:
        box = t.get_window_extent(renderer)
        inside = ((points[:, 0] >= box.x0) & (points[:, 0] <= box.x1)
                  & (points[:, 1] >= box.y0) & (points[:, 1] <= box.y1))
        assert not inside.any(), t.get_text()
    if front.eta.size:
        assert texts
    else:
        assert any("no feasible design" in t.get_text() for t in ax.texts)
