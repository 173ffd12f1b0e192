"""Design-space exploration on Dask: equal to the serial evaluation, resumable, fault
tolerant, failures recorded, mismatched specs and bad input refused."""

import dataclasses
import json
import os
import signal
import time

import numpy as np
import pytest
import xarray as xr

import regensus
from conftest import assert_bad_input
from regensus.design.explore import evaluate_points, explore, spec_from_dict, summarise
from regensus.design.explore.store import read_store
from regensus.io.errors import RegensusInputError

EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples"


def harmonic_spec(seed=1, samples=48, chunk=6):
    return spec_from_dict({
        "model": {"name": "quarter"},
        "space": {"c_s": [200.0, 3000.0], "k_s": [12000.0, 20000.0], "R_L": [0.0, 20.0]},
        "sampling": {"method": "lhs", "samples": samples, "seed": seed},
        "analysis": {"kind": "harmonic", "frequency": [1.0, 10.0]},
        "outputs": {"keep": ["eta", "p_load", "body_acc_rms", "tire_load_rms"]},
        "run": {"chunk": chunk}})


#: one worker runs this module, so that its Dask cluster (the module's fixture) starts once
pytestmark = pytest.mark.xdist_group("explore")


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    c = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                     dashboard_address=":0")
    client = Client(c)
    yield client
    client.close()
    c.close()


def _values(store):
    ds, manifest, errors = read_store(store)
    return ds, manifest, errors


def test_a_small_exploration_equals_the_serial_evaluation(cluster, tmp_path):
    spec = harmonic_spec()
    r = explore(spec, tmp_path / "s.zarr", client=cluster)
    assert r.computed == 8 and r.skipped == 0 and r.errors == 0
    ds, manifest, _ = _values(tmp_path / "s.zarr")
    points = spec.points()
    np.testing.assert_array_equal(ds["c_s"].values, points[:, 0])
    for i in range(points.shape[0]):  # point by point, serially
        ref, errors = evaluate_points(spec, points[i:i + 1])
        assert not errors
        for k in spec.outputs:
            # the same functions batched over a chunk or called point by point: rounding in
            # batched solves of conditioning <= 50, ~1e-14; 1e-12 leaves >= 1e2x
            np.testing.assert_allclose(ds[k].values[i], ref[k][0], rtol=1e-12, atol=0)
    assert manifest["done"] == list(range(8))
    assert ds.attrs["spec_hash"] == spec.digest() and ds.attrs["seed"] == 1
    assert ds["eta"].attrs["units"] == "1" and ds["c_s"].attrs["units"] == "N·s/m"
    assert ds["eta"].dims == ("point", "frequency")
    # the run is a result like the others: its report, the store's outputs and their summary
    d = r.to_dict()
    assert d["store"] == str(tmp_path / "s.zarr") and d["spec_hash"] == spec.digest()
    assert json.loads(json.dumps(d))["points"] == points.shape[0]
    np.testing.assert_array_equal(r.to_xarray()["eta"].values, ds["eta"].values)
    frame = r.to_dataframe()
    assert len(frame) == ds["eta"].size and frame.attrs["units"]["eta"] == "1"
    assert r.summarise(objective="eta@1:max").points == points.shape[0]
    assert repr(r).startswith("<ExplorationRun points=")


def test_resume_computes_only_the_missing_chunks(cluster, tmp_path):
    spec = harmonic_spec(seed=2)
    whole = tmp_path / "whole.zarr"
    explore(spec, whole, client=cluster)
    part = tmp_path / "part.zarr"
    first = explore(spec, part, client=cluster, stop_after=3)
    assert first.computed == 3
    _, manifest, _ = _values(part)
    assert len(manifest["done"]) == 3
    second = explore(spec, part, client=cluster)
    assert second.skipped == 3 and second.computed == 5
    a, _, _ = _values(whole)
    b, m, _ = _values(part)
    assert sorted(m["done"]) == list(range(8))
    for k in spec.outputs:
        np.testing.assert_array_equal(a[k].values, b[k].values)
    third = explore(spec, part, client=cluster)
    assert third.computed == 0 and third.skipped == 8


@pytest.mark.slow
def test_a_killed_worker_loses_no_point(tmp_path):
    """A worker process killed (SIGKILL) while the run goes on: Dask recomputes its tasks,
    the nanny restarts it; every point is in the store exactly once and equals the serial
    value."""
    from distributed import Client, LocalCluster

    spec = spec_from_dict({
        "model": {"name": "quarter"},
        "space": {"c_s": [300.0, 2000.0]},
        "sampling": {"method": "lhs", "samples": 12, "seed": 5},
        "analysis": {"kind": "random_road", "road_class": "C", "speed": 20.0, "lines": 5000},
        "outputs": {"keep": ["p_out", "eta"]}, "run": {"chunk": 1}})
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                           dashboard_address=":0")
    client = Client(cluster)
    killed = []

    def kill_one(report):
        if not killed:
            pids = list(client.run(os.getpid).values())
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    try:
        r = explore(spec, tmp_path / "k.zarr", client=client, on_chunk=kill_one)
    finally:
        client.close()
        cluster.close()
    assert killed and r.errors == 0
    ds, manifest, errors = _values(tmp_path / "k.zarr")
    assert manifest["done"] == list(range(12)) and not errors
    assert np.array_equal(ds["point"].values, np.arange(12))
    ref, _ = evaluate_points(spec, spec.points())
    np.testing.assert_allclose(ds["p_out"].values, ref["p_out"], rtol=1e-12)


def test_a_failing_point_is_recorded_not_fatal(tmp_path, monkeypatch):
    """Points whose analysis raises are NaN, with their error in errors.json; the rest are
    computed (an in-process cluster, so that the failing analysis can be patched in)."""
    from distributed import Client, LocalCluster

    from regensus.design.explore import analyses

    real = analyses.ANALYSES["harmonic"]

    def flaky(model, values, settings):
        if np.any(values["c_s"] > 2500.0):
            raise RegensusInputError("this damper is refused by the test")
        return real.evaluate(model, values, settings)

    monkeypatch.setitem(analyses.ANALYSES, "harmonic",
                        dataclasses.replace(real, evaluate=flaky))
    spec = harmonic_spec(seed=3, samples=24, chunk=6)
    cluster = LocalCluster(n_workers=1, processes=False, dashboard_address=":0")
    client = Client(cluster)
    try:
        r = explore(spec, tmp_path / "f.zarr", client=client)
    finally:
        client.close()
        cluster.close()
    ds, manifest, errors = _values(tmp_path / "f.zarr")
    bad = ds["c_s"].values > 2500.0
    assert bad.any() and (~bad).any()
    assert r.errors == int(bad.sum()) == len(errors)
    assert np.all(np.isnan(ds["eta"].values[bad])) and np.all(np.isfinite(ds["eta"].values[~bad]))
    assert all("refused by the test" in e for e in errors.values())
    assert manifest["done"] == list(range(4))


def test_another_spec_against_the_store_is_refused(cluster, tmp_path, run_cli):
    store = tmp_path / "s.zarr"
    explore(harmonic_spec(seed=4), store, client=cluster)
    from regensus.design.explore.store import manifest_path

    before = manifest_path(store).read_text()
    with pytest.raises(RegensusInputError, match="belongs to another spec"):
        explore(harmonic_spec(seed=5), store, client=cluster)
    spec_file = tmp_path / "other.toml"
    spec_file.write_text((EXAMPLES / "explore_quarter.toml").read_text())
    assert_bad_input(*run_cli("explore", "run", spec_file, "--out", store, "--workers", "1"),
                     "belongs to another spec")
    assert manifest_path(store).read_text() == before


def test_summarise_best_pareto_effects(cluster, tmp_path):
    spec = harmonic_spec(seed=6, samples=96, chunk=48)
    explore(spec, tmp_path / "s.zarr", client=cluster)
    s = summarise(tmp_path / "s.zarr", objective="eta@1:max",
                  constraints=["body_acc_rms@1<=2"], pareto=["eta@10:max", "tire_load_rms@10:min"])
    ds, _, _ = _values(tmp_path / "s.zarr")
    eta1 = ds["eta"].sel(frequency=1.0).values
    ok = ds["body_acc_rms"].sel(frequency=1.0).values <= 2
    assert s.best[0]["eta@1"] == pytest.approx(eta1[ok].max())
    front = s.pareto
    assert front and all(not any(o["eta@10"] >= p["eta@10"] and
                                 o["tire_load_rms@10"] <= p["tire_load_rms@10"] and o != p and
                                 (o["eta@10"] > p["eta@10"] or
                                  o["tire_load_rms@10"] < p["tire_load_rms@10"])
                                 for o in front) for p in front)
    centres, means = s.effects["c_s"]["eta"]
    assert means[0] > means[-1]  # eta falls with the damper
    assert s.plot().axes


def test_sobol_sampling_gives_sobol_indices(cluster, tmp_path):
    spec = spec_from_dict({
        "model": {"name": "quarter"}, "space": {"c_s": [200.0, 3000.0], "k_s": [12000.0, 20000.0]},
        "sampling": {"method": "sobol", "samples": 64, "seed": 1},
        "analysis": {"kind": "harmonic", "frequency": [1.0]}, "outputs": {"keep": ["eta"]}})
    assert spec.points().shape == (64 * 4, 2)
    explore(spec, tmp_path / "s.zarr", client=cluster)
    s = summarise(tmp_path / "s.zarr")
    st = s.sobol["eta"]
    assert st["c_s"]["ST"] > 0.9 and st["k_s"]["ST"] < 0.1  # eta is about the damper


@pytest.mark.parametrize("change, fragment", [
    ({"analysis": {"kind": "fourier"}}, "kind = 'fourier'"),
    ({"space": {"c_x": [1.0, 2.0]}}, "unknown parameter 'c_x'"),
    ({"outputs": {"keep": ["joy"]}}, "unknown output 'joy'"),
    ({"space": {"c_s": [500.0, 500.0]}}, "is empty"),
    ({"space": {"c_s": {"values": []}}}, "empty"),
    ({"sampling": {"method": "sobol", "samples": 100}}, "power of two"),
    ({"sampling": {"method": "magic"}}, "method = 'magic'"),
    ({"space": {"c_s": [200.0, 1e9]}}, "c_s"),
])
def test_bad_specs(tmp_path, run_cli, change, fragment):
    import tomli_w

    doc = {"model": {"name": "quarter"}, "space": {"c_s": [200.0, 3000.0]},
           "sampling": {"method": "lhs", "samples": 8},
           "analysis": {"kind": "harmonic", "frequency": [1.0]},
           "outputs": {"keep": ["eta"]}}
    doc.update(change)
    spec = tmp_path / "spec.toml"
    spec.write_text(tomli_w.dumps(doc))
    assert_bad_input(*run_cli("explore", "run", spec, "--out", tmp_path / "s.zarr"), fragment)
    assert not (tmp_path / "s.zarr").exists()


def test_an_unreachable_scheduler_is_one_line_within_the_timeout(tmp_path, run_cli,
                                                                 monkeypatch):
    from regensus.design.explore import runner

    monkeypatch.setattr(runner, "CONNECT_TIMEOUT", 1.0)  # the connection's own time-out
    start = time.monotonic()
    assert_bad_input(*run_cli("explore", "run", EXAMPLES / "explore_quarter.toml", "--out",
                              tmp_path / "s.zarr", "--scheduler", "tcp://127.0.0.1:9"),
                     "cannot be reached")
    assert time.monotonic() - start < 60  # a hang guard only: it gives up after about 1 s
    assert not (tmp_path / "s.zarr").exists()  # nothing written


def test_a_run_on_a_scheduler_closes_its_client(cluster, tmp_path):
    """``explore(..., scheduler=ADDRESS)`` opens a client to that scheduler and closes it when
    done: the scheduler counts the same clients before and after (it used to keep one per run,
    with its connections, in the caller's process)."""
    def clients():
        return cluster.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.clients))

    spec = spec_from_dict({
        "model": {"name": "quarter"}, "space": {"c_s": [300.0, 2000.0]},
        "sampling": {"method": "grid", "samples": 4},
        "analysis": {"kind": "harmonic", "frequency": [1.0]},
        "outputs": {"keep": ["eta"]}})
    before = clients()
    explore(spec, tmp_path / "s.zarr", scheduler=cluster.scheduler.address)
    deadline = time.monotonic() + 60  # a hang guard only: the scheduler hears of it at once
    while clients() != before and time.monotonic() < deadline:
        time.sleep(0.05)
    assert clients() == before


@pytest.mark.slow
def test_cli_explore_and_summarise(cluster, tmp_path, run_cli):
    """The command end to end on the module's cluster (``--scheduler``; a local cluster of its
    own is what the guide's CLI page and the Ctrl-C test start)."""
    store = tmp_path / "study.zarr"
    status, out, err = run_cli("explore", "run", EXAMPLES / "explore_quarter.toml", "--out", store,
                               "--scheduler", cluster.scheduler.address, "--json")
    assert status == 0, err
    r = json.loads(out)
    assert r["points"] == 2000 and r["computed"] == r["chunks"]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # consolidated metadata: xarray opens it without a word
        ds = xr.open_zarr(store)
    with ds:
        assert set(ds.data_vars) == {"eta", "p_out", "p_load", "body_acc_rms",
                                     "tire_load_rms", "lift_off"}
        assert ds["p_load"].attrs["long_name"] == "mean power delivered to the motors' loads R_L"
    status, out, err = run_cli("explore", "summarise", store, "--objective", "p_load@10:max",
                               "--constraint", "tire_load_rms@10<=2500", "--pareto",
                               "eta@1:max,body_acc_rms@1:min", "--out",
                               tmp_path / "sum")
    assert status == 0, err
    assert "best by p_load@10 (max)" in out and "Pareto set" in out
    assert (tmp_path / "sum" / "main_effects.png").is_file()
    assert (tmp_path / "sum" / "pareto.png").is_file() and "pareto.png" in out


@pytest.mark.parametrize("load", ["supercap", "resistor"])
def test_timedomain_on_a_sampled_road(load, tmp_path):
    t = np.arange(0.0, 1.5, 1e-3)
    (tmp_path / "road.csv").write_text("time_s,z_g_m\n" + "\n".join(
        f"{float(a)!r},{0.01 * float(np.sin(2 * np.pi * 3 * a))!r}" for a in t) + "\n")
    spec = spec_from_dict({
        "model": {"name": "quarter", "set": {"R_L": 10.0}},
        "space": {"c_s": [300.0, 1500.0]}, "sampling": {"method": "grid", "samples": 2},
        "analysis": {"kind": "timedomain", "load": load, "road": "road.csv"},
        "outputs": {"keep": ["harvested_energy", "body_acc_rms"]}}, folder=str(tmp_path))
    out, errors = evaluate_points(spec, spec.points())
    assert not errors and np.all(out["harvested_energy"] > 0)
    assert out["harvested_energy"][0] > out["harvested_energy"][1]  # less damper, more energy


def test_a_store_whose_manifest_was_lost_is_recomputed(cluster, tmp_path):
    """Killed between making the store and its manifest: the store is adopted (its spec hash
    read from its attributes) and every chunk computed again; a foreign folder is refused."""
    from regensus.design.explore.store import manifest_path

    spec = harmonic_spec(seed=7)
    store = tmp_path / "s.zarr"
    explore(spec, store, client=cluster)
    manifest_path(store).unlink()
    again = explore(spec, store, client=cluster)
    assert again.computed == again.chunks == 8
    other = tmp_path / "other.zarr"
    other.mkdir()
    with pytest.raises(RegensusInputError, match="not a regensus exploration store"):
        explore(spec, other, client=cluster)


def test_bench_on_a_vehicle_model(tmp_path):
    """The bench analysis on the half car's rig, point by point: each point is the bench of
    that model (rtol 1e-12: the same run)."""
    proto = tmp_path / "p.toml"
    proto.write_text("frequencies = [2.0, 9.0]\ndampers = [800.0]\nduration = 1.0\n")
    spec = spec_from_dict({
        "model": {"name": "half"}, "space": {"k_s_front": [15000.0, 30000.0]},
        "sampling": {"method": "grid", "samples": 2},
        "analysis": {"kind": "bench", "protocol": str(proto), "speed": 15.0},
        "outputs": {"keep": ["harvested_energy", "cap_voltage_rms_mean"]}})
    out, errors = evaluate_points(spec, spec.points())
    assert not errors
    ref = regensus.bench(regensus.model("half", k_s_front=15000.0),
                         regensus.Protocol(frequencies=(2.0, 9.0), dampers=(800.0,),
                                           duration=1.0), speed=15.0)
    assert out["harvested_energy"][0] == pytest.approx(
        # a sum of the same rows in another order: rounding of N terms, N eps ~ 1e-15; 1e-12
        # leaves >= 1e3x
        sum(r["harvested_energy"] for r in ref.rows), rel=1e-12)
    with pytest.raises(RegensusInputError, match="protocol"):
        spec_from_dict({"model": {"name": "half"}, "space": {"c_s": [300.0, 900.0]},
                        "sampling": {"method": "grid", "samples": 2},
                        "analysis": {"kind": "bench", "speed": 15.0},
                        "outputs": {"keep": ["harvested_energy"]}})


def test_timedomain_on_a_vehicle_model(tmp_path):
    """The time-domain analysis on the half car: a point is the direct run's (rtol 1e-12: the
    same computation), the motors' energy to their loads on R_L, and the supercapacitor on sine
    segments or a road file; what it does not take is refused."""
    road = "sine:2:0.01:2,sine:9:0.005:2"
    spec = spec_from_dict({
        "model": {"name": "half"}, "space": {"c_s_front": [800.0, 2500.0]},
        "sampling": {"method": "grid", "samples": 2},
        "analysis": {"kind": "timedomain", "load": "resistor", "road": road, "speed": 15.0},
        "outputs": {"keep": ["harvested_energy", "body_acc_rms", "tire_load_rms"]}})
    out, errors = evaluate_points(spec, spec.points())
    assert not errors
    run = regensus.simulate(regensus.model("half", c_s_front=800.0), road, speed=15.0)
    # the store holds the same run's figures: rounding of one more copy or sum, ~1e-15; 1e-12
    # leaves >= 1e3x
    assert out["harvested_energy"][0] == pytest.approx(run.energy["e_load"], rel=1e-12)
    assert out["tire_load_rms"][0] == pytest.approx(run.summary()["tire_load_rms"], rel=1e-12)
    t = np.arange(0.0, 1.0, 1e-3)
    (tmp_path / "road.csv").write_text("time_s,z_g_m\n" + "\n".join(
        f"{float(a)!r},{0.01 * float(np.sin(2 * np.pi * 3 * a))!r}" for a in t) + "\n")
    for road_ in ("road.csv", "sine:2:0.01:0.5"):
        cap = spec_from_dict({
            "model": {"name": "half"}, "space": {"c_s_front": [800.0, 2500.0]},
            "sampling": {"method": "grid", "samples": 2},
            "analysis": {"kind": "timedomain", "load": "supercap", "road": road_,
                         "speed": 15.0},
            "outputs": {"keep": ["harvested_energy", "cap_voltage_end"]}}, folder=str(tmp_path))
        out, errors = evaluate_points(cap, cap.points()[:1])
        assert not errors and out["harvested_energy"][0] > 0 and out["cap_voltage_end"][0] > 0
    for analysis, fragment in [
            ({"load": "battery", "road": road, "speed": 15.0}, "supercap or resistor"),
            ({"load": "resistor", "road": "sweep:1:2:0.01:1", "speed": 15.0}, "sampled road"),
            ({"load": "resistor", "road": road, "inductance": -1.0, "speed": 15.0},
             "inductance"),
            ({"load": "resistor", "road": road}, "speed")]:
        with pytest.raises(RegensusInputError, match=fragment):
            spec_from_dict({"model": {"name": "half"}, "space": {"c_s_front": [800.0, 2500.0]},
                            "sampling": {"method": "grid", "samples": 2},
                            "analysis": {"kind": "timedomain", **analysis},
                            "outputs": {"keep": ["harvested_energy"]}})


def test_a_grid_store_has_one_dimension_per_parameter(cluster, tmp_path):
    """A grid's store is the grid: one dimension per parameter (with its values), chunked in
    whole slabs of the first; each value equals the serial evaluation of its point, the
    summary reads it as points in their order, and a stopped run resumes."""
    import warnings

    spec = spec_from_dict({
        "model": {"name": "quarter"},
        "space": {"c_s": [200.0, 3000.0], "R_L": {"values": [0.0, 5.0, 20.0]}},
        "sampling": {"method": "grid", "samples": 4},
        "analysis": {"kind": "harmonic", "frequency": [1.0, 10.0]},
        "outputs": {"keep": ["eta", "p_load"]}, "run": {"chunk": 4}})
    store = tmp_path / "grid.zarr"
    first = explore(spec, store, client=cluster, stop_after=2)
    assert first.chunk == 3 and first.computed == 2  # 4 rounded to a slab of 3 points
    assert explore(spec, store, client=cluster).skipped == 2
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ds = xr.open_zarr(store)
    assert ds["eta"].dims == ("c_s", "R_L", "frequency")
    np.testing.assert_array_equal(ds["R_L"].values, [0.0, 5.0, 20.0])
    np.testing.assert_allclose(ds["c_s"].values, np.linspace(200.0, 3000.0, 4), rtol=0)
    points = spec.points()
    ref, errors = evaluate_points(spec, points)
    assert not errors
    # the same functions on the same points, batched another way: rounding of solves of
    # condition <= 50, ~1e-14; 1e-12 leaves >= 1e2x
    np.testing.assert_allclose(ds["eta"].values.reshape(12, 2), ref["eta"], rtol=1e-12)
    np.testing.assert_array_equal(ds["point"].values.ravel(), np.arange(12))
    s = summarise(store, objective="eta@1:max")
    assert s.points == 12 and s.best[0]["c_s"] == 200.0 and s.best[0]["R_L"] == 0.0
    np.testing.assert_array_equal(s.design, points)


@pytest.mark.slow
def test_ctrl_c_of_explore_prints_one_line_and_keeps_what_is_done(cluster, tmp_path):
    """Ctrl-C at a terminal reaches the whole process group, the Dask workers included: the
    run stops with exit status 130 and one line, the finished chunks stay, and the same spec
    resumes. (A process of its own, since a signal and the exit status are the subject.)"""
    import subprocess
    import sys

    from regensus.design.explore.store import manifest_path

    spec_file = tmp_path / "s.toml"
    spec_file.write_text("""
[model]
name = "quarter"
[space]
c_s = [1500.0, 3000.0]
R_L = [5.0, 20.0]
[sampling]
method = "lhs"
samples = 96
seed = 3
[analysis]
kind = "random_road"
road_class = "C"
speed = 20.0
lines = 4000
[outputs]
keep = ["p_load", "body_acc_wk_rms"]
[run]
chunk = 8
""")
    store = tmp_path / "s.zarr"
    proc = subprocess.Popen([sys.executable, "-m", "regensus", "explore", "run", str(spec_file),
                             "--out", str(store), "--workers", "1"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 600  # a hang guard only
    done = []
    while time.monotonic() < deadline and proc.poll() is None and len(done) < 2:
        try:
            done = json.loads(manifest_path(store).read_text())["done"]
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.05)
    assert proc.poll() is None, proc.communicate()[1]
    os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == [
        f"regensus: interrupted (SIGINT); {store} keeps the chunks written so far: rerun the "
        "same command to resume"]
    kept = len(json.loads(manifest_path(store).read_text())["done"])
    assert 2 <= kept < 12
    r = explore(spec_file, store, client=cluster)
    assert r.skipped == kept and r.computed == 12 - kept


def test_an_exploration_takes_a_control_laws_gain_as_a_design_variable(cluster, tmp_path):
    """``[analysis] kind = "control"``: the law's gain (``c_sky``) is a design variable beside
    the model's ``c_s``; each point of the store equals its own controlled run (the same
    arithmetic: to rounding, 1e-12)."""
    from regensus.design.explore import load_spec
    from regensus.response.control import Converter, controlled
    from regensus.roads.iso8608 import realise

    spec_path = tmp_path / "spec.toml"
    text = (EXAMPLES / "explore_control.toml"
            ).read_text().replace("samples = 3", "samples = 2").replace(
        'name = "half"', 'name = "quarter"').replace("c_s = [1500.0, 4000.0]",
                                                     "c_s = [600.0, 1200.0]").replace(
        "duration = 10.0", "duration = 2.0")
    spec_path.write_text(text)
    spec = load_spec(spec_path)
    assert spec.describe("c_sky") == ("N·s/m", "skyhook damping")
    store = tmp_path / "s.zarr"
    r = explore(spec, store, client=cluster)
    assert r.errors == 0
    ds = xr.open_zarr(store)
    assert ds["c_sky"].attrs["units"] == "N·s/m"
    road = realise("C", speed=20.0, duration=2.0, seed=0, sample_rate=300.0)
    sim = controlled(regensus.model("quarter", c_s=1200.0), road, "skyhook:c_sky=3000",
                     speed=20.0, converter=Converter(R_L_min=2.0))
    got = float(ds["p_storage"].sel(c_sky=3000.0, c_s=1200.0))
    assert got == pytest.approx(sim.control["p_storage"], rel=1e-12)
