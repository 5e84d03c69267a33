"""The output folder of a campaign: its files, resume, and the results tables.

``DIR/campaign.toml``
    The campaign as resolved (:meth:`orbhls.campaign.spec.CampaignSpec.resolved`).
``DIR/runs/RUN_ID.toml``
    Each concrete scenario (paths absolute, ``seed`` the run's noise seed).
``DIR/runs/RUN_ID.METHOD.json``
    The run's summary, the bytes ``orbhls run --summary`` writes (not for an ``error``).
``DIR/runs/RUN_ID.METHOD.result.json``
    Its record (``run_id``, ``method``, ``status``, ``reason``, ``wall_time_s``), written
    last: a run-method with this file is done and is skipped on a rerun.
``DIR/logs/RUN_ID.METHOD.mcap``
    The MCAP log, when logs are asked for.
``DIR/results.parquet``, ``DIR/results.csv``
    One row per run and method, sorted by ``(run_id, method)``.
``DIR/failures.csv``
    The rows whose status is not ``ok``.
"""

from __future__ import annotations

import json
import os
import tomllib
from pathlib import Path
from typing import Any

from .errors import CampaignError, require
from .execute import Record
from .flatten import flatten
from .plan import Run
from .spec import CampaignSpec

FIXED_COLUMNS = (
    "run_id",
    "index",
    "cell",
    "draw",
    "seed",
    "method",
    "status",
    "reason",
    "wall_time_s",
)
"""The first columns of the results table, before the values and the summary figures."""

FAILURE_COLUMNS = ("run_id", "method", "status", "reason")
"""The first columns of ``failures.csv``, before the values."""


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _first_difference(a: dict[str, Any], b: dict[str, Any]) -> str:
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            return k
    return "?"


class OutDir:
    """The output folder ``DIR`` of a campaign.

    Parameters
    ----------
    path
        The folder (created if missing).
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.runs = self.path / "runs"
        self.logs = self.path / "logs"

    def summary_path(self, run_id: str, method: str) -> Path:
        """``runs/RUN_ID.METHOD.json``."""
        return self.runs / f"{run_id}.{method}.json"

    def record_path(self, run_id: str, method: str) -> Path:
        """``runs/RUN_ID.METHOD.result.json``."""
        return self.runs / f"{run_id}.{method}.result.json"

    def log_path(self, run_id: str, method: str) -> Path:
        """``logs/RUN_ID.METHOD.mcap``."""
        return self.logs / f"{run_id}.{method}.mcap"

    def prepare(self, spec: CampaignSpec, runs: list[Run], logs: bool) -> None:
        """Creates the folder and writes ``campaign.toml`` and ``runs/RUN_ID.toml``, or
        checks that a folder being resumed holds the same campaign.

        Raises
        ------
        CampaignError
            The folder is not empty and holds no campaign, or holds a different campaign
            (another file, or a base scenario changed since).
        """
        tomli_w = require("tomli_w", "campaign")
        text = tomli_w.dumps(spec.resolved())
        existing = self.path / "campaign.toml"
        if existing.exists():
            old = tomllib.loads(existing.read_text(encoding="utf-8"))
            new = tomllib.loads(text)
            if old != new:
                raise CampaignError(
                    f"{self.path} holds a different campaign (its campaign.toml differs at "
                    f"`{_first_difference(old, new)}`): give another output folder"
                )
        elif self.path.exists() and any(self.path.iterdir()):
            raise CampaignError(
                f"{self.path} is not empty and holds no campaign.toml: give another output folder"
            )
        self.runs.mkdir(parents=True, exist_ok=True)
        if logs:
            self.logs.mkdir(exist_ok=True)
        for run in runs:
            self._write_scenario(tomli_w, run)
        if not existing.exists():
            _atomic_write(existing, text)

    def _write_scenario(self, tomli_w: Any, run: Run) -> None:
        path = self.runs / f"{run.run_id}.toml"
        text = tomli_w.dumps(run.scenario)
        if path.exists():
            if tomllib.loads(path.read_text(encoding="utf-8")) != tomllib.loads(text):
                raise CampaignError(
                    f"{path} differs from the campaign's run {run.run_id} (the base scenario "
                    "changed since): give another output folder"
                )
            return
        _atomic_write(path, text)

    def done(self, run_id: str, method: str) -> bool:
        """Whether the run-method has its record (it is skipped on a rerun)."""
        return self.record_path(run_id, method).exists()

    def write(self, record: Record) -> None:
        """Writes a run-method's summary, then its record."""
        if record["summary_json"] is not None:
            _atomic_write(
                self.summary_path(record["run_id"], record["method"]), record["summary_json"]
            )
        fields = {k: v for k, v in record.items() if k != "summary_json"}
        _atomic_write(
            self.record_path(record["run_id"], record["method"]),
            json.dumps(fields, indent=1) + "\n",
        )

    def rows(self, runs: list[Run], methods: tuple[str, ...]) -> list[dict[str, Any]]:
        """The rows of every done run-method, sorted by ``(run_id, method)``."""
        out = []
        for run in runs:
            for method in sorted(methods):
                if self.done(run.run_id, method):
                    out.append(self._row(run, method))
        return out

    def _row(self, run: Run, method: str) -> dict[str, Any]:
        rec = json.loads(self.record_path(run.run_id, method).read_text(encoding="utf-8"))
        row: dict[str, Any] = {
            "run_id": run.run_id,
            "index": run.index,
            "cell": run.cell,
            "draw": run.draw,
            "seed": run.seed,
            "method": method,
            "status": rec["status"],
            "reason": rec["reason"],
            "wall_time_s": rec["wall_time_s"],
        }
        for key, value in run.values.items():
            row[key] = json.dumps(value) if isinstance(value, list | dict) else value
        summary = self.summary_path(run.run_id, method)
        if rec["status"] != "error" and summary.exists():
            flat = flatten(json.loads(summary.read_text(encoding="utf-8")))
            for key in ("seed", "method", "wall_time_s"):
                flat.pop(key, None)
            for key, value in flat.items():
                row[f"summary.{key}" if key in row else key] = value
        return row

    def write_tables(self, rows: list[dict[str, Any]], value_keys: list[str]) -> Any:
        """Writes ``results.parquet``, ``results.csv`` and ``failures.csv``.

        Returns
        -------
        pyarrow.Table
            The results table.
        """
        table = to_table(rows)
        pq = require("pyarrow.parquet", "campaign")
        csv = require("pyarrow.csv", "campaign")
        pq.write_table(table, self.path / "results.parquet")
        csv.write_csv(table, self.path / "results.csv")
        failed = [r for r in rows if r["status"] != "ok"]
        cols = list(FAILURE_COLUMNS) + value_keys
        fail_table = to_table([{c: r.get(c) for c in cols} for r in failed], cols)
        csv.write_csv(fail_table, self.path / "failures.csv")
        return table


def _column(values: list[Any]) -> tuple[list[Any], str]:
    present = [v for v in values if v is not None]
    if not present:
        return values, "float64"
    if all(isinstance(v, bool) for v in present):
        return values, "bool"
    if all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return values, "int64"
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return [None if v is None else float(v) for v in values], "float64"
    if all(isinstance(v, str) for v in present):
        return values, "string"
    return [None if v is None else json.dumps(v) for v in values], "string"


def to_table(rows: list[dict[str, Any]], columns: list[str] | None = None) -> Any:
    """The rows as a ``pyarrow.Table``: the columns in order of first appearance (or
    ``columns``), a missing value null; a column of integers is ``int64``, of numbers
    ``float64`` (so is a column with no value), of booleans ``bool``, otherwise
    ``string``."""
    pa = require("pyarrow", "campaign")
    if columns is None:
        columns = list(dict.fromkeys(k for r in rows for k in r))
    types = {
        "bool": pa.bool_(),
        "int64": pa.int64(),
        "float64": pa.float64(),
        "string": pa.string(),
    }
    arrays = {}
    for name in columns:
        values, kind = _column([r.get(name) for r in rows])
        arrays[name] = pa.array(values, type=types[kind])
    return pa.table(arrays)
