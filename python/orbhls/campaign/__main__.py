"""``orbhls campaign``: run a campaign, replay one of its runs, write its report.

Usage::

    orbhls campaign run FILE --out DIR [--workers N] [--scheduler ADDRESS] [--logs]
    orbhls campaign replay DIR RUN_ID [--method M] [--summary F] [--out run.mcap]
    orbhls campaign report DIR [--out REPORT_DIR] [--replay-dir NAME]

Exit codes: 0 done; 2 a campaign-file error (or bad arguments); 1 any other failure (an
output folder holding another campaign, runs lost, a replay whose summary differs).
Safety stops and run errors are results (rows of the table), not failures of the command.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from .errors import CampaignError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="orbhls campaign", description="Campaigns of scenario runs (docs/campaigns.md)."
    )
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="do every run of a campaign file into DIR (resuming)")
    r.add_argument("file", type=Path, help="the campaign file (TOML)")
    r.add_argument("--out", type=Path, required=True, help="the output folder")
    r.add_argument("--workers", type=int, default=None, help="local threads (default: every core)")
    r.add_argument(
        "--scheduler", default=None, help="a Dask scheduler's address: the runs go to its cluster"
    )
    r.add_argument("--logs", action="store_true", help="write each run's MCAP log to DIR/logs")
    p_replay = sub.add_parser("replay", help="run one run of a campaign again")
    p_replay.add_argument("dir", type=Path)
    p_replay.add_argument("run_id")
    p_replay.add_argument("--method", default=None, help="default: the campaign's first method")
    p_replay.add_argument("--summary", type=Path, default=None, help="write the summary JSON here")
    p_replay.add_argument("--out", type=Path, default=None, help="write the MCAP log here")
    rep = sub.add_parser("report", help="write the report of a campaign folder")
    rep.add_argument("dir", type=Path)
    rep.add_argument(
        "--out", type=Path, default=None, help="where report.md and report/ go (default: DIR)"
    )
    rep.add_argument(
        "--replay-dir", default=None, help="the folder the replay commands name (default: DIR)"
    )
    return p


def _run(args: argparse.Namespace) -> int:
    from .core import Campaign, RunsLostError

    try:
        campaign = Campaign.from_toml(args.file)
    except CampaignError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    client = None
    if args.scheduler:
        from .errors import require

        client = require("distributed", "dask").Client(args.scheduler)
    try:
        res = campaign.run(
            args.out, client=client, workers=args.workers, logs=args.logs, progress=True
        )
    except (CampaignError, RunsLostError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    finally:
        if client is not None:
            client.close()
    print(
        f"{res.ran} run(s) done ({res.failed} not ok), {res.skipped} already done; "
        f"results in {res.out / 'results.parquet'}",
        file=sys.stderr,
    )
    return 0


def _replay(args: argparse.Namespace) -> int:
    from .replay import replay, zero_timing

    try:
        result, stored = replay(args.dir, args.run_id, args.method, args.out)
    except CampaignError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    text = result["summary_json"]
    if args.summary is not None:
        args.summary.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    if stored is None:
        print(
            f"{args.run_id}: the campaign has no summary of this run to compare with",
            file=sys.stderr,
        )
        return 0
    if zero_timing(text) != zero_timing(stored):
        print(f"{args.run_id}: the summary differs from the campaign's", file=sys.stderr)
        return 1
    print(
        f"{args.run_id}: summary identical to the campaign's (timing fields aside)", file=sys.stderr
    )
    return 0


def _report(args: argparse.Namespace) -> int:
    from .report import write_report

    path = write_report(args.dir, out=args.out, replay_dir=args.replay_dir)
    print(f"wrote {path}", file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit code."""
    args = _parser().parse_args(argv)
    command = {"run": _run, "replay": _replay, "report": _report}[args.command]
    try:
        return command(args)
    except (OSError, ValueError, ImportError, RuntimeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
