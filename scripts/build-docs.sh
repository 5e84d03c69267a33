#!/usr/bin/env bash
# Builds the documentation site into site/ (MkDocs + Material + mkdocstrings):
#   1. assembles its source in target/site-src: the pages of docs/site/, the documents of docs/
#      (method, validation report and figures, architecture, ...), and the scenario keys
#      generated from the scenario schema (scripts/scenario_keys.py, checked against the
#      installed package);
#      and the Rust API (`cargo doc --workspace --no-deps`, as rust/);
#   2. `mkdocs build --strict` (a broken link or reference fails the build).
# Usage: scripts/build-docs.sh   (from anywhere; needs cargo and python3 >= 3.11)
#
# Its virtual environment (target/docs-venv) holds MkDocs and its plugins, playwright for
# scripts/check_site.py, and the orbhls wheel of dist/ (built by scripts/build-wheels.sh when
# dist/ has none), which the API reference and the scenario keys' check read.
# Then: python scripts/check_doc_examples.py target/site-src   runs the pages' examples,
#       target/docs-venv/bin/python scripts/check_site.py      loads the site in chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
venv="${ORBHLS_DOCS_VENV:-$repo/target/docs-venv}"
src="$repo/target/site-src"

step() { printf '\n==> %s\n' "$*"; }

step "docs environment: $venv"
# A venv's scripts name its interpreter by absolute path: one moved with target/ (or made
# for another checkout) is made again.
shebang="$(head -n 1 "$venv/bin/pip" 2> /dev/null || true)"
if [ ! -x "$venv/bin/python" ] || [ "${shebang#"#!$venv/bin/"}" = "$shebang" ]; then
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --upgrade pip
fi
"$venv/bin/python" -m pip install --quiet "mkdocs==1.6.1" "mkdocs-material==9.8.1" \
  "mkdocstrings==1.0.8" "mkdocstrings-python==2.0.11" "playwright==1.66.1" "ruff~=0.17.0"
shopt -s nullglob
wheels=(dist/orbhls-*-manylinux_*_x86_64.whl)
shopt -u nullglob
if [ "${#wheels[@]}" -eq 0 ]; then
  ORBHLS_SKIP_SDIST_BUILD=1 scripts/build-wheels.sh
  wheels=(dist/orbhls-*-manylinux_*_x86_64.whl)
fi
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps "${wheels[0]}"
"$venv/bin/python" -m pip install --quiet "numpy>=1.23"

step "site source: $src"
rm -rf "$src"
mkdir -p "$src"
cp -r docs/site/. "$src/"
for doc in method.md architecture.md loop-analysis.md urdf.md protocol.md validation.md; do
  cp "docs/$doc" "$src/$doc"
done
cp -r docs/validation "$src/validation"
cp docs/scene.png "$src/scene.png"
mkdir -p "$src/campaigns"
cp docs/campaigns/report.md "$src/campaigns/report.md"
cp -r docs/campaigns/report "$src/campaigns/report"
# Two fences of the copied documents without a language: the layer diagram is text; the
# validation report's commands are its full run (about 20 minutes), which scripts/test-all.sh
# runs and compares with the committed report, so the site shows them without running them.
"$venv/bin/python" - "$src" <<'EOF'
import sys
from pathlib import Path

src = Path(sys.argv[1])


def first_bare_fence(name, new):
    path = src / name
    lines = path.read_text().splitlines()
    at = lines.index("```")
    lines[at : at + 1] = new
    path.write_text("\n".join(lines) + "\n")


first_bare_fence("architecture.md", ["```text"])
first_bare_fence(
    "validation.md",
    [
        "<!-- example: illustration the full run; scripts/test-all.sh runs it and diffs this page -->",
        "```sh",
    ],
)
EOF
# The Python package as the API reference reads it: a copy whose Sphinx roles
# (:class:`Model`, :meth:`Hls.step`) are written as code, which mkdocstrings shows as such.
rm -rf "$repo/target/site-python"
mkdir -p "$repo/target/site-python"
cp -r python/orbhls "$repo/target/site-python/orbhls"
find "$repo/target/site-python" -name '__pycache__' -prune -exec rm -rf {} +
"$venv/bin/python" - "$repo/target/site-python" <<'EOF'
import re
import sys
from pathlib import Path

role = re.compile(r":(?:class|meth|func|attr|mod|exc|data|obj):`~?([^`]+)`")
# The extension's classes are built by `__new__`; written as `__init__`, the reference shows
# the constructor's signature, with its defaults, on the class.
new = re.compile(r"def __new__\(\n(\s+)cls,((?:\n.*?)*?)\n(\s+)\) -> \w+: \.\.\.")
for f in Path(sys.argv[1]).rglob("*.py*"):
    text = role.sub(r"``\1``", f.read_text())
    text = new.sub(r"def __init__(\n\1self,\2\n\3) -> None: ...", text)
    text = re.sub(r"def __new__\(\n(\s+)cls, (.*)\n(\s+)\) -> \w+: \.\.\.",
                  r"def __init__(\n\1self, \2\n\3) -> None: ...", text)
    if "def __new__" in text:
        sys.exit(f"{f}: a __new__ left that the reference would not show")
    f.write_text(text)
EOF
# The table of the shipped scenarios, from their files.
"$venv/bin/python" - "$src/guides/scenarios.md" <<'EOF'
import sys
import tomllib
from pathlib import Path

page = Path(sys.argv[1])
rows = ["| file | facility | description |", "|---|---|---|"]
for f in sorted(Path("assets/scenarios").glob("*.toml")):
    s = tomllib.loads(f.read_text())
    rows.append(f"| `{f.name}` | `{s['facility']['kind']}` | {s.get('description', '')} |")
text = page.read_text()
if "<!-- shipped-scenarios -->" not in text:
    sys.exit(f"{page}: no <!-- shipped-scenarios --> to replace")
page.write_text(text.replace("<!-- shipped-scenarios -->", "\n".join(rows)))
EOF
# The scenario keys from the schema's source, checked against the installed orbhls.
(cd "$(mktemp -d)" && "$venv/bin/python" "$repo/scripts/scenario_keys.py" \
  "$src/guides/scenario-keys.md" --check)

step "Rust API: cargo doc --workspace --no-deps, into the site as rust/"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
cp -r target/doc "$src/rust"

step "mkdocs build --strict"
rm -rf site
"$venv/bin/mkdocs" build --strict --config-file mkdocs.yml
for page in site/rust/orbhls/index.html site/rust/orbhls_core/index.html site/rust/orbhls_sim/index.html; do
  [ -f "$page" ] || { echo "missing $page" >&2; exit 1; }
done
echo "site: $(find site -name '*.html' -not -path 'site/rust/*' | wc -l) pages and" \
  "$(find site/rust -name '*.html' | wc -l) pages of Rust API in site/"
