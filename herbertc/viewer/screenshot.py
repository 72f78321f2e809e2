"""A picture of a viewer page at a given tick, taken with headless Chromium through
Playwright (both optional: `pip install playwright` and the distribution's chromium;
`playwright install` is not needed).  The browser tests use the same launcher.

    python -m herbertc.viewer.screenshot run.html out.png [--tick N] [--width W] [--height H]
"""
from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import sys
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str | None:
    """$HERBERTC_CHROMIUM, else the first Chromium on PATH."""
    env = os.environ.get("HERBERTC_CHROMIUM")
    if env:
        return env if Path(env).exists() else None
    return next((p for p in map(shutil.which, CANDIDATES) if p), None)


def unavailable() -> str | None:
    """Why no browser can be driven here (None: it can)."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed (pip install playwright)"
    if find_chromium() is None:
        return "no Chromium found (apt-get install chromium, or set HERBERTC_CHROMIUM)"
    return None


@contextlib.contextmanager
def browser():
    """A headless Chromium (Playwright Browser)."""
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=find_chromium(), args=["--no-sandbox", "--disable-gpu"])
        try:
            yield b
        finally:
            b.close()


def open_page(b, html: str | Path, width: int = 1400, height: int = 1000):
    """(page, console messages, requested URLs) of a viewer page, loaded from file://."""
    page = b.new_page(viewport={"width": width, "height": height})
    console: list[tuple[str, str]] = []
    requests: list[str] = []
    page.on("console", lambda m: console.append((m.type, m.text)))
    page.on("pageerror", lambda e: console.append(("pageerror", str(e))))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(Path(html).resolve().as_uri())
    page.wait_for_selector("body[data-tick]")
    return page, console, requests


def seek(page, tick: int) -> int:
    """Go to `tick` and wait until the page has drawn it."""
    page.evaluate("t => window.herbertcView.seek(t)", tick)
    page.wait_for_selector(f"body[data-tick='{tick}']")
    return tick


def screenshot(html: str | Path, png: str | Path, tick: int | None = None, width: int = 1400,
               height: int = 1000, full_page: bool = False) -> None:
    with browser() as b:
        page, console, _ = open_page(b, html, width, height)
        if tick is not None:
            seek(page, tick)
        page.screenshot(path=str(png), full_page=full_page)
        errors = [m for m in console if m[0] in ("error", "pageerror")]
        if errors:
            raise RuntimeError(f"the page logged errors: {errors}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m herbertc.viewer.screenshot", description=__doc__.splitlines()[0])
    ap.add_argument("html")
    ap.add_argument("png")
    ap.add_argument("--tick", type=int)
    ap.add_argument("--width", type=int, default=1400)
    ap.add_argument("--height", type=int, default=1000)
    ap.add_argument("--full-page", action="store_true")
    a = ap.parse_args(argv)
    why = unavailable()
    if why:
        print(f"screenshot: {why}", file=sys.stderr)
        return 2
    screenshot(a.html, a.png, a.tick, a.width, a.height, a.full_page)
    print(a.png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
