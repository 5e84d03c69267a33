//! Waiting for a socket to become readable with a precise timeout: `ppoll` with a
//! nanosecond timespec (high-resolution timers), where a socket's `SO_RCVTIMEO` is rounded to
//! the kernel's tick (often 4 ms, far more than a 1 ms control period).
#![allow(unsafe_code)]

use std::time::Duration;

/// Waits until the descriptor `fd` is readable or `timeout` has passed; true when readable
/// (or on an error, so that the caller's read reports it).
#[cfg(target_os = "linux")]
pub fn wait_readable(fd: std::os::fd::RawFd, timeout: Duration) -> bool {
    let mut p = libc::pollfd {
        fd,
        events: libc::POLLIN,
        revents: 0,
    };
    let ts = libc::timespec {
        tv_sec: timeout.as_secs().min(i64::MAX as u64) as libc::time_t,
        tv_nsec: timeout.subsec_nanos() as libc::c_long,
    };
    // SAFETY: `p` and `ts` are valid for the call, one descriptor is passed and no signal mask
    // (null); ppoll writes only `p.revents`.
    let rc = unsafe { libc::ppoll(&mut p, 1, &ts, std::ptr::null()) };
    rc != 0
}

/// Elsewhere: sleeps a little and lets the caller's read decide.
#[cfg(not(target_os = "linux"))]
pub fn wait_readable(_fd: i32, timeout: Duration) -> bool {
    std::thread::sleep(timeout.min(Duration::from_micros(50)));
    true
}
