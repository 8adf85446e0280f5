"""The built site in a real browser: headless Chromium opens the pages over HTTP and no
page logs a console message (an uncaught error, a resource that fails to load, ...).
Skipped where Chromium is not installed."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

#: [ms] of virtual time the pages get to run their scripts
BUDGET_MS = 4000
#: [s] one Chromium run that takes longer has hung
TIMEOUT = 300
CHECK_PAGE = "__browser_check__.html"
_CONSOLE = re.compile(r":CONSOLE[:(]\d+\)?\] (.*)")


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _pages(site: Path) -> list[str]:
    """The home page, one page of each kind the site has (prose with equations and
    pictures, the generated CLI reference, the results' tables, a tutorial) and one page
    of the generated API reference: each brings its own scripts and styles."""
    wanted = ["index.html", "concepts/model/index.html", "reference/cli/index.html",
              "results/index.html", "tutorials/plans/index.html"]
    pages = [p for p in wanted if (site / p).exists()]
    api = sorted(str(p.relative_to(site)) for p in (site / "reference" / "api").rglob(
        "index.html"))
    return pages + api[1:2]


def console_messages(chromium: str, url: str) -> list[str]:
    """The console messages Chromium logs while it loads ``url``."""
    done = subprocess.run(
        [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
         "--enable-logging=stderr", "--v=0", f"--virtual-time-budget={BUDGET_MS}",
         "--dump-dom", url],
        capture_output=True, text=True, timeout=TIMEOUT)
    assert "</html>" in done.stdout, done.stderr[-2000:]
    return [m.group(1) for m in map(_CONSOLE.search, done.stderr.splitlines()) if m]


@pytest.fixture
def served(built_site: Path):  # noqa: ANN201
    """The site on a local HTTP server (a page opened from file:// may not fetch)."""
    server = subprocess.Popen(
        [sys.executable, "-u", "-m", "http.server", "0", "--bind", "127.0.0.1",
         "--directory", str(built_site)],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = server.stdout.readline() if server.stdout else ""
        port = re.search(r"port (\d+)", line)
        assert port, line
        yield f"http://127.0.0.1:{port.group(1)}/"
    finally:
        server.terminate()
        server.wait(timeout=10)


@pytest.mark.slow
def test_pages_log_no_console_message(built_site: Path, served: str) -> None:
    chromium = _chromium()
    if chromium is None:
        pytest.skip("chromium is not installed")
    frames = "".join(f'<iframe src="{p}"></iframe>' for p in _pages(built_site))
    check = built_site / CHECK_PAGE
    check.write_text(f"<!doctype html><html><body>{frames}</body></html>", encoding="utf-8")
    try:
        assert console_messages(chromium, served + CHECK_PAGE) == []
    finally:
        check.unlink()


def test_a_page_error_is_seen(tmp_path: Path) -> None:
    chromium = _chromium()
    if chromium is None:
        pytest.skip("chromium is not installed")
    page = tmp_path / "bad.html"
    page.write_text("<html><body><script>no_such_function()</script></body></html>")
    messages = console_messages(chromium, page.as_uri())
    assert any("no_such_function" in m for m in messages), messages
