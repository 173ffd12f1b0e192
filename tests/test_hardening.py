"""One regression test per class of the outside review (hardening issue), A1 to E20."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import regensus
from conftest import _in_process, assert_bad_input
from regensus.cli import main
from regensus.io import limits
from regensus.io.errors import RegensusInputError


def strict_json(text):
    def refuse(name):
        raise ValueError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


# --- A. the whole request is validated and bounded before any work -----------------------------
@pytest.mark.parametrize("args, fragment", [
    (["sweep", "--frequency", "0.5:15:1000000000000", "--out", "a.csv"], "count 1000000000000"),
    (["sweep", "--frequency", "0.5:15:10000", "--cs", "1:2:10000", "--out", "a.csv"],
     "GB of CSV"),
    (["optimize", "--schedule", "0.5:15:1000000"], "count 1000000"),
    (["simulate", "--road", "sine:1:0.015:1e9"], "duration = 1e+09 s"),
    (["simulate", "--road", "sine:1:0.015:4000", "--dt", "1e-4"], "time samples"),
    (["optimize", "--frequency", "1", "--particles", "10000", "--iterations", "10000"],
     "model evaluations"),
    (["random-road", "--road-class", "C", "--speed", "20", "--lines", "100000000"], "--lines"),
    (["sensitivity", "--method", "sobol", "--samples", "1048576", "--frequency", "0.5:15:1000"],
     "model evaluations"),
])
def test_a1_work_budget_checked_before_work(tmp_path, args, fragment):
    status, out, err = _run(args, tmp_path)
    assert_bad_input(status, out, err, fragment)
    assert list(tmp_path.iterdir()) == []


def test_a1_sweep_streams_in_chunks(tmp_path, monkeypatch, capsys):
    from regensus.cli import harmonic as cli_harmonic

    monkeypatch.setattr(cli_harmonic, "SWEEP_CHUNK", 7)  # many chunks for a small grid
    out = tmp_path / "g.csv"
    assert main(["sweep", "--frequency", "0.5:15:13", "--cs", "100,400,900",
                 "--out", str(out)]) == 0
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    assert len(rows) == 39

    def column(name):
        return np.array([float(r[header.index(name)]) for r in rows])

    f, cs, eta = column("frequency [Hz]"), column("c_s [N·s/m]"), column("eta [1]")
    ref = regensus.harmonic(regensus.preset().replace(c_s=cs), f)
    np.testing.assert_array_equal(eta, ref.eta)


@pytest.mark.parametrize("args", [["--set", "m_s=1e-3"], ["--set", "m_t=1e-3"],
                                  ["--dampers", "400", "--duration=1000"]])
def test_a2_long_or_stiff_integration_refused_not_hung(tmp_path, args):
    """A stiff parameter set, or a duration of many minutes of work (1000 s of bench, a valid
    number that the property suite found hanging), is refused before the integration."""
    status, out, err = _run(["bench", *args, "--duration", "10"] if "--duration=1000" not in
                            args else ["bench", *args], tmp_path)
    assert_bad_input(status, out, err, "integration steps", "stiff")


def test_a2_estimate_matches_a_stiff_run(paper):
    from regensus.model.loaded import loaded_mechanics
    from regensus.response.harvester import Supercap, bridge_steps

    q = regensus.as_model(paper.replace(alpha=3e5))  # c_t ~ 6e5 N·s/m at 0.5 Hz: a fast mode
    cap = Supercap()
    est = bridge_steps(loaded_mechanics(q, frequency=0.5), cap, 0.5, 0.25 / 0.5, frequency=0.5)
    run = regensus.simulate(q, "sine:0.5:0.01:0.5", load=cap)
    steps = run.solver["nfev"] / 6  # RK45: six evaluations a step
    assert 0.5 * steps < est < 2 * steps


@pytest.mark.parametrize("args, fragment", [
    (["optimize", "--frequency", "1", "--pareto", "--form", "bogus"], "--form"),
    (["optimize", "--frequency", "1", "--method", "bogus"], "--method"),
    (["optimize", "--frequency", "1", "--particles", "0"], "--particles = 0"),
    (["optimize", "--frequency", "1", "--weights", ""], "--weights"),
    (["harmonic", "--frequency", "1", "--params", ""], "an empty value after --params"),
    (["bench", "--dampers", ""], "an empty value after --dampers"),
    # an empty value is refused wherever it is, not taken as the option left out
    (["random-road", "--road-class", "C", "--speed", "20", "--band", ""], "after --band"),
    (["optimize", "--frequency", "1", "--schedule="], "an empty value in '--schedule='"),
    (["explore", "summarise", "s.zarr", "--pareto", " "], "an empty value after --pareto"),
    # an option where it means nothing is refused, not ignored
    (["sensitivity", "--method", "local", "--frequency", "1", "--outputs", "eta"],
     "--outputs applies to --method sobol"),
    (["sensitivity", "--method", "local", "--frequency", "1", "--seed", "3"],
     "--seed applies to --method sobol"),
    (["sensitivity", "--method", "sobol", "--frequency", "1", "--factors", "1,2"],
     "--factors applies to --method oat"),
    (["identify", "--measured", str(Path(__file__).parents[1] / "examples"
                                    / "synthetic_identification.csv"),
      "--fit", "k_e", "--noise", "1%", "--output", "p_load"],
     "--output applies with --propagate"),
    (["sweep", "--frequency", "1,,2", "--out", "a.csv"], "item of the list is empty"),
    (["sensitivity", "--seed", "-1"], "--seed = -1"),
    (["optimize", "--frequency", "1", "--seed", "-1"], "--seed = -1"),
    (["bench", "--seed", "-1"], "--seed = -1"),
    (["reproduce", "--seed", "-1"], "--seed = -1"),
    (["bench", "--dampers", "400,400"], "400 N·s/m is given more than once"),
    (["random-road", "--gd0", "1e-4", "--road-class", "C", "--speed", "20"], "not both"),
    (["simulate", "--road", "sine:1:0.015:1", "--ct-at", "value:-1"], "ct rule"),
])
def test_a3_every_option_validated_even_unused(tmp_path, args, fragment):
    assert_bad_input(*_run(args, tmp_path), fragment)


def test_a3_toml_boolean_is_not_a_number(tmp_path):
    (tmp_path / "p.toml").write_text("duration = true\n")
    (tmp_path / "s.toml").write_text('preset = "paper"\nm_s = true\n')
    assert_bad_input(*_run(["bench", "--protocol", "p.toml"], tmp_path), "True", "not a number")
    assert_bad_input(*_run(["harmonic", "--frequency", "1", "--params", "s.toml"], tmp_path),
                     "not a number")


@pytest.mark.parametrize("args, fragment", [
    (["simulate", "--road", "sine:1:1e300:10"], "amplitude = 1e+300 m"),
    (["harmonic", "--frequency", "1", "--amplitude", "1e300"], "--amplitude = 1e300 m"),
    (["simulate", "--road", "sine:1:0.01:1", "--set", "m_s=1e308"], "m_s = 1e+308"),
    (["simulate", "--road", "sine:1:0.01:1", "--set", "c_s=1e30"], "c_s = 1e+30"),
    (["simulate", "--road", "sine:1:0.01:1", "--dt", "1e-320"], "--dt = 1e-320 s"),
])
def test_a4_numbers_that_break_arithmetic(tmp_path, args, fragment):
    assert_bad_input(*_run(args, tmp_path), fragment, "allowed range")


def test_a4_huge_integer_in_toml(tmp_path):
    (tmp_path / "big.toml").write_text('preset = "paper"\nk_s = 1' + "0" * 400 + "\n")
    assert_bad_input(*_run(["harmonic", "--frequency", "1", "--params", "big.toml"], tmp_path),
                     "k_s", "too large for a number")


@pytest.mark.parametrize("points", [100, 70_000])
def test_a4_undefined_eta_is_nan_on_both_paths(paper, points):
    """No dissipation at all: eta is 0/0, undefined, the same on the NumPy and compiled paths;
    the powers are exactly zero."""
    p = paper.replace(c_s=0.0, k_e=0.0, alpha=0.0)
    f = np.linspace(2.0, 5.0, points)  # away from the undamped resonances
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = regensus.harmonic(p, f)
    assert np.all(np.isnan(r.eta)) and not np.any(r.eta_defined)
    assert np.all(r.p_cs == 0) and np.all(r.p_out == 0)
    d = strict_json(regensus.io.fileio.to_json(regensus.harmonic(p, 3.0).to_dict()))
    assert d["eta"] is None and "no element dissipates" in d["null_reasons"]["eta"]


def test_a5_input_files_that_never_end(tmp_path):
    (tmp_path / "zero.toml").symlink_to("/dev/zero")
    os.mkfifo(tmp_path / "fifo.toml")
    (tmp_path / "deep.toml").write_text("a = " + "[" * 3000 + "]" * 3000 + "\n")
    (tmp_path / "ranges.toml").write_text("ranges = 5\n")
    (tmp_path / "proto.toml").write_text('supercap = [1, "a"]\n')
    (tmp_path / "route.toml").write_text("segment = [1, 2]\n")
    for args, fragment in [
        (["harmonic", "--frequency", "1", "--params", "zero.toml"], "not a regular file"),
        (["harmonic", "--frequency", "1", "--params", "fifo.toml"], "not a regular file"),
        (["harmonic", "--frequency", "1", "--params", "deep.toml"], "nests deeper"),
        (["sensitivity", "--method", "sobol", "--ranges", "ranges.toml"], "ranges must be a"),
        (["bench", "--protocol", "proto.toml"], "supercap must be a table"),
        (["route", "route.toml"], "segment 1: expected a table of keys"),
    ]:
        assert_bad_input(*_run(args, tmp_path), fragment)


def test_a5_oversized_input_refused(tmp_path, monkeypatch):
    from regensus.io.reading import read_text

    monkeypatch.setattr(limits, "MAX_INPUT_BYTES", 100)
    (tmp_path / "big.csv").write_text("x" * 101)
    with pytest.raises(RegensusInputError, match="limited to 100 bytes"):
        read_text(tmp_path / "big.csv", "road file")


# --- B. outputs --------------------------------------------------------------------------------
def test_b6_output_paths_checked_before_work(tmp_path):
    (tmp_path / "afile").write_text("x")
    for args, fragment in [
        (["sweep", "--frequency", "1", "--out", "/proc/x.csv"], "cannot write in"),
        (["sweep", "--frequency", "1", "--out", "afile/a.csv"], "is not a folder"),
        (["sweep", "--frequency", "1", "--out", "x" * 230 + ".csv"], "bytes long"),
        (["optimize", "--frequency", "1", "--method", "exact", "--out", "afile"], "not a folder"),
    ]:
        assert_bad_input(*_run(args, tmp_path), fragment)


def test_b6_stdout_on_dev_full(tmp_path):
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "regensus", "model", "show"], stdout=full,
                              stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("regensus: error: cannot write the output")
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_b7_no_partial_output(tmp_path):
    assert_bad_input(*_run(["bench", "--out", "b", "--synthetic", "s.csv", "--noise", "-1"],
                           tmp_path), "--noise")
    assert not (tmp_path / "b").exists() and not (tmp_path / "s.csv").exists()
    (tmp_path / "D" / "optimum.json").mkdir(parents=True)
    assert_bad_input(*_run(["optimize", "--method", "exact", "--frequency", "1", "--out", "D"],
                           tmp_path), "is a folder")
    assert sorted(p.name for p in (tmp_path / "D").iterdir()) == ["optimum.json"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_b7_killed_runs_are_cleaned_and_swaps_restored(tmp_path):
    from regensus.io.fileio import atomic_directory, write_text

    pid = _dead_pid()
    stale_file = tmp_path / f".g.csv.{pid}.abc.tmp"
    stale_file.write_text("half")
    stale_dir = tmp_path / f".res.{pid}.xyz.tmp"
    stale_dir.mkdir()
    with pytest.warns(UserWarning, match="left beside g.csv by an interrupted run"):
        write_text(tmp_path / "g.csv", "whole\n")
    assert not stale_file.exists() and (tmp_path / "g.csv").read_text() == "whole\n"
    # a folder swap killed between its two renames: the old copy aside, the folder missing
    old = tmp_path / f".res.{pid}.def.old"
    old.mkdir()
    (old / "summary.json").write_text("{}")
    from regensus.io.fileio import clean_leftovers

    notes = clean_leftovers(tmp_path / "res")
    assert any("restored" in n for n in notes) and any("removed" in n for n in notes)
    assert (tmp_path / "res" / "summary.json").exists() and not old.exists()
    assert not stale_dir.exists()
    with atomic_directory(tmp_path / "res") as d:
        (d / "summary.json").write_text('{"new": 1}')
    assert (tmp_path / "res" / "summary.json").read_text() == '{"new": 1}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.csv", "res"]


@pytest.mark.parametrize("umask, file_mode, dir_mode", [(0o022, 0o644, 0o755),
                                                        (0o077, 0o600, 0o700)])
def test_b8_permissions_follow_the_umask(tmp_path, umask, file_mode, dir_mode):
    previous = os.umask(umask)  # the process's umask, restored whatever happens
    try:
        assert _run(["sweep", "--frequency", "1,2", "--out", "g.csv"], tmp_path)[0] == 0
        assert _run(["optimize", "--frequency", "1", "--method", "exact", "--out", "opt"],
                    tmp_path)[0] == 0
    finally:
        os.umask(previous)
    assert stat.S_IMODE((tmp_path / "g.csv").stat().st_mode) == file_mode
    assert stat.S_IMODE((tmp_path / "opt").stat().st_mode) == dir_mode
    assert stat.S_IMODE((tmp_path / "opt" / "optimum.json").stat().st_mode) == file_mode


def test_b8_overwrite_keeps_mode_and_symlink(tmp_path, capsys):
    out = tmp_path / "g.csv"
    out.write_text("old")
    out.chmod(0o640)
    assert main(["sweep", "--frequency", "1", "--out", str(out)]) == 0
    assert stat.S_IMODE(out.stat().st_mode) == 0o640
    target = tmp_path / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    assert main(["sweep", "--frequency", "1", "--out", str(link)]) == 0
    assert link.is_symlink() and "frequency [Hz]" in target.read_text()


def test_b9_strict_json(capsys):
    assert main(["optimize", "--frequency", "10", "--json"]) == 0
    d = strict_json(capsys.readouterr().out)
    assert d["feasible"] is False and d["history"][0] is None
    assert "no particle" in d["null_reasons"]["history[]"]


def test_b10_sobol_seed_zero_repeats(paper):
    a = regensus.sobol(paper, [1.0, 10.0], samples=64, seed=0)
    b = regensus.sobol(paper, [1.0, 10.0], samples=64, seed=0)
    for k in ("S1_conf", "ST_conf", "ST"):
        np.testing.assert_array_equal(getattr(a, k)["eta"], getattr(b, k)["eta"])


def test_b11_flags_at_bound_lift_off_and_shorted_coil(capsys):
    assert main(["optimize", "--frequency", "1", "--variables", "c_s,k_s", "--json"]) == 0
    d = strict_json(capsys.readouterr().out)
    assert d["at_bound"] == {"c_s": True, "k_s": True}
    assert main(["optimize", "--frequency", "1", "--variables", "c_s,k_s"]) == 0
    text = capsys.readouterr().out
    assert text.count("AT BOUND") == 2
    assert main(["harmonic", "--frequency", "10"]) == 0
    text = capsys.readouterr().out
    assert "LIFT-OFF" in text and "heats the motors' own coils" in text
    h = regensus.harmonic(regensus.preset(), 10.0)
    assert h.lift_off and h.to_dict()["lift_off"] is True
    assert not regensus.harmonic(regensus.preset(), 1.0).lift_off
    assert main(["random-road", "--road-class", "H", "--speed", "30", "--json"]) == 0
    rr = strict_json(capsys.readouterr().out)
    assert 0 < rr["lift_off_probability"] < 1
    assert main(["optimize", "--schedule", "0.5:15:30", "--amplitude", "0.015", "--json"]) == 0
    sched = strict_json(capsys.readouterr().out)
    assert any(sched["lift_off"])


def test_b12_contradictions_are_errors(tmp_path):
    for args in (["harmonic", "--frequency", "1", "--cs", "400", "--set", "c_s=500"],
                 ["harmonic", "--frequency", "1", "--set", "c_s=400", "--set", "c_s=500"],
                 ["random-road", "--road-class", "C", "--speed", "20", "--cs", "1",
                  "--set", "c_s=2"],
                 ["simulate", "--road", "sine:1:0.01:1", "--load", "resistor:5",
                  "--set", "R_L=6"],
                 ["sweep", "--frequency", "1", "--cs", "1,2", "--set", "c_s=3", "--out", "g.csv"]):
        status, out, err = _run(args, tmp_path)
        assert_bad_input(status, out, err)
        assert "give one" in err or "give it once" in err or "contradict" in err


# --- C. accuracy and bookkeeping -----------------------------------------------------------------
def test_c13_random_road_resolves_light_damping(paper):
    """Against adaptive quadrature split around each mode: 1e-6 down to damping ratio ~1e-5
    (the refined grid gives ~4e-9; the tolerance leaves room for the reference's own error)."""
    from scipy import integrate

    from regensus.roads.iso8608 import CLASSES, road_psd

    p = paper.replace(alpha=0.01, c_s=0.02, k_e=0.005)
    fn, zeta = regensus.as_model(p).modes()
    assert zeta.max() < 2e-5
    res = regensus.random_road(p, "C", speed=20.0)

    def integrand(f):
        return 2 * road_psd(f, 20.0, CLASSES["C"]) * regensus.harmonic(p, f, amplitude=1.0).p_out

    edges = [0.5, 15.0]
    for f0, z in zip(fn.ravel(), zeta.ravel()):
        edges += list(f0 * (1 + z * np.array([-1e3, -1e2, -30, -10, -3, -1, -0.3, 0, 0.3, 1, 3,
                                              10, 30, 1e2, 1e3])))
    edges = np.unique(np.clip(edges, 0.5, 15.0))
    ref = sum(integrate.quad(integrand, a, b, limit=500, epsabs=0, epsrel=1e-13)[0]
              for a, b in zip(edges[:-1], edges[1:]))
    assert res.p_out == pytest.approx(ref, rel=1e-6)


def test_c14_books_with_inductance_and_joins(paper):
    from regensus.roads.signals import SineSegment, parse_road, segment_phases

    p = paper.replace(c_s=400.0, R_L=5.0)
    sim = regensus.simulate(p, [SineSegment(6.0, 0.01, 5.0)], dt=2.5e-4, inductance=2e-3)
    e = sim.energy
    # the books are exact integrals (Van Loan) of the held road: rounding of n ~ 1e4 step sums, n
    # eps ~ 2e-12 relative (observed ~1e-13); 1e-9 leaves >= 1e2x
    assert abs(e["balance_residual"]) < 1e-9 * e["e_in"]
    assert abs(e["electrical_residual"]) < 1e-9 * e["e_electric"]
    assert e["magnetic_change"] != 0  # the coil's energy is in the electrical book
    # joins: the road's height is continuous where the next amplitude reaches it
    road = parse_road("sine:1.3:0.005:2.1,sine:4:0.015:1.37,sine:10:0.015:1.01")
    assert all(jump == 0 for _, jump in segment_phases(road))
    sim = regensus.simulate(p, road, dt=1e-4)
    k = np.flatnonzero(np.isin(np.round(sim.t, 9), [2.1, 3.47]))
    assert np.all(np.abs(sim.z_g[k + 1] - sim.z_g[k]) < 0.015 * 2 * np.pi * 10 * 1e-4 * 1.01)
    e = sim.energy
    # as above: rounding of the step sums only, ~2e-12 relative; 1e-9 leaves >= 1e2x
    assert abs(e["balance_residual"]) < 1e-9 * e["e_in"] and e["e_in_jumps"] == 0
    # where it cannot be continuous (15 mm -> 5 mm), the run says so and books the jump
    with pytest.warns(UserWarning, match="the road jumps"):
        sim = regensus.simulate(p, parse_road("sine:1.3:0.015:2.1,sine:10:0.005:1"), dt=1e-4)
    e = sim.energy
    # as above, the jumps' work included: ~2e-12 relative; 1e-9 leaves >= 1e2x
    assert e["e_in_jumps"] != 0 and abs(e["balance_residual"]) < 1e-9 * e["e_in"]
    # means and RMS over the same whole periods: once settled, each segment's powers balance
    with pytest.warns(UserWarning, match="the road jumps"):
        sim = regensus.simulate(p, parse_road("sine:1.3:0.015:20.1,sine:10:0.005:20"),
                                dt=2e-3)
    for s in sim.segments:
        assert s["settled"]
        assert s["p_in"] == pytest.approx(s["p_cs"] + s["p_ct"] + s["p_out"], rel=1e-6)


def test_c15_reference_uses_the_callers_tire_policy(paper):
    from regensus.roads.signals import SineSegment

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sim = regensus.simulate(paper, [SineSegment(20.0, 0.002, 4.0)], dt=2e-3, policy="warn")
    s = sim.segments[0]
    assert s["harmonic_eta"] == pytest.approx(s["eta"], rel=1e-6)


# --- D. what a user reads ------------------------------------------------------------------------
def test_d16_csv_headers_have_units_and_tire_fit_reads_sweep_names(tmp_path, capsys):
    assert main(["bench", "--dampers", "400", "--duration", "0.3", "--out",
                 str(tmp_path / "b")]) == 0
    header = (tmp_path / "b" / "bench.csv").read_text().splitlines()[0].split(",")
    assert all(h.endswith("]") and " [" in h for h in header), header
    (tmp_path / "t.csv").write_text("frequency [Hz],c_t [N·s/m]\n1,2283\n10,246.5\n")
    assert main(["tire-fit", str(tmp_path / "t.csv")]) == 0
    assert "alpha = 2283" in capsys.readouterr().out
    assert main(["simulate", "--road", "sine:1:0.01:2,sine:3:0.01:2", "--out",
                 str(tmp_path / "sim")]) == 0
    header = (tmp_path / "sim" / "segments.csv").read_text().splitlines()[0].split(",")
    assert "frequency [Hz]" in header and "p_out [W]" in header and "eta [1]" in header
    front = regensus.pareto_front(regensus.preset(), 1.0, variables=("c_s", "k_s"),
                                  population=8, generations=2)
    assert list(front.columns())[:2] == ["c_s [N·s/m]", "k_s [N/m]"]


def test_d17_text_outputs(tmp_path, capsys):
    assert main(["simulate", "--road", "sine:2:0.01:2", "--set", "R_L=5"]) == 0
    text = capsys.readouterr().out
    assert "p_load" in text and "Wh" in text
    assert main(["simulate", "--road", "sine:2:0.01:1", "--load", "supercap:1,0.05,0"]) == 0
    text = capsys.readouterr().out
    assert "final capacitor voltage" in text and "harvested" in text
    assert main(["bench", "--dampers", "200,400", "--duration", "0.5"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert "{" not in last and "balance scores" in last
    status, out, err = _run([], tmp_path)
    assert_bad_input(status, out, err)
    assert "regensus: error: regensus:" not in err


def test_d19_version_has_one_home():
    from importlib.metadata import version

    assert regensus.__version__ == version("regensus")


# --- E. the Python API ---------------------------------------------------------------------------
def test_e20_api_refuses_with_one_error(paper):
    from regensus.model.tire import fit_tire_damping, tire_damping
    from regensus.roads import signals as road

    cases = [
        lambda: regensus.harmonic(paper.replace(m_s=np.ones(3), k_s=np.ones(4) * 1e4), 1.0),
        lambda: regensus.harmonic(paper.replace(c_s=np.ones(3)), np.ones(4)),
        lambda: fit_tire_damping(["a", "b"], [1, 2]),
        lambda: regensus.route(paper, []),
        lambda: regensus.schedule(paper, []),
        lambda: road.parse_road(None),
        lambda: regensus.pareto_front(paper, 1.0, variables=("c_s", "k_s"), population=0),
        lambda: regensus.random_road(paper.replace(c_s=np.array([-1.0])), "C", speed=20.0),
        lambda: regensus.pareto_front(paper, 1.0, bounds=(2.0, 1.0)),
        lambda: tire_damping(1.0, f_min=15.0, f_max=0.5),
        lambda: paper.replace(m_s=np.datetime64("2020-01-01")),
        lambda: paper.replace(m_s=b"250"),
        lambda: regensus.harmonic(paper, np.array(["1"])),
        lambda: regensus.harmonic("bus", 1.0),
        lambda: regensus.harmonic(42, 1.0),
        lambda: regensus.random_road("full", "C", speed=20.0, coherence=3.0),
        lambda: regensus.simulate("half", "sine:1:0.01:1"),
        lambda: regensus.optimize("half", 1.0, speed=20.0, variables=("c_s.middle",)),
        lambda: regensus.model("full", c_s=np.ones(3), k_s=np.ones(4) * 2e4),
    ]
    for case in cases:
        with pytest.raises(RegensusInputError) as exc:
            case()
        assert "\n" not in str(exc.value)


def _run(args, cwd: Path):
    """``regensus ARGS`` in ``cwd`` through ``main(argv)`` (the process is not the subject)."""
    return _in_process(args, cwd=cwd)


def test_e20_objective_takes_the_documented_ranges(paper):
    """The optimisation API refuses a frequency or amplitude outside the documented ranges,
    as the command line does."""
    with pytest.raises(RegensusInputError, match="frequency = 1e-300 Hz is outside"):
        regensus.optimize(paper, 1e-300, weights="1hz", method="exact")
    with pytest.raises(RegensusInputError, match="amplitude = 1e\\+300 m is outside"):
        regensus.optimize(paper, 1.0, weights="1hz", method="exact", amplitude=1e300)
