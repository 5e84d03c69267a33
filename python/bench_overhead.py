"""Call overhead of the Python bindings: Model.rnea and M1.step on the KUKA LWR-4, beside
pinocchio.rnea on the same arm when Pinocchio is installed.

    python python/bench_overhead.py [--number N] [--repeat R]

Prints the median time per call (microseconds) over R repeats of N calls each.
"""

import argparse
import os
import statistics
import sys
import timeit
from pathlib import Path

# Running this file puts its folder, python/, first on sys.path, where the package's sources
# (without the compiled extension) would shadow the installed orbhls.
if sys.path and Path(sys.path[0]).resolve() == Path(__file__).resolve().parent:
    del sys.path[0]

import numpy as np  # noqa: E402
import orbhls  # noqa: E402

ASSETS = Path(__file__).resolve().parents[1] / "assets"


def medians_us(calls, number, repeat):
    """Median time per call (us) of each callable; the repeats of the candidates are
    interleaved so that a change of machine load affects them alike."""
    timers = {name: timeit.Timer(fn) for name, fn in calls.items()}
    for fn in calls.values():
        fn()  # warm up
    samples = {name: [] for name in calls}
    for _ in range(repeat):
        for name, timer in timers.items():
            samples[name].append(timer.timeit(number))
    return {name: 1e6 * statistics.median(s) / number for name, s in samples.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--number", type=int, default=20000, help="calls per repeat")
    ap.add_argument("--repeat", type=int, default=15, help="repeats")
    args = ap.parse_args()

    rng = np.random.default_rng(1)
    arm = orbhls.Model.from_urdf(ASSETS / "lwr4.urdf")
    orbital = orbhls.Model.from_urdf(ASSETS / "orbital_lwr4.urdf", floating_base=True)
    q = rng.uniform(0.5 * arm.lower, 0.5 * arm.upper)
    v, a = rng.uniform(-1, 1, 7), rng.uniform(-1, 1, 7)
    m1 = orbhls.M1(orbital, arm, "tool")
    m1.reset(q, v)
    tau_hat = np.zeros(7)

    calls = {
        "orbhls Model.rnea (7 dof)": lambda: arm.rnea(q, v, a),
        "orbhls M1.step": lambda: m1.step(q, v, tau_hat),
    }
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
    if pin is not None:
        model = pin.buildModelFromUrdf(str(ASSETS / "lwr4.urdf"))
        data = model.createData()
        ours, theirs = arm.rnea(q, v, a), pin.rnea(model, data, q, v, a)
        assert np.allclose(ours, theirs, rtol=1e-9, atol=1e-12), "rnea disagrees with Pinocchio"
        calls["pinocchio.rnea (7 dof)"] = lambda: pin.rnea(model, data, q, v, a)
    rows = list(medians_us(calls, args.number, args.repeat).items())

    print(
        f"orbhls {orbhls.__version__}, {args.repeat} x {args.number} calls, "
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores"
    )
    print(f"{'call':<28} {'median (us)':>12}")
    for name, t in rows:
        print(f"{name:<28} {t:>12.3f}")
    if pin is not None:
        print(f"ratio Model.rnea / pinocchio.rnea: {rows[0][1] / rows[2][1]:.2f}")
    else:
        print("pinocchio not installed: no side-by-side (pip install pin)")


if __name__ == "__main__":
    main()
