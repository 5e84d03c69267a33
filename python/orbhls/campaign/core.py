"""The :class:`Campaign`: a campaign file's concrete runs, done locally or on a Dask
cluster into an output folder."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import require
from .execute import Record, Task, run_dask, run_local
from .plan import Run, plan
from .progress import Progress
from .results import OutDir
from .spec import CampaignSpec, load


class RunsLostError(RuntimeError):
    """Some runs could not be completed (their worker was lost past the retries); what was
    done is recorded, and a rerun into the same folder resumes."""


@dataclass
class CampaignResult:
    """What :meth:`Campaign.run` did.

    Attributes
    ----------
    out
        The output folder.
    table
        The results table (``pyarrow.Table``), as ``results.parquet``.
    ran
        Run-methods done by this call.
    skipped
        Run-methods already done (resume).
    failed
        Run-methods of this call whose status is not ``ok``.
    """

    out: Path
    table: Any
    ran: int
    skipped: int
    failed: int
    lost: list[tuple[str, str]] = field(default_factory=list)


class Campaign:
    """A campaign of scenario runs: a Monte-Carlo dispersion and an optional grid over a
    base scenario, each run done with every method.

    Build with :meth:`from_toml`; every concrete scenario is built and checked there,
    before any run.

    Parameters
    ----------
    spec
        The checked campaign file.
    """

    def __init__(self, spec: CampaignSpec) -> None:
        self.spec = spec
        self._runs, scenarios = plan(spec)
        self._built = {r.run_id: s for r, s in zip(self._runs, scenarios, strict=True)}

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Campaign:
        """Reads a campaign file and builds its concrete runs.

        Raises
        ------
        CampaignError
            An unknown key, a value outside the scenario's valid range, a bad distribution
            parameter, an empty grid or a method not valid on the scenario; the message
            names the file and the key.
        """
        return cls(load(path))

    @property
    def methods(self) -> tuple[str, ...]:
        """The methods every run is done with."""
        return self.spec.methods

    def runs(self) -> list[Run]:
        """The concrete runs, in index order (see :class:`orbhls.campaign.plan.Run`)."""
        return list(self._runs)

    def tasks(self, out: OutDir, logs: bool = False) -> list[Task]:
        """The run-methods not yet done in ``out``, in index then method order."""
        base = str(self.spec.scenario.parent)
        return [
            Task(r.run_id, m, r.scenario, base, str(out.log_path(r.run_id, m)) if logs else None)
            for r in self._runs
            for m in self.methods
            if not out.done(r.run_id, m)
        ]

    def run(
        self,
        out: str | os.PathLike[str],
        client: Any = None,
        workers: int | None = None,
        logs: bool = False,
        progress: bool = False,
        retries: int = 3,
    ) -> CampaignResult:
        """Does every run with every method into ``out`` (skipping those already done).

        Parameters
        ----------
        out
            The output folder (see :mod:`orbhls.campaign.results`).
        client
            A ``dask.distributed.Client``: the runs go to its cluster. ``None``: local
            threads.
        workers
            Local threads; ``None``: ``os.cpu_count()``. Ignored with a client.
        logs
            Write each run-method's MCAP log to ``out/logs``.
        progress
            Draw a progress bar on stderr.
        retries
            Dask: how often a task whose worker was lost is retried.

        Returns
        -------
        CampaignResult

        Raises
        ------
        CampaignError
            ``out`` holds a different campaign.
        RunsLostError
            Runs could not be completed (after the tables of the others are written).
        ImportError
            pyarrow or tomli-w (``orbhls[campaign]``), or with a client distributed
            (``orbhls[dask]``), is not installed.
        """
        require("pyarrow", "campaign")
        if client is not None:
            require("distributed", "dask")
        dest = OutDir(out)
        dest.prepare(self.spec, self._runs, logs)
        todo = self.tasks(dest, logs)
        total = len(self._runs) * len(self.methods)
        bar = Progress(len(todo), enabled=progress)
        bar.draw()
        lost: list[tuple[str, str]] = []

        def done(record: Record) -> None:
            dest.write(record)
            bar.update(record["status"] != "ok")

        def gone(task: Task, err: BaseException) -> None:
            lost.append((task.run_id, task.method))
            bar.update(True)

        if client is not None:
            run_dask(client, todo, done, gone, retries)
        else:
            run_local(todo, workers or os.cpu_count() or 1, done, self._built)
        keys = list(self._runs[0].values) if self._runs else []
        table = dest.write_tables(dest.rows(self._runs, self.methods), keys)
        result = CampaignResult(
            dest.path, table, len(todo) - len(lost), total - len(todo), bar.failed - len(lost), lost
        )
        if lost:
            names = ", ".join(f"{r}.{m}" for r, m in lost[:10])
            raise RunsLostError(
                f"{len(lost)} run(s) could not be completed ({names}); rerun into {dest.path} to resume"
            )
        return result

    def report(self, out: str | os.PathLike[str]) -> Any:
        """Writes the campaign's report from its folder
        (:func:`orbhls.campaign.report.write_report`)."""
        from .report import write_report

        return write_report(out)
