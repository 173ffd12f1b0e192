import json
import struct
from html.parser import HTMLParser

import numpy as np
import pytest

import regensus
from conftest import _in_process
from regensus.design.objective import WEIGHT_PRESETS
from regensus.design.optimize import optimize
from regensus.output import reproduce as rep

#: every figure's layout problems (figure_layout.problems), filled while the study runs
LAYOUT: dict = {}

#: tens of seconds each; one worker runs them all, so that the study (the module's fixture) runs
#: once under pytest-xdist's loadgroup distribution
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("reproduce")]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The study as a user runs it: ``regensus reproduce`` (in-process), its JSON summary;
    each figure's layout is checked as it is saved."""
    from figure_layout import problems
    from regensus.output import plots

    save = plots.save

    def checked(fig, path, **kwargs):
        LAYOUT[path.name] = problems(fig)
        return save(fig, path, **kwargs)

    out = tmp_path_factory.mktemp("repro") / "results"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(plots, "save", checked)
        status, stdout, err = _in_process(["reproduce", "--out", str(out), "--seed", "3",
                                           "--json"])
    assert status == 0, err
    return out, json.loads(stdout)


def test_no_figure_has_overlapping_text_a_legend_over_data_or_an_empty_panel(run):
    out, _ = run
    assert sorted(LAYOUT) == sorted(p.name for p in out.glob("*.png"))
    bad = {name: found for name, found in LAYOUT.items() if found}
    assert not bad, bad


def test_the_layout_check_sees_each_defect():
    from matplotlib.figure import Figure

    from figure_layout import problems

    fig = Figure(figsize=(4, 3))
    ax, empty = fig.subplots(1, 2)
    x = np.linspace(0, 1, 200)
    ax.plot(x, x, label="a line under the legend")  # through the upper right corner
    ax.legend(loc="upper right")
    ax.set_title("a long title that runs into the next one")
    empty.set_title("and the next title, which it runs into")
    found = problems(fig)
    assert any(f.startswith("legend over data") for f in found), found
    assert any(f.startswith("empty axes") for f in found), found
    assert any(f.startswith("overlap: title") for f in found), found


def test_every_csv_reads_with_plain_pandas_and_has_a_sidecar(run):
    import pandas as pd

    out, _ = run
    csvs = sorted(out.glob("*.csv"))
    assert len(csvs) >= 10
    for path in csvs:
        frame = pd.read_csv(path)
        assert len(frame.columns) > 1 and len(frame) > 0, path
        meta = json.loads(path.with_name(path.name + ".json").read_text())
        assert meta["columns"] == list(frame.columns) and "regensus_version" in meta
    assert json.loads((out / "sobol.csv.json").read_text())["seed"] == 3
    assert json.loads((out / "summary.json").read_text())["units"]


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    w, h = struct.unpack(">II", data[16:24])
    return w, h


def test_every_file_exists_and_pngs_are_real_images(run):
    out, summary = run
    on_disk = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert on_disk == sorted(summary["files"])
    expected = {"fig1_tire_damping.png", "fig3_oat.png", "fig4_damper.png",
                "fig5_time_domain.png", "fig7_bench.png", "fig8_linear_vs_bench.png",
                "elasticity_heatmap.png", "damping_schedule.png", "pareto_1hz.png",
                "random_road_power_vs_speed.png", "summary.json", "report.md", "report.html"}
    assert expected <= set(on_disk)
    for png in out.glob("*.png"):
        w, h = png_size(png)
        assert 400 <= w <= 3000 and 300 <= h <= 3000, (png.name, w, h)
        assert png.stat().st_size > 15000, png.name  # not a blank canvas
        # every figure has the CSV behind it (or is drawn from one shared with another)
    for fig in summary["figures"]:
        assert (out / fig["file"]).exists()
    csvs = {p.stem for p in out.glob("*.csv")}
    for stem in ("fig1_tire_damping", "fig3_oat", "fig5_time_domain", "fig7_bench",
                 "damping_schedule", "pareto_1hz", "random_road_power_vs_speed"):
        assert stem in csvs


def test_summary_is_strict_json_with_reasons(run):
    """RFC 8259: no NaN or Infinity literals; every null has its reason."""
    out, _ = run

    def refuse(name):
        raise ValueError(f"non-strict JSON constant {name}")

    disk = json.loads((out / "summary.json").read_text(), parse_constant=refuse)
    assert "history[]" in next(iter(disk["null_reasons"]))
    report = (out / "report.md").read_text()
    assert "on a bound" in report and "LIFT-OFF" in report
    assert "nothing reaches a load" in report  # R_L = 0: the coil heats itself


def test_summary_matches_the_public_api(run):
    out, summary = run
    disk = json.loads((out / "summary.json").read_text())
    h = disk["headline"]
    for key in ("c_eq", "c_t_10hz", "eta_1hz_cs400", "eta_10hz_cs500", "c_s_opt_1hz",
                "c_s_opt_10hz"):
        assert set(h[key]) >= {"paper", "computed", "unit", "note"}
    p = regensus.preset()
    assert h["c_eq"]["computed"] == p.c_eq
    assert h["c_t_10hz"]["computed"] == regensus.tire_damping(10.0)
    assert h["eta_1hz_cs400"]["computed"] == regensus.harmonic(
        p.replace(c_s=400.0), 1.0, amplitude=0.015).eta
    assert h["eta_10hz_cs500"]["computed"] == regensus.harmonic(
        p.replace(c_s=500.0), 10.0, amplitude=0.015).eta
    one = optimize(p, 1.0, weights=WEIGHT_PRESETS["1hz"], method="exact")
    # the study prints the optimum to full precision from the same exact solver (a root of a
    # polynomial, located to ~1e-15 relative); 1e-9 leaves >= 1e5x
    assert h["c_s_opt_1hz"]["computed"] == pytest.approx(one.c_s_opt, rel=1e-9)
    ten = optimize(p, 10.0, weights=WEIGHT_PRESETS["10hz"], method="exact", amplitude=0.005)
    assert h["c_s_opt_10hz"]["computed"] == pytest.approx(ten.c_s_opt, rel=1e-9)
    assert h["c_s_opt_1hz"]["paper"] == 400.0 and h["c_s_opt_10hz"]["paper"] == 500.0
    assert disk["seed"] == 3 and disk["parameters"]["m_s"] == 250.0
    assert disk["versions"]["numpy"] == np.__version__
    assert disk["run_time_s"] > 0
    assert len(disk["claims"]) == 6
    assert all(isinstance(c["holds"], bool) for c in disk["claims"].values())
    assert set(disk["readings"]) == {str(i) for i in range(1, 9)}


class _Checker(HTMLParser):
    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self):
        super().__init__()
        self.stack, self.images, self.errors = [], [], []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs).get("src", ""))
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"unexpected </{tag}> (open: {self.stack[-3:]})")
        else:
            self.stack.pop()


def test_html_is_well_formed_and_self_contained(run):
    out, summary = run
    text = (out / "report.html").read_text()
    assert text.startswith("<!DOCTYPE html>")
    chk = _Checker()
    chk.feed(text)
    assert not chk.errors and not chk.stack
    assert len(chk.images) == len(summary["figures"]) >= 10
    assert all(src.startswith("data:image/png;base64,") for src in chk.images)
    md = (out / "report.md").read_text()
    assert "| optimal damper at 1 Hz (`c_s_opt_1hz`) | 400 |" in md
    # efficiencies in %, as the figures give them: the paper's 53 % at 400 N·s/m
    assert "| efficiency at 1 Hz, c_s = 400 N·s/m (`eta_1hz_cs400`) | 53.00 |" in md
    assert f"{summary['headline']['c_s_opt_1hz']['computed']:.5g}" in md


def test_failed_run_keeps_previous_results(tmp_path, monkeypatch):
    out = tmp_path / "results"
    out.mkdir()
    (out / "summary.json").write_text("{}")
    (out / "old.txt").write_text("previous run")

    def boom(*args, **kwargs):
        raise RuntimeError("a step failed")

    monkeypatch.setattr(rep, "_sensitivity", boom)  # the second step: the first has written
    with pytest.raises(RuntimeError):
        rep.reproduce(out, quiet=True)
    assert sorted(p.name for p in out.iterdir()) == ["old.txt", "summary.json"]
    assert [p.name for p in tmp_path.iterdir()] == ["results"]  # no temporary left behind


def test_cli_bad_measured_file(run_cli, tmp_path):
    from conftest import assert_bad_input

    bad = tmp_path / "m.csv"
    bad.write_text("frequency_hz,c_s\n1,abc\n")
    assert_bad_input(*run_cli("reproduce", "--out", tmp_path / "r", "--measured", bad),
                     ":2: c_s = 'abc'")
    assert not (tmp_path / "r").exists()


def test_refuses_to_replace_a_folder_that_is_not_ours(run_cli, tmp_path):
    from conftest import assert_bad_input

    mine = tmp_path / "thesis"
    mine.mkdir()
    (mine / "chapter1.tex").write_text("precious")
    assert_bad_input(*run_cli("reproduce", "--out", mine), "not a regensus results folder")
    assert (mine / "chapter1.tex").read_text() == "precious"


def test_the_study_page_shows_this_runs_numbers(run):
    """docs/guide/study.md's headline table: each row's 'paper' and 'ours' are the summary's,
    to the digits the page shows (half a unit of the last digit)."""
    import re
    from pathlib import Path

    _, summary = run
    page = Path(__file__).resolve().parents[1] / "docs" / "guide" / "study.md"
    rows = re.findall(r"^\| `(\w+)` \| .* \| ([-\d.]+) \| ([-\d.]+) \|$", page.read_text("utf-8"),
                      re.M)
    assert len(rows) >= 7
    for key, paper, ours in rows:
        entry = summary["headline"][key]
        for shown, value in ((paper, entry["paper"]), (ours, entry["computed"])):
            digits = len(shown.split(".")[1]) if "." in shown else 0
            assert abs(float(shown) - value) <= 0.5 * 10.0 ** -digits * (1 + 1e-9), (key, shown)
