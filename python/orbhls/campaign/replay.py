"""One run of a campaign alone, from its folder: the concrete scenario
``DIR/runs/RUN_ID.toml`` run again, its summary the campaign's, timing fields aside."""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path
from typing import Any

from .._orbhls import Scenario
from .errors import CampaignError

_TIMING = re.compile(r'("(?:step_median_us|step_max_us|wall_time_s)": )[^,\n}]+')


def zero_timing(summary_json: str) -> str:
    """A summary's JSON text with its wall-clock fields (``timing.step_median_us``,
    ``timing.step_max_us``, ``wall_time_s``) set to ``0.0``, as ``orbhls run
    --deterministic`` writes them: the bytes to compare two runs of the same scenario by."""
    return _TIMING.sub(r"\g<1>0.0", summary_json)


def _methods(out: Path) -> list[str]:
    try:
        resolved = tomllib.loads((out / "campaign.toml").read_text(encoding="utf-8"))
    except OSError:
        raise CampaignError(f"{out}: no campaign.toml: not a campaign folder") from None
    return list(resolved["methods"])


def replay(
    out: str | os.PathLike[str],
    run_id: str,
    method: str | None = None,
    log: str | os.PathLike[str] | None = None,
) -> tuple[dict[str, Any], str | None]:
    """Runs one run of a campaign again.

    Parameters
    ----------
    out
        The campaign's folder.
    run_id
        The run, e.g. ``"r000003"``.
    method
        One of the campaign's methods; ``None``: the first.
    log
        Where to write the run's MCAP log, or ``None``.

    Returns
    -------
    result : dict
        What :meth:`orbhls.Scenario.run` returns (the summary only).
    stored : str or None
        The campaign's summary JSON of this run-method (``None`` if it has none: not run
        yet, or an ``error``).

    Raises
    ------
    CampaignError
        ``out`` is not a campaign folder, or has no such run or method.
    """
    out = Path(out)
    methods = _methods(out)
    method = (method or methods[0]).lower()
    if method not in methods:
        raise CampaignError(
            f"{out}: method {method!r} is not one of the campaign's ({', '.join(methods)})"
        )
    path = out / "runs" / f"{run_id}.toml"
    if not path.exists():
        raise CampaignError(f"{out}: no run {run_id!r} (no {path})")
    result = Scenario.from_toml(path).run(method=method, log=log, series=False)
    stored = out / "runs" / f"{run_id}.{method}.json"
    return result, stored.read_text(encoding="utf-8") if stored.exists() else None
