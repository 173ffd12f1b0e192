"""``regensus reproduce``: the paper's study end to end on one parameter set.

Every number written is computed in the run; the paper's values stand beside ours with the
difference and the reading used. The output folder is built under a temporary name and swapped
in only when complete, so a failed run leaves the previous results intact.
"""

from __future__ import annotations

import importlib.metadata
import platform
import sys
import time
from pathlib import Path

import numpy as np

from . import plots
from .fileio import atomic_directory, write_csv, write_json
from .harmonic import harmonic_response
from .params import Params, preset
from .tire import tire_damping

#: the Fig. 5 road: four 10 s sine segments with the paper's amplitudes; the frequencies (not
#: given in the paper) are ours: the body resonance, a mid frequency in the 15 mm band, the wheel
#: resonance and a high frequency in the 5 mm band (Sec. 5's bands)
FIG5_ROAD = "sine:1:0.015:10,sine:4:0.015:10,sine:10:0.005:10,sine:13:0.005:10"
#: seconds per bench point in ``reproduce`` (``regensus bench`` defaults to 10 s)
REPRODUCE_BENCH_DURATION = 6.0


def _versions() -> dict:
    out = {"python": platform.python_version()}
    for pkg in ("regensus", "numpy", "scipy", "matplotlib", "SALib", "numba", "pymoo"):
        try:
            out[pkg] = importlib.metadata.version(pkg)
        except importlib.metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def headline(name, paper, computed, unit, note):
    diff = None if paper is None or computed is None else computed - paper
    return {"paper": paper, "computed": computed, "difference": diff, "unit": unit, "note": note}


class Progress:
    """One line per step on stderr, with the elapsed time."""

    def __init__(self, total: int, quiet: bool = False):
        self.total, self.done, self.t0, self.quiet = total, 0, time.perf_counter(), quiet

    def step(self, what: str):
        self.done += 1
        if not self.quiet:
            print(f"[{self.done}/{self.total}] {what} ({time.perf_counter() - self.t0:.1f} s)",
                  file=sys.stderr, flush=True)


def reproduce(out_dir: str | Path = "results", params: Params | None = None, seed: int = 0,
              quiet: bool = False) -> dict:
    """Run the study; write figures, CSV, ``summary.json`` and reports into ``out_dir``.

    Returns the summary dict (also written as ``summary.json``).
    """
    t0 = time.perf_counter()
    p = params if params is not None else preset("paper")
    steps = [_model, _sensitivity, _optimisation, _time_domain, _bench]
    prog = Progress(len(steps), quiet)
    summary: dict = {"seed": seed, "parameters": p.to_dict(), "versions": _versions(),
                     "headline": {}, "claims": {}, "files": []}
    with atomic_directory(out_dir) as tmp:
        for step in steps:
            step(p, tmp, summary, seed)
            prog.step(step.__doc__.splitlines()[0])
        summary["run_time_s"] = time.perf_counter() - t0
        summary["files"] = sorted(str(f.relative_to(tmp)) for f in tmp.rglob("*") if f.is_file())
        summary["files"].append("summary.json")
        write_json(tmp / "summary.json", summary)
    return summary


def _model(p: Params, out: Path, summary: dict, seed: int):
    """Model: tire law (Fig. 1), c_eq and the headline efficiencies."""
    f = np.linspace(p.f_min, p.f_max, 500)
    ct = tire_damping(f, p.alpha, p.beta, p.f_min, p.f_max)
    ct10 = float(tire_damping(10.0, p.alpha, p.beta, p.f_min, p.f_max))
    write_csv(out / "fig1_tire_damping.csv", {"frequency [Hz]": f, "c_t [N·s/m]": ct})
    plots.save(plots.tire_damping_figure(f, ct, 10.0, 382.0, ct10, (p.f_min, p.f_max)),
               out / "fig1_tire_damping.png")
    h = summary["headline"]
    h["c_eq"] = headline("c_eq", 479.97, float(p.c_eq), "N·s/m",
                         "k_e k_f / (R_m + R_L), Eq. (3.1); READING.md gives 479.97 for Table 1")
    h["c_t_10hz"] = headline("c_t_10hz", 382.0, ct10, "N·s/m",
                             "Eq. (2.1) at 10 Hz; the paper's text says 'approximately 382' "
                             "(READING.md item 1): we use the equation")
    e1 = float(harmonic_response(p.replace(c_s=400.0), 1.0, 0.015).eta)
    e10 = float(harmonic_response(p.replace(c_s=500.0), 10.0, 0.015).eta)
    h["eta_1hz_cs400"] = headline("eta_1hz_cs400", 0.53, e1, "1",
                                  "Eq. (3.6), f = 1 Hz, c_s = 400 N·s/m, Z = 0.015 m")
    h["eta_10hz_cs500"] = headline("eta_10hz_cs500", 0.39, e10, "1",
                                   "Eq. (3.6), f = 10 Hz, c_s = 500 N·s/m, Z = 0.015 m, c_t from "
                                   "Eq. (2.1) (246.5 N·s/m)")


def _sensitivity(p: Params, out: Path, summary: dict, seed: int):
    """Sensitivity: Fig. 3 (one at a time), exact elasticities, Sobol indices, the claims."""
    from . import sensitivity as sens

    oat = sens.one_at_a_time(p)
    local = sens.local_elasticities(p)
    sob = sens.sobol_indices(p, samples=1024, seed=seed)
    write_csv(out / "fig3_oat.csv", oat.columns())
    write_csv(out / "elasticity.csv", local.columns())
    write_csv(out / "sobol.csv", sob.columns(), header_comment=[f"seed {seed}, N {sob.samples}"])
    plots.save(plots.oat_figure(oat), out / "fig3_oat.png")
    plots.save(plots.elasticity_heatmap(local), out / "elasticity_heatmap.png")
    plots.save(plots.sobol_figure(sob), out / "sobol_indices.png")
    claims = sens.paper_claims(oat, local)
    summary["claims"] = {k: {"claim": v["claim"], "holds": v["holds"], "evidence": v["evidence"]}
                         for k, v in claims["claims"].items()}
    summary["sensitivity"] = {"ranking_low": claims["ranking_low"],
                              "ranking_high": claims["ranking_high"],
                              "bands_hz": claims["bands_hz"],
                              "sobol_samples": sob.samples, "sobol_seed": seed}


def _optimisation(p: Params, out: Path, summary: dict, seed: int):
    """Optimisation: Fig. 4 (swarm and exact optimum at 1 and 10 Hz), schedule, Pareto front."""
    from . import optimize as opt
    from . import pareto
    from .objective import WEIGHT_PRESETS

    cs = np.linspace(50.0, 3000.0, 600)
    panels, results = [], {}
    cases = ((1.0, "1hz", 0.015, "body_acc_rms", 400.0, 0.53),
             (10.0, "10hz", 0.015, "tire_load_rms", 500.0, 0.39),
             (10.0, "10hz", 0.005, "tire_load_rms", 500.0, 0.39))
    for f, preset_name, amp, metric, paper_cs, paper_eta in cases:
        key = f"{f:g}hz_{amp * 1000:g}mm"
        pso = opt.optimize(p, f, WEIGHT_PRESETS[preset_name], "ratio", "pso", seed=seed,
                           amplitude=amp)
        alt = opt.optimize(p, f, WEIGHT_PRESETS[preset_name], "deficit", "exact", amplitude=amp)
        results[key] = {"ratio_pso": pso.to_dict(), "deficit_exact": alt.to_dict()}
        if amp == 0.005:
            continue  # Fig. 4 is drawn at the paper's 15 mm; the 5 mm case is in the summary
        r = harmonic_response(p.replace(c_s=cs), f, amp)
        limit = (4.0 if metric == "body_acc_rms" else 3000.0) / np.sqrt(2)
        label = ("RMS body acceleration [m/s²]" if metric == "body_acc_rms"
                 else "RMS tire dynamic load [N]")
        write_csv(out / f"fig4_{f:g}hz.csv", {"c_s [N·s/m]": cs, "eta [1]": r.eta,
                                             f"{metric} [{r.UNITS[metric]}]": getattr(r, metric)})
        panels.append(dict(c_s=cs, eta=r.eta, metric=getattr(r, metric), metric_label=label,
                           limit_rms=limit, limit_label="constraint (peak limit / √2)",
                           c_opt=pso.c_s_exact if pso.feasible else None, c_pso=pso.c_s_opt,
                           paper_cs=paper_cs, paper_eta=paper_eta,
                           title=f"({'a' if f == 1 else 'b'}) {f:g} Hz, Z = {amp * 1000:g} mm"
                           + ("" if pso.feasible else " - infeasible")))
    plots.save(plots.fig4_figure(panels), out / "fig4_damper.png")
    sched = opt.damping_schedule(p, np.linspace(0.5, 15.0, 146), WEIGHT_PRESETS["1hz"])
    write_csv(out / "damping_schedule.csv", sched.columns())
    plots.save(plots.schedule_figure(sched), out / "damping_schedule.png")
    front = pareto.pareto_front_1d(p, 1.0)
    write_csv(out / "pareto_1hz.csv", front.columns())
    plots.save(plots.pareto_figure(front, "Pareto front over c_s at 1 Hz (exact)"),
               out / "pareto_1hz.png")
    summary["optimisation"] = results
    h = summary["headline"]
    one = results["1hz_15mm"]["ratio_pso"]
    ten = results["10hz_15mm"]["ratio_pso"]
    ten5 = results["10hz_5mm"]["ratio_pso"]
    h["c_s_opt_1hz"] = headline("c_s_opt_1hz", 400.0, one["c_s_exact"], "N·s/m",
                                f"exact optimum of the 'ratio' form (Table 2, 1 Hz weights), "
                                f"Z = 15 mm; the swarm found {one['c_s_opt']:.2f} "
                                f"(gap {one['gap']:.1e}); 'deficit' form: "
                                f"{results['1hz_15mm']['deficit_exact']['c_s_opt']:.1f}")
    h["c_s_opt_10hz"] = headline(
        "c_s_opt_10hz", 500.0, ten5["c_s_exact"], "N·s/m",
        f"exact optimum of the 'ratio' form (Table 2, 10 Hz weights) at Z = 5 mm (bench "
        f"protocol): at 15 mm no damper in 50-3000 N·s/m meets Eq. (4.2) (least violation "
        f"{ten['violation']:.2f} at c_s = {ten['c_s_opt']:.0f}; READING.md item 4)")
    h["eta_1hz_opt"] = headline("eta_1hz_opt", 0.53, one["eta"], "1",
                                "eta at our 1 Hz optimum (the paper: 53 % at 400)")
    h["eta_10hz_opt"] = headline("eta_10hz_opt", 0.39, ten5["eta"], "1",
                                 "eta at our 10 Hz optimum, Z = 5 mm (the paper: 39 % at 500)")
    r400 = harmonic_response(p.replace(c_s=400.0), 10.0, 0.015)
    r500 = harmonic_response(p.replace(c_s=500.0), 10.0, 0.015)
    h["tire_load_penalty_400_vs_500"] = headline(
        "tire_load_penalty_400_vs_500", 0.0006,
        float(r400.tire_load_rms / r500.tire_load_rms - 1), "1",
        "relative rise of the RMS tire dynamic load at 10 Hz when 400 is chosen over 500 "
        "(the paper: 0.06 %)")


def _time_domain(p: Params, out: Path, summary: dict, seed: int):
    """Time domain: Fig. 5, the paper's four-segment road with the optimal damper."""
    from .road import parse_road
    from .timedomain import simulate_segments

    sim = simulate_segments(p.replace(c_s=400.0), parse_road(FIG5_ROAD), dt=1e-3)
    step = 5  # the CSV at 200 Hz keeps the file small; the figure uses every sample
    write_csv(out / "fig5_time_domain.csv", {
        "t [s]": sim.t[::step], "z_g [m]": sim.z_g[::step],
        "body_acc [m/s^2]": sim.body_acc[::step], "tire_load [N]": sim.tire_load[::step]})
    plots.save(plots.fig5_figure(sim), out / "fig5_time_domain.png")
    e = sim.energy_totals()
    summary["time_domain"] = {
        "road": FIG5_ROAD, "c_s": 400.0,
        "segments": [{k: s[k] for k in ("frequency", "amplitude", "c_t", "body_acc_rms",
                                        "tire_load_rms", "eta", "harmonic_body_acc_rms",
                                        "harmonic_tire_load_rms", "harmonic_eta", "settled")}
                     for s in sim.segments],
        "energy": e, "energy_balance_relative": e["balance_residual"] / e["e_in"]}


def _bench(p: Params, out: Path, summary: dict, seed: int):
    """Bench: Fig. 7 with the supercapacitor, Fig. 8 linear model against the bench."""
    from dataclasses import replace

    from .bench import Protocol, run_bench

    proto = replace(Protocol(), duration=REPRODUCE_BENCH_DURATION)
    res = run_bench(p, proto)
    write_csv(out / "fig7_bench.csv", res.columns())
    plots.save(plots.fig7_figure(res), out / "fig7_bench.png")
    rows = [{**r, "body_acc_rms_ref": r["body_acc_rms_linear"],
             "tire_load_rms_ref": r["tire_load_rms_linear"]} for r in res.rows]
    plots.save(plots.fig8_figure(rows), out / "fig8_linear_vs_bench.png")
    summary["bench"] = {"protocol": proto.to_dict(), "findings": res.findings(),
                        "energy_balance": res.energy_balance}
