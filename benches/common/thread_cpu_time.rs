//! The calling thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`, what Python's
//! `time.thread_time_ns` reads): it leaves out the time the thread waits for a core, so it
//! stays steady on a shared machine. Included by `benches/scaling.rs` and
//! `examples/batch_throughput.rs`.

use std::time::Duration;

/// The calling thread's CPU time.
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
pub fn thread_cpu_time() -> Option<Duration> {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable `struct timespec` of the 64-bit Linux ABI.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) };
    let (secs, nanos) = (
        u64::try_from(t.tv_sec).ok()?,
        u32::try_from(t.tv_nsec).ok()?,
    );
    (rc == 0).then_some(Duration::new(secs, nanos))
}

/// The calling thread's CPU time: not available on this platform.
#[cfg(not(all(target_os = "linux", target_pointer_width = "64")))]
pub fn thread_cpu_time() -> Option<Duration> {
    None
}
