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

from ..io.fileio import atomic_directory, write_csv, write_json
from ..io.glossary import unit
from ..model.closed_form import SQRT2
from ..model.params import Params, preset
from ..response.harmonic import harmonic
from . import plots
from .units import with_units_map

__all__ = [
    "reproduce",
    "headline",
    "Progress",
]


#: the Fig. 5 road: four 10 s sine segments with the paper's amplitudes; the frequencies (not
#: given in the paper) are ours: the body resonance, a mid frequency in the 15 mm band, the wheel
#: resonance and a high frequency in the 5 mm band (Sec. 5's bands)
FIG5_ROAD = "sine:1:0.015:10,sine:4:0.015:10,sine:10:0.005:10,sine:13:0.005:10"
#: seconds per bench point in ``reproduce`` (``regensus bench`` defaults to 10 s)
REPRODUCE_BENCH_DURATION = 6.0
#: the time domain's books in the summary
ENERGY_BOOKS = ("e_in", "e_in_jumps", "e_cs", "e_ct", "e_out", "stored_change", "e_electric",
                "e_joule", "e_load", "magnetic_change", "balance_residual",
                "electrical_residual")


def _versions() -> dict:
    out = {"python": platform.python_version()}
    for pkg in ("regensus", "numpy", "scipy", "matplotlib", "SALib", "numba", "pymoo"):
        try:
            out[pkg] = importlib.metadata.version(pkg)
        except importlib.metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def headline(paper, computed, unit, note):
    """A headline number: the paper's value, ours, the difference and the reading used.

    Parameters
    ----------
    paper : float or None
        The paper's number.
    computed : float
        Ours.
    unit : str
        Their unit.
    note : str
        The reading used.

    Returns
    -------
    dict
    """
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
              quiet: bool = False, measured: str | Path | None = None) -> dict:
    """Run the study; write figures, CSV, ``summary.json`` and reports into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Output folder; replaced only when the whole run has succeeded.
    params : Params, optional
        Parameter set (default: the paper's Table 1).
    seed : int
        Seed of every random method (Sobol sampling and bootstrap, the swarm).
    quiet : bool
        No progress lines on stderr.
    measured : path, optional
        Measured bench results (see :mod:`regensus.response.measured`) to set against the simulation
        in Fig. 8.

    Returns the summary dict (also written as ``summary.json``).

    Returns
    -------
    dict
        The summary (also written as ``summary.json``).
    """
    t0 = time.perf_counter()
    target = Path(out_dir)
    if target.exists() and (not target.is_dir() or (any(target.iterdir())
                                                   and not (target / "summary.json").exists())):
        from ..io.errors import RegensusInputError

        raise RegensusInputError(
            f"--out {str(target)!r} exists and is not a regensus results folder (no "
            "summary.json): reproduce replaces its folder whole, so give a new or empty one")
    p = params if params is not None else preset("paper")
    meas = None
    if measured is not None:
        from ..response.measured import load_measured
        from ..response.protocol import Protocol

        meas = load_measured(measured, Protocol().amplitude)  # validated before any work
    steps = [_model, _sensitivity, _optimisation, _time_domain, _bench, _random_road]
    prog = Progress(len(steps), quiet)
    summary: dict = {"seed": seed, "parameters": p.to_dict(), "versions": _versions(),
                     "headline": {}, "claims": {}, "readings": {}, "figures": [], "files": [],
                     "measured": None if meas is None else meas.source}
    from . import report

    with atomic_directory(out_dir) as tmp:
        for step in steps:
            step(p, tmp, summary, seed, meas)
            prog.step(step.__doc__.splitlines()[0])
        summary["run_time_s"] = time.perf_counter() - t0
        report.write_reports(tmp, summary)
        summary["files"] = sorted(str(f.relative_to(tmp)) for f in tmp.rglob("*") if f.is_file())
        summary["files"].append("summary.json")
        write_json(tmp / "summary.json", with_units_map(summary))
    return summary


def _figure(summary, out, fig, name, caption, section):
    """Save a figure and register it for the reports."""
    plots.save(fig, out / name)
    summary["figures"].append({"file": name, "caption": caption, "section": section})


def _reading(summary, number, computed: str, values: dict | None = None):
    """What we computed for docs/model.md item ``number``."""
    summary["readings"][str(number)] = {"computed": computed, "values": values or {}}


def _model(p: Params, out: Path, summary: dict, seed: int, meas=None):
    """Model: tire law (Fig. 1), c_eq and the headline efficiencies."""
    f = np.linspace(p.f_min, p.f_max, 500)
    ct = p.tire_damping(f)
    ct10 = float(p.tire_damping(10.0))
    write_csv(out / "fig1_tire_damping.csv", {"frequency [Hz]": f, "c_t [N·s/m]": ct})
    _figure(summary, out, plots.tire_damping_figure(f, ct, 10.0, 382.0, ct10, (p.f_min, p.f_max)),
            "fig1_tire_damping.png", "Fig. 1: tire damping c_t = alpha f^beta, Eq. (2.1), with "
            "the law's value and the paper's 'approximately 382' at 10 Hz", "model")
    h = summary["headline"]
    h["c_eq"] = headline(479.97, float(p.c_eq), "N·s/m",
                         "k_e k_f / (R_m + R_L), Eq. (3.1); Table 1 gives 479.97")
    h["c_t_10hz"] = headline(382.0, ct10, "N·s/m",
                             "Eq. (2.1) at 10 Hz; the paper's text says 'approximately 382' "
                             "(reading 1 of docs/model.md): we use the equation")
    e1 = float(harmonic(p.replace(c_s=400.0), 1.0, amplitude=0.015).eta)
    e10 = float(harmonic(p.replace(c_s=500.0), 10.0, amplitude=0.015).eta)
    h["eta_1hz_cs400"] = headline(0.53, e1, "1",
                                  "Eq. (3.6), f = 1 Hz, c_s = 400 N·s/m, Z = 0.015 m")
    h["eta_10hz_cs500"] = headline(0.39, e10, "1",
                                   "Eq. (3.6), f = 10 Hz, c_s = 500 N·s/m, Z = 0.015 m, c_t from "
                                   "Eq. (2.1) (246.5 N·s/m)")
    e10_text = float(harmonic(p.replace(c_s=500.0, alpha=382.0 / 10 ** p.beta), 10.0,
                              amplitude=0.015).eta)
    _reading(summary, 1, f"Eq. (2.1) gives c_t(10 Hz) = {ct10:.2f} N·s/m, not 382. We use the "
             f"equation: eta(10 Hz, c_s = 500) = {e10:.4f}; with the text's 382 it would be "
             f"{e10_text:.4f} (the paper: 0.39).",
             {"c_t_10hz_law": ct10, "eta_10hz_cs500_law": e10, "eta_10hz_cs500_text_ct": e10_text})
    # Eq. (3.3)'s repeated row: we solve Eq. (3.2) by Eq. (3.4); check against the model
    # layer's general solve, which assembles Eq. (3.2) from the quarter car's elements
    fq = np.linspace(p.f_min, p.f_max, 200)
    r = harmonic(p, fq)
    zs, zt = r.X[:, 0], r.X[:, 1]  # the closed form's Eq. (3.3) amplitudes
    z = harmonic(p, fq, amplitude=r.amplitude, solver="general").X
    dev = float(max(np.max(np.abs(zs / z[:, 0] - 1)), np.max(np.abs(zt / z[:, 1] - 1))))
    bal = float(np.max(np.abs(r.p_in / (r.p_cs + r.p_ct + r.p_out) - 1)))
    _reading(summary, 5, f"The closed form (Eq. 3.4, real form) agrees with a direct complex "
             f"solve of Eq. (3.2), assembled from the model's elements, to {dev:.1e} relative "
             f"over {p.f_min:g}-{p.f_max:g} Hz; the "
             f"road's power equals the three dissipations to {bal:.1e}.",
             {"max_relative_deviation": dev, "max_power_balance_error": bal})
    # the coil closed on itself (paper) against a matched load R_L = R_m
    base = harmonic(p.replace(c_s=400.0), 1.0, amplitude=0.015)
    matched = harmonic(p.replace(c_s=400.0, R_L=p.R_m), 1.0, amplitude=0.015)
    _reading(summary, 6, f"With the paper's c_eq (R_L = 0) all of P_out = {base.p_out:.3f} W "
             f"heats the coil (p_load = 0). With a matched load R_L = R_m = {p.R_m:g} Ω at 1 Hz, "
             f"c_s = 400: c_eq = {matched.c_eq['motor']:.1f} N·s/m, eta = {matched.eta:.3f}, "
             f"p_load = {matched.p_load:.3f} W of P_out = {matched.p_out:.3f} W (k_e/k_f = "
             f"{p.electric_share:.3f} of it is electrical).",
             {"p_out_short": float(base.p_out), "eta_matched": float(matched.eta),
              "p_load_matched": float(matched.p_load), "p_out_matched": float(matched.p_out)})


def _sensitivity(p: Params, out: Path, summary: dict, seed: int, meas=None):
    """Sensitivity: Fig. 3 (one at a time), exact elasticities, Sobol indices, the claims."""
    from ..design import sensitivity as sens

    oat = sens.one_at_a_time(p)
    local = sens.elasticities(p)
    sob = sens.sobol(p, samples=1024, seed=seed, outputs=("eta",))
    write_csv(out / "fig3_oat.csv", oat.columns())
    write_csv(out / "elasticity.csv", local.columns())
    write_csv(out / "sobol.csv", sob.columns(), notes=[f"seed {seed}, N {sob.samples}"],
              meta={"seed": seed, "samples": sob.samples})
    _figure(summary, out, plots.oat_figure(oat), "fig3_oat.png",
            "Fig. 3: eta against frequency at five levels (-40 % to +40 %) of each structural "
            "parameter", "sensitivity")
    _figure(summary, out, plots.elasticity_heatmap(local), "elasticity_heatmap.png",
            "Exact local elasticities (p / eta) d eta / dp of every parameter over frequency "
            "(complex step)", "sensitivity")
    _figure(summary, out, plots.sobol_figure(sob, max_panels=8), "sobol_indices.png",
            f"Sobol first-order and total indices of eta, ±20 % ranges, N = {sob.samples}, "
            f"seed {seed}, 95 % bootstrap intervals", "sensitivity")
    claims = sens.paper_claims(oat, local)
    summary["claims"] = {k: {"claim": v["claim"], "holds": v["holds"], "evidence": v["evidence"]}
                         for k, v in claims["claims"].items()}
    summary["sensitivity"] = {"ranking_low": claims["ranking_low"],
                              "ranking_high": claims["ranking_high"],
                              "bands_hz": claims["bands_hz"],
                              "sobol_samples": sob.samples, "sobol_seed": seed}


def _optimisation(p: Params, out: Path, summary: dict, seed: int, meas=None):
    """Optimisation: Fig. 4 (swarm and exact optimum at 1 and 10 Hz), schedule, Pareto front."""
    from ..design import optimize as opt
    from ..design import pareto
    from ..design.objective import WEIGHT_PRESETS, Constraints
    from ..design.schedule import schedule

    cs = np.linspace(50.0, 3000.0, 600)
    panels, results = [], {}
    cases = ((1.0, "1hz", 0.015, "body_acc_rms", 400.0, 0.53),
             (10.0, "10hz", 0.015, "tire_load_rms", 500.0, 0.39),
             (10.0, "10hz", 0.005, "tire_load_rms", 500.0, 0.39))
    for f, preset_name, amp, _metric, _paper_cs, _paper_eta in cases:
        key = f"{f:g}hz_{amp * 1000:g}mm"
        pso = opt.optimize(p, f, weights=WEIGHT_PRESETS[preset_name], form="ratio",
                           method="pso", seed=seed, amplitude=amp)
        alt = opt.optimize(p, f, weights=WEIGHT_PRESETS[preset_name], form="deficit",
                           method="exact", amplitude=amp)
        results[key] = {"ratio_pso": pso, "deficit_exact": alt}
    ten5_opt = results["10hz_5mm"]["ratio_pso"].c_s_exact
    for f, _preset, amp, metric, paper_cs, paper_eta in cases:
        if amp == 0.005:
            continue  # Fig. 4 is drawn at the paper's 15 mm; the 5 mm optimum is marked on (b)
        pso = results[f"{f:g}hz_{amp * 1000:g}mm"]["ratio_pso"]
        r = harmonic(p.replace(c_s=cs), f, amplitude=amp)
        paper = Constraints()  # Eq. (4.2)'s limits, peaks: their RMS on the plot
        limit = (paper.body_acc_peak if metric == "body_acc_rms"
                 else paper.tire_load_peak) / SQRT2
        label = ("RMS body acceleration [m/s²]" if metric == "body_acc_rms"
                 else "RMS tire dynamic load [N]")
        write_csv(out / f"fig4_{f:g}hz.csv", {"c_s [N·s/m]": cs, "eta [1]": r.eta,
                                             f"{metric} [{unit(metric)}]": getattr(r, metric)})
        panels.append(dict(c_s=cs, eta=r.eta, metric=getattr(r, metric), metric_label=label,
                           limit_rms=limit, limit_label="constraint (peak limit / √2)",
                           c_opt=pso.c_s_exact if pso.feasible else None, c_pso=pso.c_s_opt,
                           paper_cs=paper_cs, paper_eta=paper_eta,
                           c_headline=None if f == 1 else ten5_opt,
                           headline_label=f"the 5 mm optimum, {ten5_opt:.1f} (marked only: "
                                          "the curves are at 15 mm)",
                           title=f"({'a' if f == 1 else 'b'}) {f:g} Hz, Z = {amp * 1000:g} mm"
                           + ("" if pso.feasible else ": no damper meets the constraint")))
    results = {k: {name: r.to_dict() for name, r in v.items()} for k, v in results.items()}
    _figure(summary, out, plots.fig4_figure(panels), "fig4_damper.png",
            "Fig. 4: eta and RMS body acceleration (1 Hz) / RMS tire dynamic load (10 Hz) against "
            "c_s at Z = 15 mm, with our exact and swarm optima and the paper's values",
            "optimisation")
    sched = schedule(p, np.linspace(0.5, 15.0, 146), weights=WEIGHT_PRESETS["1hz"])
    write_csv(out / "damping_schedule.csv", sched.columns())
    _figure(summary, out, plots.schedule_figure(sched), "damping_schedule.png",
            "Damping by frequency: the exact optimal c_s*(f) with Table 2's 1 Hz weights, bench "
            "amplitudes (15 mm to 7 Hz, 5 mm above)", "optimisation")
    front = pareto.pareto_front(p, 1.0)
    write_csv(out / "pareto_1hz.csv", front.columns())
    _figure(summary, out, plots.pareto_figure(front, "Pareto front over c_s at 1 Hz (exact)"),
            "pareto_1hz.png", "Pareto front of (eta, RMS body acceleration, RMS tire load) over "
            "c_s at 1 Hz, every non-dominated grid point", "optimisation")
    printed = opt.optimize(p, 1.0, weights=WEIGHT_PRESETS["1hz"], form="printed",
                           method="exact")
    _reading(summary, 2, f"Minimised as printed (J = r1 eta^2 + ...), Eq. (4.1) drives eta down: "
             f"its 1 Hz optimum is c_s = {printed.c_s_opt:.0f} N·s/m with eta = "
             f"{printed.eta:.3f}. Our default 'ratio' form (terms normalised at c_s = 1000, high "
             f"eta rewarded) gives {results['1hz_15mm']['ratio_pso']['c_s_exact']:.2f} N·s/m "
             f"(eta {results['1hz_15mm']['ratio_pso']['eta']:.3f}); the 'deficit' form "
             f"{results['1hz_15mm']['deficit_exact']['c_s_opt']:.2f}.",
             {"printed_c_s_opt": printed.c_s_opt, "printed_eta": printed.eta})
    summary["optimisation"] = results
    h = summary["headline"]
    one = results["1hz_15mm"]["ratio_pso"]
    ten = results["10hz_15mm"]["ratio_pso"]
    ten5 = results["10hz_5mm"]["ratio_pso"]
    h["c_s_opt_1hz"] = headline(400.0, one["c_s_exact"], "N·s/m",
                                f"exact optimum of the 'ratio' form (Table 2, 1 Hz weights), "
                                f"Z = 15 mm; the swarm found {one['c_s_opt']:.2f} "
                                f"(gap {one['gap']:.1e}); 'deficit' form: "
                                f"{results['1hz_15mm']['deficit_exact']['c_s_opt']:.1f}")
    h["c_s_opt_10hz"] = headline(500.0, ten5["c_s_exact"], "N·s/m",
        f"exact optimum of the 'ratio' form (Table 2, 10 Hz weights) at Z = 5 mm (bench "
        f"protocol): at 15 mm no damper in 50-3000 N·s/m meets Eq. (4.2) (least violation "
        f"{ten['violation']:.2f} at c_s = {ten['c_s_opt']:.0f}; reading 4 of docs/model.md)")
    h["eta_1hz_opt"] = headline(0.53, one["eta"], "1",
                                "eta at our 1 Hz optimum (the paper: 53 % at 400)")
    h["eta_10hz_opt"] = headline(0.39, ten5["eta"], "1",
                                 "eta at our 10 Hz optimum, Z = 5 mm (the paper: 39 % at 500)")
    grid = harmonic(p.replace(c_s=np.linspace(50.0, 3000.0, 600)), 10.0, amplitude=0.015)
    _reading(summary, 4, f"At 10 Hz and 15 mm the tire dynamic load amplitude is at least "
             f"{grid.tire_load_peak.min():.0f} N (> 3000) and the body acceleration at least "
             f"{grid.body_acc_peak.min():.2f} m/s² (> 4) for every c_s in 50-3000 N·s/m: the "
             f"problem is reported infeasible (least violation {ten['violation']:.2f}). At the "
             f"bench's 5 mm it is feasible: c_s* = {ten5['c_s_exact']:.1f} N·s/m.",
             {"min_tire_load_peak_15mm": float(grid.tire_load_peak.min()),
              "min_body_acc_peak_15mm": float(grid.body_acc_peak.min())})
    r400 = harmonic(p.replace(c_s=400.0), 10.0, amplitude=0.015)
    r500 = harmonic(p.replace(c_s=500.0), 10.0, amplitude=0.015)
    h["tire_load_penalty_400_vs_500"] = headline(0.0006,
        float(r400.tire_load_rms / r500.tire_load_rms - 1), "1",
        "relative rise of the RMS tire dynamic load at 10 Hz when 400 is chosen over 500 "
        "(the paper: 0.06 %)")


def _time_domain(p: Params, out: Path, summary: dict, seed: int, meas=None):
    """Time domain: Fig. 5, the paper's four-segment road with the optimal damper."""
    from ..response.timedomain import simulate

    sim = simulate(p.replace(c_s=400.0), FIG5_ROAD, dt=1e-3)
    step = 5  # the CSV at 200 Hz keeps the file small; the figure uses every sample
    write_csv(out / "fig5_time_domain.csv", {
        "t [s]": sim.t[::step], "z_g [m]": sim.z_g[::step],
        "body_acc [m/s^2]": sim.body_acc[::step], "tire_load [N]": sim.tire_load[::step, 0]})
    _figure(summary, out, plots.fig5_figure(sim), "fig5_time_domain.png",
            "Fig. 5: the four-segment sine road (1, 4, 10, 13 Hz; 15, 15, 5, 5 mm; our "
            "frequencies), body acceleration and tire dynamic load, c_s = 400 N·s/m, solved "
            "exactly per segment", "time domain")
    e = {k: sim.energy[k] for k in ENERGY_BOOKS}
    dev = max(max(abs(s_["body_acc_rms"] / s_["harmonic_body_acc_rms"] - 1),
                  abs(s_["tire_load_rms"] / s_["harmonic_tire_load_rms"] - 1))
              for s_ in sim.segments)
    _reading(summary, 3, f"Each Eq. (4.1) term is the time mean of one harmonic: RMS = amplitude "
             f"/ sqrt 2 in closed form. The time-domain RMS over the last whole periods of each "
             f"Fig. 5 segment matches it to {dev:.1e} relative (what is left of the transients "
             f"after 5 s).", {"max_relative_deviation": float(dev)})
    summary["time_domain"] = {
        "road": FIG5_ROAD, "c_s": 400.0,
        "segments": [{k: s[k] for k in ("frequency", "amplitude", "c_t", "body_acc_rms",
                                        "tire_load_rms", "eta", "harmonic_body_acc_rms",
                                        "harmonic_tire_load_rms", "harmonic_eta", "settled")}
                     for s in sim.segments],
        "energy": e, "energy_balance_relative": e["balance_residual"] / e["e_in"],
        "pulls_the_road": _pulls(sim)}


def _pulls(sim) -> list:
    """Where the paper's linear tire pulls the road in the Fig. 5 run: per segment, the time its
    dynamic force exceeds the static wheel load (the contact force would be negative: a real
    tire leaves the road, ``--tire-contact unilateral``) and the largest excess of the force
    over that load (negative: the margin left) [s, N]."""
    from ..model.solve import static_wheel_load

    static = float(static_wheel_load(sim.model, sim.model.tires()[0]))
    dt = float(sim.t[1] - sim.t[0])
    out = []
    for s in sim.segments:
        inside = (sim.t >= s["t_start"]) & (sim.t < s["t_end"])
        pull = sim.tire_force[inside, 0] - static  # > 0: the tire in tension
        out.append({"frequency": s["frequency"], "amplitude": s["amplitude"],
                    "time": float(np.sum(pull > 0) * dt), "most": float(pull.max())})
    return out


def _bench(p: Params, out: Path, summary: dict, seed: int, meas=None):
    """Bench: Fig. 7 with the supercapacitor, Fig. 8 linear model against the bench."""
    from dataclasses import replace

    from ..response.bench import bench
    from ..response.protocol import Protocol

    proto = replace(Protocol(), duration=REPRODUCE_BENCH_DURATION)
    res = bench(p, proto)
    write_csv(out / "fig7_bench.csv", res.columns())
    _figure(summary, out, plots.fig7_figure(res), "fig7_bench.png",
            f"Fig. 7: simulated bench (supercapacitor {proto.supercap.capacitance:g} F behind a "
            f"rectifier, {proto.duration:g} s per point): RMS body acceleration, tire dynamic "
            "load and capacitor voltage for c_s = 200, 400, 1000 N·s/m", "bench")
    rows = res.fig8_rows()
    _figure(summary, out, plots.fig8_figure(rows), "fig8_linear_vs_bench.png",
            "Fig. 8: the linear model (closed form, motor as c_eq) against the simulated bench "
            "with the supercapacitor; (c) the capacitor voltage against the linear model's RMS "
            "coil EMF, the most it can reach", "bench")
    summary["bench"] = {"protocol": proto.to_dict(), "findings": res.findings(),
                        "energy_balance": res.energy_balance}
    if meas is not None:
        from ..response.measured import QUANTITIES, compare

        cmp = compare(p, meas, protocol=proto)
        write_csv(out / "fig8_measured.csv", {k: [r[k] for r in cmp["rows"]]
                                              for k in cmp["rows"][0]})
        plot_rows = [{**r, **{f"{q}_ref": r[f"{q}_sim"] for q in QUANTITIES}}
                     for r in cmp["rows"]]
        _figure(summary, out, plots.fig8_figure(plot_rows, "simulation", "measured",
                                              voltage_reference=None),
                "fig8_simulation_vs_measured.png",
                f"Fig. 8: simulation against the measured data of {meas.source}", "bench")
        summary["bench"]["measured_comparison"] = cmp["statistics"]
    f = res.findings()
    freqs = ", ".join(f"{x:g}" for x in proto.frequencies)
    _reading(summary, 8, f"Table 3 is lost: the bench runs at {freqs} Hz "
             f"(15 mm up to 7 Hz, 5 mm from 8 Hz) and Fig. 5 at 1, 4, 10, 13 Hz. Computed: the "
             f"capacitor voltage falls as the damper grows at "
             f"{100 * f['cap_voltage_falls_share']:.0f} % of the frequencies; the damper that "
             f"balances the three figures best is {f['balanced_damper']:g} N·s/m "
             f"(the paper: 400).", {"frequencies": list(proto.frequencies), **f})


def _random_road(p: Params, out: Path, summary: dict, seed: int, meas=None):
    """Random roads (beyond the paper): power against speed, eta and power against c_s."""
    from ..response.random_road import random_road
    from ..roads.iso8608 import CLASSES, DEFAULT_BAND

    classes = list("ABCDE")
    gd0 = np.array([CLASSES[c] for c in classes])
    speed = np.linspace(10 / 3.6, 130 / 3.6, 40)
    by_speed = random_road(p.replace(c_s=400.0), None, speed=speed[None, :], gd0=gd0[:, None])
    cs = np.linspace(100.0, 3000.0, 120)
    by_cs = random_road(p.replace(c_s=cs), None, speed=20.0, gd0=gd0)  # (dampers, classes)
    write_csv(out / "random_road_power_vs_speed.csv", {
        "speed [km/h]": np.tile(3.6 * speed, len(classes)),
        "class": np.repeat(classes, speed.size), "p_out [W]": by_speed.p_out.ravel(),
        "eta [1]": np.broadcast_to(by_speed.eta, by_speed.p_out.shape).ravel(),
        "body_acc_wk_rms [m/s^2]": by_speed.body_acc_wk_rms.ravel(),
        "tire_load_rms [N]": by_speed.tire_load_rms.ravel()})
    write_csv(out / "random_road_vs_cs.csv", {
        "c_s [N·s/m]": np.repeat(cs, len(classes)), "class": np.tile(classes, cs.size),
        "eta [1]": by_cs.eta.ravel(), "p_out [W]": by_cs.p_out.ravel(),
        "body_acc_wk_rms [m/s^2]": by_cs.body_acc_wk_rms.ravel()})
    _figure(summary, out, plots.power_vs_speed_figure(3.6 * speed, by_speed.p_out, classes,
                                                      shorted=p.R_L == 0),
            "random_road_power_vs_speed.png", "Random roads (ISO 8608 A-E): mean motor power "
            "against speed, c_s = 400 N·s/m, 0.5-15 Hz, each line with its own c_t(f)",
            "random road")
    _figure(summary, out, plots.random_road_cs_figure(cs, by_cs.eta[:, 0], by_cs.p_out.T,
                                                      classes, 72.0),
            "random_road_vs_cs.png", "Random roads at 72 km/h: eta and mean motor power against "
            "c_s per class", "random road")
    ref = random_road(p.replace(c_s=400.0), "C", speed=20.0)
    _reading(summary, 7, f"Solved exactly in the frequency domain, line by line with c_t(f): on "
             f"an ISO 8608 class C road at 72 km/h (0.5-15 Hz), c_s = 400: P_out = "
             f"{ref.p_out:.2f} W, eta = {ref.eta:.3f}, W_k-weighted body acceleration "
             f"{ref.body_acc_wk_rms:.3f} m/s², RMS tire load {ref.tire_load_rms:.0f} N.",
             {"p_out": float(ref.p_out), "eta": float(ref.eta)})
    summary["random_road"] = {"class_C_72kmh_cs400": ref.to_dict(),
                              "band_hz": list(DEFAULT_BAND)}
