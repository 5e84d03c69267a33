//! Receiving with a deadline on a UDP socket, without allocation.

use std::io::ErrorKind;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use super::codec::MAX_PACKET;

/// The receive buffer's length: longer than any valid packet, so that an oversized one is
/// seen as such (a datagram longer than the buffer is cut to it, still oversized).
pub const RECV_BUFFER: usize = 2 * MAX_PACKET;

/// The next datagram into `buf` before `deadline`: its length and sender, or `None` at the
/// deadline. A datagram already queued is returned even after the deadline (the caller
/// judges its sequence number). Errors of earlier sends reported by the socket (a closed
/// peer port) are skipped.
pub fn recv_from_until(
    sock: &UdpSocket,
    buf: &mut [u8],
    deadline: Instant,
) -> Option<(usize, SocketAddr)> {
    loop {
        let left = deadline
            .checked_duration_since(Instant::now())
            .unwrap_or_default();
        // A zero timeout would mean "block forever": past the deadline, a 1 µs poll.
        let _ = sock.set_read_timeout(Some(left.max(Duration::from_micros(1))));
        match sock.recv_from(buf) {
            Ok(got) => return Some(got),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                return None
            }
            Err(_) if Instant::now() < deadline => continue,
            Err(_) => return None,
        }
    }
}

/// As [`recv_from_until`], the length only.
pub fn recv_until(sock: &UdpSocket, buf: &mut [u8], deadline: Instant) -> Option<usize> {
    recv_from_until(sock, buf, deadline).map(|(len, _)| len)
}

/// Sleeps until `t` (a coarse sleep, then a short spin for the last 200 µs).
pub fn sleep_until(t: Instant) {
    let spin = Duration::from_micros(200);
    if let Some(left) = t.checked_duration_since(Instant::now()) {
        if left > spin {
            std::thread::sleep(left - spin);
        }
    }
    while Instant::now() < t {
        std::hint::spin_loop();
    }
}
