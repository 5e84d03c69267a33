"""The linearized fixed-base M1 loop of scenario 1 against the total loop delay
(``orbhls.loop_analysis``, ``docs/loop-analysis.md``): the spectral radius for the three gain
shapings of the joint PD, and the eigenvalues in the complex plane at 2 ms of loop delay.

    python -m orbhls.validation.loop_analysis [REPO]

draws ``REPO/docs/validation/loop_analysis.png`` from ``REPO/assets`` (``REPO`` defaults to
the current folder, the repository)."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import numpy as np

import orbhls

from .plotting import plt

SCENARIO = Path("assets") / "scenarios" / "scenario1_lwr4.toml"
GAINS = ("full", "full_at_start", "diagonal")
DELAYS = (0, 25)


def analyses(at: str = "start", root: Path = Path(".")) -> dict[str, dict]:
    """``orbhls.loop_analysis`` of scenario 1 (of the repository ``root``) for each gain
    shaping."""
    scenario = root / SCENARIO
    out = {}
    for g in GAINS:
        config = tomllib.loads(scenario.read_text())
        config["obsw"]["gains"] = g
        s = orbhls.Scenario.from_dict(config, base_dir=scenario.parent)
        out[g] = orbhls.loop_analysis(s, delays=DELAYS, at=at)
    return out


def figure(out_dir: str | Path, root: Path = Path(".")) -> Path:
    """Saves ``loop_analysis.png`` in ``out_dir``: the spectral radius against the total loop
    delay (at the start and at the goal of scenario 1's motion, from the repository
    ``root``), and the eigenvalues at 2 ms; returns its path."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    colors = {"full": "tab:green", "full_at_start": "tab:blue", "diagonal": "tab:red"}
    for ax, at in zip(axes[:2], ("start", "goal"), strict=True):
        for g, a in analyses(at, root).items():
            ax.plot(a["delays"], a["spectral_radius"], "o-", ms=3, color=colors[g], label=g)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("total loop delay (ms)")
        ax.set_ylabel("spectral radius")
        ax.set_title(f"linearized at the {at} (q0)" if at == "start" else "linearized at the goal")
        ax.legend()
    ax = axes[2]
    t = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(t), np.sin(t), "k", lw=0.8)
    for g, a in analyses("start", root).items():
        z = a["eigenvalues"][2]
        ax.plot(z.real, z.imag, ".", color=colors[g], label=g)
    ax.set_aspect("equal")
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_title("eigenvalues at 2 ms, at the start")
    ax.legend(loc="lower left")
    fig.tight_layout()
    path = out_dir / "loop_analysis.png"
    fig.savefig(path)
    plt.close(fig)
    return path


if __name__ == "__main__":
    repo = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    print(figure(repo / "docs" / "validation", repo))
