"""Campaigns of scenario runs: Monte-Carlo dispersions and grid sweeps over a base scenario,
each run done with every method, locally (threads) or on a Dask cluster; see
``docs/campaigns.md``.

``Campaign.from_toml(path)`` reads and checks a campaign file and builds every concrete
run; ``.runs()`` lists them; ``.run(out=DIR, client=None, workers=None, logs=False,
progress=False)`` does them into ``DIR`` (resuming); ``.report(DIR)`` writes the report.
The command line is ``orbhls campaign run|replay|report`` (``python -m orbhls.campaign``).
"""

from .core import Campaign, CampaignResult, RunsLostError
from .errors import CampaignError
from .plan import Run
from .replay import replay, zero_timing

__all__ = [
    "Campaign",
    "CampaignError",
    "CampaignResult",
    "Run",
    "RunsLostError",
    "replay",
    "zero_timing",
]
