"""The MCAP log of a run (``Scenario.run(log=...)``): read back with the ``mcap`` package,
every message decoded with the protobuf schema its channel names, the values equal to the
run's own time series; ``orbhls.log.read_log`` gives the same arrays; Scenario 1's log
within 1 MB per simulated second."""

from pathlib import Path

import numpy as np
import orbhls
import pytest
from conftest import LOG_PASSIVITY, LOG_TOPICS, log_counts, log_stamps, scenario_copy
from orbhls.log import read_log

mcap_reader = pytest.importorskip(
    "mcap.reader", reason="reading the MCAP log needs the mcap package (pip install mcap)"
)
mcap_protobuf = pytest.importorskip(
    "mcap_protobuf.decoder",
    reason="decoding the log needs mcap-protobuf-support (pip install orbhls[log])",
)

SCENARIOS = Path(__file__).resolve().parents[2] / "assets" / "scenarios"
SCENARIO1 = SCENARIOS / "scenario1_lwr4.toml"
# /tf every 10 ms: every tenth period at 1 kHz.
TF_EVERY = 10

# The channels of a run with a passivity observer (M1) and their schemas.
SCHEMAS = {**LOG_TOPICS, **LOG_PASSIVITY}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """Scenario 1 (LWR-4), 0.3 s with M1, and its log."""
    d = tmp_path_factory.mktemp("log")
    s = scenario_copy(d, SCENARIO1, 0.3)
    log = d / "run.mcap"
    return s, s.run("m1", log=log), log


def decoded_messages(path):
    """{topic: [(log_time, message)]}, every message decoded with its channel's schema."""
    out = {}
    with open(path, "rb") as f:
        reader = mcap_reader.make_reader(f, decoder_factories=[mcap_protobuf.DecoderFactory()])
        summary = reader.get_summary()
        for c in summary.channels.values():
            schema = summary.schemas[c.schema_id]
            assert c.message_encoding == "protobuf", c.topic
            assert schema.encoding == "protobuf", c.topic
            assert schema.name == SCHEMAS[c.topic], c.topic
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            # The decoded message is of the type the schema names.
            assert decoded.DESCRIPTOR.full_name == schema.name
            out.setdefault(channel.topic, []).append((message.log_time, decoded))
        counts = summary.statistics.channel_message_counts
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        chunks = {c.compression for c in summary.chunk_indexes}
    return out, {summary.channels[i].topic: n for i, n in counts.items()}, metadata, chunks


def test_log_decodes_with_its_schemas_and_equals_the_run(short_run):
    s, r, log = short_run
    k = s.steps
    messages, counts, metadata, chunks = decoded_messages(log)
    assert set(messages) == set(SCHEMAS)
    assert counts == log_counts(SCHEMAS, k)
    assert chunks == {"zstd"}
    assert metadata["orbhls"]["method"] == "m1"
    assert metadata["orbhls"]["steps"] == str(k)
    stamps = np.round(r["t"] * 1e9).astype(np.uint64)
    for topic, msgs in messages.items():
        want = log_stamps(topic, stamps)
        np.testing.assert_array_equal([t for t, _ in msgs], want, err_msg=topic)
        if SCHEMAS[topic].startswith("orbhls."):
            times = log_stamps(topic, r["t"])
            np.testing.assert_array_equal([m.t for _, m in msgs], times, err_msg=topic)

    def rows(topic, get):
        return np.array([get(m) for _, m in messages[topic]])

    state = "/orbital_state"
    np.testing.assert_array_equal(rows(state, lambda m: list(m.q)), r["q"])
    np.testing.assert_array_equal(rows(state, lambda m: list(m.qd)), r["qd"])
    np.testing.assert_array_equal(rows(state, lambda m: list(m.v_b)), r["base_twist"])
    np.testing.assert_array_equal(rows(state, lambda m: list(m.mu)), r["locked_velocity"])
    np.testing.assert_array_equal(rows(state, lambda m: list(m.momentum_map)), r["momentum"])
    np.testing.assert_array_equal(
        rows(state, lambda m: list(m.g_b.position)), r["base_pose"][:, :3, 3]
    )
    ref = "/reference_state"
    np.testing.assert_array_equal(rows(ref, lambda m: list(m.q)), r["ref_q"])
    np.testing.assert_array_equal(rows(ref, lambda m: list(m.momentum_map)), r["ref_momentum"])
    cmd = "/obsw_command"
    np.testing.assert_array_equal(rows(cmd, lambda m: list(m.tau_hat)), r["tau_hat"])
    np.testing.assert_array_equal(rows(cmd, lambda m: list(m.f_b_hat)), r["f_b_hat"])
    fac = "/facility_command"
    np.testing.assert_array_equal(rows(fac, lambda m: list(m.tau)), r["tau"])
    np.testing.assert_array_equal(rows(fac, lambda m: list(m.vehicle_wrench)), r["vehicle_wrench"])
    meas = "/measurement"
    np.testing.assert_array_equal(rows(meas, lambda m: list(m.f_e)), r["f_e_measured"])
    assert not any(m.HasField("vehicle") for _, m in messages[meas]), "fixed base"
    contact = "/contact"
    np.testing.assert_array_equal(rows(contact, lambda m: list(m.facility.wrench)), r["f_e"])
    np.testing.assert_array_equal(rows(contact, lambda m: list(m.reference.wrench)), r["ref_f_e"])
    np.testing.assert_array_equal(rows(contact, lambda m: m.facility.active), r["contact"])
    np.testing.assert_array_equal(rows(contact, lambda m: m.reference.active), r["ref_contact"])
    plant = "/plant_state"
    np.testing.assert_array_equal(rows(plant, lambda m: list(m.q)), r["plant_q"])
    np.testing.assert_array_equal(rows(plant, lambda m: list(m.qd)), r["plant_qd"])
    assert all(len(m.momentum_map) == 0 for _, m in messages[plant]), "no vehicle"
    power = "/contact/power"
    assert np.all(np.isfinite(rows(power, lambda m: m.hls.kinetic_energy)))
    assert np.all(np.isfinite(rows(power, lambda m: m.reference.energy_exchanged)))
    assert np.all(np.isfinite(rows("/hls/passivity", lambda m: m.observed)))
    # /safety/state every 10 ms: running, within the limits, and the commanded torques'
    # largest use of their limits (1.5 times assets/lwr4.urdf's efforts, the default
    # safety.torque_scale) over the periods since the last message, that of /facility_command.
    safety = "/safety/state"
    assert np.all(rows(safety, lambda m: m.state) == 0)
    qd_usage = rows(safety, lambda m: m.qd_usage)
    assert np.all((qd_usage > 0.0) & (qd_usage < 1.0))
    effort = 1.5 * np.array([200.0, 200.0, 100.0, 100.0, 100.0, 30.0, 30.0])
    usage = np.abs(rows("/facility_command", lambda m: list(m.tau)) / effort)
    windows = [usage[max(0, i - 9) : i + 1] for i in range(0, k, 10)]
    want = [w.max() for w in windows]
    np.testing.assert_allclose(rows(safety, lambda m: m.tau_usage), want, rtol=1e-7)
    joints = [np.unravel_index(w.argmax(), w.shape)[1] for w in windows]
    np.testing.assert_array_equal(rows(safety, lambda m: m.tau_joint), joints)


def test_read_log_gives_the_run_arrays(short_run):
    s, r, log = short_run
    k = s.steps
    got = read_log(log)
    assert set(got) == set(SCHEMAS)
    stamps = np.round(r["t"] * 1e9).astype(np.uint64)
    for topic, fields in got.items():
        want = log_stamps(topic, stamps)
        assert fields["log_time"].dtype == np.uint64
        np.testing.assert_array_equal(fields["log_time"], want, err_msg=topic)
        for name, column in fields.items():
            assert len(column) == len(want), (topic, name)
    state = got["/orbital_state"]
    np.testing.assert_array_equal(state["t"], r["t"])
    np.testing.assert_array_equal(state["q"], r["q"])
    np.testing.assert_array_equal(state["momentum_map"], r["momentum"])
    np.testing.assert_array_equal(state["g_b.position"], r["base_pose"][:, :3, 3])
    assert state["g_b.orientation.w"].shape == (k,)
    np.testing.assert_array_equal(got["/reference_state"]["q"], r["ref_q"])
    np.testing.assert_array_equal(got["/obsw_command"]["tau_hat"], r["tau_hat"])
    np.testing.assert_array_equal(got["/facility_command"]["tau"], r["tau"])
    np.testing.assert_array_equal(got["/measurement"]["f_e"], r["f_e_measured"])
    assert not any(name.startswith("vehicle.") for name in got["/measurement"]), "fixed base"
    np.testing.assert_array_equal(got["/contact"]["facility.wrench"], r["f_e"])
    np.testing.assert_array_equal(got["/contact"]["facility.active"], r["contact"])
    assert got["/contact"]["facility.active"].dtype == np.bool_
    np.testing.assert_array_equal(got["/plant_state"]["q"], r["plant_q"])
    assert got["/plant_state"]["momentum_map"].shape == (k, 0)
    assert got["/hls/passivity"]["observed"].shape == (k,)
    tf = got["/tf"]
    np.testing.assert_array_equal(
        tf["hls/spacecraft.translation"], r["base_pose"][::TF_EVERY, :3, 3]
    )
    assert tf["hls/spacecraft.rotation"].shape == (len(range(0, k, TF_EVERY)), 4)
    assert set(tf["hls/spacecraft.parent_frame_id"]) == {"world"}
    only = read_log(log, topics=["/obsw_command"])
    assert list(only) == ["/obsw_command"]
    np.testing.assert_array_equal(only["/obsw_command"]["tau_hat"], r["tau_hat"])


def test_read_log_of_a_vehicle_run_has_the_vehicle(tmp_path):
    s = scenario_copy(tmp_path, SCENARIOS / "scenario1_vehicle.toml", 0.05)
    log = tmp_path / "vehicle.mcap"
    r = s.run("m3", log=log)
    got = read_log(log)
    assert got["/measurement"]["vehicle.pose.position"].shape == (s.steps, 3)
    np.testing.assert_array_equal(got["/plant_state"]["momentum_map"], r["facility_momentum"])
    np.testing.assert_array_equal(got["/facility_command"]["vehicle_twist"], r["vehicle_twist"])


def test_read_log_of_a_missing_file_raises(tmp_path):
    with pytest.raises(OSError):
        read_log(tmp_path / "none.mcap")


@pytest.fixture(scope="module")
def scenario1_log(tmp_path_factory):
    """The whole of Scenario 1 (14 s at 1 kHz) with M1: the summary and the log's path."""
    s = orbhls.Scenario.from_toml(SCENARIO1)
    log = tmp_path_factory.mktemp("scenario1") / "scenario1.mcap"
    r = s.run("m1", log=log, series=False)
    assert r["summary"]["steps"] * s.dt == pytest.approx(14.0)
    return r["summary"], log


def test_scenario1_log_has_every_channel_every_period(scenario1_log):
    summary, log = scenario1_log
    with open(log, "rb") as f:
        s = mcap_reader.make_reader(f).get_summary()
    counts = {s.channels[i].topic: n for i, n in s.statistics.channel_message_counts.items()}
    k = summary["steps"]
    assert counts == log_counts(SCHEMAS, k)


def test_scenario1_log_is_within_1_mb_per_simulated_second(scenario1_log):
    # Measured: 13.94 MB for the 14 s, 0.996 MB per simulated second (13.81 MB, 0.986 MB
    # before the scene's channels and the fixed links' frames of /tf).
    summary, log = scenario1_log
    seconds = summary["steps"] * summary["dt"]
    size = log.stat().st_size
    assert size / seconds <= 1e6, f"{size / seconds / 1e6:.2f} MB per simulated second"
