"""The report of a campaign: ``report.md`` and its figures, from the results table.

    write_report(campaign_dir, out=None, replay_dir=None)

reads ``campaign.toml`` (the campaign as resolved) and ``results.parquet`` of a campaign
folder and writes ``report.md`` with, for each method, the distribution of the fidelity
figures (the ``tracking_error.*`` columns: the largest difference from the reference run over
the run), each figure against each dispersed parameter, the failure rate (``safety_stop`` or
``error``) against each parameter, and the worst runs with the command that replays them.
Everything in the report follows from the table alone (no wall-clock figure, no date), so a
campaign rerun gives the same ``report.md``.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["FIDELITY", "write_report"]

#: The fidelity figures: column, label, unit.
FIDELITY: tuple[tuple[str, str, str], ...] = (
    ("tracking_error.q_max", "joint position error", "rad"),
    ("tracking_error.base_position_max", "spacecraft position error", "m"),
    ("tracking_error.base_rotation_max", "spacecraft rotation error", "rad"),
    ("tracking_error.base_twist_max", "spacecraft twist error", "m/s, rad/s"),
)
#: Continuous parameters are binned into this many equally populated bins for failure rates.
BINS = 5
#: Worst runs listed per method.
WORST = 5
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


@dataclass(frozen=True)
class Table:
    """The results table as NumPy columns (object arrays for text)."""

    columns: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(self.columns["run_id"])

    def col(self, name: str) -> np.ndarray:
        """One column."""
        return self.columns[name]

    def num(self, name: str) -> np.ndarray:
        """A numeric column as float64 (missing values NaN)."""
        c = self.columns.get(name)
        if c is None:
            return np.full(len(self), np.nan)
        return np.array([np.nan if v is None else float(v) for v in c], dtype=float)

    def labels(self, name: str) -> list[str] | None:
        """The sorted values of a text parameter (e.g. a grid over ``hls.compensation``);
        ``None`` for a numeric one."""
        c = self.columns[name]
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in c):
            return None
        return sorted({str(v) for v in c})

    def param(self, name: str, labels: list[str] | None) -> np.ndarray:
        """A parameter column as positions: its numbers, or the index of each text value in
        ``labels``."""
        if labels is None:
            return self.num(name)
        return np.array([labels.index(str(v)) for v in self.columns[name]], dtype=float)

    def where(self, mask: np.ndarray) -> Table:
        """The rows where ``mask`` holds."""
        return Table({k: v[mask] for k, v in self.columns.items()})


def _read_table(path: Path) -> Table:
    try:
        import pyarrow.parquet as pq
    except ImportError as e:  # pragma: no cover - the extra is a test dependency
        raise ImportError(
            "the campaign report reads results.parquet with pyarrow: pip install 'orbhls[campaign]'"
        ) from e
    t = pq.read_table(path)
    return Table({n: np.array(t.column(n).to_pylist(), dtype=object) for n in t.column_names})


def _fmt(x: Any) -> str:
    """Three significant digits; integers and text as they are."""
    if x is None:
        return "–"
    if isinstance(x, bool | np.bool_):
        return str(bool(x)).lower()
    if isinstance(x, int | np.integer):
        return str(int(x))
    if isinstance(x, float | np.floating):
        if math.isnan(x):
            return "–"
        if float(x).is_integer() and abs(x) < 1e6:
            return str(int(x))
        return f"{x:.3g}"
    return str(x)


def _md_table(head: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(_fmt(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def _parameters(campaign: dict[str, Any]) -> list[tuple[str, str]]:
    """The dispersed and grid keys with a word on how each varies."""
    out = []
    for d in campaign.get("dispersion", []):
        dist = d["dist"]
        if dist == "uniform":
            how = f"uniform [{_fmt(d['low'])}, {_fmt(d['high'])}]"
        elif dist == "normal":
            how = f"normal, mean {_fmt(d['mean'])}, std {_fmt(d['std'])}"
        elif dist == "lognormal":
            how = f"lognormal, mean {_fmt(d['mean'])}, sigma {_fmt(d['sigma'])} (of the log)"
        else:
            how = "choice of " + ", ".join(_fmt(v) for v in d["values"])
        out.append((d["key"], how))
    for g in campaign.get("grid", []):
        out.append((g["key"], "grid: " + ", ".join(_fmt(v) for v in g["values"])))
    return out


def _discrete(campaign: dict[str, Any], key: str) -> bool:
    for d in campaign.get("dispersion", []):
        if d["key"] == key:
            return d["dist"] == "choice"
    return True


class _Figures:
    def __init__(self, folder: Path, link: str):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        self.plt = plt
        self.folder = folder
        self.link = link
        folder.mkdir(parents=True, exist_ok=True)

    def save(self, fig: Any, name: str, caption: str) -> str:
        fig.set_layout_engine("constrained")
        fig.savefig(self.folder / name, dpi=100, metadata={"Software": None})
        self.plt.close(fig)
        return f"![{caption}]({self.link}/{name})\n\n*{caption}*"


def _log_bins(values: np.ndarray, n: int = 20) -> np.ndarray | int:
    v = values[np.isfinite(values) & (values > 0)]
    if len(v) < 2 or v.max() < 10.0 * v.min():
        return n
    return np.geomspace(v.min(), v.max(), n + 1)


def _histograms(fig_: _Figures, ok: Table, methods: list[str]) -> str:
    plt = fig_.plt
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.0))
    for ax, (col, label, unit) in zip(axes.flat, FIDELITY, strict=True):
        allv = ok.num(col)
        bins = _log_bins(allv)
        for i, m in enumerate(methods):
            v = ok.where(ok.col("method") == m).num(col)
            v = v[np.isfinite(v)]
            if len(v):
                ax.hist(v, bins=bins, alpha=0.55, color=COLORS[i % len(COLORS)], label=m)
        if not isinstance(bins, int):
            ax.set_xscale("log")
        ax.set_xlabel(f"{label} ({unit})")
        ax.set_ylabel("runs")
        ax.legend()
    return fig_.save(
        fig,
        "fidelity_histograms.png",
        "Distribution of the fidelity figures over the completed runs, per method",
    )


def _against(fig_: _Figures, ok: Table, methods: list[str], key: str, discrete: bool) -> str:
    plt = fig_.plt
    labels = ok.labels(key)
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.0))
    for ax, (col, label, unit) in zip(axes.flat, FIDELITY, strict=True):
        for i, m in enumerate(methods):
            sub = ok.where(ok.col("method") == m)
            x, y = sub.param(key, labels), sub.num(col)
            if discrete and len(x):
                levels = np.unique(x[np.isfinite(x)])
                offset = (i - (len(methods) - 1) / 2) * 0.08 * _spacing(levels)
                x = x + offset
            ax.scatter(x, y, s=12, alpha=0.7, color=COLORS[i % len(COLORS)], label=m)
        if not isinstance(_log_bins(ok.num(col)), int):
            ax.set_yscale("log")
        if labels is not None:
            ax.set_xticks(np.arange(len(labels)), labels)
        ax.set_xlabel(key)
        ax.set_ylabel(f"{label} ({unit})")
        ax.legend()
    name = "against_" + key.replace(".", "_") + ".png"
    return fig_.save(fig, name, f"The fidelity figures against `{key}`, per method")


def _spacing(levels: np.ndarray) -> float:
    if len(levels) < 2:
        return 1.0
    return float(np.min(np.diff(levels)))


def _bins_of(x: np.ndarray, discrete: bool) -> list[tuple[str, np.ndarray]]:
    """Groups of rows: one per value of a discrete parameter, else equally populated bins."""
    if discrete:
        return [(_fmt(v), x == v) for v in np.unique(x[np.isfinite(x)])]
    edges = np.quantile(x[np.isfinite(x)], np.linspace(0.0, 1.0, BINS + 1))
    groups = []
    for i in range(BINS):
        lo, hi = edges[i], edges[i + 1]
        last = i == BINS - 1
        mask = (x >= lo) & ((x <= hi) if last else (x < hi))
        groups.append((f"[{_fmt(lo)}, {_fmt(hi)}{']' if last else ')'}", mask))
    return groups


def _failure_rates(
    fig_: _Figures, table: Table, methods: list[str], key: str, discrete: bool
) -> tuple[str, str]:
    """The failure rate per bin of ``key`` and method: a table and a figure."""
    plt = fig_.plt
    failed = table.col("status") != "ok"
    labels = table.labels(key)
    if labels is None:
        groups = _bins_of(table.num(key), discrete)
    else:
        x = table.param(key, labels)
        groups = [(label, x == i) for i, label in enumerate(labels)]
    rows = []
    fig, ax = plt.subplots(figsize=(6.0, 3.2))
    width = 0.8 / max(len(methods), 1)
    for i, m in enumerate(methods):
        is_m = table.col("method") == m
        rates = []
        for _, g in groups:
            n = int(np.sum(g & is_m))
            rates.append(np.sum(g & is_m & failed) / n if n else np.nan)
        pos = np.arange(len(groups)) + (i - (len(methods) - 1) / 2) * width
        ax.bar(pos, rates, width=width, color=COLORS[i % len(COLORS)], label=m)
        rows.append([m, *[f"{100 * r:.0f} %" if np.isfinite(r) else "–" for r in rates]])
    ax.set_xticks(np.arange(len(groups)), [label for label, _ in groups], fontsize=8)
    ax.set_xlabel(key)
    ax.set_ylabel("failed runs (fraction)")
    ax.set_ylim(0.0, 1.05)
    ax.legend()
    name = "failures_" + key.replace(".", "_") + ".png"
    md = fig_.save(fig, name, f"Failure rate (safety stop or error) against `{key}`")
    return _md_table(["method", *[label for label, _ in groups]], rows), md


def _summary_rows(table: Table, methods: list[str]) -> list[list[Any]]:
    rows = []
    for m in methods:
        st = table.where(table.col("method") == m).col("status")
        rows.append(
            [m, len(st), int(np.sum(st == "ok")), int(np.sum(st == "safety_stop")),
             int(np.sum(st == "error"))]
        )  # fmt: skip
    return rows


def _fidelity_rows(ok: Table, methods: list[str]) -> list[list[Any]]:
    rows = []
    for col, label, unit in FIDELITY:
        for m in methods:
            v = ok.where(ok.col("method") == m).num(col)
            v = v[np.isfinite(v)]
            if len(v) == 0:
                rows.append([f"{label} ({unit})", m, 0, None, None, None])
                continue
            rows.append(
                [f"{label} ({unit})", m, len(v), float(np.median(v)),
                 float(np.quantile(v, 0.9)), float(v.max())]
            )  # fmt: skip
    return rows


def _worst(table: Table, methods: list[str], keys: list[str], replay_dir: str) -> str:
    col = FIDELITY[0][0]
    parts = []
    for m in methods:
        sub = table.where(table.col("method") == m)
        y = sub.num(col)
        failed = sub.col("status") != "ok"
        # Failed runs first (by run id), then the largest joint error.
        order = sorted(
            range(len(sub)),
            key=lambda i: (not failed[i], -(y[i] if np.isfinite(y[i]) else np.inf)),
        )[:WORST]
        rows = []
        for i in order:
            rid = sub.col("run_id")[i]
            rows.append(
                [rid, sub.col("status")[i], y[i], *[sub.col(k)[i] for k in keys],
                 f"`orbhls campaign replay {replay_dir} {rid} --method {m} --out {rid}_{m}.mcap`"]
            )  # fmt: skip
        parts.append(f"**{m}**\n\n" + _md_table(["run", "status", col, *keys, "replay"], rows))
    return "\n\n".join(parts)


def _failures(table: Table) -> str:
    failed = table.where(table.col("status") != "ok")
    if len(failed) == 0:
        return "No run failed."
    rows = [
        [failed.col("run_id")[i], failed.col("method")[i], failed.col("status")[i],
         str(failed.col("reason")[i]).replace("|", "/")]
        for i in range(len(failed))
    ]  # fmt: skip
    return _md_table(["run", "method", "status", "reason"], rows)


def write_report(
    campaign_dir: str | Path, out: str | Path | None = None, replay_dir: str | None = None
) -> Path:
    """Writes ``report.md`` and its figures (``report/*.png``) for a campaign folder.

    Args:
        campaign_dir: the campaign's output folder (``campaign.toml``, ``results.parquet``).
        out: where ``report.md`` and ``report/`` go (default: ``campaign_dir``).
        replay_dir: the folder named in the replay commands (default: ``campaign_dir`` as
            given).

    Returns:
        The path of ``report.md``.
    """
    src = Path(campaign_dir)
    dest = Path(out) if out is not None else src
    campaign = tomllib.loads((src / "campaign.toml").read_text())
    table = _read_table(src / "results.parquet")
    methods = [str(m) for m in campaign["methods"]]
    params = _parameters(campaign)
    keys = [k for k, _ in params]
    ok = table.where(table.col("status") == "ok")
    figs = _Figures(dest / "report", "report")
    replay = replay_dir if replay_dir is not None else str(campaign_dir)
    md = [f"# Campaign report: {campaign.get('description', '')}".rstrip(), ""]
    md += [
        f"Scenario `{Path(campaign['scenario']).name}`, methods {', '.join(methods)}, "
        f"{len(table) // max(len(methods), 1)} runs (master seed {campaign['seed']}). "
        "The fidelity figures are the largest differences from the reference run (the "
        "orbital robot alone, in free fall, with the same OBSW) over each run.",
        "",
        _md_table(["parameter", "varied as"], params),
        "",
        "## Outcome",
        "",
        _md_table(["method", "runs", "ok", "safety stop", "error"], _summary_rows(table, methods)),
        "",
        "## Fidelity figures",
        "",
        "Over the completed runs (status `ok`).",
        "",
        _md_table(
            ["figure", "method", "runs", "median", "90 %", "max"], _fidelity_rows(ok, methods)
        ),
        "",
        _histograms(figs, ok, methods),
        "",
        "## Against each parameter",
        "",
    ]
    for key in keys:
        md += [f"### `{key}`", "", _against(figs, ok, methods, key, _discrete(campaign, key)), ""]
        rates, fig = _failure_rates(figs, table, methods, key, _discrete(campaign, key))
        md += ["Failure rate:", "", rates, "", fig, ""]
    md += [
        "## Worst runs",
        "",
        f"Failed runs first, then the largest `{FIDELITY[0][0]}`; each line's command replays "
        "the run alone (its summary is the campaign's, timing aside) and writes its MCAP log.",
        "",
        _worst(table, methods, keys, replay),
        "",
        "## Failures",
        "",
        _failures(table),
        "",
    ]
    dest.mkdir(parents=True, exist_ok=True)
    path = dest / "report.md"
    path.write_text("\n".join(md))
    return path
