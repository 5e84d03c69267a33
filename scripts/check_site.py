"""Checks the built documentation site (site/) in a real headless browser.

Serves site/ on 127.0.0.1 on a free port (a server thread of this script, stopped at the end),
drives Debian's chromium through playwright (its executable, not playwright's own download),
and checks, with bounded waits:

* every page of the site loads (HTTP 200), has its heading and a navigation, and requests
  nothing that fails (no 404 for a stylesheet, script or image) and logs no error;
* the search finds a term of the method's page and a key that only the generated scenario
  keys page holds, and its results link to those pages;
* the Python API page holds the classes, and the Rust API pages load.

    python scripts/check_site.py [SITE_DIR]    (default site/; CHROMIUM=/path overrides)
"""

from __future__ import annotations

import functools
import http.server
import os
import shutil
import sys
import threading
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parent.parent
TIMEOUT_MS = 15_000


class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def chromium() -> str:
    path = (
        os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    )
    if not path:
        sys.exit("no chromium: apt-get install chromium (or set CHROMIUM)")
    return path


def pages(site: Path) -> list[str]:
    """The URL paths of the site's pages (the Rust API aside)."""
    out = []
    for html in sorted(site.rglob("index.html")):
        rel = html.relative_to(site).parent
        if rel.parts and rel.parts[0] in ("rust", "assets", "search"):
            continue
        out.append("/" if rel == Path(".") else f"/{rel.as_posix()}/")
    return out


def search(page, base: str, term: str, expect_path: str) -> int:
    """Types `term` into the search box; returns the number of results linking to
    `expect_path`."""
    page.goto(f"{base}/")
    box = page.locator("input.md-search__input")
    box.click()
    box.fill(term)
    page.wait_for_selector(".md-search-result__item", timeout=TIMEOUT_MS)
    links = page.locator(".md-search-result__item a").evaluate_all("els => els.map(e => e.href)")
    hits = [h for h in links if expect_path in h]
    print(f"search {term!r}: {len(links)} results, {len(hits)} on {expect_path}")
    return len(hits)


def main() -> int:
    site = Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "site").resolve()
    if not (site / "index.html").is_file():
        sys.exit(f"{site}: no site (run scripts/build-docs.sh)")
    handler = functools.partial(Quiet, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{server.server_address[1]}"
    print(f"serving {site} on {base}")
    failures: list[str] = []
    t0 = time.monotonic()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(
                executable_path=chromium(), headless=True, args=["--no-sandbox"]
            )
            page = browser.new_page()
            page.set_default_timeout(TIMEOUT_MS)
            bad: list[str] = []
            page.on(
                "response", lambda r: bad.append(f"{r.status} {r.url}") if r.status >= 400 else None
            )
            # A request cut short by the next navigation (net::ERR_ABORTED) is not a failure;
            # a missing file is a 404 above; anything else (another host, a refused
            # connection) is.
            page.on(
                "requestfailed",
                lambda r: (
                    None
                    if "ERR_ABORTED" in (r.failure or "")
                    else bad.append(f"failed {r.url}: {r.failure}")
                ),
            )
            page.on(
                "console", lambda m: bad.append(f"console {m.text}") if m.type == "error" else None
            )

            listed = pages(site)
            for path in listed:
                bad.clear()
                response = page.goto(base + path, wait_until="load")
                if response is None or response.status != 200:
                    failures.append(f"{path}: HTTP {response.status if response else 'none'}")
                    continue
                h1 = page.locator("article h1").first.inner_text()
                nav = page.locator("nav.md-nav--primary").count()
                if not h1.strip() or not nav:
                    failures.append(f"{path}: no heading or navigation")
                if bad:
                    failures.append(f"{path}: {bad[:3]}")
                print(f"page {path}: {h1.strip()!r}")
            if len(listed) < 15:
                failures.append(f"only {len(listed)} pages found")

            bad.clear()
            if search(page, base, "momentum map", "/method/") == 0:
                failures.append("search: 'momentum map' finds nothing on the method page")
            if search(page, base, "ft_tare_samples", "/guides/scenario-keys/") == 0:
                failures.append("search: 'ft_tare_samples' finds nothing on the scenario keys page")

            page.goto(f"{base}/api/python/")
            for name in (
                "orbhls._orbhls.Model",
                "orbhls._orbhls.M1",
                "orbhls._orbhls.Scenario",
                "orbhls.log.read_log",
            ):
                if page.locator(f"[id='{name}']").count() != 1:
                    failures.append(f"Python API: no entry {name}")

            page.goto(f"{base}/api/rust/")
            page.locator("a[href$='rust/orbhls_core/']").first.click()
            page.wait_for_load_state("load")
            if "orbhls_core" not in page.title():
                failures.append(f"Rust API: the link leads to {page.url} ({page.title()!r})")
            print(f"Rust API: {page.title()!r}")
            browser.close()
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=5)
    for f in failures:
        print("FAILED:", f, file=sys.stderr)
    print(f"browser check: {len(failures)} failures in {time.monotonic() - t0:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
