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
    steps = [_model, _sensitivity]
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
