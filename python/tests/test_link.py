"""The OBSW link from Python (orbhls.link): the codec, its errors, and a Python controller as
the OBSW of a real two-process HLS session on loopback (started and stopped here)."""

from __future__ import annotations

import json
import struct
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import orbhls
from orbhls import link

from .conftest import ASSETS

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
        (lambda p: p[:100] + struct.pack("<d", np.nan) + p[108:], "non-finite value"),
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


def short_scenario(tmp_path: Path, duration: float) -> Path:
    text = (ASSETS / "scenarios" / "scenario1_lwr4.toml").read_text()
    text = text.replace("duration = 14.0", f"duration = {duration}")
    text = text.replace('"../', f'"{ASSETS}/')
    path = tmp_path / "scenario1_short.toml"
    path.write_text(text)
    return path


def pd(goal, seen, kp=20.0, kd=6.0):
    """A joint PD in Python: the user's OBSW (the last state it saw in ``seen``)."""

    def controller(s: link.ObswState):
        seen["q"] = s.q
        return np.zeros(6), kp * (goal - s.q) - kd * s.qd

    return controller


@pytest.mark.skipif(not CLI.is_file(), reason="the orbhls CLI is not built (target/release)")
def test_a_python_controller_is_the_obsw_of_a_two_process_session(tmp_path):
    path = short_scenario(tmp_path, 2.0)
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
            [CLI, "facility", "serve", path, "--bind", "127.0.0.1:0", "--wait-s", "20"],
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            addr = facility.stdout.readline().split()[-1]
            hls = subprocess.run(
                [
                    CLI, "hls", "connect", path, "--facility", addr, "--method", "m1",
                    "--obsw", hls_obsw.address, "--reference-obsw", reference_obsw.address,
                    "--summary", summary, "--slack", "3",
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
    assert links["obsw"]["cycles"] == 2000
    assert stats["hls"]["answered"] >= 1990 and stats["reference"]["answered"] == 2000
    # The orbital robot follows the Python PD, and the HLS follows the reference that runs
    # the same controller: errors of M1's order (the in-process M1 run of scenario 1 is at
    # 7e-3 rad over 14 s), while the joints moved by a tenth of a radian.
    assert result["tracking_error"]["q_max"] < 5e-3
    assert np.min(np.abs(seen["q"] - q0)) > 0.1
    assert "faults" not in result
