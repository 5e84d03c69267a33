//! Receiving with a deadline on a UDP socket, without allocation.

use std::net::{SocketAddr, UdpSocket};
use std::os::fd::AsRawFd;
use std::time::{Duration, Instant};

use super::codec::MAX_PACKET;
use crate::realtime::poll::wait_readable;

/// The receive buffer's length: longer than any valid packet, so that an oversized one is
/// seen as such (a datagram longer than the buffer is cut to it, still oversized).
pub const RECV_BUFFER: usize = 2 * MAX_PACKET;

/// The next datagram into `buf` before `deadline`: its length and sender, or `None` at the
/// deadline. A datagram already queued is returned even after the deadline (the caller
/// judges its sequence number). The socket must be non-blocking ([`nonblocking`]); the wait
/// is `ppoll`'s, precise to the timer's resolution. Errors of earlier sends reported by the
/// socket (a closed peer port) are skipped.
pub fn recv_from_until(
    sock: &UdpSocket,
    buf: &mut [u8],
    deadline: Instant,
) -> Option<(usize, SocketAddr)> {
    loop {
        if let Ok(got) = sock.recv_from(buf) {
            return Some(got);
        }
        let left = deadline.checked_duration_since(Instant::now())?;
        if left.is_zero() {
            return None;
        }
        wait_readable(sock.as_raw_fd(), left);
    }
}

/// Makes `sock` non-blocking, as [`recv_from_until`] needs.
pub fn nonblocking(sock: &UdpSocket, link: &'static str) -> crate::Result<()> {
    sock.set_nonblocking(true).map_err(|e| {
        crate::SimError::link(link, format!("cannot make the socket non-blocking: {e}"))
    })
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
