//! Locking the process's memory: `mlockall(MCL_CURRENT | MCL_FUTURE)`, so that the loop does
//! not take page faults on memory that was swapped out or not yet mapped.
#![allow(unsafe_code)]

/// Locks every current and future page of the process in RAM. `Err` says why not (typically
/// `RLIMIT_MEMLOCK` without `CAP_IPC_LOCK`).
#[cfg(target_os = "linux")]
pub fn lock_all() -> Result<(), String> {
    // SAFETY: mlockall takes only flags and touches no memory of ours; it cannot violate Rust's
    // memory model, and its failure is reported through the return value and errno.
    let rc = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!(
            "mlockall(MCL_CURRENT | MCL_FUTURE) failed: {} (needs CAP_IPC_LOCK or a large \
             enough RLIMIT_MEMLOCK, `ulimit -l`)",
            std::io::Error::last_os_error()
        ))
    }
}

/// Not supported outside Linux.
#[cfg(not(target_os = "linux"))]
pub fn lock_all() -> Result<(), String> {
    Err("memory locking is not supported on this platform".to_string())
}

/// Touches `bytes` of stack, so that the loop's stack pages are mapped (and, once locked,
/// resident) before it starts.
pub fn prefault_stack() {
    const BYTES: usize = 256 * 1024;
    let mut page = [0u8; BYTES];
    for b in page.iter_mut().step_by(4096) {
        *b = std::hint::black_box(1);
    }
    std::hint::black_box(&page);
}
