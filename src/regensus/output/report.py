"""The reproduction report, as Markdown and as one self-contained HTML file.

Both are rendered from the same content (a list of blocks built from ``summary.json``'s data),
so they say the same thing; the HTML embeds its figures as base64 PNG.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

from ..io.fileio import write_text

READING_TITLES = {
    "1": "c_t at 10 Hz: Eq. (2.1) against the text's 'approximately 382'",
    "2": "The objective (Eq. 4.1) as printed would minimise the efficiency",
    "3": "Eq. (4.1) is a time average, but each case is a single harmonic",
    "4": "The 10 Hz constraints cannot hold at 15 mm",
    "5": "Eq. (3.3) repeats a row in the Δ2 determinant",
    "6": "c_eq = k_e k_f / R_m means the coil is shorted through its own resistance",
    "7": "Random road excitation, set aside by the paper",
    "8": "Table 3 and the figures are missing from the text",
}
SECTIONS = (("model", "1. Model"), ("sensitivity", "2. Sensitivity of the efficiency"),
            ("optimisation", "3. Damper optimisation"), ("time domain", "4. Time domain"),
            ("bench", "5. Bench test"), ("random road", "6. Random roads (beyond the paper)"))


#: the headline's quantities in words (the report's row names; summary.json keeps the keys)
HEADLINE_NAMES = {
    "c_eq": "equivalent motor damping",
    "c_t_10hz": "tire damping at 10 Hz",
    "eta_1hz_cs400": "efficiency at 1 Hz, c_s = 400 N·s/m",
    "eta_10hz_cs500": "efficiency at 10 Hz, c_s = 500 N·s/m",
    "c_s_opt_1hz": "optimal damper at 1 Hz",
    "c_s_opt_10hz": "optimal damper at 10 Hz",
    "eta_1hz_opt": "efficiency at the 1 Hz optimum",
    "eta_10hz_opt": "efficiency at the 10 Hz optimum",
    "tire_load_penalty_400_vs_500": "rise of the RMS tire load at 10 Hz, 400 rather than 500 "
                                    "N·s/m",
}


def _fmt(v, unit=""):
    if v is None:
        return "-"
    if isinstance(v, float):
        if unit == "1" and abs(v) < 10:
            return f"{v:.4f}"
        if unit == "%":
            return f"{v:.2f}"
        return f"{v:.5g}"
    return str(v)


def blocks(summary: dict) -> list[tuple]:
    """The report's content: ("h", level, text) | ("p", text) | ("table", header, rows) |
    ("fig", file, caption) | ("code", text)."""
    b: list[tuple] = []
    p = summary["parameters"]
    b.append(("h", 1, "regensus: reproduction of the hybrid energy-regenerative suspension "
                      "study"))
    b.append(("p", f"Parameter set '{p['name']}' ({p.get('source', '')}). Seed "
                   f"{summary['seed']}; run time {summary['run_time_s']:.1f} s; regensus "
                   f"{summary['versions'].get('regensus')}, NumPy "
                   f"{summary['versions'].get('numpy')}, SciPy {summary['versions'].get('scipy')}."
                   " Every number below was computed in this run."))
    b.append(("h", 2, "The paper's numbers beside ours"))
    rows = []
    for key, v in summary["headline"].items():
        ratio = v["unit"] == "1"  # efficiencies and relative changes: in %, as the figures
        scale, unit = (100.0, "%") if ratio else (1.0, v["unit"])

        def cell(x, scale=scale, unit=unit):
            return _fmt(None if x is None else scale * x, unit)

        rows.append([f"{HEADLINE_NAMES.get(key, key)} (`{key}`)", cell(v["paper"]),
                     cell(v["computed"]), cell(v["difference"]),
                     unit, v["note"]])
    b.append(("table", ["quantity", "paper", "ours", "difference", "unit", "reading"], rows))
    by_section: dict = {}
    for fig in summary["figures"]:
        by_section.setdefault(fig["section"], []).append(fig)
    for key, title in SECTIONS:
        b.append(("h", 2, title))
        if key == "sensitivity" and summary.get("claims"):
            b.append(("p", "The paper's claims on Fig. 3, each computed (bands: low 0.5-2 Hz, "
                           "middle 3-7 Hz, high 8-12 Hz):"))
            b.append(("table", ["claim", "holds", "evidence"],
                      [[c["claim"], "true" if c["holds"] else "FALSE",
                        ", ".join(f"{k} = {_fmt(v)}" for k, v in c["evidence"].items())]
                       for c in summary["claims"].values()]))
            sens = summary.get("sensitivity", {})
            if sens:
                b.append(("p", "Ranking by mean |elasticity| around 1 Hz: " + ", ".join(
                    r["parameter"] for r in sens["ranking_low"]) + "; around 10 Hz: " +
                    ", ".join(r["parameter"] for r in sens["ranking_high"]) + "."))
        if key == "optimisation" and summary.get("optimisation"):
            rows = []
            for case, results in summary["optimisation"].items():
                for method, r in results.items():
                    on_bound = [v for v, hit in r.get("at_bound", {}).items() if hit]
                    rows.append([case, method, _fmt(r["c_s_opt"]),
                                 "yes" if r["feasible"] else "NO (least violation)",
                                 ", ".join(on_bound) or "-",
                                 "LIFT-OFF" if r.get("lift_off") else "-"])
            b.append(("p", "Every optimum, with the variables that sit on a bound of the "
                           "search (the optimum may lie beyond it) and wheel lift-off (the "
                           "peak dynamic tire force reaching the static wheel load):"))
            b.append(("table", ["case", "method", "c_s found [N·s/m]", "feasible",
                                "on a bound", "wheel"], rows))
        if key == "random road" and summary["parameters"].get("R_L") == 0:
            b.append(("p", "R_L = 0: the paper's coil is closed on its own resistance, so the "
                           "motor's electrical power heats the coil and nothing reaches a load; "
                           "P_out below is the mechanical power the motor takes, not harvested "
                           "power."))
        pulls = summary.get("time_domain", {}).get("pulls_the_road") or []
        if key == "time domain" and pulls and not any(x["time"] > 0 for x in pulls):
            peak = max(x["most"] for x in pulls)
            b.append(("p", "The study keeps the paper's linear tire, which may pull the road. "
                           "In the Fig. 5 run it never does (its dynamic force stays below the "
                           "static wheel load in every segment" + (f", by {-peak:.4g} N"
                                                                    if peak < 0 else "")
                           + "), so a unilateral tire (--tire-contact unilateral) gives the "
                             "same run."))
        elif key == "time domain" and pulls:
            b.append(("p", "The study keeps the paper's linear tire, which may pull the road. "
                           "In the Fig. 5 run it does so " + "; ".join(
                               f"at {x['frequency']:g} Hz, {1000 * x['amplitude']:g} mm for "
                               f"{x['time']:.3g} s (up to {x['most']:.4g} N)"
                               for x in pulls if x["time"] > 0)
                           + ": there a real wheel leaves the road (regensus simulate "
                             "--tire-contact unilateral runs it so)."))
        if key == "bench" and summary.get("bench"):
            f = summary["bench"]["findings"]
            b.append(("p", "Capacitor voltage falls as the damper grows: "
                           f"{'yes' if f['cap_voltage_falls_with_damper'] else 'no'} "
                           f"({100 * f['cap_voltage_falls_share']:.0f} % of the frequencies). "
                           f"Balance scores ({f['score_definition']}): " + ", ".join(
                               f"{k} N·s/m: {v:.3f}" for k, v in f["balance_score"].items())
                           + f"; the most balanced damper is {f['balanced_damper']:g} N·s/m. "
                           f"Worst energy-book residual {summary['bench']['energy_balance']:.1e}."))
            if summary["bench"].get("measured_comparison"):
                b.append(("table", ["quantity", "n", "RMSE", "mean relative error", "R²"],
                          [[q, st["n"], _fmt(st["rmse"]), _fmt(st["mean_relative_error"]),
                            _fmt(st["r2"])]
                           for q, st in summary["bench"]["measured_comparison"].items()]))
        if key == "random road" and summary.get("random_road"):
            d = summary["random_road"]["class_C_72kmh_cs400"]
            b.append(("p", f"ISO 8608 class C at 72 km/h, c_s = 400 N·s/m, "
                           f"{d['band'][0]:g}-{d['band'][1]:g} Hz: P_out = {d['p_out']:.2f} W, "
                           f"eta = {d['eta']:.3f}, W_k-weighted body acceleration "
                           f"{d['body_acc_wk_rms']:.3f} m/s², tire load ratio "
                           f"{d['tire_load_ratio']:.3f}."))
        for fig in by_section.get(key, []):
            b.append(("fig", fig["file"], fig["caption"]))
    b.append(("h", 2, "Where the paper is ambiguous or inconsistent, and what we computed"))
    b.append(("p", "Each reading is stated in full, with what regensus does, in docs/model.md of "
                   "the regensus repository."))
    for n in sorted(summary["readings"], key=int):
        b.append(("h", 3, f"{n}. {READING_TITLES.get(n, '')}"))
        b.append(("p", summary["readings"][n]["computed"]))
    b.append(("h", 2, "How to rerun"))
    b.append(("code", "make reproduce                     # sets up .venv, writes results/\n"
                      f"regensus reproduce --out results --seed {summary['seed']}\n"
                      "regensus reproduce --params mine.toml --measured bench.csv"))
    return b


def to_markdown(bl) -> str:
    out = []
    for blk in bl:
        kind = blk[0]
        if kind == "h":
            out.append("#" * blk[1] + " " + blk[2])
        elif kind == "p":
            out.append(blk[1])
        elif kind == "table":
            header, rows = blk[1], blk[2]
            out.append("| " + " | ".join(header) + " |")
            out.append("|" + "---|" * len(header))
            out += ["| " + " | ".join(str(c).replace("|", "/") for c in r) + " |" for r in rows]
        elif kind == "fig":
            out.append(f"![{blk[2]}]({blk[1]})\n\n*{blk[2]}*")
        elif kind == "code":
            out.append("```\n" + blk[1] + "\n```")
        out.append("")
    return "\n".join(out)


_CSS = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;
color:#222;line-height:1.45}table{border-collapse:collapse;margin:1em 0;font-size:.9em}
td,th{border:1px solid #ccc;padding:.3em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}figure{margin:1.5em 0}img{max-width:100%}figcaption{font-style:italic;
font-size:.9em}pre{background:#f6f6f6;padding:.8em}"""


def _code(text: str) -> str:
    """Markdown's code spans (`key`) as HTML's."""
    import re

    return re.sub(r"`([^`]+)`", r"<code>\1</code>", text)


def to_html(bl, folder: Path) -> str:
    e = html.escape
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
           "<title>regensus reproduction report</title>", f"<style>{_CSS}</style>", "</head>",
           "<body>"]
    for blk in bl:
        kind = blk[0]
        if kind == "h":
            out.append(f"<h{blk[1]}>{e(blk[2])}</h{blk[1]}>")
        elif kind == "p":
            out.append(f"<p>{e(blk[1])}</p>")
        elif kind == "table":
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{e(str(h))}</th>" for h in blk[1]) + "</tr>")
            for r in blk[2]:
                out.append("<tr>" + "".join(f"<td>{_code(e(str(c)))}</td>" for c in r)
                           + "</tr>")
            out.append("</table>")
        elif kind == "fig":
            data = base64.b64encode((folder / blk[1]).read_bytes()).decode("ascii")
            out.append(f'<figure><img alt="{e(blk[2])}" src="data:image/png;base64,{data}">'
                       f"<figcaption>{e(blk[2])}</figcaption></figure>")
        elif kind == "code":
            out.append(f"<pre>{e(blk[1])}</pre>")
    out += ["</body>", "</html>", ""]
    return "\n".join(out)


def write_reports(folder: Path, summary: dict):
    """Write ``report.md`` and ``report.html`` (figures embedded) into ``folder``."""
    bl = blocks(summary)
    write_text(folder / "report.md", to_markdown(bl))
    write_text(folder / "report.html", to_html(bl, folder))
