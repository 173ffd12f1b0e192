"""The app's screenshots in docs/guide/app.md (app_live.png, app_store.png), made the way the
browser tests drive the app: a store of examples/explore_quarter.toml, the app served on a
free port, the system's Chromium through Playwright.

    .venv/bin/python docs/figures/make_app_screenshots.py
"""

from __future__ import annotations

import contextlib
import io
import shutil
import tempfile
from pathlib import Path

from playwright.sync_api import sync_playwright

from regensus.app import free_port, serve, url
from regensus.cli import main

HERE = Path(__file__).resolve().parent


def shoot() -> None:
    folder = Path(tempfile.mkdtemp(prefix="regensus-shots-"))
    store = folder / "study.zarr"
    with contextlib.redirect_stdout(io.StringIO()):
        main(["explore", "run", str(HERE.parents[1] / "examples" / "explore_quarter.toml"),
              "--out", str(store), "--workers", "1"])
    port = free_port()
    server = serve([store], port=port, threaded=True)
    try:
        with sync_playwright() as pw:
            exe = shutil.which("chromium") or shutil.which("chromium-browser")
            browser = pw.chromium.launch(executable_path=exe,
                                         args=["--no-sandbox", "--disable-gpu"])
            page = browser.new_page(viewport={"width": 1280, "height": 1000})
            page.goto(url("127.0.0.1", port))
            page.locator(".regensus-pick").wait_for(timeout=120_000)
            pick = page.locator(".regensus-pick input")
            pick.fill("7")
            pick.press("Enter")
            page.locator(".live-p_load-at-10").wait_for(timeout=120_000)
            page.wait_for_timeout(1000)
            page.screenshot(path=str(HERE / "app_store.png"))
            page.locator(".bk-tab", has_text="live model").click()
            page.locator(".p-load").wait_for(timeout=120_000)
            box = page.locator(".slider-R_L input.bk-input").first  # a load that harvests
            box.fill("5")
            box.press("Enter")
            page.wait_for_timeout(1500)
            page.screenshot(path=str(HERE / "app_live.png"))
            browser.close()
    finally:
        server.stop()
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    shoot()
