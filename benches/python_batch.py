#!/usr/bin/env python3
"""Throughput of the Python batched calls against the Rust loop over the same states.

For N LWR-4 states (fixed and floating base) it times ``Model.rnea_batch``,
``crba_batch``, ``aba_batch`` and ``frame_jacobian_batch`` (median over the repeats, per
state) and runs ``cargo run --release --example batch_throughput N REPEATS`` for the Rust
time per call of the same algorithms on the same states. The two alternate over several
rounds, so that a change of the machine's load affects both alike. Each side measures the
wall-clock time and the thread's CPU time (``time.thread_time_ns``; the example reads the
same clock), which leaves out the time spent waiting for a core and so stays steady on a
shared machine. The example also times its loop storing every result in a buffer allocated
once for the batch, as a batched call must ("Rust+out"). It prints the medians over the
rounds of each round's median, and the ratios Python / Rust; the target is a ratio of at
most 1.2 (Python within 20 % of Rust).
Not part of the tests: the numbers depend on the machine and its load.

Usage (from the repository root, with the ``orbhls`` package installed; the example is built
into ``CARGO_TARGET_DIR`` when that is set)::

    python3 benches/python_batch.py [--n 10000] [--repeats 5] [--rounds 5]
"""

import argparse
import os
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import orbhls

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 1.2


def states(model, n):
    """The states of examples/batch_throughput.rs: row k, joint or velocity index i."""
    k = np.arange(n, dtype=float)[:, None]
    iq = np.arange(model.nq, dtype=float)[None, :]
    iv = np.arange(model.nv, dtype=float)[None, :]
    q = 0.9 * model.upper[None, :] * np.sin(0.7 * k + 1.3 * iq)
    v = np.sin(0.3 * k + 0.5 * iv)
    a = np.cos(0.2 * k + 0.9 * iv)
    tau = 5.0 * np.sin(0.11 * k + 0.4 * iv)
    return q, v, a, tau


def per_state_ns(f, n, repeats):
    """Medians over `repeats` calls of f() (one batch of n states) of the wall-clock and CPU
    time per state (ns)."""
    f()  # warm-up
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter_ns(), time.thread_time_ns()
        f()
        c1, t1 = time.thread_time_ns(), time.perf_counter_ns()
        wall.append((t1 - t0) / n)
        cpu.append((c1 - c0) / n)
    return statistics.median(wall), statistics.median(cpu)


def python_times(n, repeats):
    out = {}
    models = {
        "lwr4_fixed": orbhls.Model.from_urdf(ROOT / "assets" / "lwr4.urdf"),
        "lwr4_floating": orbhls.Model.from_urdf(ROOT / "assets" / "orbital_lwr4.urdf", floating_base=True),
    }
    for label, m in models.items():
        q, v, a, tau = states(m, n)
        calls = {
            "rnea": lambda: m.rnea_batch(q, v, a),
            "crba": lambda: m.crba_batch(q),
            "aba": lambda: m.aba_batch(q, v, tau),
            "frame_jacobian": lambda: m.frame_jacobian_batch(q, "tool"),
        }
        for alg, f in calls.items():
            out[(label, alg)] = per_state_ns(f, n, repeats)
    return out


def rust_times(n, repeats):
    subprocess.run(["cargo", "build", "--quiet", "--release", "--example", "batch_throughput"], cwd=ROOT, check=True)
    # cargo builds into CARGO_TARGET_DIR when it is set (relative to the repository root).
    target = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
    text = subprocess.run(
        [str(target / "release" / "examples" / "batch_throughput"), str(n), str(repeats)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    out = {}
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        label, alg, wall, cpu, cpu_store = line.split()
        out[(label, alg)] = (float(wall), float(cpu), float(cpu_store))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10000, help="states per batch")
    ap.add_argument("--repeats", type=int, default=5, help="timed batches per call and round")
    ap.add_argument("--rounds", type=int, default=5, help="alternations of Rust and Python")
    args = ap.parse_args()
    rust_rounds, py_rounds = [], []
    for _ in range(args.rounds):
        rust_rounds.append(rust_times(args.n, args.repeats))
        py_rounds.append(python_times(args.n, args.repeats))
    med = lambda rounds, key, i: statistics.median(r[key][i] for r in rounds)  # noqa: E731
    print(f"median time per state (ns), N = {args.n}, {args.rounds} rounds of {args.repeats} batches")
    print("CPU time: Rust = the bare single-state loop, Rust+out = the same storing each result")
    print(
        f"{'model':<14} {'algorithm':<15} {'Rust':>8} {'Rust+out':>8} {'Python':>8} {'ratio':>6} "
        f"{'vs +out':>7}   wall: {'Rust':>8} {'Python':>8} {'ratio':>6}"
    )
    worst = {"CPU": 0.0, "CPU, vs Rust+out,": 0.0, "wall-clock": 0.0}
    for key in py_rounds[0]:
        r_wall, r_cpu, r_out = (med(rust_rounds, key, i) for i in range(3))
        p_wall, p_cpu = (med(py_rounds, key, i) for i in range(2))
        ratios = (p_cpu / r_cpu, p_cpu / r_out, p_wall / r_wall)
        for what, ratio in zip(worst, ratios):
            worst[what] = max(worst[what], ratio)
        print(
            f"{key[0]:<14} {key[1]:<15} {r_cpu:8.1f} {r_out:8.1f} {p_cpu:8.1f} {ratios[0]:6.3f} "
            f"{ratios[1]:7.3f}   wall: {r_wall:8.1f} {p_wall:8.1f} {ratios[2]:6.3f}"
        )
    for what, ratio in worst.items():
        verdict = "within" if ratio <= TARGET_RATIO else "NOT within"
        print(f"worst {what} ratio {ratio:.3f}: {verdict} the target {TARGET_RATIO}")


if __name__ == "__main__":
    main()
