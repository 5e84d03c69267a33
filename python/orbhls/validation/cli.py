"""The command line: runs every experiment and writes ``OUT/validation.md`` and
the figures ``OUT/validation/*.png``; a full run then fails when a claim's status or a headline
figure departs from what ``expected`` says (after writing the report, so it can be read)."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from . import cutoff_sweep, delay_sweep, scenario1_fixed, scenario1_vehicle, scenario2, theorems
from .claims import CLAIMS
from .context import Context
from .expected import check
from .plotting import Figures
from .report import write
from .runs import combine, log, run_all, settings

# The report's sections, in order.
EXPERIMENTS = (scenario1_fixed, scenario1_vehicle, scenario2, theorems, delay_sweep, cutoff_sweep)


def generate(out: Path, root: Path, quick: bool = False, jobs: int = 2) -> str:
    """Runs every experiment, writes ``out/validation.md`` and ``out/validation/*.png``, and
    returns the markdown."""
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="orbhls-validation-") as work:
        st = settings(quick, root, Path(work))
        runs = combine([r for e in EXPERIMENTS for r in e.runs(st)])
        log(f"running {len(runs)} scenarios, {jobs} at a time ...")
        results = run_all(st, runs, jobs)
    ctx = Context(st, Figures(out / "validation"))
    sections = []
    for e in EXPERIMENTS:
        log(f"  analysing {e.__name__.rsplit('.', 1)[-1]}")
        sections.append(e.analyse(ctx, results))
    text = write(CLAIMS, sections, results, quick)
    (out / "validation.md").write_text(text)
    log(
        f"wrote {out / 'validation.md'} and {len(ctx.figures.names)} figures in {out / 'validation'}"
    )
    if not quick:
        measured = {k: v for s in sections for k, v in s.measured.items()}
        problems = check(CLAIMS, measured)
        if problems:
            raise SystemExit(
                "the claims table departs from python/orbhls/validation/expected.py:\n  "
                + "\n  ".join(problems)
            )
        log(f"every claim as expected ({len(measured)} claims)")
    return text


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m orbhls.validation", description=__doc__.split("\n\n")[0]
    )
    ap.add_argument("--quick", action="store_true", help="shortened runs and sweeps")
    ap.add_argument("--out", type=Path, default=Path("docs"), help="output folder (default: docs)")
    ap.add_argument(
        "--root",
        type=Path,
        default=Path("."),
        help="the repository, for assets/scenarios (default: .)",
    )
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    if not (root / "assets" / "scenarios").is_dir():
        ap.error(f"{root} has no assets/scenarios: give the repository with --root")
    generate(args.out.resolve(), root, args.quick, args.jobs)
    return 0
