"""The OBSW link from Python (orbhls.link): the codec, its errors, and a Python controller as
the OBSW of a real two-process HLS session on loopback (started and stopped here)."""

from __future__ import annotations

import json
import struct
import subprocess
import threading
from pathlib import Path

import numpy as np
import orbhls
import pytest
from conftest import ASSETS
from orbhls import link

CLI = ASSETS.parent / "target" / "release" / "orbhls"
N = 7


def state_packet(seq=3, n=N, t=0.25, kind=link.KIND_OBSW_STATE, version=link.VERSION):
    rng = np.random.default_rng(seq)
    body = np.concatenate(
        [[t], np.eye(3).ravel(), [1.0, 2.0, 3.0], rng.normal(size=18 + 2 * n + 6)]
    )
    head = link.HEADER.pack(link.MAGIC, version, kind, seq, n, 0, 250_000_000)
    return head + body.astype("<f8").tobytes(), body


def test_a_state_decodes_into_arrays_of_the_documented_shapes():
    packet, body = state_packet()
    s = link.decode_state(packet, N)
    assert (s.seq, s.stamp_ns, s.t) == (3, 250_000_000, 0.25)
    np.testing.assert_array_equal(s.g_b[:3, 3], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(s.g_b[:3, :3], np.eye(3))
    np.testing.assert_array_equal(s.v_b, body[13:19])
    np.testing.assert_array_equal(s.momentum_map, body[25:31])
    np.testing.assert_array_equal(s.q, body[31:38])
    np.testing.assert_array_equal(s.qd, body[38:45])
    np.testing.assert_array_equal(s.f_e, body[45:51])
    assert len(packet) == link.state_length(N)


@pytest.mark.parametrize(
    ("mangle", "message"),
    [
        (lambda p: p[:10], "10 bytes, 24 needed"),
        (lambda p: p[:-8], "is 432 bytes, got 424"),
        (lambda p: b"XHLS" + p[4:], "bad magic"),
        (lambda p: state_packet(version=2)[0], "protocol version 2, expected 1"),
        (lambda p: state_packet(kind=4)[0], "packet kind 4"),
        (lambda p: state_packet(n=6)[0], "state of 6 joints, expected 7"),
        (
            lambda p: p[:184] + struct.pack("<d", np.nan) + p[192:],
            "non-finite value at body index 20",
        ),
        (lambda p: p + bytes(2000), "at most 1472"),
    ],
)
def test_a_bad_state_raises_a_link_error_naming_the_problem(mangle, message):
    packet, _ = state_packet()
    with pytest.raises(link.LinkError, match=message):
        link.decode_state(mangle(packet), N)


def test_an_answer_of_the_wrong_shape_or_with_a_nan_is_refused():
    assert issubclass(link.LinkError, orbhls.OrbhlsError)
    good = link.encode_answer(5, 7, np.zeros(6), np.ones(N), N)
    assert len(good) == link.HEADER.size + 8 * (6 + N)
    assert link.HEADER.unpack_from(good)[2:5] == (link.KIND_OBSW_ANSWER, 5, N)
    with pytest.raises(link.LinkError, match=r"`tau_hat` must have shape \(7,\), got \(6,\)"):
        link.encode_answer(5, 7, np.zeros(6), np.ones(6), N)
    with pytest.raises(link.LinkError, match="`f_b_hat` has a non-finite value at index 2"):
        link.encode_answer(5, 7, [0, 0, np.nan, 0, 0, 0], np.ones(N), N)


def short_scenario(tmp_path: Path, duration: float, dt: float = 0.001) -> Path:
    """Scenario 1 cut to ``duration`` s at period ``dt``, the supervisor's longest period
    raised from 5 to 50 ms (a check only: a nominal run is the same) so that a stall of the
    test machine is answered with safe commands rather than a stop."""
    text = (ASSETS / "scenarios" / "scenario1_lwr4.toml").read_text()
    text = text.replace("duration = 14.0", f"duration = {duration}")
    text = text.replace("dt = 0.001", f"dt = {dt}")
    text = text.replace('"../', f'"{ASSETS}/')
    path = tmp_path / "scenario1_short.toml"
    path.write_text(text + "\n[safety]\nmax_period = 0.05\n")
    return path


# Sessions on loopback with the release CLI: the facility (the clock master, in real time
# at 1 kHz), the HLS, and the OBSW, each its own process, started and stopped here.
#
# Agreement with the in-process run: the links carry every f64 bit for bit and the HLS runs
# the same arithmetic in the same order, so when every cycle is answered in time (no missed,
# late, duplicated or reordered packet) the HLS's tracking errors are *equal* to those of the
# in-process run (tolerance zero; crates/sim/tests/link_remote.rs shows the same without a
# clock, bit for bit). A loaded machine may disturb a cycle (the HLS then answers it with the
# safe command, or the facility holds its last command); each such period moves the facility
# off the orbital robot's path and nothing brings it back, so the in-process figures cannot
# be expected: the test then checks the session's structure and says how many were disturbed.


class Served:
    """``orbhls ARGS`` printing ``listening on ADDR``; killed on exit."""

    def __init__(self, *args):
        self.proc = subprocess.Popen(
            [CLI, *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        line = self.proc.stdout.readline()
        assert line.startswith("listening on "), (line, self.proc.stderr.read())
        self.address = line.split()[-1]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.proc.kill()
        self.proc.wait()

    def wait(self, timeout=60):
        return self.proc.wait(timeout=timeout)


PATIENT_FACILITY = ("--answer-window", "20")
PATIENT_HLS = ("--slack", "20", "--obsw-timeout", "20")


def session(
    tmp_path,
    scenario,
    facility_args=PATIENT_FACILITY,
    hls_args=PATIENT_HLS,
    method="m1",
    vehicle=False,
):
    """The facility and the HLS on loopback (with ``vehicle``, over the vehicle link too, the
    scenario's own method unless ``method``); returns both summaries and the HLS's exit code.
    By default each end waits for the other up to 20 periods (the facility for an answer,
    the HLS for a reading and for its OBSW), so that a stall of this shared machine delays
    the loop rather than costing a cycle; the clock still paces every cycle at 1 kHz."""
    fac_json, hls_json = tmp_path / "facility.json", tmp_path / "hls.json"
    bind = ("--bind", "127.0.0.1:0", *(("--vehicle-bind", "127.0.0.1:0") if vehicle else ()))
    args = (*bind, "--wait-s", "20", "--summary", fac_json, *facility_args)
    with Served("facility", "serve", scenario, *args) as facility:
        links = ["--facility", facility.address]
        if vehicle:
            line = facility.proc.stdout.readline()
            assert line.startswith("vehicle listening on "), line
            links += ["--vehicle", line.split()[-1]]
        hls = subprocess.run(
            [
                CLI,
                "hls",
                "connect",
                scenario,
                *links,
                *(("--method", method) if method else ()),
                "--summary",
                hls_json,
                "--watchdog",
                "50",
                *map(str, hls_args),
            ],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert facility.wait() == 0
    assert hls.returncode in (0, 3), hls.stderr
    h, f = json.loads(hls_json.read_text()), json.loads(fac_json.read_text())
    check_outcome(h, f, hls.returncode)
    return h, f, hls.returncode


def check_outcome(hls, facility, code):
    """Every cycle run was answered; the run either ran every cycle (exit 0) or was stopped by
    its supervisor after a fault (exit 3: on a disturbed run the light wrist can pass its
    velocity limit), the facility ending with the HLS's goodbye."""
    arm = links_of(hls)["arm"]
    assert arm["cycles"] == hls["steps"]
    assert arm["packets"]["answered"] == hls["steps"]
    if code == 0:
        assert facility["end"] == "complete" and facility["cycles"] == hls["steps"]
        assert "faults" not in hls
    else:
        assert len(hls["faults"]) == 1 and facility["end"] == "hls_goodbye"
        print("the supervisor stopped the run:", hls["faults"][0]["message"])


def links_of(summary):
    return {x["link"]: x for x in summary["links"]}


def disturbed(hls, facility):
    """Cycles not answered in time and packets out of sequence, on either end (by end and
    counter, the nonzero ones)."""
    ends = {"hls": links_of(hls)["arm"], "facility": facility["link"]}
    counts = {f"{end}.missed_cycles": e["missed_cycles"] for end, e in ends.items()}
    for end, e in ends.items():
        for k in ("missed", "late", "out_of_order", "duplicate"):
            counts[f"{end}.{k}"] = e["packets"][k]
    return {k: v for k, v in counts.items() if v}


def in_process(tmp_path, scenario):
    out = tmp_path / "in_process.json"
    subprocess.run(
        [CLI, "run", scenario, "--method", "m1", "--summary", out],
        check=True,
        capture_output=True,
        timeout=60,
    )
    return json.loads(out.read_text())


def assert_agrees(hls, inproc):
    assert hls["steps"] == inproc["steps"]
    for key in ("tracking_error", "tracking_error_total", "reference"):
        assert hls[key] == inproc[key], key


needs_cli = pytest.mark.skipif(
    not CLI.is_file(), reason="the orbhls CLI is not built (target/release)"
)


def assert_agrees_unless_disturbed(tmp_path, path, hls, facility, code):
    """Equal to the in-process run when no cycle was disturbed (see above)."""
    n = disturbed(hls, facility)
    obsw = links_of(hls).get("obsw")
    if obsw and obsw["missed_cycles"]:
        n["obsw.missed_cycles"] = obsw["missed_cycles"]
    if n:
        print(f"disturbed on this machine, not compared: {n}")
        return
    assert code == 0
    assert_agrees(hls, in_process(tmp_path, path))


@needs_cli
def test_two_processes_follow_the_in_process_run(tmp_path):
    path = short_scenario(tmp_path, 5.0)
    hls, facility, code = session(tmp_path, path)
    assert_agrees_unless_disturbed(tmp_path, path, hls, facility, code)


@needs_cli
def test_three_processes_with_the_obsw_apart(tmp_path):
    path = short_scenario(tmp_path, 5.0)
    with Served("obsw", "serve", path, "--bind", "127.0.0.1:0") as obsw:
        hls_args = ("--obsw", obsw.address, *PATIENT_HLS)
        hls, facility, code = session(tmp_path, path, hls_args=hls_args)
    remote, arm = links_of(hls)["obsw"], links_of(hls)["arm"]
    # The OBSW is asked in every period with a reading.
    assert remote["cycles"] == hls["steps"] - arm["missed_cycles"]
    assert_agrees_unless_disturbed(tmp_path, path, hls, facility, code)


@needs_cli
def test_network_faults_are_counted_and_answered_with_a_complete_log(tmp_path):
    from orbhls.log import read_log

    path = short_scenario(tmp_path, 3.0)
    log = tmp_path / "hls.mcap"
    faults = (
        "--loss",
        "0.03",
        "--duplicate",
        "0.05",
        "--reorder",
        "0.05",
        "--jitter-us",
        "300",
        "--fault-seed",
        "7",
        # A stall of the machine costs cycles here (the answer is not waited for): the
        # facility does not end the session for up to 2 s of them in a row.
        "--watchdog",
        "2000",
    )
    # The default waits here: the injected faults cost cycles. The log also served live
    # (no viewer connects): the file is the same either way.
    hls, facility, _ = session(tmp_path, path, faults, ("--out", log, "--live", "127.0.0.1:0"))
    assert hls["live"]["sent"] == hls["steps"] and hls["live"]["dropped"] == 0, hls["live"]
    injected, arm = facility["injected"], links_of(hls)["arm"]
    p = arm["packets"]
    # Each class was injected, and the HLS end saw it; every cycle run was answered, with the
    # safe command when its reading did not come in time (check_outcome).
    assert injected["dropped"] > 0 and p["missed"] > 0, (injected, p)
    assert injected["duplicated"] > 0 and p["duplicate"] > 0, (injected, p)
    assert injected["reordered"] > 0 and p["out_of_order"] > 0, (injected, p)
    assert arm["missed_cycles"] > 0
    # The log holds every period run (up to a stop).
    logged = read_log(
        log, topics=["/measurement", "/facility_command", "/link/arm", "/safety/state"]
    )
    counts = {topic: len(fields["log_time"]) for topic, fields in logged.items()}
    assert counts["/measurement"] == hls["steps"] and counts["/facility_command"] == hls["steps"]
    # Every period's link timing too, its missed periods those of the summary.
    missed = int(np.sum(logged["/link/arm"]["missed"]))
    assert counts["/link/arm"] == hls["steps"] and missed == arm["missed_cycles"]
    # /safety/state every 10 ms (ten periods) holds where a period since the last one was
    # missed (and a stop adds its last message).
    held = np.asarray(logged["/link/arm"]["missed"], dtype=bool)
    windows = [held[max(0, i - 9) : i + 1].any() for i in range(0, len(held), 10)]
    states = np.asarray(logged["/safety/state"]["state"])
    if hls.get("faults"):
        assert states[-1] == 2
        states = states[:-1]
    np.testing.assert_array_equal(states, np.where(windows, 1, 0))
    assert states.max() == 1


KP = np.array([20.0, 20.0, 8.0, 8.0, 2.0, 1.0, 0.02])
KD = np.array([4.0, 4.0, 1.5, 1.5, 0.3, 0.1, 0.002])


def pd(goal, seen, kp=KP, kd=KD):
    """A joint PD in Python, its gains scaled to the joints' inertias (the wrist's is
    7e-5 kg m²): the user's OBSW (the last state it saw in ``seen``)."""

    def controller(s: link.ObswState):
        seen["q"] = s.q
        return np.zeros(6), kp * (goal - s.q) - kd * s.qd

    return controller


@pytest.mark.skipif(not CLI.is_file(), reason="the orbhls CLI is not built (target/release)")
def test_a_python_controller_is_the_obsw_of_a_two_process_session(tmp_path):
    # 500 Hz: two Python servers in one interpreter answer well within 2 ms.
    path = short_scenario(tmp_path, 2.0, dt=0.002)
    q0 = np.array([0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1])
    goal = q0 + 0.2
    summary = tmp_path / "hls.json"
    seen = {}
    with (
        link.ObswServer(pd(goal, seen), n=N) as hls_obsw,
        link.ObswServer(pd(goal, {}), n=N) as reference_obsw,
    ):
        stats = {}
        threads = [
            threading.Thread(target=lambda s=s, k=k: stats.__setitem__(k, s.serve(wait=20)))
            for k, s in (("hls", hls_obsw), ("reference", reference_obsw))
        ]
        for t in threads:
            t.start()
        facility = subprocess.Popen(
            [
                CLI,
                "facility",
                "serve",
                path,
                "--bind",
                "127.0.0.1:0",
                "--wait-s",
                "20",
                *PATIENT_FACILITY,
            ],
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            addr = facility.stdout.readline().split()[-1]
            hls = subprocess.run(
                [
                    CLI,
                    "hls",
                    "connect",
                    path,
                    "--facility",
                    addr,
                    "--method",
                    "m1",
                    "--obsw",
                    hls_obsw.address,
                    "--reference-obsw",
                    reference_obsw.address,
                    "--summary",
                    summary,
                    *PATIENT_HLS,
                ],
                capture_output=True,
                text=True,
                timeout=60,
            )
            assert hls.returncode == 0, hls.stderr
            assert facility.wait(timeout=30) == 0
        finally:
            facility.kill()
            facility.wait()
        for t in threads:
            t.join(timeout=30)
    result = json.loads(summary.read_text())
    links = {x["link"]: x for x in result["links"]}
    assert set(links) == {"arm", "obsw", "reference_obsw"}
    print(stats)
    assert result["steps"] == 1000
    assert links["obsw"]["cycles"] == 1000 - links["arm"]["missed_cycles"]
    assert stats["hls"]["answered"] == links["obsw"]["cycles"]
    assert stats["reference"]["answered"] == 1000
    # The orbital robot follows the Python PD (every joint moved by more than 0.1 rad), and
    # the HLS follows the reference that runs the same controller within a tenth of that
    # motion: measured 0.017 rad, the facility's model errors (masses, inertias, a 0.3 %
    # gravity-compensation error) against gains this soft (the scenario's own, stiffer joint
    # PD gives 7e-3 rad over 14 s).
    assert result["tracking_error"]["q_max"] < 0.02
    assert np.min(np.abs(seen["q"] - q0)) > 0.1
    assert "faults" not in result


def short_vehicle_scenario(tmp_path: Path, duration: float) -> Path:
    """Scenario 1 on the admittance vehicle cut to ``duration`` s, with the same raised
    longest period as :func:`short_scenario`."""
    text = (ASSETS / "scenarios" / "scenario1_vehicle.toml").read_text()
    text = text.replace("duration = 15.0", f"duration = {duration}")
    text = text.replace('"../', f'"{ASSETS}/')
    path = tmp_path / "scenario1_vehicle_short.toml"
    path.write_text(text + "\n[safety]\nmax_period = 0.05\n")
    return path


def vehicle_session(tmp_path, path, facility_args=PATIENT_FACILITY, hls_args=PATIENT_HLS):
    """The vehicle facility (arm and vehicle links) and the HLS, with the scenario's method."""
    return session(tmp_path, path, facility_args, hls_args, method=None, vehicle=True)


@needs_cli
def test_the_vehicle_facility_as_two_processes_over_the_arm_and_vehicle_links(tmp_path):
    # The KR 120's RSI-like link every 4 ms beside the arm's at 1 kHz, in real time, 3 s of
    # M3 (the approach begins at 1 s).
    from orbhls.log import read_log

    path = short_vehicle_scenario(tmp_path, 3.0)
    h, fac, code = vehicle_session(
        tmp_path, path, hls_args=(*PATIENT_HLS, "--out", tmp_path / "v.mcap")
    )
    assert h["method"] == "m3" and h["steps"] == 3000
    links = links_of(h)
    assert set(links) == {"arm", "vehicle"}
    vehicle, served = links["vehicle"], fac["vehicle_link"]
    # 750 interface cycles at 250 Hz, each answered at the facility unless it missed it.
    assert vehicle["rate_hz"] == pytest.approx(250.0) and vehicle["cycles"] == 750
    assert served["cycles"] == 750
    assert served["packets"]["answered"] == 750 - served["missed_cycles"]
    assert vehicle["packets"]["accepted"] == 750 - vehicle["packets"]["missed"]
    # The log holds every interface cycle's timing, its missed cycles those of the summary.
    cycles = read_log(tmp_path / "v.mcap", topics=["/link/vehicle"])["/link/vehicle"]
    assert len(cycles["seq"]) == 750 and list(cycles["seq"][:3]) == [1, 2, 3]
    assert int(np.sum(cycles["missed"])) == vehicle["missed_cycles"]
    assert np.all(cycles["answer_us"][~cycles["missed"].astype(bool)] > 0)
    n = disturbed(h, fac)
    for end, e in (("hls", vehicle), ("facility", served)):
        if e["missed_cycles"]:
            n[f"{end}.vehicle.missed_cycles"] = e["missed_cycles"]
    if n:
        print(f"disturbed on this machine, not compared: {n}")
        return
    # Undisturbed, the session is the one of crates/sim/tests/link_vehicle.rs (without a
    # clock): within 0.15 % of the in-process run, which measures the vehicle every period.
    assert code == 0
    out = tmp_path / "in_process.json"
    subprocess.run([CLI, "run", path, "--summary", out], check=True, capture_output=True)
    inproc = json.loads(out.read_text())
    for key, value in inproc["tracking_error"].items():
        assert h["tracking_error"][key] == pytest.approx(value, rel=0.01), key


@needs_cli
def test_faults_on_the_vehicle_link_are_counted_and_answered(tmp_path):
    path = short_vehicle_scenario(tmp_path, 2.0)
    faults = ("--loss", "0.03", "--duplicate", "0.05", "--reorder", "0.05", "--fault-seed", "3")
    h, fac, _ = vehicle_session(tmp_path, path, faults, ())
    injected, p = fac["vehicle_injected"], links_of(h)["vehicle"]["packets"]
    # Each class was injected on the vehicle link and seen at the HLS end, which answered
    # each missed state with the safe command (a watchdog event, check_outcome: every arm
    # cycle answered).
    assert injected["dropped"] > 0 and p["missed"] > 0, (injected, p)
    assert injected["duplicated"] > 0 and p["duplicate"] > 0, (injected, p)
    assert injected["reordered"] > 0 and p["out_of_order"] + p["late"] > 0, (injected, p)
    assert links_of(h)["vehicle"]["missed_cycles"] > 0
    assert p["answered"] == links_of(h)["vehicle"]["cycles"]
