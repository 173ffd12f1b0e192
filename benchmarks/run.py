"""Benchmarks of regensus: `make bench`. Prints each figure against its target and writes them to
benchmarks/results.json. Timings are the median of repeated runs after a warm-up (this machine's
timings vary from run to run); the figures are never asserted in the test suite.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import platform
import shutil
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import regensus  # noqa: E402
from regensus.io.fileio import write_json  # noqa: E402

RESULTS: list[dict] = []


def timeit(fn, repeat=7, warmup=1):
    """Median and best wall time of ``fn()`` [s] over ``repeat`` runs after ``warmup`` runs."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), min(times)


def record(name, value, unit, target, better="lower", **extra):
    ok = value <= target if better == "lower" else value >= target
    RESULTS.append(dict(name=name, value=value, unit=unit, target=target, better=better,
                        meets_target=bool(ok), **extra))
    cmp = "<=" if better == "lower" else ">="
    mark = "ok  " if ok else "MISS"
    print(f"  {mark} {name:58s} {value:12.4g} {unit:8s} (target {cmp} {target:g})", flush=True)


# --- issue 2: the closed form ------------------------------------------------------------------
def bench_harmonic():
    from regensus.output.verify import steady_state_ivp

    p = regensus.preset()
    f = np.linspace(0.5, 15, 1000)[:, None]
    cs = np.linspace(50, 3000, 1000)[None, :]
    grid = p.replace(c_s=cs)
    med, best = timeit(lambda: regensus.harmonic(grid, f), repeat=9)
    n = f.size * cs.size
    record("harmonic: points per second (1000 f x 1000 c_s, median)", n / med / 1e6,
           "M/s", 20.0, better="higher", best_rate=n / best / 1e6)
    one = p.replace(c_s=400.0)
    t_ivp, _ = timeit(lambda: steady_state_ivp(one, 1.0, 0.015, rtol=1e-8, atol=1e-12),
                      repeat=3, warmup=0)
    per_point = med / n
    record("harmonic: solve_ivp steady state per point / closed form per point",
           t_ivp / per_point, "x", 1.0, better="higher", ivp_seconds=t_ivp)


# --- issue 3: sensitivity ---------------------------------------------------------------------
def bench_sensitivity():
    p = regensus.preset()

    def oat_and_local():
        regensus.one_at_a_time(p)
        regensus.elasticities(p)

    med, _ = timeit(oat_and_local, repeat=7)
    record("sensitivity: OAT (5 x 5 x 1000) + 10 elasticities x 1000 f", med, "s", 0.2)
    med, _ = timeit(lambda: regensus.sobol(p, samples=1024, seed=0), repeat=3)
    record("sensitivity: Sobol N=1024, 5 params, 30 f, 3 outputs, CIs", med, "s", 5.0)


# --- issue 4: optimisation --------------------------------------------------------------------
def bench_optimize():
    from regensus.design import optimize as opt
    from regensus.design.objective import WEIGHT_PRESETS, Objective

    p = regensus.preset()
    w = WEIGHT_PRESETS["1hz"]
    bounds = {"c_s": (50.0, 3000.0)}

    def swarm():
        obj = Objective(p, 1.0, w)
        return opt.particle_swarm(obj, bounds, seed=0, **opt.PSO_DEFAULTS)

    med, _ = timeit(swarm, repeat=9)
    record("optimize: our swarm, 100 particles x 100 iterations", med * 1e3, "ms", 20.0)
    obj = Objective(p, 1.0, w)
    med_exact, _ = timeit(lambda: opt.optimize_exact(obj, bounds), repeat=15)
    record("optimize: exact one-variable optimum", med_exact * 1e3, "ms", 2.0)
    f = np.linspace(0.5, 15, 146)
    med_s, _ = timeit(lambda: regensus.schedule(p, f), repeat=3)
    record("optimize: damping schedule at 146 frequencies", med_s, "s", 0.5)
    _bench_pymoo_pso(p, w, med)
    try:
        import logging

        from pyswarms.single import GlobalBestPSO
    except ImportError:
        print("  (pyswarms not installed: no comparison)")
        return
    logging.getLogger("pyswarms").setLevel(logging.ERROR)
    obj = Objective(p, 1.0, w)

    def cost(x):
        J, v = obj(x)
        return J + 1e9 * v  # pyswarms has no feasibility rule: a penalty

    def theirs():
        s = GlobalBestPSO(n_particles=100, dimensions=1,
                          options={"c1": 2.0, "c2": 2.0, "w": 0.8},
                          bounds=(np.array([50.0]), np.array([3000.0])),
                          velocity_clamp=(-1475, 1475))
        return s.optimize(cost, iters=100, verbose=False)

    med_theirs, _ = timeit(theirs, repeat=3)
    best_cost, best_x = theirs()
    x_exact = opt.optimize_exact(Objective(p, 1.0, w), bounds).x_opt[0]
    record("optimize: pyswarms GlobalBestPSO time / ours", med_theirs / med, "x", 1.0,
           better="higher", pyswarms_ms=med_theirs * 1e3, pyswarms_c_s=float(best_x[0]),
           exact_c_s=x_exact)


def _bench_pymoo_pso(p, w, ours):
    """pymoo's PSO (maintained) at the paper's settings, on the same constrained objective."""
    import warnings

    from pymoo.algorithms.soo.nonconvex.pso import PSO
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    from regensus.design.objective import Objective

    obj = Objective(p, 1.0, w)

    class _Problem(Problem):
        def __init__(self):
            super().__init__(n_var=1, n_obj=1, n_ieq_constr=1, xl=np.array([50.0]),
                             xu=np.array([3000.0]))

        def _evaluate(self, X, out, *args, **kwargs):
            J, v = obj(X)
            out["F"] = J[:, None]
            out["G"] = v[:, None]

    def theirs():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return minimize(_Problem(), PSO(pop_size=100, w=0.8, c1=2.0, c2=2.0,
                                            adaptive=False), ("n_gen", 100), seed=0,
                            verbose=False)

    med, _ = timeit(theirs, repeat=3)
    res = theirs()
    record("optimize: pymoo PSO time / ours (same settings and objective)", med / ours, "x",
           1.0, better="higher", pymoo_ms=med * 1e3, pymoo_c_s=float(res.X[0]))


# --- issue 5: time domain and bench ------------------------------------------------------------
def bench_timedomain():
    from regensus.output.reproduce import FIG5_ROAD
    from regensus.roads.signals import parse_road

    p = regensus.preset().replace(c_s=400.0)
    segs = parse_road(FIG5_ROAD)
    med, _ = timeit(lambda: regensus.simulate(p, segs, dt=1e-3), repeat=7)
    record("time domain: 40 s linear simulation at 1 kHz (Fig. 5 road)", med * 1e3, "ms", 50.0)
    t = time.perf_counter()
    res = regensus.bench(regensus.preset(), regensus.Protocol())
    record("bench: 16 frequencies x 3 dampers with the supercapacitor (10 s each)",
           time.perf_counter() - t, "s", 60.0, energy_residual=res.energy_balance)


# --- issue 6: random roads ----------------------------------------------------------------------
def bench_random_road():
    from regensus.roads.iso8608 import CLASSES

    p = regensus.preset()
    med, _ = timeit(lambda: regensus.random_road(p, "C", speed=20.0, lines=10000), repeat=21)
    record("random road: one spectral evaluation, 10 000 lines", med * 1e3, "ms", 5.0)
    gd0 = np.array(list(CLASSES.values()))[:, None]
    v = np.linspace(5, 40, 50)[None, :]
    grid = p.replace(c_s=np.linspace(100, 3000, 100))
    med, _ = timeit(lambda: regensus.random_road(grid, None, speed=v, gd0=gd0), repeat=3)
    record("random road: map of 8 classes x 50 speeds x 100 dampers", med, "s", 2.0)


# --- the vehicle model layer ---------------------------------------------------------------------
def bench_model():
    full = regensus.model("full")
    f = np.geomspace(0.5, 15.0, 1000)[:, None]
    cs = np.linspace(500.0, 3000.0, 200)
    grid = full.replace(c_s_fl=cs, c_s_fr=cs)
    med, _ = timeit(lambda: regensus.harmonic(grid, f, amplitude=0.01, speed=20.0), repeat=3)
    record("general solver: 7-DOF full car, 1000 f x 200 c_s (points per second)",
           f.size * cs.size / med / 1e6, "M/s", 1.0, better="higher")
    med, _ = timeit(lambda: regensus.random_road(full, "C", speed=20.0, lines=10000), repeat=5)
    record("full-car random road: 10 000 lines, 4 inputs, isotropic coherence", med * 1e3, "ms",
           50.0)


# --- issue 7: the whole study -------------------------------------------------------------------
def bench_reproduce():
    import tempfile

    from regensus.output.reproduce import reproduce

    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        reproduce(Path(tmp) / "results", quiet=True)
        record("reproduce: the whole paper study, figures and reports", time.perf_counter() - t,
               "s", 20.0)


def bench_import():
    """``import regensus`` in a fresh interpreter (pandas and xarray stay lazy), and the
    labelled views of a 100 x 100 sweep."""
    import subprocess

    code = ("import time, sys; t = time.perf_counter(); import regensus; "
            "print(time.perf_counter() - t); "
            "print(int(any(m in sys.modules for m in ('pandas', 'xarray', 'matplotlib'))))")

    def once():
        out = subprocess.run([sys.executable, "-X", "frozen_modules=on", "-c", code],
                             capture_output=True, text=True, check=True).stdout.split()
        return float(out[0]), int(out[1])

    runs = [once() for _ in range(7)]
    heavy = max(r[1] for r in runs)
    record("import regensus (fresh interpreter; pandas, xarray, matplotlib not imported: "
           f"{'no' if heavy else 'yes'})", statistics.median(r[0] for r in runs), "s", 0.2)
    grid = regensus.sweep(regensus.preset(), np.linspace(0.5, 15, 100),
                          c_s=np.linspace(100, 3000, 100))
    ds = grid.to_xarray()  # first call imports xarray
    med, _ = timeit(lambda: grid.to_xarray())
    record(f"to_xarray of a 100 x 100 sweep ({len(ds.data_vars)} variables)", 1e3 * med, "ms",
           50.0)
    med, _ = timeit(lambda: grid.to_dataframe())
    record("to_dataframe of a 100 x 100 sweep", 1e3 * med, "ms", 100.0)


def bench_roads():
    """Trips over 1 km of profile at 10 mm spacing (quarter and full car, 20 m/s) and the ISO
    8608 classification of a 10 km profile."""
    from regensus.roads.profiles import realise_profile

    road1 = realise_profile("C", 1000.0, 0.01, seed=1, tracks=2)
    med, _ = timeit(lambda: regensus.drive("quarter", road1, speed=20.0), repeat=5)
    record("drive the quarter car over 1 km at 10 mm spacing (20 m/s)", med, "s", 0.2)
    med, _ = timeit(lambda: regensus.drive("full", road1, speed=20.0), repeat=3)
    record("drive the full car over 1 km at 10 mm spacing (20 m/s)", med, "s", 1.0)
    road10 = realise_profile("C", 10000.0, 0.05, seed=2)
    med, _ = timeit(lambda: regensus.classify(road10), repeat=5)
    record("classify a 10 km profile (ISO 8608, 0.05 m spacing)", med, "s", 1.0)


def bench_explore():
    """The supercapacitor-harvester exploration (examples/explore_supercap.toml's analysis,
    24 points at the default chunk) on a local cluster of 1 and of 2 worker processes; the
    clusters are started before the clock."""
    import logging
    import tempfile

    from distributed import Client, LocalCluster

    from regensus.design.explore import explore, spec_from_dict

    spec = spec_from_dict({  # the analysis of examples/explore_supercap.toml
        "model": {"name": "quarter"}, "space": {"c_s": [200.0, 2000.0], "R_m": [5.0, 20.0]},
        "sampling": {"method": "lhs", "samples": 24, "seed": 1},
        "analysis": {"kind": "timedomain", "load": "supercap",
                     "road": "sine:2:0.015:2,sine:8:0.005:2"},
        "outputs": {"keep": ["harvested_energy", "body_acc_rms"]}})
    runs = {}
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
        client = Client(cluster)
        try:
            from regensus.design.explore import run_chunk

            client.run(run_chunk, spec, 0, spec.points()[:1])  # warm: imports, first calls
            with tempfile.TemporaryDirectory() as tmp:
                t = time.perf_counter()
                r = explore(spec, Path(tmp) / "s.zarr", client=client)
                runs[workers] = (time.perf_counter() - t, r)
        finally:
            client.close()
            cluster.close()
    (t1, r1), (t2, _) = runs[1], runs[2]
    record("explore, supercap harvester: speed-up of 2 workers over 1", t1 / t2, "x", 1.7,
           better="higher")
    # the tasks' part of the run (after the store is made): its excess over the work itself
    overhead = r1["seconds"] / r1["task_seconds"] - 1
    record(f"explore: per-task overhead at the default chunk ({r1['chunk']} points, "
           f"{r1['task_seconds'] / r1['chunks']:.2f} s a task)", 100 * overhead, "%", 5.0)
    record("explore: single-worker rate, supercap harvester", r1["points"] / t1, "points/s",
           1.0, better="higher")
    from regensus.design.explore import evaluate_points, load_spec

    quarter = load_spec(HERE.parent / "examples" / "explore_quarter.toml")
    pts = quarter.points()
    med, _ = timeit(lambda: evaluate_points(quarter, pts), repeat=5)
    record("explore: harmonic metrics at 2 frequencies, one core, inside a task",
           pts.shape[0] / med, "points/s", 1e5, better="higher")


# --- issue 20: controlled suspensions -------------------------------------------------------
def bench_control():
    from regensus.response.control import controlled
    from regensus.response.control.spectral import closed_loop_spectral
    from regensus.roads.iso8608 import realise

    full = regensus.model("full")
    road = realise("C", speed=20.0, duration=60.0, sample_rate=1000.0, seed=1)
    med, best = timeit(lambda: controlled(full, road, "skyhook", speed=20.0), repeat=3)
    record("control: 60 s full car, skyhook at 1 kHz (median)", med, "s", 0.5, best=best)
    med, best = timeit(lambda: closed_loop_spectral(full, "C", speed=20.0, control="passive",
                                                    lines=10_000), repeat=7)
    record("control: spectral closed loop, full car, 10 000 lines", 1000 * med, "ms", 50.0,
           best=1000 * best)
    t = time.perf_counter()
    regensus.control("half", "C", speed=20.0, laws=("passive", "skyhook", "groundhook", "lqr"),
                     gains=10, seeds=3, duration=60.0)
    record("control compare: 4 laws x 10 gains x 3 seeds, half car, 60 s (1 process)",
           time.perf_counter() - t, "s", 60.0)


def bench_nonlinear():
    """1 km of class D road with potholes at 15 m/s, full car: with lift-off, stops and
    asymmetric dampers; and with stops that never engage (no event) beside the linear trip."""
    from regensus.roads.profiles import realise_profile

    road = realise_profile("D", 1000.0, 0.05, seed=3)
    holes = [f"flat:-0.08:0.8:0.4@{x}" for x in (150, 400, 700)]
    car = regensus.model("full", stop_gap=0.06, stop_gap_rebound=0.08, k_stop=1e5, c_stop=500.0,
                         c_s_rebound=3000.0)
    med, best = timeit(lambda: regensus.drive(car, road, speed=15.0, events=holes,
                                              tire_contact="unilateral"), repeat=3)
    record("nonlinear: 1 km class D, potholes, full car, lift-off and stops (15 m/s)", med,
           "s", 2.0, best=best)
    idle = regensus.model("full", stop_gap=0.5, k_stop=1e5)  # switched, but no event
    # a ratio of two timings: each the median of 9, interleaved, so that a busy spell of the
    # machine does not fall on one side only (one linear trip took 0.07 to 0.32 s in a row
    # here; medians of 3 run one after the other gave ratios of 0.8x to 2.3x in one hour)
    lin, quiet = [], []
    regensus.drive("full", road, speed=15.0, events=holes)  # warm
    regensus.drive(idle, road, speed=15.0, events=holes)
    for _ in range(9):
        lin.append(timeit(lambda: regensus.drive("full", road, speed=15.0, events=holes),
                          repeat=1, warmup=0)[0])
        quiet.append(timeit(lambda: regensus.drive(idle, road, speed=15.0, events=holes),
                            repeat=1, warmup=0)[0])
    lin, quiet = statistics.median(lin), statistics.median(quiet)
    record("nonlinear with no event / the linear drive, same road (full car)", quiet / lin,
           "x", 2.0, seconds=quiet, linear_seconds=lin)
    # the bench (RK45 on the laws): the paper's 48 points with a lifting tire, stops and an
    # asymmetric damper, beside the linear bench (our target: within 2x)
    rig = regensus.model("quarter", R_L=1.0, stop_gap=0.012, k_stop=2e5, c_stop=800.0,
                         c_s_rebound=1600.0)
    t = time.perf_counter()
    res = regensus.bench(rig, regensus.Protocol(), tire_contact="unilateral")
    nl = time.perf_counter() - t
    t = time.perf_counter()
    regensus.bench(rig.linearised(), regensus.Protocol())
    lin = time.perf_counter() - t
    record("nonlinear bench / the linear bench: 48 points, quarter car, lift-off, stops",
           nl / lin, "x", 2.0, seconds=nl, linear_seconds=lin,
           energy_residual=res.energy_balance)


def bench_identify():
    """A quarter-car fit of 4 parameters to the 48 synthetic bench points, with its intervals
    (4 starts), and with the profile likelihoods too."""
    data = HERE.parent / "examples" / "synthetic_identification.csv"
    fit = ("k_e", "k_f", "R_m", "k_t")
    med, best = timeit(lambda: regensus.identify("quarter", data, fit=fit, noise="1%",
                                                 profile=False), repeat=5)
    record("identify: 4 parameters, 48 points, intervals (4 starts)", med, "s", 2.0,
           best=best)
    med, best = timeit(lambda: regensus.identify("quarter", data, fit=fit, noise="1%"),
                       repeat=3)
    record("identify: the same with the profile likelihoods", med, "s", 10.0, best=best)


# --- issue 23: the app in the browser ------------------------------------------------------
def _browser(pw):
    import shutil

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    return pw.chromium.launch(executable_path=exe, args=[
        "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"])


def _latency(page, name, value):
    """Seconds from sending a slider's typed value to the page showing the new power."""
    before = page.inner_text(".p-load")
    box = page.locator(f".slider-{name} input.bk-input").first
    box.fill(str(value))
    t = time.perf_counter()
    box.press("Enter")
    while page.inner_text(".p-load") == before:
        page.wait_for_timeout(2)
    return time.perf_counter() - t


def bench_app():
    """A slider's change to the updated page in headless Chromium (the quarter car's harmonic
    response and random road; the full car's), and a store of 100 000 points opened in the
    store view, through the same browser driver as the tests."""
    import tempfile

    from playwright.sync_api import sync_playwright

    from regensus.app import free_port, serve, url
    from regensus.cli import main as cli

    folder = Path(tempfile.mkdtemp(prefix="regensus-bench-app-"))
    spec = folder / "big.toml"
    spec.write_text((HERE.parent / "examples" / "explore_quarter.toml").read_text()
                    .replace("samples = 2000", "samples = 100000"))
    with contextlib.redirect_stdout(io.StringIO()):
        cli(["explore", "run", str(spec), "--out", str(folder / "big.zarr"), "--workers", "2"])
    port = free_port()
    server = serve([], port=port, threaded=True)
    big_port = free_port()
    big = serve([folder / "big.zarr"], port=big_port, threaded=True)
    time.sleep(2)
    try:
        with sync_playwright() as pw:
            browser = _browser(pw)
            page = browser.new_page()
            page.goto(url("127.0.0.1", port))
            page.wait_for_selector(".p-load", timeout=120_000)
            _latency(page, "R_L", 5)  # the first: compiled kernels and caches warm
            quarter = [_latency(page, "c_s", 800 + 10 * k) for k in range(9)]
            record("app: slider to updated page, quarter car (median of 9)",
                   1e3 * statistics.median(quarter), "ms", 200.0,
                   best=1e3 * min(quarter))
            page.locator(".bk-input-group select").first.select_option("full")
            page.wait_for_timeout(3000)
            _latency(page, "R_L", 5)
            full = [_latency(page, "c_s", 800 + 10 * k) for k in range(9)]
            record("app: slider to updated page, full car's random road (median of 9)",
                   1e3 * statistics.median(full), "ms", 500.0, best=1e3 * min(full))
            t = time.perf_counter()
            page2 = browser.new_page()
            page2.goto(url("127.0.0.1", big_port))  # a store given, the app opens on it
            page2.locator(".regensus-pick").wait_for(timeout=120_000)
            page2.locator(".bk-Canvas >> visible=true").first.wait_for(timeout=120_000)
            record("app: a store of 100 000 points opened in the store view",
                   time.perf_counter() - t, "s", 3.0)
            browser.close()
    finally:
        server.stop()
        big.stop()
        shutil.rmtree(folder, ignore_errors=True)


BENCHES = {"import": bench_import, "roads": bench_roads, "harmonic": bench_harmonic,
           "sensitivity": bench_sensitivity,
           "optimize": bench_optimize, "timedomain": bench_timedomain,
           "random_road": bench_random_road, "model": bench_model, "explore": bench_explore,
           "control": bench_control, "nonlinear": bench_nonlinear,
           "identify": bench_identify, "app": bench_app,
           "reproduce": bench_reproduce}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("only", nargs="*", help=f"benchmarks to run: {', '.join(BENCHES)}")
    args = ap.parse_args(argv)
    names = args.only or list(BENCHES)
    print(f"regensus {regensus.__version__} benchmarks on {platform.machine()}, "
          f"Python {platform.python_version()}, NumPy {np.__version__}")
    for name in names:
        print(f"[{name}]", flush=True)
        BENCHES[name]()
    write_json(HERE / "results.json", dict(
        machine=platform.machine(), python=platform.python_version(), numpy=np.__version__,
        results=RESULTS))
    missed = [r["name"] for r in RESULTS if not r["meets_target"]]
    print(f"{len(RESULTS) - len(missed)} of {len(RESULTS)} figures meet their targets; "
          f"written to {HERE / 'results.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
