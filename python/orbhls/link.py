"""The OBSW link from Python: a user's controller as the OBSW of an HLS over UDP.

The HLS (``orbhls hls connect SCENARIO --facility ADDR --obsw ADDR``) sends the simulated
orbital state every period; the OBSW answers with the spacecraft wrench and the joint
torques, echoing the state's sequence number (the packets are specified in
``docs/protocol.md``)::

    import numpy as np
    from orbhls.link import ObswServer

    def controller(s):
        # s.t, s.g_b (4x4), s.v_b, s.mu, s.momentum_map, s.q, s.qd, s.f_e
        return np.zeros(6), -5.0 * s.qd

    with ObswServer(controller, n=7, bind=("127.0.0.1", 0)) as server:
        print("listening on", server.address)
        stats = server.serve()

The links carry no authentication: use them on an isolated lab network.
"""

from __future__ import annotations

import math
import socket
import struct
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from orbhls._orbhls import OrbhlsError

MAGIC = b"OHLS"
VERSION = 1
HEADER = struct.Struct("<4sHHIHHQ")
MAX_PACKET = 1472
KIND_OBSW_STATE = 3
KIND_OBSW_ANSWER = 4
KIND_HELLO = 5
KIND_BYE = 6


class LinkError(OrbhlsError):
    """A packet of the OBSW link that does not decode, or an answer of the wrong shape (an
    :class:`orbhls.OrbhlsError`, so a ``ValueError``)."""


@dataclass(frozen=True)
class ObswState:
    """The orbital state of one period, as the HLS sends it."""

    seq: int
    stamp_ns: int
    t: float
    g_b: np.ndarray  # (4, 4) spacecraft pose
    v_b: np.ndarray  # (6,) body twist, linear first, in {B}
    mu: np.ndarray  # (6,) locked velocity
    momentum_map: np.ndarray  # (6,) inertial frame, force first
    q: np.ndarray  # (n,)
    qd: np.ndarray  # (n,)
    f_e: np.ndarray  # (6,) external wrench at the end-effector, tool frame


def state_length(n: int) -> int:
    """The byte length of an ObswState packet of ``n`` joints."""
    return HEADER.size + 8 * (37 + 2 * n)


def _header(buf: bytes) -> tuple[int, int, int, int, int]:
    if len(buf) < HEADER.size:
        raise LinkError(f"packet of {len(buf)} bytes, {HEADER.size} needed for the header")
    if len(buf) > MAX_PACKET:
        raise LinkError(f"packet of {len(buf)} bytes, at most {MAX_PACKET}")
    magic, version, kind, seq, n, flags, stamp = HEADER.unpack_from(buf)
    if magic != MAGIC:
        raise LinkError(f"bad magic {magic!r}, expected {MAGIC!r}")
    if version != VERSION:
        raise LinkError(f"protocol version {version}, expected {VERSION}")
    return kind, seq, n, flags, stamp


def decode_state(buf: bytes, n: int | None = None) -> ObswState:
    """Decodes an ObswState packet (of ``n`` joints, when given); raises LinkError."""
    kind, seq, got_n, _, stamp = _header(buf)
    if kind != KIND_OBSW_STATE:
        raise LinkError(f"packet kind {kind}, expected {KIND_OBSW_STATE} (ObswState)")
    if n is not None and got_n != n:
        raise LinkError(f"state of {got_n} joints, expected {n}")
    need = state_length(got_n)
    if len(buf) != need:
        raise LinkError(f"ObswState of {got_n} joints is {need} bytes, got {len(buf)}")
    x = np.frombuffer(buf, dtype="<f8", offset=HEADER.size).astype(float)
    if not np.all(np.isfinite(x)):
        raise LinkError(f"non-finite value at body index {int(np.argmin(np.isfinite(x)))}")
    g = np.eye(4)
    g[:3, :3] = x[1:10].reshape(3, 3)
    g[:3, 3] = x[10:13]
    q0 = 31
    return ObswState(
        seq=seq,
        stamp_ns=stamp,
        t=float(x[0]),
        g_b=g,
        v_b=x[13:19],
        mu=x[19:25],
        momentum_map=x[25:31],
        q=x[q0 : q0 + got_n],
        qd=x[q0 + got_n : q0 + 2 * got_n],
        f_e=x[q0 + 2 * got_n : q0 + 2 * got_n + 6],
    )


def _vector(name: str, value, size: int) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.shape != (size,):
        raise LinkError(f"`{name}` must have shape ({size},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise LinkError(
            f"`{name}` has a non-finite value at index {int(np.argmin(np.isfinite(a)))}"
        )
    return a


def encode_answer(seq: int, stamp_ns: int, f_b_hat, tau_hat, n: int) -> bytes:
    """An ObswAnswer packet echoing ``seq``: ``f_b_hat`` (6,), ``tau_hat`` (n,)."""
    f = _vector("f_b_hat", f_b_hat, 6)
    tau = _vector("tau_hat", tau_hat, n)
    head = HEADER.pack(MAGIC, VERSION, KIND_OBSW_ANSWER, seq & 0xFFFFFFFF, n, 0, stamp_ns)
    return head + np.concatenate([f, tau]).astype("<f8").tobytes()


@dataclass
class ServeStats:
    """What a served session did."""

    answered: int = 0
    bad: int = 0
    duplicate: int = 0
    latency_us: list[float] = field(default_factory=list)

    def as_dict(self) -> dict:
        """The counts, with the median and largest answer time of the controller (µs)."""
        lat = sorted(self.latency_us)
        return {
            "answered": self.answered,
            "bad": self.bad,
            "duplicate": self.duplicate,
            "controller_p50_us": lat[len(lat) // 2] if lat else math.nan,
            "controller_max_us": lat[-1] if lat else math.nan,
        }


class ObswServer:
    """Serves ``controller(state) -> (f_b_hat, tau_hat)`` on the OBSW link for ``n`` joints."""

    def __init__(
        self,
        controller: Callable[[ObswState], tuple],
        n: int,
        bind: tuple[str, int] = ("127.0.0.1", 0),
    ):
        if not callable(controller):
            raise TypeError(
                "`controller` must be callable: controller(state) -> (f_b_hat, tau_hat)"
            )
        if not isinstance(n, int) or not 1 <= n <= 32:
            raise ValueError(f"`n` must be a joint count in 1..32, got {n!r}")
        self.controller = controller
        self.n = n
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(bind)

    @property
    def address(self) -> str:
        """The bound address, ``host:port`` (what ``--obsw`` takes)."""
        host, port = self.sock.getsockname()
        return f"{host}:{port}"

    def __enter__(self) -> ObswServer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Closes the socket."""
        self.sock.close()

    def serve(self, wait: float = 30.0, idle: float = 5.0, max_states: int | None = None) -> dict:
        """Answers states until the HLS says goodbye, ``max_states`` are answered, or none
        arrives for ``idle`` seconds (``wait`` before the first); returns the counts."""
        stats = ServeStats()
        last_seq = None
        self.sock.settimeout(wait)
        while max_states is None or stats.answered < max_states:
            try:
                buf, peer = self.sock.recvfrom(2 * MAX_PACKET)
            except (TimeoutError, OSError):
                # Nothing for `idle` seconds, or the socket closed.
                break
            self.sock.settimeout(idle)
            try:
                kind = _header(buf)[0]
                if kind == KIND_BYE:
                    break
                s = decode_state(buf, self.n)
            except LinkError:
                stats.bad += 1
                continue
            if last_seq is not None and s.seq == last_seq:
                stats.duplicate += 1
                continue
            last_seq = s.seq
            start = time.perf_counter()
            f_b_hat, tau_hat = self.controller(s)
            packet = encode_answer(s.seq, s.stamp_ns, f_b_hat, tau_hat, self.n)
            stats.latency_us.append((time.perf_counter() - start) * 1e6)
            self.sock.sendto(packet, peer)
            stats.answered += 1
        return stats.as_dict()
