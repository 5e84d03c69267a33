"""Doing the runs: one run-method (:func:`run_task`, what a worker calls), locally on a
thread pool (the run releases the GIL) or on a Dask cluster.

A run that fails deterministically (the safety supervisor stopped it, or the scenario
runner refused it) is returned as a record, not raised, so it is recorded and not retried;
only a lost worker makes Dask retry a task.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any, TypedDict

from .._orbhls import Scenario


@dataclass(frozen=True)
class Task:
    """One run with one method, as sent to a worker (plain data: it pickles).

    Attributes
    ----------
    run_id, method
        Which run and method.
    scenario
        The concrete scenario (paths absolute).
    base_dir
        The base scenario's folder.
    log
        Where to write the MCAP log, or ``None``.
    """

    run_id: str
    method: str
    scenario: dict[str, Any]
    base_dir: str
    log: str | None = None


class Record(TypedDict):
    """The outcome of a task: ``status`` ``"ok"``, ``"safety_stop"`` (the summary has
    faults; ``reason`` the first one's message) or ``"error"`` (``reason`` the error, no
    summary); ``wall_time_s`` the time of :meth:`orbhls.Scenario.run` (s);
    ``summary_json`` its bytes (``None`` on an error)."""

    run_id: str
    method: str
    status: str
    reason: str
    wall_time_s: float
    summary_json: str | None


def run_task(task: Task, scenario: Scenario | None = None) -> Record:
    """Runs one task (a worker's function): builds the scenario (unless given, built from
    the same dict), runs it with the summary only, and classifies the outcome. Never raises
    for a run that fails: it becomes an ``error`` record."""
    t0 = time.perf_counter()
    try:
        if scenario is None:
            scenario = Scenario.from_dict(task.scenario, task.base_dir)
        t0 = time.perf_counter()
        result = scenario.run(method=task.method, log=task.log, series=False)
    except Exception as e:  # every failure of a run is a result
        return Record(
            run_id=task.run_id,
            method=task.method,
            status="error",
            reason=f"{type(e).__name__}: {e}",
            wall_time_s=time.perf_counter() - t0,
            summary_json=None,
        )
    wall = time.perf_counter() - t0
    faults = result["summary"].get("faults") or []
    return Record(
        run_id=task.run_id,
        method=task.method,
        status="safety_stop" if faults else "ok",
        reason=str(faults[0].get("message", "")) if faults else "",
        wall_time_s=wall,
        summary_json=result["summary_json"],
    )


OnDone = Callable[[Record], None]
"""Called on the caller's thread with each record as it comes."""

OnLost = Callable[[Task, BaseException], None]
"""Called with a task that could not be completed (its worker lost past the retries)."""


def run_local(
    tasks: Iterable[Task],
    workers: int,
    on_done: OnDone,
    built: Mapping[str, Scenario] | None = None,
) -> None:
    """Runs the tasks on ``workers`` threads of this process; ``on_done`` gets each record
    as it completes; ``built`` maps run ids to their scenarios already built (a scenario is
    immutable and may run on several threads at once)."""
    built = built or {}
    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="orbhls-run") as pool:
        futures = [pool.submit(run_task, t, built.get(t.run_id)) for t in tasks]
        for f in as_completed(futures):
            on_done(f.result())


def run_dask(
    client: Any,
    tasks: list[Task],
    on_done: OnDone,
    on_lost: OnLost,
    retries: int = 3,
    fn: Callable[[Task], Record] = run_task,
) -> None:
    """Runs the tasks on the cluster of a ``dask.distributed.Client``; results come back
    to this process as they complete (``on_done``); a task whose worker was lost is
    retried up to ``retries`` times, then given to ``on_lost``. ``fn`` is what a worker
    calls (:func:`run_task`)."""
    from distributed import as_completed as dask_completed

    if not tasks:
        return
    futures = client.map(fn, tasks, retries=retries, pure=False)
    by_key = {f.key: t for f, t in zip(futures, tasks, strict=True)}
    for f in dask_completed(futures):
        try:
            on_done(f.result())
        except Exception as e:  # a lost worker or a cluster failure
            on_lost(by_key[f.key], e)
        finally:
            f.release()
