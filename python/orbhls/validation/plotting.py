"""Figure helpers (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.text  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import smooth  # noqa: E402

__all__ = ["plt", "ticker", "Figures", "COLORS", "plot6", "shade", "log_drift", "same_ylim"]

ticker = matplotlib.ticker
LIN = ("x", "y", "z")
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "figure.dpi": 110,
    "savefig.dpi": 110,
}
plt.rcParams.update(STYLE)

# The Unicode symbols of the labels as mathtext (the default font lacks 𝒥).
MATHTEXT = (
    ("𝒥̃", r"$\tilde{\mathcal{J}}$"),
    ("𝒥_lin,ref", r"$\mathcal{J}_\mathrm{lin,ref}$"),
    ("𝒥_lin", r"$\mathcal{J}_\mathrm{lin}$"),
    ("𝒥_ang", r"$\mathcal{J}_\mathrm{ang}$"),
    ("𝒥", r"$\mathcal{J}$"),
    ("τ̂", r"$\hat{\tau}$"),
    ("F̂_b", r"$\hat{F}_b$"),
    ("J_bᵀF_e", r"$J_b^T F_e$"),
    ("V_b,ref", r"$V_{b,\mathrm{ref}}$"),
    ("V_b", r"$V_b$"),
    ("p_b,ref", r"$p_{b,\mathrm{ref}}$"),
    ("p_b", r"$p_b$"),
    ("q_i,ref", r"$q_{i,\mathrm{ref}}$"),
    ("μ_ref", r"$\mu_\mathrm{ref}$"),
)


def mathtext(fig) -> None:
    for t in fig.findobj(matplotlib.text.Text):
        s = t.get_text()
        if "$" in s:
            continue
        for a, b in MATHTEXT:
            s = s.replace(a, b)
        t.set_text(s)


class Figures:
    """Saves the figures of the report into ``folder`` and gives their markdown."""

    def __init__(self, folder: Path, link: str = "validation"):
        self.folder = folder
        self.link = link
        self.names: list[str] = []
        folder.mkdir(parents=True, exist_ok=True)

    def save(self, fig, name: str, caption: str) -> str:
        """Writes ``fig`` as ``name``; returns the markdown image with its caption."""
        mathtext(fig)
        fig.set_layout_engine("constrained")
        fig.savefig(self.folder / name, bbox_inches="tight")
        plt.close(fig)
        self.names.append(name)
        return f"![{caption}]({self.link}/{name})\n\n*{caption}*"


def shade(ax, windows, label=True):
    for i, (a, b) in enumerate(windows):
        ax.axvspan(a, b, color="0.85", zorder=0, label="contact" if (label and i == 0) else None)


def plot6(ax, t, x, sl, style="-", label_prefix="", lw=1.2, alpha=1.0, labels=True):
    """The linear (``sl = 0``) or angular (``sl = 1``) half of the 6-vectors ``x``."""
    for k in range(3):
        i = sl * 3 + k
        ax.plot(
            t,
            x[:, i],
            style,
            color=COLORS[i],
            lw=lw,
            alpha=alpha,
            label=f"{label_prefix}{LIN[k]}" if labels else None,
        )


def log_drift(ax, t, series, ylim=(1e-7, 1.0), n=50):
    """Semilog plot of non-negative series [(label, y, color, style)] as n-sample moving averages;
    an identically zero series is named in a note instead (it has no place on a log axis)."""
    zero = []
    for label, y, c, ls in series:
        if np.all(y == 0):
            zero.append(label)
        else:
            ax.semilogy(
                t, np.maximum(smooth(y, n), ylim[0] * 1e-3), ls, color=c, lw=1.4, label=label
            )
    ax.set_yscale("log")
    ax.set_ylim(*ylim)
    if zero:
        ax.text(
            0.5,
            0.2,
            "exactly 0 over the whole window (not drawn on a log axis):\n" + "\n".join(zero),
            transform=ax.transAxes,
            fontsize=9,
            ha="center",
            va="center",
            bbox=dict(fc="white", ec="0.6", alpha=0.95),
        )


def same_ylim(axes, rows) -> None:
    """The same y range across the columns of each of ``rows``."""
    ncol = axes.shape[1]
    for row in rows:
        lo = min(axes[row, c].get_ylim()[0] for c in range(ncol))
        hi = max(axes[row, c].get_ylim()[1] for c in range(ncol))
        for c in range(ncol):
            axes[row, c].set_ylim(lo, hi)
