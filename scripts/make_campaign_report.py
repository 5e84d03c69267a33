#!/usr/bin/env python3
"""Regenerates docs/campaigns/report.md and its figures: runs the shipped campaign
assets/campaigns/scenario1_errors_delays.toml on the local cores and writes its report.

    python3 scripts/make_campaign_report.py [--out DIR] [--workers N]

Needs orbhls installed from this checkout with the campaign extra:
`pip install ".[campaign]"`. `--out` (default docs/campaigns) is where report.md and report/
are written; the campaign's own folder is a temporary one. The replay commands in the report
name `campaign-out/scenario1_errors_delays`, the folder of the campaign file's own command.
"""

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CAMPAIGN = ROOT / "assets" / "campaigns" / "scenario1_errors_delays.toml"
REPLAY_DIR = "campaign-out/scenario1_errors_delays"

try:
    from orbhls import Campaign
    from orbhls.campaign.report import write_report
except ImportError as e:
    sys.exit(f'{e}; install orbhls with the campaign extra: pip install "{ROOT}[campaign]"')


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "campaigns")
    p.add_argument("--workers", type=int, default=None)
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "campaign"
        Campaign.from_toml(CAMPAIGN).run(out=folder, workers=args.workers)
        path = write_report(folder, out=args.out, replay_dir=REPLAY_DIR)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
