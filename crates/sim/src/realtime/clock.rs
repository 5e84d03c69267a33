//! A periodic ticker with absolute deadlines on `CLOCK_MONOTONIC`: period `k` is released at
//! `t₀ + k T` and due at `t₀ + (k + 1) T`; [`Ticker::wait`] sleeps until the next release with
//! `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`, so that the schedule does not drift
//! with the time the loop takes. After a late period the schedule is kept, not shifted: the
//! releases that have passed return at once, and the loop catches up.
#![allow(unsafe_code)]

/// Nanoseconds per second.
const NS: u64 = 1_000_000_000;

/// The monotonic clock in nanoseconds since an arbitrary origin.
#[cfg(target_os = "linux")]
pub fn now_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a live, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    (ts.tv_sec as u64).saturating_mul(NS) + ts.tv_nsec as u64
}

/// The monotonic clock in nanoseconds since the first call.
#[cfg(not(target_os = "linux"))]
pub fn now_ns() -> u64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    let origin = *ORIGIN.get_or_init(Instant::now);
    origin.elapsed().as_nanos() as u64
}

/// Sleeps until the monotonic clock reads `t_ns` (at once if it has passed).
#[cfg(target_os = "linux")]
fn sleep_until(t_ns: u64) {
    let ts = libc::timespec {
        tv_sec: (t_ns / NS) as libc::time_t,
        tv_nsec: (t_ns % NS) as libc::c_long,
    };
    // A signal interrupts the sleep with EINTR: sleep again until the deadline.
    loop {
        // SAFETY: `ts` is a valid timespec (nanoseconds below 10⁹); the remainder pointer may
        // be null with TIMER_ABSTIME.
        let rc = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                std::ptr::null_mut(),
            )
        };
        if rc != libc::EINTR {
            return;
        }
    }
}

/// Sleeps until the monotonic clock reads `t_ns` (at once if it has passed).
#[cfg(not(target_os = "linux"))]
fn sleep_until(t_ns: u64) {
    let now = now_ns();
    if t_ns > now {
        std::thread::sleep(std::time::Duration::from_nanos(t_ns - now));
    }
}

/// A periodic ticker of period `T` (see the module documentation).
#[derive(Clone, Debug)]
pub struct Ticker {
    period_ns: u64,
    release_ns: u64,
}

impl Ticker {
    /// A ticker of period `period_ns` (at least 1 ns) whose first period is released one
    /// period from now.
    pub fn new(period_ns: u64) -> Self {
        let period_ns = period_ns.max(1);
        Self {
            period_ns,
            release_ns: now_ns() + period_ns,
        }
    }

    /// The period (ns).
    pub fn period_ns(&self) -> u64 {
        self.period_ns
    }

    /// Sleeps until the next period's release and returns that period's deadline (ns on the
    /// monotonic clock, [`now_ns`]): the end of the period.
    pub fn wait(&mut self) -> u64 {
        sleep_until(self.release_ns);
        self.release_ns += self.period_ns;
        self.release_ns
    }
}
