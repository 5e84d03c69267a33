"""Campaign benchmark (not a test): the overhead of a campaign per run, and runs per second
with one and two local workers.

* Overhead: the wall time of ``Campaign.from_toml(...).run(out, workers=1)`` (planning,
  validation, the concrete scenario files, the per-run records and the tables included)
  against the same runs done directly, ``Scenario.run(method, series=False)`` on scenarios
  built beforehand, one after the other. Target: below 5 %.
* Throughput: run-methods per second with ``workers=1`` and ``workers=2``. Target: a
  speed-up of at least 1.8 (on a machine with two free cores).

Medians over the repetitions (and the minima, less sensitive to other load on the machine). Usage::

    python benches/campaign.py [--runs 4] [--duration 1.0] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import orbhls

SCENARIO = Path(__file__).resolve().parents[1] / "assets" / "scenarios" / "scenario1_lwr4.toml"


def campaign_file(folder: Path, runs: int, duration: float) -> Path:
    """A Monte-Carlo campaign on scenario 1 with methods m1 and p1."""
    path = folder / "bench.toml"
    path.write_text(
        f'description = "campaign benchmark"\nscenario = "{SCENARIO}"\nmethods = ["m1", "p1"]\n'
        f"runs = {runs}\nseed = 7\n[overrides]\nduration = {duration}\n"
        '[[dispersion]]\nkey = "facility.errors.mass"\ndist = "uniform"\nlow = 0.0\nhigh = 0.05\n'
        '[[dispersion]]\nkey = "sensors.command_delay"\ndist = "choice"\nvalues = [0, 1, 2]\n',
        encoding="utf-8",
    )
    return path


def direct(path: Path) -> tuple[float, float]:
    """Wall and CPU time of the campaign's runs done directly, one after the other (s)."""
    campaign = orbhls.Campaign.from_toml(path)
    base = str(campaign.spec.scenario.parent)
    scenarios = [orbhls.Scenario.from_dict(r.scenario, base) for r in campaign.runs()]
    t0, c0 = time.perf_counter(), time.process_time()
    for s in scenarios:
        for m in campaign.methods:
            s.run(method=m, series=False)
    return time.perf_counter() - t0, time.process_time() - c0


def through_campaign(path: Path, workers: int) -> tuple[float, float]:
    """Wall and CPU time (every thread of the process) of the whole campaign into a fresh
    folder (s)."""
    with tempfile.TemporaryDirectory() as out:
        t0, c0 = time.perf_counter(), time.process_time()
        orbhls.Campaign.from_toml(path).run(Path(out) / "out", workers=workers)
        return time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    """Runs the benchmark and prints the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=4, help="Monte-Carlo draws (each with m1 and p1)")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3, help="repetitions (medians)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = campaign_file(Path(tmp), args.runs, args.duration)
        n = args.runs * 2
        wall: dict[str, list[float]] = {"direct": [], "w1": [], "w2": []}
        cpu: dict[str, list[float]] = {"direct": [], "w1": [], "w2": []}
        for _ in range(args.repeat):
            for key, fn in (
                ("direct", lambda: direct(path)),
                ("w1", lambda: through_campaign(path, 1)),
                ("w2", lambda: through_campaign(path, 2)),
            ):
                w, c = fn()
                wall[key].append(w)
                cpu[key].append(c)
    med = {k: statistics.median(v) for k, v in wall.items()}
    med_cpu = {k: statistics.median(v) for k, v in cpu.items()}
    print(
        f"scenario1_lwr4, {args.duration} s simulated, {n} run-methods (m1, p1), median of {args.repeat}, {os.cpu_count()} cores"
    )
    print(
        f"{'':24} {'wall (s)':>9} {'wall/run (ms)':>14} {'runs/s':>7} {'CPU (s)':>8} {'CPU/run (ms)':>13}"
    )
    for key, label in (
        ("direct", "direct Scenario.run"),
        ("w1", "campaign, 1 worker"),
        ("w2", "campaign, 2 workers"),
    ):
        print(
            f"{label:24} {med[key]:9.3f} {1e3 * med[key] / n:14.1f} {n / med[key]:7.2f} "
            f"{med_cpu[key]:8.3f} {1e3 * med_cpu[key] / n:13.1f}"
        )
    low = {k: min(v) for k, v in wall.items()}
    print(
        f"minima (wall, s): direct {low['direct']:.3f}, 1 worker {low['w1']:.3f}, "
        f"2 workers {low['w2']:.3f}: overhead {100 * (low['w1'] / low['direct'] - 1):+.1f} %, "
        f"speed-up {low['w1'] / low['w2']:.2f}x"
    )
    print(
        f"campaign overhead per run, 1 worker vs direct: wall {100 * (med['w1'] / med['direct'] - 1):+.1f} %, CPU {100 * (med_cpu['w1'] / med_cpu['direct'] - 1):+.1f} %  (target < 5 %)"
    )
    print(
        f"speed-up, 2 workers vs 1 (wall): {med['w1'] / med['w2']:.2f}x  (target >= 1.8x, with two free cores)"
    )


if __name__ == "__main__":
    main()
