"""orbhls.Scenario: loading and checking the shipped scenarios, runs on the simulated facility
(summary, time series, determinism), a Python OBSW, and the MCAP log."""

import json
import math
import re
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import orbhls
import pytest
from conftest import ASSETS, LOG_PASSIVITY, LOG_TOPICS, log_counts, log_stamps

SCENARIOS = sorted((ASSETS / "scenarios").glob("*.toml"))
LWR4 = ASSETS / "scenarios" / "scenario1_lwr4.toml"
ROOT = ASSETS.parent

FACILITY_METHODS = {
    "fixed_base": ["m1", "p0", "p1"],
    "admittance_vehicle": ["m3", "p1"],
    "impedance_vehicle": ["m2"],
}

# The summary JSON of `orbhls run --summary` (crates/sim/src/metrics.rs).
PAIR = {"linear", "angular"}
TRACKING = {"q_max", "base_position_max", "base_rotation_max", "base_twist_max"}
CONTACT = {"first_s", "duration_s", "count", "momentum_gain"}
# One entry of `contacts` (crates/sim/src/metrics/contacts.rs), HLS and reference alike.
CONTACT_RECORD = {
    "start_s",
    "duration_s",
    "impulse",
    "impulse_norm",
    "energy_exchanged",
    "restitution",
    "normal_velocity_in",
    "normal_velocity_out",
    "kinetic_energy_before",
    "kinetic_energy_after",
    "actuation_work",
    "energy_created",
    "touching",
    "pushing",
    "closed",
}
SUMMARY = {
    "scenario",
    "method",
    "steps",
    "dt",
    "momentum_drift_free",
    "tracking_error",
    "contact",
    "timing",
    "seed",
    "facility_momentum_drift_free",
    "tracking_error_total",
    "reference",
    "limits",
    "wall_time_s",
    "contacts",
    "compensation",
}
# M1 and M3 only: the passivity observer over the run.
PASSIVITY = {
    "observed_min",
    "observed_end",
    "dissipated",
    "damping_max",
    "damped_periods",
    "port_observed_min",
    "port_dissipated",
}
# Entries that measure the computer, not the simulation.
TIMING_KEYS = {"timing", "wall_time_s"}

TOPICS = LOG_TOPICS

DURATION = 1.0  # s: the shortened Scenario 1
PUSH_START = 0.7  # s: its first push, moved into the run


def write_scenario(directory, source, replace=(), extra=""):
    """A copy of the scenario `source` in `directory`, its model paths made absolute, with
    the regex substitutions `replace` (pattern, text, count) and `extra` appended."""
    text = Path(source).read_text()

    def absolute(m):
        return f'{m.group(1)} = "{(Path(source).parent / m.group(2)).resolve().as_posix()}"'

    text = re.sub(r'^(urdf|arm_urdf) = "([^"]*)"', absolute, text, flags=re.M)
    for pattern, new, count in replace:
        text, k = re.subn(pattern, new, text, count=count, flags=re.M)
        assert k > 0, pattern
    path = Path(directory) / Path(source).name
    path.write_text(text + extra)
    return path


def short_lwr4(directory, duration=DURATION, push_start=PUSH_START):
    """Scenario 1 on the fixed-base LWR-4, `duration` long, its first push at `push_start`."""
    return write_scenario(
        directory,
        LWR4,
        [
            (r"^duration = 14\.0$", f"duration = {duration}", 1),
            (r"^start = 8\.0$", f"start = {push_start}", 1),
        ],
    )


@pytest.fixture(scope="module")
def short(tmp_path_factory):
    return orbhls.Scenario.from_toml(short_lwr4(tmp_path_factory.mktemp("short")))


@pytest.fixture(scope="module")
def runs(short):
    """The shortened Scenario 1 run with M1 and P1."""
    return {m: short.run(m) for m in ("m1", "p1")}


def joint_pd(goal, model, bandwidth_hz=1.5, damping=1.0):
    """A joint PD to `goal` on the state the OBSW gets, shaped by the orbital robot's reduced
    inertia: tau_hat = Lambda_q(q) (w^2 (goal - q) - 2 zeta w qd); records its calls."""
    w = 2.0 * np.pi * bandwidth_hz
    calls = []

    def obsw(t, state):
        q, qd = state["q"], state["qd"]
        tau_hat = model.reduced_inertia(q) @ (w * w * (goal - q) - 2.0 * damping * w * qd)
        calls.append((t, state, tau_hat))
        return np.zeros(6), tau_hat

    return obsw, calls


# --- loading ---------------------------------------------------------------------------------


def test_every_shipped_scenario_loads():
    assert len(SCENARIOS) >= 4
    for path in SCENARIOS:
        config = tomllib.loads(path.read_text())
        s = orbhls.Scenario.from_toml(path)
        kind = config["facility"]["kind"]
        assert s.name == config.get("name", path.stem)
        assert s.path == path
        assert s.facility == kind
        assert s.methods == config.get("methods", FACILITY_METHODS[kind])
        assert set(s.methods) <= set(FACILITY_METHODS[kind])
        assert s.default_method == config.get("method", s.methods[0])
        assert s.dt == config.get("dt", 1e-3)
        assert s.duration == config["duration"]
        assert s.steps == round(config["duration"] / s.dt)
        assert s.seed == config.get("seed", s.seed)
        assert s.nq == len(config["orbital"]["q0"])
        assert s.ee_frame == config["orbital"].get("ee_frame", "tool")
        assert s.name in repr(s)
    assert orbhls.Scenario.from_toml(str(LWR4)).methods == ["m1", "p0", "p1"]


def test_methods_default_to_the_facility(tmp_path):
    path = write_scenario(tmp_path, LWR4, [(r"^methods = .*\n", "", 1), (r"^method = .*\n", "", 1)])
    s = orbhls.Scenario.from_toml(path)
    assert s.methods == ["m1", "p0", "p1"]
    assert s.default_method == "m1"


@pytest.mark.parametrize(
    "replace, extra, key",
    [
        ([(r"^description = ", "bogus_key = 1\ndescription = ", 1)], "", "bogus_key"),
        ([], "\nbogus_push_key = 1\n", "bogus_push_key"),
        ([(r"^\[facility\]$", "[facility]\ncolour = 3", 1)], "", "colour"),
        ([(r"^dt = 0\.001$", "dt = 0.5", 1)], "", "`dt`"),
        ([(r"^duration = 14\.0$", "duration = -1.0", 1)], "", "`duration`"),
        ([(r"^bandwidth_hz = 4\.0$", "bandwidth_hz = 0.0", 1)], "", "`obsw.bandwidth_hz`"),
        ([(r"^q0 = .*$", "q0 = [0.2, 0.5]", 1)], "", "`orbital.q0`"),
        ([(r"^methods = .*$", 'methods = ["m1", "m2"]', 1)], "", "`methods`"),
        ([(r'^urdf = ".*"$', 'urdf = "no_such_robot.urdf"', 1)], "", "`orbital.urdf`"),
    ],
)
def test_bad_files_name_the_key_and_the_file(tmp_path, replace, extra, key):
    path = write_scenario(tmp_path, LWR4, replace, extra)
    with pytest.raises(orbhls.OrbhlsError) as e:
        orbhls.Scenario.from_toml(path)
    assert key in str(e.value)
    assert str(path) in str(e.value)
    assert not isinstance(e.value, FileNotFoundError)


def test_missing_file_raises(tmp_path):
    path = tmp_path / "missing.toml"
    with pytest.raises(FileNotFoundError, match="missing.toml") as e:
        orbhls.Scenario.from_toml(path)
    assert isinstance(e.value, orbhls.ScenarioNotFoundError)
    assert isinstance(e.value, orbhls.OrbhlsError)
    assert "cannot read the scenario" in str(e.value)
    with pytest.raises(TypeError, match="path"):
        orbhls.Scenario.from_toml(3)


# --- runs ------------------------------------------------------------------------------------


def test_summary_has_the_keys_of_the_cli_json(runs, short):
    for method, r in runs.items():
        s = r["summary"]
        if method in ("m1", "m3"):
            assert set(s) == SUMMARY | {"passivity"}
            assert set(s["passivity"]) == PASSIVITY
        else:
            assert set(s) == SUMMARY
        assert s["compensation"] == "both"  # the scenarios' default
        assert set(s["momentum_drift_free"]) == PAIR
        assert set(s["tracking_error"]) == TRACKING
        assert set(s["tracking_error_total"]) == TRACKING
        assert set(s["contact"]) == CONTACT
        assert set(s["contact"]["momentum_gain"]) == PAIR
        assert set(s["timing"]) == {"step_median_us", "step_max_us"}
        assert set(s["reference"]) == {"contact", "momentum_drift_free"}
        assert set(s["limits"]) == {"torque_saturated_steps", "vehicle_limited_steps"}
        assert s["scenario"] == short.name
        assert s["method"] == method
        assert s["steps"] == short.steps == round(DURATION / short.dt)
        assert s["dt"] == short.dt
        assert s["seed"] == short.seed
        assert s["facility_momentum_drift_free"] is None
        assert s["contact"]["first_s"] == pytest.approx(PUSH_START)
        assert s["timing"]["step_median_us"] > 0.0


def check_contact_record(c):
    assert set(c) == CONTACT_RECORD
    assert isinstance(c["impulse"], list) and len(c["impulse"]) == 3
    assert all(isinstance(x, float) for x in c["impulse"])
    nullable = {"restitution", "normal_velocity_in", "normal_velocity_out"}
    flags = {"touching", "pushing", "closed"}
    for key in CONTACT_RECORD - nullable - flags - {"impulse"}:
        assert isinstance(c[key], float), key
    assert all(c[k] is None or isinstance(c[k], float) for k in nullable)
    assert all(isinstance(c[k], bool) for k in flags)
    assert c["impulse_norm"] == pytest.approx(math.hypot(*c["impulse"]), rel=1e-12)
    assert c["energy_created"] == pytest.approx(
        c["kinetic_energy_after"]
        - c["kinetic_energy_before"]
        - c["energy_exchanged"]
        - c["actuation_work"],
        abs=1e-12,
    )


def test_summary_lists_each_contact_with_its_reference(runs):
    for method, r in runs.items():
        contacts = r["summary"]["contacts"]
        # The shortened Scenario 1 has one push, from PUSH_START to past the end of the run.
        assert isinstance(contacts, list) and len(contacts) == 1, method
        c = contacts[0]
        assert set(c) == CONTACT_RECORD | {"reference"}
        check_contact_record({k: v for k, v in c.items() if k != "reference"})
        check_contact_record(c["reference"])
        for side in (c, c["reference"]):
            assert side["start_s"] == pytest.approx(PUSH_START)
            assert side["pushing"] and not side["touching"] and not side["closed"]
            # A push has no restitution nor a normal velocity.
            assert side["restitution"] is None
            assert side["normal_velocity_in"] is None and side["normal_velocity_out"] is None
            assert side["impulse_norm"] > 0.0


def test_summary_without_contact_has_no_first_contact(tmp_path):
    s = orbhls.Scenario.from_toml(short_lwr4(tmp_path, duration=0.2))
    summary = s.run("m1")["summary"]
    assert summary["contact"]["first_s"] is None
    assert summary["contact"]["duration_s"] == 0.0
    assert summary["contacts"] == []
    assert summary["steps"] == 200


CLI = ROOT / "target" / "release" / "orbhls"


@pytest.mark.skipif(not CLI.is_file(), reason="the orbhls CLI is not built (target/release)")
def test_summary_equals_the_cli_json(runs, short, tmp_path):
    out = tmp_path / "run.json"
    subprocess.run(
        [CLI, "run", short.path, "--method", "p1", "--summary", out],
        check=True,
        capture_output=True,
    )
    cli = json.loads(out.read_text())
    ours = runs["p1"]["summary"]
    assert set(cli) == set(ours)
    for key in set(cli) - TIMING_KEYS:
        assert_same(ours[key], cli[key], key)


@pytest.mark.skipif(not CLI.is_file(), reason="the orbhls CLI is not built (target/release)")
def test_summary_json_is_the_cli_file_byte_for_byte(short, tmp_path):
    out = tmp_path / "run.json"
    subprocess.run(
        [CLI, "run", short.path, "--method", "m1", "--summary", out, "--deterministic"],
        check=True,
        capture_output=True,
    )
    ours = short.run("m1", series=False, deterministic=True)
    assert set(ours) == {"summary", "summary_json"}
    assert ours["summary_json"] == out.read_text()
    assert ours["summary"]["wall_time_s"] == 0.0
    assert ours["summary"]["timing"] == {"step_median_us": 0.0, "step_max_us": 0.0}


def assert_same(a, b, where):
    """Equal JSON values, numbers to 1e-12 relative."""
    if isinstance(b, dict):
        assert isinstance(a, dict) and set(a) == set(b), where
        for k in b:
            assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-12, abs=0.0), where
    else:
        assert a == b and type(a) is type(b), where


def test_series_shapes(runs, short):
    k, n = short.steps, short.nq
    shapes = {
        "t": (k,),
        "q": (k, n),
        "qd": (k, n),
        "base_pose": (k, 4, 4),
        "base_twist": (k, 6),
        "locked_velocity": (k, 6),
        "momentum": (k, 6),
        "tau_hat": (k, n),
        "f_b_hat": (k, 6),
        "tau": (k, n),
        "vehicle_wrench": (k, 6),
        "vehicle_pose": (k, 4, 4),
        "vehicle_twist": (k, 6),
        "f_e": (k, 6),
        "f_e_measured": (k, 6),
        "contact": (k,),
        "plant_q": (k, n),
        "plant_qd": (k, n),
        "facility_momentum": (k, 6),
        "ref_q": (k, n),
        "ref_qd": (k, n),
        "ref_base_pose": (k, 4, 4),
        "ref_base_twist": (k, 6),
        "ref_locked_velocity": (k, 6),
        "ref_momentum": (k, 6),
        "ref_f_e": (k, 6),
        "ref_contact": (k,),
    }
    for r in runs.values():
        assert set(r) == set(shapes) | {"summary", "summary_json"}
        assert json.loads(r["summary_json"]) == r["summary"]
        for name, shape in shapes.items():
            assert r[name].shape == shape, name
            want = np.bool_ if name.endswith("contact") else np.float64
            assert r[name].dtype == want, name
            if name == "facility_momentum":
                # Measured on vehicle facilities only.
                assert np.all(np.isnan(r[name])), name
            else:
                assert np.all(np.isfinite(r[name])), name
        np.testing.assert_allclose(r["t"], np.arange(k) * short.dt, rtol=0, atol=1e-12)
        for g in (r["base_pose"], r["ref_base_pose"]):
            np.testing.assert_allclose(g[:, 3], np.tile([0, 0, 0, 1.0], (k, 1)), atol=0)
            rot = g[:, :3, :3]
            np.testing.assert_allclose(
                rot @ rot.transpose(0, 2, 1), np.broadcast_to(np.eye(3), rot.shape), atol=1e-9
            )


def test_momentum_before_contact(runs, short):
    """M1 keeps the momentum map J constant before the first contact (to 1e-9); P1, from the
    differentiated joint velocities, does not; in contact J changes for both and the
    reference."""
    m1, p1 = runs["m1"], runs["p1"]
    for r in (m1, p1):
        assert not r["contact"][r["t"] < PUSH_START - 1e-9].any()
        assert r["contact"].any()
        # The true contact wrench is zero out of contact and not in it.
        assert np.all(r["f_e"][~r["contact"]] == 0.0)
        assert np.all(np.linalg.norm(r["f_e"][r["contact"]], axis=1) > 0.0)
    free = m1["t"] < PUSH_START
    drift = lambda j: np.abs(j[free] - j[0]).max()  # noqa: E731
    assert drift(m1["momentum"]) < 1e-9
    assert drift(m1["ref_momentum"]) < 1e-9
    assert drift(p1["momentum"]) > 1e-5
    # Before the contact the arm moves: J is constant although the joints are not.
    assert np.abs(m1["q"][free] - m1["q"][0]).max() > 1e-4
    # The summary's drift is the same series' drift.
    for r in (m1, p1):
        d = r["momentum"][free] - r["momentum"][0]
        s = r["summary"]["momentum_drift_free"]
        assert s["linear"] == pytest.approx(np.linalg.norm(d[:, :3], axis=1).max(), abs=1e-15)
        assert s["angular"] == pytest.approx(np.linalg.norm(d[:, 3:], axis=1).max(), abs=1e-15)
    # The pushes change J, by nearly as much as on the reference.
    gain = np.abs(m1["momentum"][-1] - m1["momentum"][0]).max()
    ref_gain = np.abs(m1["ref_momentum"][-1] - m1["ref_momentum"][0]).max()
    assert gain > 1e-2
    assert gain == pytest.approx(ref_gain, rel=0.05)


def test_hls_tracks_the_reference(runs):
    for r in runs.values():
        e = r["summary"]["tracking_error"]
        free = r["t"] < PUSH_START
        q_err = np.abs(r["q"][free] - r["ref_q"][free]).max()
        assert q_err == pytest.approx(e["q_max"], rel=1e-12)
        dp = np.linalg.norm(r["base_pose"][free, :3, 3] - r["ref_base_pose"][free, :3, 3], axis=1)
        assert dp.max() == pytest.approx(e["base_position_max"], rel=1e-12)
        # Before the push, measured: joints 7.7e-4 (M1) and 7.4e-4 rad (P1), the facility's
        # model errors and friction through the joint loop both share; the spacecraft 3.1e-6
        # and 5.9e-6 m, 3.4e-6 and 6.9e-6 rad (crates/sim/tests/scenario1.rs separates the
        # methods on the whole run, where P1's error has grown).
        assert q_err < 2e-3
        assert e["base_position_max"] < 1e-5 and e["base_rotation_max"] < 1e-5, e
    # The OBSW and facility commands are those of the HLS's state.
    m1 = runs["m1"]
    assert np.abs(m1["tau_hat"]).max() > 0.0
    assert np.abs(m1["tau"]).max() > 0.0
    assert np.all(m1["f_b_hat"] == 0.0)


def test_same_seed_gives_identical_series(short):
    a, b = short.run("p1", seed=7), short.run("p1", seed=7)
    c = short.run("p1", seed=8)
    assert a["summary"]["seed"] == 7
    for name in set(a) - {"summary", "summary_json"}:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    for key in set(a["summary"]) - TIMING_KEYS:
        assert a["summary"][key] == b["summary"][key], key
    # The seed drives the noise: another seed, other readings.
    assert not np.array_equal(a["f_e_measured"], c["f_e_measured"])
    assert not np.array_equal(a["momentum"], c["momentum"])


def test_runs_in_threads(short):
    """Runs release the GIL: two threads run at once and get what one thread gets."""
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(2) as pool:
        a, b = pool.map(lambda m: short.run(m, seed=5), ["m1", "p1"])
    for r, m in ((a, "m1"), (b, "p1")):
        np.testing.assert_array_equal(r["momentum"], short.run(m, seed=5)["momentum"])


def test_run_arguments_are_checked(short):
    with pytest.raises(ValueError, match="unknown method"):
        short.run("m9")
    with pytest.raises(orbhls.OrbhlsError, match="`m2` is not valid on this scenario"):
        short.run("m2")
    with pytest.raises(ValueError, match="seed"):
        short.run("m1", seed=-1)
    with pytest.raises(TypeError, match="seed"):
        short.run("m1", seed=1.5)
    with pytest.raises(TypeError, match="obsw: expected a callable"):
        short.run("m1", obsw=42)
    assert short.run("M1", seed=3)["summary"]["method"] == "m1"


# --- Python OBSW -----------------------------------------------------------------------------


def test_python_obsw_drives_the_run(tmp_path, free):
    s = orbhls.Scenario.from_toml(short_lwr4(tmp_path, duration=0.8, push_start=0.6))
    goal = np.array([0.0, 0.7, -0.1, -1.0, 0.2, 0.6, 0.1])
    obsw, calls = joint_pd(goal, free, bandwidth_hz=3.0)
    r = s.run("m1", obsw=obsw)
    k = s.steps
    # Called once per period for each run, the HLS's state first, at t = k dt.
    assert len(calls) == 2 * k
    runs = [c[1]["run"] for c in calls]
    assert runs[0::2] == ["hls"] * k and runs[1::2] == ["reference"] * k
    ts = np.array([c[0] for c in calls])
    np.testing.assert_allclose(ts[0::2], r["t"], atol=1e-12)
    np.testing.assert_allclose(ts[1::2], r["t"], atol=1e-12)
    t0, state, _ = calls[0]
    keys = {"base_pose", "base_twist", "locked_velocity", "momentum", "q", "qd", "run"}
    assert set(state) == keys
    assert state["base_pose"].shape == (4, 4)
    for name in ("base_twist", "locked_velocity", "momentum"):
        assert state[name].shape == (6,)
    assert state["q"].shape == state["qd"].shape == (7,)
    # The command of the HLS calls is the run's OBSW command, the states its states.
    hls_calls = calls[0::2]
    np.testing.assert_array_equal(np.array([c[2] for c in hls_calls]), r["tau_hat"])
    np.testing.assert_array_equal(np.array([c[1]["q"] for c in hls_calls]), r["q"])
    np.testing.assert_array_equal(np.array([c[1]["momentum"] for c in hls_calls]), r["momentum"])
    ref_calls = calls[1::2]
    np.testing.assert_array_equal(np.array([c[1]["q"] for c in ref_calls]), r["ref_q"])
    # The PD takes the joints to the goal before the push, on the facility and in the
    # reference.
    before = int(round(0.6 / s.dt)) - 1
    e0 = np.abs(goal - r["q"][0]).max()
    assert np.abs(goal - r["q"][before]).max() < 0.1 * e0
    assert np.abs(goal - r["ref_q"][before]).max() < 0.1 * e0
    assert np.abs(r["q"][before] - r["ref_q"][before]).max() < 0.02
    # M1 still keeps J before the first contact.
    pre = r["t"] < 0.6
    assert np.abs(r["momentum"][pre] - r["momentum"][0]).max() < 1e-9
    assert r["summary"]["contact"]["first_s"] == pytest.approx(0.6)
    # The callback's run is as deterministic as the scenario's.
    obsw2, _ = joint_pd(goal, free, bandwidth_hz=3.0)
    r2 = s.run("m1", obsw=obsw2)
    np.testing.assert_array_equal(r["q"], r2["q"])


@pytest.mark.parametrize(
    "ret, match",
    [
        ((np.zeros(6), np.zeros(5)), r"obsw return value tau_hat: expected shape \(7,\), got \(5"),
        ((np.zeros(3), np.zeros(7)), r"obsw return value f_b_hat: expected shape \(6,\), got \(3"),
        ((np.zeros(6), np.zeros((7, 1))), r"tau_hat: expected shape \(7,\), got \(7, 1\)"),
        ((np.zeros(6), np.full(7, np.nan)), r"obsw return value tau_hat: non-finite value nan"),
        ((np.zeros(6),), r"obsw return value: expected a pair .*\(6,\) and \(7,\)"),
        (np.zeros(7), r"obsw return value: expected a pair"),
        (None, r"obsw return value: expected a pair"),
    ],
)
def test_python_obsw_wrong_return_raises(short, ret, match):
    calls = []

    def obsw(t, state):
        calls.append(t)
        return ret if len(calls) > 2 else (np.zeros(6), np.zeros(7))

    with pytest.raises(ValueError, match=match) as e:
        short.run("m1", obsw=obsw)
    # Every message names the expected shapes.
    assert "(6,)" in str(e.value) and "(7,)" in str(e.value)
    assert any("obsw callback at t = 0.0010 s (hls run)" in n for n in e.value.__notes__)
    # The run stopped at the bad value.
    assert len(calls) == 3


def test_python_obsw_exception_propagates(short):
    calls = []

    def obsw(t, state):
        calls.append(t)
        if t >= 0.0049:
            raise RuntimeError("the OBSW gave up")
        return np.zeros(6), np.zeros(7)

    with pytest.raises(RuntimeError, match="the OBSW gave up") as e:
        short.run("p1", obsw=obsw)
    assert type(e.value) is RuntimeError
    assert calls[-1] == pytest.approx(0.005)
    assert len(calls) == 11  # five periods of two calls, then the failing one
    assert any("t = 0.0050 s" in n for n in e.value.__notes__)
    # The scenario is intact: it runs again.
    assert short.run("p1")["summary"]["steps"] == short.steps


def test_python_obsw_keyboard_interrupt_propagates(short):
    def obsw(t, state):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        short.run("m1", obsw=obsw)


# --- MCAP log --------------------------------------------------------------------------------


def test_mcap_log(tmp_path):
    mcap_reader = pytest.importorskip(
        "mcap.reader", reason="reading the MCAP log needs the mcap package (pip install mcap)"
    )
    mcap_protobuf = pytest.importorskip(
        "mcap_protobuf.decoder",
        reason="decoding the log needs mcap-protobuf-support (pip install orbhls[log])",
    )
    s = orbhls.Scenario.from_toml(short_lwr4(tmp_path, duration=0.3, push_start=0.2))
    log = tmp_path / "run.mcap"
    r = s.run("m1", log=log)
    k = s.steps
    with open(log, "rb") as f:
        reader = mcap_reader.make_reader(f, decoder_factories=[mcap_protobuf.DecoderFactory()])
        summary = reader.get_summary()
        channels = {c.topic: c for c in summary.channels.values()}
        # M1 logs its passivity observer as well.
        topics = {**TOPICS, **LOG_PASSIVITY}
        assert set(channels) == set(topics)
        for topic, c in channels.items():
            schema = summary.schemas[c.schema_id]
            assert schema.name == topics[topic], topic
            assert schema.encoding == "protobuf"
            assert c.message_encoding == "protobuf"
            # /tf every 10 ms (every tenth period), every other channel every period.
            want = log_counts([topic], k)[topic]
            assert summary.statistics.channel_message_counts[c.id] == want, topic
        messages = {topic: [] for topic in topics}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert decoded.DESCRIPTOR.full_name == schema.name
            messages[channel.topic].append((message.log_time, decoded))
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert metadata["orbhls"]["method"] == "m1"
    assert metadata["orbhls"]["steps"] == str(k)
    stamps = np.round(r["t"] * 1e9).astype(np.uint64)
    for topic, msgs in messages.items():
        times = np.array([m[0] for m in msgs])
        np.testing.assert_array_equal(times, log_stamps(topic, stamps), topic)
    # The log and the series agree.
    state = messages["/orbital_state"]
    np.testing.assert_array_equal(np.array([m.momentum_map for _, m in state]), r["momentum"])
    np.testing.assert_array_equal(np.array([m.q for _, m in state]), r["q"])
    ref = messages["/reference_state"]
    np.testing.assert_array_equal(np.array([m.q for _, m in ref]), r["ref_q"])
    cmd = messages["/obsw_command"]
    np.testing.assert_array_equal(np.array([m.tau_hat for _, m in cmd]), r["tau_hat"])
    fac = messages["/facility_command"]
    np.testing.assert_array_equal(np.array([m.tau for _, m in fac]), r["tau"])
    contact = messages["/contact"]
    np.testing.assert_array_equal(np.array([m.facility.wrench for _, m in contact]), r["f_e"])
    # /tf: foxglove.FrameTransforms from `world`, the three trees.
    _, tf = messages["/tf"][-1]
    frames = {e.child_frame_id: e for e in tf.transforms}
    roots = [e for e in tf.transforms if e.parent_frame_id == "world"]
    assert {e.child_frame_id.split("/")[0] for e in roots} == {"hls", "reference", "facility"}
    for e in tf.transforms:
        assert {f.name for f, _ in e.ListFields()} == {
            "timestamp",
            "parent_frame_id",
            "child_frame_id",
            "translation",
            "rotation",
        }
        assert e.parent_frame_id == "world" or e.parent_frame_id in frames
        q = e.rotation
        assert np.hypot.reduce([q.x, q.y, q.z, q.w]) == pytest.approx(1.0)
    hls_root = next(e for e in roots if e.child_frame_id.startswith("hls/"))
    p = hls_root.translation
    # The last /tf is that of the last period at a multiple of 10 ms.
    last = (k - 1) // 10 * 10
    np.testing.assert_allclose([p.x, p.y, p.z], r["base_pose"][last, :3, 3], atol=1e-12)


def test_log_that_cannot_be_written_raises(short, tmp_path):
    with pytest.raises(OSError, match="no_such_dir"):
        short.run("m1", log=tmp_path / "no_such_dir" / "run.mcap")


def test_shipped_scenarios_run_briefly(tmp_path):
    """Every shipped scenario, shortened, runs with each of its methods."""
    for path in SCENARIOS:
        d = tmp_path / path.stem
        d.mkdir()
        short_path = write_scenario(d, path, [(r"^duration = .*$", "duration = 0.05", 1)])
        s = orbhls.Scenario.from_toml(short_path)
        for m in s.methods:
            r = s.run(m)
            assert r["summary"]["steps"] == 50
            assert r["q"].shape == (50, s.nq)


def test_scenario_path_is_the_given_one(tmp_path):
    path = short_lwr4(tmp_path)
    assert orbhls.Scenario.from_toml(path).path == path
    assert orbhls.Scenario.from_toml(str(path)).path == path


# --- Scenario.from_dict ----------------------------------------------------------------------

SCENARIOS_DIR = ASSETS / "scenarios"


def shipped(name, **changes):
    """A shipped scenario as a dict (tomllib), with top-level keys changed."""
    config = tomllib.loads((SCENARIOS_DIR / f"{name}.toml").read_text())
    config.update(changes)
    return config


def short_dict():
    """The shortened Scenario 1 of `short_lwr4`, as a dict."""
    config = shipped("scenario1_lwr4", duration=DURATION)
    config["push"][0]["start"] = PUSH_START
    return config


def test_from_dict_runs_as_the_file(short):
    s = orbhls.Scenario.from_dict(short_dict(), base_dir=SCENARIOS_DIR)
    assert s.path is None
    assert s.name == "scenario"
    assert (s.facility, s.methods, s.dt, s.steps, s.seed, s.nq) == (
        short.facility,
        short.methods,
        short.dt,
        short.steps,
        short.seed,
        short.nq,
    )
    a, b = s.run("p1"), short.run("p1")
    for name in set(b) - {"summary", "summary_json"}:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    for key in set(b["summary"]) - TIMING_KEYS - {"scenario"}:
        assert a["summary"][key] == b["summary"][key], key
    assert a["summary"]["scenario"] == "scenario"


def test_from_dict_changed_keys_change_the_run():
    config = short_dict()
    config["name"] = "no pushes"
    del config["push"]
    config["sensors"] = {"encoder_noise": 0.0, "encoder_resolution": 0.0}
    # Without the predictor, whose joints would run ahead of the measured ones.
    config["hls"] = {"compensation": "none"}
    s = orbhls.Scenario.from_dict(config, base_dir=str(SCENARIOS_DIR))
    assert s.name == "no pushes"
    r = s.run("m1")
    assert r["summary"]["steps"] == s.steps and "faults" not in r["summary"]
    assert not r["contact"].any()
    assert r["summary"]["contact"]["first_s"] is None
    # Exact encoders: the HLS sees the facility's joints one period (the default measurement
    # delay) late, exactly; with the shipped noisy, quantized encoders it does not.
    np.testing.assert_array_equal(r["q"][1:], r["plant_q"][:-1])
    noisy = orbhls.Scenario.from_dict(
        {**short_dict(), "hls": {"compensation": "none"}}, base_dir=SCENARIOS_DIR
    ).run("m1")
    assert not np.array_equal(noisy["q"][1:], noisy["plant_q"][:-1])
    assert np.abs(noisy["q"][1:] - noisy["plant_q"][:-1]).max() < 1e-4


def test_from_dict_accepts_numpy_and_paths():
    config = short_dict()
    config["orbital"]["q0"] = np.array(config["orbital"]["q0"])
    config["duration"] = np.float64(0.05)
    config["seed"] = np.int64(4)
    config["orbital"]["urdf"] = (SCENARIOS_DIR / config["orbital"]["urdf"]).resolve()
    config["push"] = tuple(config["push"])
    s = orbhls.Scenario.from_dict(config, base_dir=SCENARIOS_DIR)
    assert (s.steps, s.seed) == (50, 4)
    assert s.run("m1")["q"][0] == pytest.approx(short_dict()["orbital"]["q0"], abs=1e-5)


def test_from_dict_paths_are_relative_to_base_dir(tmp_path):
    with pytest.raises(orbhls.OrbhlsError, match=r"^scenario dict: `orbital.urdf`"):
        orbhls.Scenario.from_dict(short_dict(), base_dir=tmp_path)
    with pytest.raises(ValueError, match="base_dir: .*missing is not a folder"):
        orbhls.Scenario.from_dict(short_dict(), base_dir=tmp_path / "missing")
    with pytest.raises(TypeError, match="base_dir"):
        orbhls.Scenario.from_dict(short_dict(), base_dir=3)


def _bogus_key(c):
    c["bogus_key"] = 1


def _bogus_nested_key(c):
    c["facility"]["colour"] = 3


def _bogus_push_key(c):
    c["push"][1]["strength"] = 1.0


def _bad_type(c):
    c["dt"] = "fast"


def _bad_nested_type(c):
    c["facility"]["errors"]["mass"] = [0.1]


def _out_of_range(c):
    c["dt"] = 0.5


def _missing(c):
    del c["duration"]


def _bad_q0(c):
    c["orbital"]["q0"] = [0.2, 0.5]


@pytest.mark.parametrize(
    "change, words",
    [
        (_bogus_key, ["unknown field `bogus_key`"]),
        (_bogus_nested_key, ["unknown field `colour`", "in `facility`"]),
        (_bogus_push_key, ["unknown field `strength`", "push"]),
        (_bad_type, ["invalid type", "in `dt`"]),
        (_bad_nested_type, ["invalid type", "in `facility.errors.mass`"]),
        (_out_of_range, ["`dt` = 0.5: must lie in"]),
        (_missing, ["missing field `duration`"]),
        (_bad_q0, ["`orbital.q0`"]),
    ],
)
def test_from_dict_bad_values_name_the_key(change, words):
    config = short_dict()
    change(config)
    with pytest.raises(orbhls.OrbhlsError) as e:
        orbhls.Scenario.from_dict(config, base_dir=SCENARIOS_DIR)
    msg = str(e.value)
    assert msg.startswith("scenario dict: ") and "\n" not in msg
    for w in words:
        assert w in msg


def test_from_dict_values_that_are_not_toml_raise_type_error():
    for key, value, match in [
        ("duration", None, r"`duration`: None is not a scenario value"),
        ("duration", object(), r"`duration`: expected a bool, int, float, str, list or dict"),
        ("duration", 2**70, r"`duration`: integer .* out of the 64-bit range"),
    ]:
        config = short_dict()
        config[key] = value
        with pytest.raises((TypeError, ValueError), match=match):
            orbhls.Scenario.from_dict(config, base_dir=SCENARIOS_DIR)
    config = short_dict()
    config["facility"]["errors"]["mass"] = None
    with pytest.raises(TypeError, match=r"`facility.errors.mass`: None"):
        orbhls.Scenario.from_dict(config, base_dir=SCENARIOS_DIR)
    config = short_dict()
    config["orbital"]["q0"][3] = {1, 2}
    with pytest.raises(TypeError, match=r"`orbital.q0\[3\]`"):
        orbhls.Scenario.from_dict(config, base_dir=SCENARIOS_DIR)
    config = short_dict()
    config["facility"][7] = 1
    with pytest.raises(TypeError, match=r"`facility`: keys must be str, got int 7"):
        orbhls.Scenario.from_dict(config, base_dir=SCENARIOS_DIR)
    with pytest.raises(TypeError, match="config: expected a dict, got list"):
        orbhls.Scenario.from_dict([("duration", 1.0)])


def test_from_dict_method_errors_name_the_dict():
    s = orbhls.Scenario.from_dict(short_dict(), base_dir=SCENARIOS_DIR)
    with pytest.raises(orbhls.OrbhlsError, match=r"^scenario dict: method `m3` is not valid"):
        s.run("m3")


def test_vehicle_series_facility_momentum_and_reference_locked_velocity():
    """On a vehicle facility the momentum map measured on the facility is a series, and its
    drift is the summary's; the reference's locked velocity is V_b + A_l qdot."""
    config = shipped("scenario1_vehicle", duration=0.3)
    # The spacecraft drifts and turns from the start: mu is not zero.
    config["orbital"]["base_twist"] = [0.01, 0.0, -0.005, 0.0, 0.002, 0.01]
    s = orbhls.Scenario.from_dict(config, SCENARIOS_DIR)
    r = s.run("m3")
    jf = r["facility_momentum"]
    assert jf.shape == (s.steps, 6) and np.all(np.isfinite(jf))
    assert not r["contact"].any()
    d = jf - jf[0]
    drift = r["summary"]["facility_momentum_drift_free"]
    assert drift["linear"] == pytest.approx(np.linalg.norm(d[:, :3], axis=1).max(), rel=1e-12)
    assert drift["angular"] == pytest.approx(np.linalg.norm(d[:, 3:], axis=1).max(), rel=1e-12)
    assert drift["linear"] > 0.0
    # The measured momentum map is not the HLS's (the servo lags and the twist is filtered).
    assert np.abs(jf - r["momentum"]).max() > 1e-6
    vehicle = orbhls.Model.from_urdf(ASSETS / "orbital_lwr4_600kg.urdf", floating_base=True)
    for k in (0, s.steps // 2, s.steps - 1):
        q, qd = r["ref_q"][k], r["ref_qd"][k]
        mu = r["ref_base_twist"][k] + vehicle.mechanical_connection(q) @ qd
        np.testing.assert_allclose(r["ref_locked_velocity"][k], mu, rtol=1e-9, atol=1e-12)
    assert np.linalg.norm(r["ref_locked_velocity"], axis=1).min() > 1e-2


def test_vehicle_m3_keeps_the_momentum_map_that_p1_drifts():
    """Scenario 1 on the admittance vehicle, the 4 s of arm motion before the contact: M3's
    momentum map is the integrated state and stays where it started to the bit (Theorem 2 with
    F_e = 0), P1's drifts with its filtered joint accelerations; both follow the reference's
    spacecraft position to the vehicle servo's lag, which they share (the whole run, the
    contact included: crates/sim/tests/vehicle_accuracy.rs)."""
    s = orbhls.Scenario.from_dict(shipped("scenario1_vehicle", duration=4.0), SCENARIOS_DIR)
    runs = {m: s.run(m) for m in ("m3", "p1")}
    for r in runs.values():
        assert not r["contact"].any()
    m3, p1 = runs["m3"]["momentum"], runs["p1"]["momentum"]
    assert np.array_equal(m3, np.broadcast_to(m3[0], m3.shape))
    # Measured: P1 0.0167 (largest component), M3 0.
    assert np.abs(p1 - p1[0]).max() > 1e-3
    for m, r in runs.items():
        e = r["summary"]["tracking_error"]
        dp = np.linalg.norm(r["base_pose"][:, :3, 3] - r["ref_base_pose"][:, :3, 3], axis=1)
        assert dp.max() == pytest.approx(e["base_position_max"], rel=1e-12)
        # Measured: 1.20e-4 m (M3), 1.24e-4 m (P1); 7.4e-5 and 7.7e-5 rad.
        assert e["base_position_max"] < 2.5e-4 and e["base_rotation_max"] < 1.5e-4, (m, e)
