"""The design explorer in the browser (#23): the app served on this machine and driven by
Playwright in headless Chromium (the system's, installed by the project's set-up), and its
numbers against the library's verbs.

Error estimates behind the tolerances: the page shows the power with 12 significant digits,
so a value read back from it carries a rounding of at most 5e-12 relative; the tolerance 1e-9
(the issue's) is 200 times that. The store's figures and a re-run design are the same
arithmetic (equal to rounding, measured 0), shown with 12 digits as well.
"""

from __future__ import annotations

import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

import regensus
from regensus.app import free_port, serve, url
from regensus.app.live import live_figures
from regensus.cli import main

#: one worker runs this module: its server and its store are made once
pytestmark = [pytest.mark.xdist_group("app"),
              pytest.mark.filterwarnings("ignore::DeprecationWarning"),
              pytest.mark.filterwarnings("ignore::ResourceWarning")]

SPEC = """
[model]
name = "quarter"
[space]
c_s = [200.0, 3000.0]
R_L = [1.0, 20.0]
[sampling]
method = "lhs"
samples = 64
seed = 1
[analysis]
kind = "harmonic"
frequency = [1.0, 10.0]
amplitude = 0.015
[outputs]
keep = ["eta", "p_load", "body_acc_rms", "tire_load_rms"]
"""


def chromium() -> str:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    raise RuntimeError("no Chromium on this machine: make test installs it (apt-get install "
                       "chromium); see the Makefile")


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    """Playwright's own browser download is not reachable here: the system's Chromium, with
    the flags that keep it off the network."""
    return {**browser_type_launch_args, "executable_path": chromium(),
            "args": ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                     "--disable-component-update", "--disable-sync", "--no-first-run"]}


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    folder = tmp_path_factory.mktemp("app")
    spec = folder / "spec.toml"
    spec.write_text(SPEC)
    out = folder / "study.zarr"
    assert main(["explore", "run", str(spec), "--out", str(out), "--workers", "1"]) == 0
    return out


def _wait_listening(port: int, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout  # a guard against a hang only
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    raise AssertionError(f"nothing listens on {port}")


def _port_free(port: int) -> bool:
    """Whether a new server can listen on the port (as servers do, with SO_REUSEADDR: the
    closed connections' TIME_WAIT does not hold a port, a listening socket does)."""
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
            s.listen()
            return True
        except OSError:
            return False


@pytest.fixture(scope="module")
def app(store):
    port = free_port()
    server = serve([store], port=port, threaded=True)
    _wait_listening(port)
    yield url("127.0.0.1", port)
    server.stop()
    server.join(timeout=30)
    assert not server.is_alive() and _port_free(port)


@pytest.fixture(scope="module")
def page(app, browser):
    """One page for the module's browser tests (the app loads once; each test sets what it
    reads)."""
    context = browser.new_context(accept_downloads=True)
    pg = context.new_page()
    pg.goto(app)
    # a store given, the app opens on its tab: its scatter is drawn before the live model is
    # built (a tab is built when first opened)
    pg.locator(".regensus-pick").wait_for(timeout=60_000)
    pg.locator(".bk-Canvas >> visible=true").first.wait_for(timeout=60_000)
    assert pg.locator(".p-load").count() == 0
    pg.locator(".bk-tab", has_text="live model").click()
    pg.wait_for_selector(".p-load", timeout=60_000)
    yield pg
    context.close()


def _open(page, app_url):
    """The live model tab, in front."""
    page.locator(".bk-tab", has_text="live model").click()


def _p_load(page) -> float:
    return float(page.inner_text(".p-load"))


def _set(page, label: str, value) -> None:
    """Type a value into an editable slider's box and send it."""
    box = page.locator(f".slider-{label} input.bk-input").first
    box.fill(str(value))
    box.press("Enter")


def _wait_change(page, before: float, timeout: float = 30.0) -> float:
    end = time.monotonic() + timeout  # a guard against a hang only
    while time.monotonic() < end:
        now = _p_load(page)
        if now != before:
            return now
        page.wait_for_timeout(50)
    raise AssertionError("the power did not change")


def test_a_slider_gives_the_power_the_api_computes_and_the_export_reads_back(app, page,
                                                                              tmp_path,
                                                                              capsys):
    _open(page, app)
    before = _p_load(page)
    _set(page, "R_L", 5.5)  # values no other test sets: each moves the power
    after_rl = _wait_change(page, before)
    _set(page, "c_s", 1500)
    shown = _wait_change(page, after_rl)
    want = live_figures(regensus.model("quarter", R_L=5.5, c_s=1500.0), "C", speed=20.0)
    # the page's 12 digits round by at most 5e-12: 1e-9 is a margin of 200
    assert abs(shown / want["road"]["p_load"] - 1) < 1e-9
    # the design as a vehicle file: harmonic --params gives the same numbers
    with page.expect_download() as got:
        page.get_by_role("button", name="design (TOML)").click()
    path = tmp_path / "design.toml"
    got.value.save_as(path)
    assert main(["harmonic", "--params", str(path), "--frequency", "2", "--json"]) == 0
    import json

    back = json.loads(capsys.readouterr().out)
    h = regensus.harmonic(regensus.model("quarter", R_L=5.5, c_s=1500.0), [2.0])
    # the file carries every digit (repr): the same numbers to rounding, 1e-12 is 4500 eps
    assert abs(np.ravel(back["p_load"])[0] / float(np.ravel(h.p_load)[0]) - 1) < 1e-12


def test_moves_sent_faster_than_they_compute_end_on_the_last_ones_numbers(app, page):
    """Moves that arrive while a computation runs are coalesced: the page ends on the
    numbers of the last values sent, and the spinner is off once it is done."""
    _open(page, app)
    before = _p_load(page)
    for value in (6.1, 6.2, 6.3, 6.4):  # sent back to back, none waited for
        _set(page, "R_L", value)
    want = live_figures(regensus.model("quarter", R_L=6.4, c_s=float(
        page.locator(".slider-c_s input.bk-input").first.input_value())), "C", speed=20.0)
    # the page's 12 digits round by at most 5e-12: 1e-9 is a margin of 200
    close = lambda: abs(_p_load(page) / want["road"]["p_load"] - 1) < 1e-9  # noqa: E731
    end = time.monotonic() + 30.0  # a guard against a hang only
    while time.monotonic() < end and not close():
        page.wait_for_timeout(50)
    assert _p_load(page) != before and close()
    page.locator(".live-busy .loader").wait_for(state="attached", timeout=30_000)
    page.locator(".live-busy .loader.spin").wait_for(state="detached", timeout=30_000)


def test_a_bad_value_shows_the_clis_message_and_the_page_lives_on(app, page):
    _open(page, app)
    _set(page, "c_s", -100)
    alert = page.locator(".live-error")
    alert.wait_for(state="visible", timeout=30_000)
    text = page.locator(".live-error p").inner_text()
    assert "c_s" in text and "N·s/m" in text and "Traceback" not in text
    before = _p_load(page)
    _set(page, "c_s", 900)  # the server still answers
    alert.wait_for(state="hidden", timeout=30_000)
    assert _p_load(page) == before or _p_load(page) > 0


def test_every_panel_has_something_drawn(app, page, tmp_path):
    """A panel with nothing in it is one colour (the background and the grid at most a few):
    each figure's canvas must show the line or bars in the plot colour."""
    from PIL import Image

    _open(page, app)
    _set(page, "R_L", 5)
    page.wait_for_timeout(500)
    canvases = page.locator(".bk-Canvas >> visible=true")
    assert canvases.count() >= 5
    for i in range(canvases.count()):
        shot = tmp_path / f"panel{i}.png"
        canvases.nth(i).screenshot(path=str(shot))
        img = np.asarray(Image.open(shot).convert("RGB"), int)
        blue = np.sum((img[..., 2] > 150) & (img[..., 0] < 80))  # the plot colour, #1f77b4
        assert blue > 50, f"panel {i} is empty"


def test_the_store_view_shows_a_points_figures_and_its_design_re_run(app, page, store,
                                                                    tmp_path):
    from PIL import Image

    from regensus.app.store import store_table

    _open(page, app)
    page.locator(".bk-tab", has_text="study.zarr").click()
    scatter = page.locator(".bk-Canvas >> visible=true").first
    scatter.wait_for(timeout=30_000)
    scatter.screenshot(path=str(tmp_path / "scatter.png"))
    img = np.asarray(Image.open(tmp_path / "scatter.png").convert("RGB"), int)[:, :-50]
    # the points (Viridis) and the Pareto set (red) are coloured; the background, the grid
    # and the labels are grey (the toolbar, with its coloured logo, is the 50 px cut off at
    # the right): an empty scatter has no coloured pixels
    assert np.sum(img.max(axis=2) - img.min(axis=2) > 60) > 200, "the scatter is empty"
    pick = page.locator(".regensus-pick input")
    pick.fill("7")
    pick.press("Enter")
    cell = page.locator(".store-p_load-at-10")
    cell.wait_for(timeout=30_000)
    table, _, _ = store_table(store)
    row = table[table["point"] == 7].iloc[0]
    # shown with 12 digits (a rounding of 5e-12 at most): 1e-9 is a margin of 200
    assert abs(float(cell.inner_text()) / row["p_load@10"] - 1) < 1e-9
    live = float(page.inner_text(".live-p_load-at-10"))
    assert abs(live / row["p_load@10"] - 1) < 1e-9  # the re-run: the same, to the rounding


def test_the_cli_serves_prints_the_url_and_stops_cleanly_on_ctrl_c():
    import signal

    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "regensus", "app",
                             "--port", str(port), "--no-show"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        assert re.search(rf"http://127\.0\.0\.1:{port}/regensus", line), line
        _wait_listening(port)
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/regensus", timeout=60) as r:
            assert r.status == 200 and b"bokeh" in r.read().lower()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)  # a guard against a hang only
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert "stopped" in out and "Traceback" not in err
    assert _port_free(port)


def test_bad_app_input_is_refused_in_one_line(tmp_path, capsys):
    for args, fragment in ((["app", str(tmp_path / "none.zarr")], "not an exploration store"),
                           (["app", "--port", "70000"], "a TCP port")):
        assert main(args) == 2
        err = capsys.readouterr().err.strip()
        assert fragment in err and len(err.splitlines()) == 1, err


def test_the_live_models_presets_and_the_stores_ringed_point(store):
    """Off the browser: a preset chosen gives that preset's numbers (the same arithmetic as
    the API, so equal), a model chosen offers its own presets, and the store's selected
    point is ringed where it lies on the current axes."""
    from regensus.app.live import LiveModel
    from regensus.app.store import StoreView, store_table

    live = LiveModel("full")
    assert live.preset.options == ["full_midsize", "paper_vehicle"]
    live.preset.value = "paper_vehicle"
    want = live_figures(regensus.model("full", preset="paper_vehicle"), "C", speed=20.0)
    assert live.base.preset == "paper_vehicle"
    assert live.last["road"]["power"] == want["road"]["power"]
    live.choice.value = "half"
    assert live.preset.options == ["half_midsize"] and live.base.name == "half"
    assert live.sliders["c_s"].value == regensus.model("half").values["c_s_front"]

    view = StoreView(store)
    table, _, _ = store_table(store)
    row = table[table["point"] == 7].iloc[0]
    view.select(7)
    assert view.picked.data == {"x": [row[view.x.value]], "y": [row[view.y.value]]}
    view.x.value = "p_load@10"
    assert view.picked.data["x"] == [row["p_load@10"]]


RANDOM_SPEC = """
[model]
name = "half"
[space]
c_s = [800.0, 2500.0]
[sampling]
method = "lhs"
samples = 4
seed = 2
[analysis]
kind = "random_road"
road_class = "C"
speed = 15.0
lines = 300
[outputs]
keep = ["p_load", "eta", "body_acc_wk_rms"]
"""


def test_a_random_road_stores_point_re_runs_on_the_stores_road(tmp_path):
    """A vehicle's random-road store: a point's re-run is on the store's own road and speed
    (its numbers again, the same arithmetic: equal to the page's 12 digits), its bars are
    the road's power per element, and its curve is the design's harmonic response."""
    from regensus.app.live import FREQUENCY
    from regensus.app.store import StoreView, store_table

    spec = tmp_path / "rr.toml"
    spec.write_text(RANDOM_SPEC)
    out = tmp_path / "rr.zarr"
    assert main(["explore", "run", str(spec), "--out", str(out), "--workers", "1"]) == 0
    view = StoreView(out)
    view.select(2)
    assert not view.error.visible, view.error.object
    table, _, _ = store_table(out)
    row = table[table["point"] == 2].iloc[0]
    shown = float(re.search(r"live-p_load-road'>([^<]+)<", view.detail.object).group(1))
    # shown with 12 digits (a rounding of 5e-12 at most): 1e-9 is a margin of 200
    assert abs(shown / row["p_load"] - 1) < 1e-9
    design = regensus.model("half", c_s=float(row["c_s"]))
    road = regensus.random_road(design, "C", speed=15.0, lines=300)
    assert view.books.data["element"] == list(road.power)
    h = regensus.harmonic(design, FREQUENCY, speed=15.0)
    assert np.array_equal(view.curve.data["p_load"], np.ravel(h.p_load))
