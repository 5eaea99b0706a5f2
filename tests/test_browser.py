"""The explorer app in a real browser: Voila serves it, Debian's Chromium (via Playwright) uses it.

The app is ``notebooks/explorer_app.ipynb``.  Voila runs on 127.0.0.1 on a free
port in a subprocess, stopped by the fixture's finaliser; Chromium is the
system one (``shutil.which("chromium")``, never a browser Playwright downloads).
The test presses the step button and moves the slider and checks that the
picture and the counters change; screenshots go to ``tests/artifacts/``.

Under CI (``CI=true``) a missing Chromium, Voila or Playwright fails the test;
elsewhere it is skipped.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
APP = ROOT / "notebooks" / "explorer_app.ipynb"
ARTIFACTS = Path(__file__).resolve().parent / "artifacts"
IN_CI = os.environ.get("CI", "").lower() == "true"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def missing(what: str):
    """Fail under CI, skip elsewhere."""
    if IN_CI:
        pytest.fail(f"the browser test needs {what} (CI=true)", pytrace=False)
    pytest.skip(f"needs {what}")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_http(url: str, proc: subprocess.Popen, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"voila exited with code {proc.returncode}")
        try:
            with urllib.request.urlopen(url, timeout=5) as r:  # the loopback address only
                if r.status == 200:
                    return
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass
        time.sleep(0.3)
    raise TimeoutError(f"voila did not answer at {url} within {timeout:.0f} s")


@pytest.fixture(scope="module")
def chromium() -> str:
    path = shutil.which("chromium")
    if path is None:
        missing("Debian's chromium (apt-get install chromium)")
    return path


@pytest.fixture(scope="module")
def playwright_api():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        missing("the playwright package (pip install playwright)")
    return sync_playwright


@pytest.fixture(scope="module")
def voila_url(request):
    try:
        import voila  # noqa: F401
    except ImportError:
        missing("voila (pip install voila)")
    port = free_port()
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    log = ARTIFACTS / "voila.log"
    out = log.open("w")
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "voila",
            str(APP),
            f"--port={port}",
            "--no-browser",
            "--Voila.ip=127.0.0.1",
            "--show_tracebacks=True",
        ],
        cwd=ROOT,
        stdout=out,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        env=env,
    )

    def stop():
        proc.terminate()
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=15)
        out.close()

    request.addfinalizer(stop)
    url = f"http://127.0.0.1:{port}/"
    try:
        wait_for_http(url, proc, timeout=90)
    except (RuntimeError, TimeoutError) as err:
        pytest.fail(f"{err}; log:\n{log.read_text()[-3000:]}", pytrace=False)
    return url


def counters_text(page) -> str:
    # the counters are the HTML widget that names the step
    return page.locator(".widget-html-content", has_text="largest angle so far").inner_text()


def test_explorer_app_steps_in_chromium(chromium, playwright_api, voila_url):
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    with playwright_api() as p:
        browser = p.chromium.launch(executable_path=chromium, headless=True, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1300, "height": 950})
            errors: list[str] = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(voila_url, timeout=120_000)
            picture = page.locator("img.widget-image")
            picture.wait_for(state="visible", timeout=120_000)
            page.locator(".widget-html-content", has_text="largest angle so far").wait_for(
                timeout=60_000
            )
            page.screenshot(path=str(ARTIFACTS / "explorer_step0.png"), full_page=True)
            before_src = picture.get_attribute("src")
            before_png = picture.screenshot()
            before_text = counters_text(page)
            assert re.search(r"step 0\b", before_text), before_text

            # the step button: the next state, a new picture, new counters
            page.get_by_role("button", name="step \u25b6").click()
            page.wait_for_function(
                """() => [...document.querySelectorAll('.widget-html-content')]
                        .some(e => /step 1\\b/.test(e.innerText))""",
                timeout=60_000,
            )
            page.wait_for_function(
                "src => document.querySelector('img.widget-image').src !== src",
                arg=before_src,
                timeout=60_000,
            )
            after_text = counters_text(page)
            assert after_text != before_text
            page.screenshot(path=str(ARTIFACTS / "explorer_step1.png"), full_page=True)

            # the slider, by keyboard: further steps, a different picture again
            handle = page.locator(".widget-slider .noUi-handle, .slider-container .noUi-handle")
            handle.first.focus()
            for _ in range(40):
                page.keyboard.press("ArrowRight")
            page.wait_for_function(
                """() => [...document.querySelectorAll('.widget-html-content')]
                        .some(e => /step (\\d+)\\b/.test(e.innerText)
                                   && +e.innerText.match(/step (\\d+)\\b/)[1] > 20)""",
                timeout=60_000,
            )
            page.wait_for_timeout(500)
            moved_text = counters_text(page)
            moved_png = picture.screenshot()
            page.screenshot(path=str(ARTIFACTS / "explorer_slider.png"), full_page=True)
            assert moved_text not in (before_text, after_text)
            assert moved_png != before_png
            assert "disks" in moved_text and "largest angle so far" in moved_text
            assert not errors, errors
        finally:
            browser.close()
