"""Campaigns of scenario runs (orbhls.campaign): the seeding rule, resume, replay, the
checks before any run, the statuses, the command line and a Dask cluster.

Short runs: scenario 1 on the LWR-4 cut to 0.3 s (the arm at rest before its motion), a
few draws, methods m1 and p1.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import orbhls
import pytest
from orbhls.campaign import Campaign, CampaignError, replay, zero_timing
from orbhls.campaign.sample import sample
from orbhls.campaign.spec import Dispersion

pa = pytest.importorskip("pyarrow")
pytest.importorskip("tomli_w")
pq = pytest.importorskip("pyarrow.parquet")

SCENARIO = Path(__file__).resolve().parents[2] / "assets" / "scenarios" / "scenario1_lwr4.toml"

DISPERSIONS = """
[[dispersion]]
key = "facility.errors.mass"
dist = "uniform"
low = 0.0
high = 0.05

[[dispersion]]
key = "sensors.command_delay"
dist = "choice"
values = [0, 1, 2]

[[dispersion]]
key = "obsw.q_goal.3"
dist = "normal"
mean = -0.6
std = 0.05

[[dispersion]]
key = "contact.friction"
dist = "lognormal"
mean = -1.2
sigma = 0.3
"""

GRID = """
[[grid]]
key = "contact.stiffness"
values = [1e4, 1e5]
"""


def write_campaign(
    folder: Path, body: str = DISPERSIONS + GRID, runs: int | None = 3, head: str = ""
) -> Path:
    """A campaign file in ``folder`` on scenario 1 (relative path), 0.3 s runs."""
    folder.mkdir(parents=True, exist_ok=True)
    scenario = os.path.relpath(SCENARIO, folder)
    count = "" if runs is None else f"runs = {runs}\n"
    text = (
        f'description = "test campaign"\nscenario = "{scenario}"\nmethods = ["m1", "p1"]\n'
        f"{count}seed = 42\n{head}\n[overrides]\nduration = 0.3\n{body}"
    )
    path = folder / "campaign.toml"
    path.write_text(text, encoding="utf-8")
    return path


def comparable(table):
    """The results table without its wall-clock columns."""
    keep = [c for c in table.column_names if c != "wall_time_s" and not c.startswith("timing.")]
    return table.select(keep)


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The campaign file and its results with two local threads."""
    folder = tmp_path_factory.mktemp("campaign")
    path = write_campaign(folder / "spec")
    out = folder / "out2"
    result = Campaign.from_toml(path).run(out, workers=2)
    return path, out, result


# ---------------------------------------------------------------------------- seeding rule


def test_runs_are_the_grid_times_the_draws_with_common_random_numbers(local):
    path, _, _ = local
    runs = Campaign.from_toml(path).runs()
    assert [r.run_id for r in runs] == [f"r{i:06d}" for i in range(6)]
    assert [(r.cell, r.draw) for r in runs] == [(c, k) for c in range(2) for k in range(3)]
    for r in runs:
        assert r.scenario["seed"] == r.seed
        assert r.scenario["duration"] == 0.3
        assert r.scenario["facility"]["errors"]["mass"] == r.values["facility.errors.mass"]
        assert r.scenario["obsw"]["q_goal"][3] == r.values["obsw.q_goal.3"]
        assert r.scenario["contact"]["stiffness"] == r.values["contact.stiffness"]
        assert Path(r.scenario["orbital"]["urdf"]).is_absolute()
        assert r.values["sensors.command_delay"] in (0, 1, 2)
        assert isinstance(r.values["sensors.command_delay"], int)
        assert 0.0 <= r.values["facility.errors.mass"] < 0.05
    # Draw k has the same values and noise seed in both grid cells; the cells differ.
    for k in range(3):
        a, b = runs[k], runs[3 + k]
        assert (a.seed, {**a.values, "contact.stiffness": 0}) == (
            b.seed,
            {**b.values, "contact.stiffness": 0},
        )
        assert (a.values["contact.stiffness"], b.values["contact.stiffness"]) == (1e4, 1e5)
    assert len({r.seed for r in runs[:3]}) == 3


def test_overrides_take_dotted_keys_and_nested_tables(tmp_path):
    body = (
        '"obsw.q_goal.3" = -0.5\n"push.1.start" = 0.2\n[overrides.facility.errors]\nmass = 0.04\n'
        "[overrides.hls]\n" + GRID
    )
    run = Campaign.from_toml(write_campaign(tmp_path, body, runs=None)).runs()[0]
    base = orbhls.Scenario.from_toml(SCENARIO)
    assert base.duration == 14.0 and run.scenario["duration"] == 0.3
    assert run.scenario["obsw"]["q_goal"][3] == -0.5 and run.scenario["obsw"]["q_goal"][2] == 0.3
    assert run.scenario["push"][1]["start"] == 0.2 and run.scenario["push"][0]["start"] == 8.0
    assert run.scenario["facility"]["errors"] == {
        "mass": 0.04,
        "com": 0.02,
        "inertia": 0.05,
        "gravity": 0.003,
    }
    assert "hls" not in run.scenario


def test_draws_depend_on_the_master_seed_and_the_index_alone(tmp_path):
    few = Campaign.from_toml(write_campaign(tmp_path / "a", DISPERSIONS, runs=3)).runs()
    many = Campaign.from_toml(write_campaign(tmp_path / "b", DISPERSIONS, runs=8)).runs()
    assert [(r.seed, r.values) for r in few] == [(r.seed, r.values) for r in many[:3]]
    dispersions = (
        Dispersion("x", "normal", {"mean": 0.0, "std": 1.0}),
        Dispersion("y", "choice", {"values": [1, 2, 3]}),
    )
    forward = [sample(42, k, dispersions) for k in range(6)]
    backward = [sample(42, k, dispersions) for k in reversed(range(6))][::-1]
    assert forward == backward
    assert sample(43, 0, dispersions) != forward[0]
    # Draw k follows numpy's generator from SeedSequence([seed, k]) (first child).
    child = np.random.SeedSequence([42, 4]).spawn(2)[0]
    rng = np.random.default_rng(child)
    assert forward[4][1]["x"] == rng.normal(0.0, 1.0)


def test_results_are_the_same_with_one_and_two_workers(local, tmp_path):
    path, out2, two = local
    one = Campaign.from_toml(path).run(tmp_path / "out1", workers=1)
    assert one.table.num_rows == 12 and one.ran == 12 and one.skipped == 0
    assert comparable(one.table).equals(comparable(two.table))
    assert comparable(pq.read_table(tmp_path / "out1" / "results.parquet")).equals(
        comparable(two.table)
    )
    names = two.table.column_names
    assert names[:9] == [
        "run_id",
        "index",
        "cell",
        "draw",
        "seed",
        "method",
        "status",
        "reason",
        "wall_time_s",
    ]
    assert names[9:14] == [
        "facility.errors.mass",
        "sensors.command_delay",
        "obsw.q_goal.3",
        "contact.friction",
        "contact.stiffness",
    ]
    for col in (
        "tracking_error.q_max",
        "momentum_drift_free.linear",
        "timing.step_median_us",
        "passivity.observed_min",
        "limits.torque_saturated_steps",
    ):
        assert col in names, col
    rows = two.table.to_pylist()
    assert [(r["run_id"], r["method"]) for r in rows] == sorted(
        (f"r{i:06d}", m) for i in range(6) for m in ("m1", "p1")
    )
    assert {r["status"] for r in rows} == {"ok"}
    assert not (out2 / "logs").exists()
    runs = {r.run_id: r for r in Campaign.from_toml(path).runs()}
    for row in rows:
        run = runs[row["run_id"]]
        assert (
            row["seed"] == run.seed and row["contact.stiffness"] == run.values["contact.stiffness"]
        )
        summary = json.loads((out2 / "runs" / f"{row['run_id']}.{row['method']}.json").read_text())
        assert summary["seed"] == run.seed
        assert row["tracking_error.q_max"] == summary["tracking_error"]["q_max"]
    # Other draws give other figures; the same draw in the other grid cell the same ones
    # (no contact in 0.3 s: the contact stiffness has no effect), common random numbers.
    q_max = [r["tracking_error.q_max"] for r in rows if r["method"] == "m1"]
    assert len(set(q_max[:3])) == 3
    assert q_max[3:] == q_max[:3]


# ------------------------------------------------------------------------------ resume


def test_resume_reruns_only_the_missing_runs(local, tmp_path):
    path, _, two = local
    out = tmp_path / "out"
    Campaign.from_toml(path).run(out, workers=2)
    runs = out / "runs"
    removed = [("r000001", "p1"), ("r000004", "m1")]
    for run_id, method in removed:
        (runs / f"{run_id}.{method}.result.json").unlink()
        (runs / f"{run_id}.{method}.json").unlink()
    kept = {p: p.stat().st_mtime_ns for p in runs.glob("*.result.json")}
    again = Campaign.from_toml(path).run(out, workers=2)
    assert (again.ran, again.skipped) == (2, 10)
    assert {p: p.stat().st_mtime_ns for p in kept} == kept
    for run_id, method in removed:
        assert (runs / f"{run_id}.{method}.result.json").exists()
    assert comparable(again.table).equals(comparable(two.table))
    assert comparable(pq.read_table(out / "results.parquet")).equals(comparable(two.table))


def test_resume_refuses_a_folder_of_another_campaign(local, tmp_path):
    _, out, _ = local
    other = write_campaign(tmp_path, runs=2)
    with pytest.raises(CampaignError, match="holds a different campaign.*`runs`"):
        Campaign.from_toml(other).run(out)
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "x.txt").write_text("x")
    with pytest.raises(CampaignError, match="holds no campaign.toml"):
        Campaign.from_toml(other).run(tmp_path / "busy")


# ------------------------------------------------------------------------------ replay


def test_replay_gives_the_campaigns_summary(local):
    _, out, _ = local
    for run_id, method in (("r000004", "m1"), ("r000002", "p1")):
        result, stored = replay(out, run_id, method)
        assert stored is not None
        assert zero_timing(result["summary_json"]) == zero_timing(stored)
        assert '"step_median_us": 0.0' in zero_timing(stored)
        assert zero_timing(stored) != stored
    with pytest.raises(CampaignError, match="no run 'r000099'"):
        replay(out, "r000099")
    with pytest.raises(CampaignError, match="not one of the campaign's"):
        replay(out, "r000001", "p0")


# ---------------------------------------------------------------- checks before any run

BAD = [
    (
        "unknown key",
        '[[dispersion]]\nkey = "facility.errors.mas"\ndist = "uniform"\nlow = 0.0\nhigh = 0.1\n',
        r'\[\[dispersion\]\] key "facility.errors.mas".*unknown field `mas`',
    ),
    (
        "value out of range",
        '[[dispersion]]\nkey = "dt"\ndist = "uniform"\nlow = 0.5\nhigh = 0.6\n',
        r'\[\[dispersion\]\] key "dt": value 0.5.*must lie in',
    ),
    (
        "list index out of range",
        '[[dispersion]]\nkey = "push.7.start"\ndist = "uniform"\nlow = 0.0\nhigh = 0.1\n',
        r'\[\[dispersion\]\] key "push.7.start": index 7 out of range',
    ),
    (
        "uniform low >= high",
        '[[dispersion]]\nkey = "facility.errors.mass"\ndist = "uniform"\nlow = 0.1\nhigh = 0.1\n',
        r'\[\[dispersion\]\] key "facility.errors.mass": `low` must be below `high`',
    ),
    (
        "normal std <= 0",
        '[[dispersion]]\nkey = "facility.errors.com"\ndist = "normal"\nmean = 0.0\nstd = 0.0\n',
        r'\[\[dispersion\]\] key "facility.errors.com": `std` must be positive',
    ),
    (
        "lognormal sigma <= 0",
        '[[dispersion]]\nkey = "contact.friction"\ndist = "lognormal"\nmean = 0.0\nsigma = -1.0\n',
        r'\[\[dispersion\]\] key "contact.friction": `sigma` must be positive',
    ),
    (
        "choice without values",
        '[[dispersion]]\nkey = "sensors.command_delay"\ndist = "choice"\nvalues = []\n',
        r'\[\[dispersion\]\] key "sensors.command_delay": choice `values` must be a non-empty list',
    ),
    (
        "unknown distribution",
        '[[dispersion]]\nkey = "contact.friction"\ndist = "gauss"\nmean = 0.0\nstd = 1.0\n',
        r'\[\[dispersion\]\] key "contact.friction": `dist` = .gauss.: expected one of',
    ),
    (
        "missing parameter",
        '[[dispersion]]\nkey = "contact.friction"\ndist = "normal"\nmean = 0.3\n',
        r'\[\[dispersion\]\] key "contact.friction": normal needs `std`',
    ),
    (
        "unknown parameter",
        '[[dispersion]]\nkey = "contact.friction"\ndist = "uniform"\nlow = 0.1\nhigh = 0.3\nstd = 1.0\n',
        r'\[\[dispersion\]\] key "contact.friction": unknown parameter `std` of uniform',
    ),
    (
        "empty grid",
        '[[grid]]\nkey = "contact.stiffness"\nvalues = []\n',
        r'\[\[grid\]\] key "contact.stiffness": empty grid',
    ),
    (
        "grid value out of range",
        '[[grid]]\nkey = "contact.stiffness"\nvalues = [1e4, -1.0]\n',
        r'\[\[grid\]\] key "contact.stiffness": value -1.0 .*must be non-negative',
    ),
    (
        "unknown override",
        "[overrides.sensors]\nencoder_nois = 1e-6\n",
        r'\[overrides\] key "sensors.encoder_nois".*unknown field `encoder_nois`',
    ),
    (
        "seed dispersed",
        '[[dispersion]]\nkey = "seed"\ndist = "choice"\nvalues = [1, 2]\n',
        r'\[\[dispersion\]\] key "seed": the seed of each run is drawn from the master `seed`',
    ),
]


@pytest.mark.parametrize(("what", "body", "message"), BAD, ids=[b[0] for b in BAD])
def test_a_bad_campaign_is_refused_naming_the_key_and_the_file(tmp_path, what, body, message):
    path = write_campaign(tmp_path, body)
    with pytest.raises(CampaignError, match=message) as info:
        Campaign.from_toml(path)
    assert str(info.value).startswith(f"campaign {path}: ")
    assert isinstance(info.value, orbhls.OrbhlsError) and isinstance(info.value, ValueError)


def test_campaign_level_errors(tmp_path):
    bad_method = (
        write_campaign(tmp_path / "a", DISPERSIONS)
        .read_text()
        .replace('["m1", "p1"]', '["m1", "m2"]')
    )
    (tmp_path / "a" / "campaign.toml").write_text(bad_method)
    with pytest.raises(
        CampaignError,
        match=r'methods: "m2" is not valid on scenario scenario1_lwr4.toml \(valid: m1, p0, p1\)',
    ):
        Campaign.from_toml(tmp_path / "a" / "campaign.toml")
    with pytest.raises(CampaignError, match="give `runs`"):
        Campaign.from_toml(write_campaign(tmp_path / "b", DISPERSIONS, runs=None))
    assert len(Campaign.from_toml(write_campaign(tmp_path / "c", GRID, runs=None)).runs()) == 2
    with pytest.raises(CampaignError, match="unknown key `colour`"):
        Campaign.from_toml(write_campaign(tmp_path / "d", GRID, head='colour = "red"'))
    with pytest.raises(
        CampaignError, match='key "contact.stiffness" is dispersed or gridded twice'
    ):
        Campaign.from_toml(write_campaign(tmp_path / "e", GRID + GRID))


def test_the_command_line_refuses_a_bad_file_before_any_run(tmp_path):
    path = write_campaign(tmp_path, BAD[0][1])
    out = tmp_path / "out"
    proc = cli("run", path, "--out", out)
    assert proc.returncode == 2
    assert f'campaign {path}: [[dispersion]] key "facility.errors.mas"' in proc.stderr
    assert not out.exists()


# ---------------------------------------------------------------------------- statuses

FAULT = """
[[overrides.fault]]
kind = "torque_spike"
t = 0.1
joint = 0

[[grid]]
key = "fault.0.value"
values = [0.0, 1000.0]

[[grid]]
key = "safety.position_margin"
values = [-0.02, 1.0]
"""


def test_safety_stops_and_errors_are_recorded_rows(tmp_path):
    # Cells: (0 N m, -0.02 rad) runs; a 1000 N m torque spike at 0.1 s stops it; a 1 rad
    # inward margin puts joint 3 of q0 beyond its band: a fault the runner cannot clear, an
    # error at t = 0 (a configuration that fails deterministically).
    path = write_campaign(tmp_path / "spec", FAULT, runs=1)
    out = tmp_path / "out"
    campaign = Campaign.from_toml(path)
    result = campaign.run(out, workers=2, logs=True)
    rows = {(r["run_id"], r["method"]): r for r in result.table.to_pylist()}
    assert len(rows) == 8 and result.failed == 6
    for method in ("m1", "p1"):
        assert rows["r000000", method]["status"] == "ok" and rows["r000000", method]["reason"] == ""
        stop = rows["r000002", method]
        assert stop["status"] == "safety_stop"
        assert stop["reason"].startswith("commanded joint torque [0] (tau)")
        assert stop["fault.0.value"] == 1000.0 and stop["safety.position_margin"] == -0.02
        assert stop["steps"] == 101
        for run_id in ("r000001", "r000003"):
            err = rows[run_id, method]
            assert err["status"] == "error"
            assert "cannot clear the safety fault: measured joint position [3]" in err["reason"]
            assert err["tracking_error.q_max"] is None
            assert not (out / "runs" / f"{run_id}.{method}.json").exists()
        assert (out / "logs" / f"r000000.{method}.mcap").stat().st_size > 0
        assert (out / "logs" / f"r000002.{method}.mcap").stat().st_size > 0
    failures = (out / "failures.csv").read_text().splitlines()
    assert (
        failures[0]
        == '"run_id","method","status","reason","fault.0.value","safety.position_margin"'
    )
    assert [line.split(",")[:3] for line in failures[1:]] == [
        [f'"{r}"', f'"{m}"', f'"{s}"']
        for r, s in (("r000001", "error"), ("r000002", "safety_stop"), ("r000003", "error"))
        for m in ("m1", "p1")
    ]
    # Recorded, not retried: a rerun skips them all.
    again = campaign.run(out, workers=2, logs=True)
    assert (again.ran, again.skipped) == (0, 8)


# ------------------------------------------------------------------------ command line


def cli(*args) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "orbhls.campaign", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_the_command_line_runs_and_replays(local, tmp_path):
    path, _, two = local
    out = tmp_path / "out"
    proc = cli("run", path, "--out", out, "--workers", "2")
    assert proc.returncode == 0, proc.stderr
    assert "12/12 runs done, 0 failed" in proc.stderr
    assert comparable(pq.read_table(out / "results.parquet")).equals(comparable(two.table))
    assert (
        (out / "results.csv")
        .read_text()
        .startswith('"run_id","index","cell","draw","seed","method"')
    )
    summary, log = tmp_path / "s.json", tmp_path / "r.mcap"
    proc = cli("replay", out, "r000003", "--method", "p1", "--summary", summary, "--out", log)
    assert proc.returncode == 0, proc.stderr
    assert "summary identical to the campaign's" in proc.stderr
    stored = (out / "runs" / "r000003.p1.json").read_text()
    assert zero_timing(summary.read_text()) == zero_timing(stored)
    assert log.stat().st_size > 0
    proc = cli("replay", out, "r000077")
    assert proc.returncode == 1 and "no run 'r000077'" in proc.stderr


def test_import_orbhls_needs_neither_pyarrow_nor_dask(tmp_path):
    path = write_campaign(tmp_path, GRID, runs=1)
    code = (
        "import sys\n"
        "for m in ('pyarrow', 'dask', 'distributed', 'tomli_w'): sys.modules[m] = None\n"
        "import orbhls\n"
        f"c = orbhls.Campaign.from_toml({str(path)!r})\n"
        "assert len(c.runs()) == 2 and issubclass(orbhls.CampaignError, orbhls.OrbhlsError)\n"
        "try:\n"
        f"    c.run({str(tmp_path / 'out')!r})\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "pip install orbhls[campaign]" in proc.stdout
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------------- Dask


@pytest.fixture(scope="module")
def dask_client():
    """A real LocalCluster: two worker processes, one thread each, on the loopback."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    client = distributed.Client(cluster, timeout=60)
    try:
        yield client
    finally:
        client.close(timeout=30)
        cluster.close(timeout=30)


def test_a_dask_cluster_gives_the_local_table(local, tmp_path, dask_client):
    path, _, two = local
    campaign = Campaign.from_toml(path)
    with ThreadPoolExecutor(1) as pool:  # bounded: fail rather than hang on a stuck cluster
        result = pool.submit(campaign.run, tmp_path / "out", client=dask_client).result(timeout=120)
    assert result.ran == 12
    assert len(dask_client.scheduler_info()["workers"]) == 2
    assert comparable(result.table).equals(comparable(two.table))
    # The command line on the same cluster, by the scheduler's address.
    proc = cli("run", path, "--out", tmp_path / "cli", "--scheduler", dask_client.scheduler.address)
    assert proc.returncode == 0, proc.stderr
    assert comparable(pq.read_table(tmp_path / "cli" / "results.parquet")).equals(
        comparable(two.table)
    )


def test_a_run_whose_worker_is_lost_is_retried(local, tmp_path, dask_client):
    from orbhls.campaign.execute import run_dask, run_task
    from orbhls.campaign.results import OutDir

    path, out2, _ = local
    marker = tmp_path / "killed"

    def dies_once(task):
        # The first attempt at r000001.m1 kills its worker process mid-run.
        if task.run_id == "r000001" and task.method == "m1" and not marker.exists():
            marker.write_text("x")
            os._exit(1)
        return run_task(task)

    campaign = Campaign.from_toml(path)
    tasks = [
        t for t in campaign.tasks(OutDir(tmp_path / "none")) if t.run_id in ("r000000", "r000001")
    ]
    done, lost = [], []
    with ThreadPoolExecutor(1) as pool:
        pool.submit(
            run_dask, dask_client, tasks, done.append, lambda t, e: lost.append(t), 2, dies_once
        ).result(timeout=120)
    assert marker.exists() and lost == []
    assert sorted((r["run_id"], r["method"]) for r in done) == [
        (r, m) for r in ("r000000", "r000001") for m in ("m1", "p1")
    ]
    for r in done:
        assert r["status"] == "ok"
        assert zero_timing(r["summary_json"]) == zero_timing(
            (out2 / "runs" / f"{r['run_id']}.{r['method']}.json").read_text()
        )
