"""Open a page in the system's headless Chromium (Debian's ``chromium``) through Playwright.

Playwright never downloads a browser here: it is pointed at the installed executable. Where no
Chromium is installed the browser tests are skipped, unless ``RAILVIB_REQUIRE_BROWSER=1`` (set
by ``.ci/run``, which installs Chromium), where a missing browser is a failure.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest

CHROMIUM_FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync"]
"""The closed network refuses Chromium's background connections: switch them off."""


def chromium_executable() -> str:
    """Path of the installed Chromium, or skip (fail where the CI requires a browser)."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("RAILVIB_REQUIRE_BROWSER") == "1":
        pytest.fail("RAILVIB_REQUIRE_BROWSER=1 but no chromium is installed")
    pytest.skip("no Chromium installed (apt-get install chromium); .ci/run installs it")


@dataclass
class LoadedPage:
    """What the browser saw: errors, failed requests, and each image's decoded size."""

    title: str
    errors: list[str] = field(default_factory=list)
    images: list[dict] = field(default_factory=list)
    headings: list[str] = field(default_factory=list)


def open_page(path: Path) -> LoadedPage:
    """Load `path` (file://) headless, wait for it, and report what the page shows."""
    sync_api = pytest.importorskip("playwright.sync_api")
    executable = chromium_executable()
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, headless=True,
                                             args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page()
            errors: list[str] = []
            page.on("pageerror", lambda error: errors.append(f"page error: {error}"))
            page.on("console", lambda message: errors.append(f"console: {message.text}")
                    if message.type == "error" else None)
            page.on("requestfailed", lambda request: errors.append(f"failed: {request.url}"))
            page.goto(path.resolve().as_uri(), wait_until="load")
            # lazily loaded figures load only when scrolled to: load and decode every one now
            page.evaluate("""() => Promise.all(Array.from(document.images).map(i => {
                i.loading = "eager"; return i.decode().catch(() => null); }))""")
            images = page.evaluate("""() => Array.from(document.images).map(i => ({
                alt: i.alt, complete: i.complete, width: i.naturalWidth,
                height: i.naturalHeight, shown: i.getBoundingClientRect().width}))""")
            headings = page.evaluate(
                "() => Array.from(document.querySelectorAll('h1, h2, h3')).map(h => h.textContent)")
            return LoadedPage(title=page.title(), errors=errors, images=images,
                              headings=headings)
        finally:
            browser.close()


@dataclass
class Layout:
    """The page as laid out in one window: the document's width against the window's, and
    where the summary (``#summary``) ends, in CSS px."""

    width: int
    height: int
    document_width: int
    viewport_width: int
    summary_bottom: float | None
    wide_elements: list[str] = field(default_factory=list)


def measure_layout(path: Path, sizes, screenshot_dir: Path | None = None) -> list[Layout]:
    """Lay `path` out in a window of each (width, height) in `sizes` and measure it; with
    `screenshot_dir`, save what the first screen shows there as ``layout-WIDTHxHEIGHT.png``."""
    sync_api = pytest.importorskip("playwright.sync_api")
    executable = chromium_executable()
    layouts = []
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, headless=True,
                                             args=CHROMIUM_FLAGS)
        try:
            for width, height in sizes:
                page = browser.new_page(viewport={"width": width, "height": height})
                page.goto(path.resolve().as_uri(), wait_until="load")
                measured = page.evaluate("""() => {
                    const root = document.documentElement;
                    const summary = document.querySelector('#summary');
                    const wide = Array.from(document.body.querySelectorAll('*')).filter(e =>
                        e.getBoundingClientRect().right > root.clientWidth + 0.5
                        && !e.closest('.scroll')).map(e => e.tagName + '.' + e.className);
                    return {document_width: root.scrollWidth, viewport_width: root.clientWidth,
                            summary_bottom: summary ? summary.getBoundingClientRect().bottom
                                                    : null,
                            wide_elements: wide.slice(0, 10)};
                }""")
                if screenshot_dir is not None:
                    page.screenshot(path=str(Path(screenshot_dir) / f"layout-{width}x{height}.png"))
                layouts.append(Layout(width=width, height=height, **measured))
                page.close()
        finally:
            browser.close()
    return layouts
