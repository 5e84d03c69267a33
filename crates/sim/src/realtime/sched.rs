//! The scheduling policy of the calling thread: `SCHED_FIFO` at a priority
//! (`pthread_setschedparam`), and the policy in force (`pthread_getschedparam`).
#![allow(unsafe_code)]

/// The name of the real-time FIFO policy.
pub const FIFO: &str = "SCHED_FIFO";
/// The name of the ordinary time-sharing policy.
pub const OTHER: &str = "SCHED_OTHER";

/// Puts the calling thread under `SCHED_FIFO` at `priority`. `Err` says why not (a priority
/// out of range, or no `CAP_SYS_NICE` / `RLIMIT_RTPRIO`).
#[cfg(target_os = "linux")]
pub fn set_fifo(priority: i32) -> Result<(), String> {
    // SAFETY: these only read the policy's constant range.
    let (lo, hi) = unsafe {
        (
            libc::sched_get_priority_min(libc::SCHED_FIFO),
            libc::sched_get_priority_max(libc::SCHED_FIFO),
        )
    };
    if priority < lo || priority > hi {
        return Err(format!(
            "SCHED_FIFO priority {priority} is out of range {lo}..={hi}"
        ));
    }
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: `param` is a valid, initialized sched_param that outlives the call, and
    // pthread_self() is the calling thread, which is alive.
    let rc = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!(
            "SCHED_FIFO at priority {priority} is not permitted: {} (needs CAP_SYS_NICE or \
             RLIMIT_RTPRIO >= {priority}, `ulimit -r`)",
            std::io::Error::from_raw_os_error(rc)
        ))
    }
}

/// Not supported outside Linux.
#[cfg(not(target_os = "linux"))]
pub fn set_fifo(_priority: i32) -> Result<(), String> {
    Err("SCHED_FIFO is not supported on this platform".to_string())
}

/// The calling thread's policy name (`SCHED_FIFO`, or `SCHED_OTHER` for every
/// non-real-time policy) and its priority.
#[cfg(target_os = "linux")]
pub fn current() -> (&'static str, i32) {
    let mut policy: libc::c_int = 0;
    let mut param = libc::sched_param { sched_priority: 0 };
    // SAFETY: both out-pointers point to live, writable locals of the right types, and
    // pthread_self() is the calling thread.
    let rc = unsafe { libc::pthread_getschedparam(libc::pthread_self(), &mut policy, &mut param) };
    match (rc, policy) {
        (0, libc::SCHED_FIFO) => (FIFO, param.sched_priority),
        _ => (OTHER, 0),
    }
}

/// Outside Linux: ordinary scheduling.
#[cfg(not(target_os = "linux"))]
pub fn current() -> (&'static str, i32) {
    (OTHER, 0)
}
