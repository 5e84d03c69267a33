#!/usr/bin/env python3
"""Log-log plot and fitted slopes of the scaling study (benches/scaling.rs).

Reads criterion's median estimates,
``target/criterion/scaling_<algorithm>/<topology>_<base>/<joints>/new/estimates.json``, fits
the slope of log(time) against log(joints) by least squares over all sizes and between the
two largest sizes, and writes ``docs/scaling.png`` (log-log, one panel per algorithm, one
line per topology and base, reference slopes 1 and 2 dashed) and ``docs/scaling.md`` (the
medians, the slopes and how to rerun).

Usage (from the repository root)::

    cargo bench --bench scaling
    python3 scripts/plot_scaling.py [--criterion target/criterion] [--out docs]

Needs numpy and matplotlib.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ALGORITHMS = ["rnea", "aba", "crba", "frame_jacobian"]
TOPOLOGIES = ["chain", "tree"]
BASES = ["fixed", "floating"]
SIZES = [7, 14, 28, 56]
BASE_COLORS = {"fixed": "C0", "floating": "C1"}
STYLES = {"chain": ("-", "o"), "tree": (":", "s")}


def load(criterion: Path) -> dict:
    """Median times (ns) keyed by (algorithm, topology, base) -> list over SIZES."""
    medians = {}
    missing = []
    for alg in ALGORITHMS:
        for topo in TOPOLOGIES:
            for base in BASES:
                row = []
                for n in SIZES:
                    f = (
                        criterion
                        / f"scaling_{alg}"
                        / f"{topo}_{base}"
                        / str(n)
                        / "new"
                        / "estimates.json"
                    )
                    if not f.is_file():
                        missing.append(str(f))
                        continue
                    row.append(json.loads(f.read_text())["median"]["point_estimate"])
                if len(row) == len(SIZES):
                    medians[(alg, topo, base)] = row
    if missing:
        sys.exit(
            "missing criterion results (run `cargo bench --bench scaling`):\n  "
            + "\n  ".join(missing)
        )
    return medians


def slope(ns, ts) -> float:
    """Least-squares slope of log t against log n."""
    return float(np.polyfit(np.log(ns), np.log(ts), 1)[0])


def plot(medians: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, axes = plt.subplots(2, 2, figsize=(10, 8), sharex=True)
    n = np.array(SIZES, float)
    for ax, alg in zip(axes.flat, ALGORITHMS, strict=True):
        for topo in TOPOLOGIES:
            for base in BASES:
                ts = np.array(medians[(alg, topo, base)]) / 1e3
                ls, marker = STYLES[topo]
                ax.loglog(
                    n,
                    ts,
                    ls,
                    marker=marker,
                    color=BASE_COLORS[base],
                    label=f"{topo}, {base} (slope {slope(SIZES, ts):.2f})",
                )
        # Reference slopes through the smallest fixed-base chain time.
        t0 = medians[(alg, "chain", "fixed")][0] / 1e3
        for p, grey in ((1, "0.45"), (2, "0.7")):
            ax.loglog(n, t0 * (n / n[0]) ** p, "--", color=grey, lw=1, label=f"slope {p}")
        ax.set_title(alg)
        ax.set_xticks(SIZES)
        ax.set_xticklabels([str(s) for s in SIZES])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    for ax in axes[1]:
        ax.set_xlabel("revolute joints")
    for ax in axes[:, 0]:
        ax.set_ylabel("median CPU time per call (us)")
    fig.suptitle("Scaling with the number of joints: chains (solid) and binary trees (dotted)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def table(medians: dict) -> str:
    head = "| algorithm | topology | base | " + " | ".join(f"{n} joints (us)" for n in SIZES)
    head += " | slope (all) | slope 28-56 |\n"
    head += "|---|---|---|" + "---:|" * len(SIZES) + "---:|---:|\n"
    rows = []
    for alg in ALGORITHMS:
        for topo in TOPOLOGIES:
            for base in BASES:
                ts = medians[(alg, topo, base)]
                cells = " | ".join(f"{t / 1e3:.2f}" for t in ts)
                rows.append(
                    f"| {alg} | {topo} | {base} | {cells} | {slope(SIZES, ts):.2f} | "
                    f"{slope(SIZES[-2:], ts[-2:]):.2f} |"
                )
    return head + "\n".join(rows) + "\n"


def markdown(medians: dict) -> str:
    return f"""# Scaling with the number of joints

The recursive algorithms timed on synthetic models of 7, 14, 28 and 56 revolute joints
(`benches/scaling.rs`): serial **chains** (link `i` hangs from link `i - 1`, depth `n`) and
binary **trees** (link `i` hangs from link `i / 2`, depth about `log2 n`), fixed and
floating base, with seeded random joint axes, link placements and physically consistent
inertias. Each entry is criterion's median time of one call, measured as the thread's CPU
time so that the load of a shared machine (time spent waiting for a core) stays out of it;
the slopes are least-squares fits of log(time) against log(joints), over all four sizes and
between the two largest.

![log-log plot of the median times](scaling.png)

{table(medians)}
Expected: RNEA, ABA and the frame Jacobian are O(n), slope 1. CRBA is O(n d) for a tree of
depth d: after the O(n) pass that transforms every inertia to the root frame and sums the
composite inertias, each joint's column `I^C_i s_i` is projected on the axis of every
ancestor, one 6-vector dot product per (joint, ancestor) pair. That is O(n^2) on a chain
(d = n) but O(n log n) on a binary tree (d about log2 n), which is why CRBA on a tree is
lighter than on a chain of the same size: the work follows the depth, not the joint count.
(Clearing the dense n x n matrix is O(n^2) for every topology, but it is a memset.) The
quadratic term is cheap per pair next to a 6x6 inertia transform per body, so at these sizes
the linear pass still weighs most and the fitted slope of CRBA on a chain lies between 1 and
2, rising towards 2 with size (the 28-56 column). A floating base adds six rows and
columns, O(n) more work, not a new trend.

Absolute times depend on the machine and on its load; the slopes are the result. Rerun:

```sh
cargo bench --bench scaling           # about two minutes: 64 points, 1 s of measurement each
python3 scripts/plot_scaling.py       # rewrites docs/scaling.png and docs/scaling.md
```
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--criterion", type=Path, default=ROOT / "target" / "criterion")
    ap.add_argument("--out", type=Path, default=ROOT / "docs")
    args = ap.parse_args()
    medians = load(args.criterion)
    args.out.mkdir(parents=True, exist_ok=True)
    plot(medians, args.out / "scaling.png")
    (args.out / "scaling.md").write_text(markdown(medians))
    print(table(medians), end="")
    print(f"wrote {args.out / 'scaling.png'} and {args.out / 'scaling.md'}")


if __name__ == "__main__":
    main()
