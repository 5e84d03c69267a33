"""Runs every code example of the documentation site's pages.

The pages are the Markdown files of the site's source (scripts/build-docs.sh assembles them in
target/site-src). Each fenced block is, by its language:

* ``python``: run with this interpreter; ``sh``/``bash``: run with ``bash -euo pipefail``.
  Both run in a scratch folder in which the repository's top-level entries (``assets``,
  ``examples``, ``target``, ...) are linked, so that what they write stays out of the
  repository. A block that only includes a file (``--8<-- "examples/m1_loop.py"``) runs that
  file.
* ``rust``: an included example (``--8<-- "examples/NAME.rs"``), which CI builds with
  ``cargo clippy --all-targets`` and runs where scripts/test-all.sh says so, or a quote of one,
  marked ``<!-- example: quote examples/NAME.rs -->`` on the line before: every line of the
  block must be a line of that file.
* ``toml``: parsed; ``xml``: parsed; ``text``: shown, not run (equations, layouts, output).
* marked ``<!-- example: illustration REASON -->`` on the line before: not run; counted and
  listed, and there should be few.

A block without a language is an error, as is any other language.

    python scripts/check_doc_examples.py SITE_SOURCE_DIR
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FENCE = re.compile(r"^(\s*)```(\S*)\s*$")
MARK = re.compile(r"<!--\s*example:\s*(illustration|quote)\s+(.+?)\s*-->")
SNIPPET = re.compile(r'^--8<--\s+"([^"]+)"\s*$')
TIMEOUT = 600


def blocks(path: Path):
    """(line, language, body, marker) of each fenced block of a page."""
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, lang, start = m[1], m[2], i
        body = []
        i += 1
        while i < len(lines) and not re.match(rf"^{indent}```\s*$", lines[i]):
            body.append(lines[i][len(indent) :])
            i += 1
        prev = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        mark = MARK.search(prev)
        yield start + 1, lang, "\n".join(body), (mark[1], mark[2]) if mark else None
        i += 1


def scratch() -> Path:
    d = Path(tempfile.mkdtemp(prefix="orbhls-doc-example-"))
    for entry in ROOT.iterdir():
        if entry.name not in (".git",):
            (d / entry.name).symlink_to(entry)
    return d


def run(cmd: list[str], cwd: Path) -> None:
    env = dict(os.environ, MPLBACKEND="Agg")
    # `python`, `pip` of the interpreter running this checker come first.
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    done = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    if done.returncode != 0:
        raise RuntimeError(
            f"exit {done.returncode}\n--- stdout\n{done.stdout[-3000:]}\n--- stderr\n{done.stderr[-3000:]}"
        )


def check(page: Path, line: int, lang: str, body: str, mark) -> str:
    """Runs or checks one block; returns what was done."""
    snippet = SNIPPET.match(body.strip())
    included = ROOT / snippet[1] if snippet else None
    if included and not included.is_file():
        raise RuntimeError(f"included file {snippet[1]} does not exist")
    if mark and mark[0] == "illustration":
        return f"illustration ({mark[1]})"
    if lang in ("python", "py"):
        d = scratch()
        if included:
            run([sys.executable, str(included)], d)
            return f"ran {snippet[1]}"
        (d / "_example.py").write_text(body + "\n")
        run([sys.executable, "_example.py"], d)
        return "ran"
    if lang in ("sh", "bash", "shell"):
        d = scratch()
        script = included.read_text() if included else body
        (d / "_example.sh").write_text(script + "\n")
        run(["bash", "-euo", "pipefail", "_example.sh"], d)
        return "ran"
    if lang == "rust":
        if included:
            if included.parent != ROOT / "examples":
                raise RuntimeError("a Rust block includes a cargo example of examples/")
            return f"cargo-example {snippet[1]}"
        if not (mark and mark[0] == "quote"):
            raise RuntimeError("a Rust block must include or quote a cargo example")
        source = ROOT / mark[1]
        if source.parent != ROOT / "examples" or not source.is_file():
            raise RuntimeError(f"{mark[1]} is not a cargo example of examples/")
        have = {x.strip() for x in source.read_text().splitlines()}
        missing = [x for x in body.splitlines() if x.strip() and x.strip() not in have]
        if missing:
            raise RuntimeError(f"lines not in {mark[1]}: {missing[:5]}")
        return f"quotes {mark[1]}"
    if lang == "toml":
        tomllib.loads(included.read_text() if included else body)
        return "parsed"
    if lang == "xml":
        ET.fromstring(body)
        return "parsed"
    if lang == "text":
        return "text"
    raise RuntimeError(
        f"a code block needs a language (python, sh, rust, toml, xml, text), not {lang!r}"
    )


def main() -> int:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    src = Path(sys.argv[1])
    pages = sorted(src.rglob("*.md"))
    if not pages:
        sys.exit(f"no pages in {src}")
    counts: dict[str, int] = {}
    failures, illustrations = [], []
    for page in pages:
        for line, lang, body, mark in blocks(page):
            where = f"{page.relative_to(src)}:{line}"
            t0 = time.monotonic()
            try:
                what = check(page, line, lang, body, mark)
            except Exception as e:
                failures.append(f"{where} ({lang or 'no language'}): {e}")
                print(f"FAIL {where}", flush=True)
                continue
            kind = what.split(" ")[0]
            counts[kind] = counts.get(kind, 0) + 1
            if kind == "illustration":
                illustrations.append(f"{where}: {what}")
            print(f"ok   {where} ({lang}): {what}, {time.monotonic() - t0:.1f} s", flush=True)
    print("blocks:", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    for x in illustrations:
        print("not run:", x)
    for f in failures:
        print("FAILED:", f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
