//! Page faults of the calling thread (`getrusage`, minor plus major faults).
#![allow(unsafe_code)]

/// The minor plus major page faults of the calling thread so far (`RUSAGE_THREAD`), `None`
/// when they cannot be read.
#[cfg(target_os = "linux")]
pub fn page_faults() -> Option<u64> {
    // SAFETY: rusage is a plain C struct for which all-zero bytes are valid.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `usage` is a live, writable rusage; getrusage only writes into it.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut usage) };
    if rc != 0 {
        return None;
    }
    let faults = usage.ru_minflt.saturating_add(usage.ru_majflt);
    u64::try_from(faults).ok()
}

/// Not supported outside Linux.
#[cfg(not(target_os = "linux"))]
pub fn page_faults() -> Option<u64> {
    None
}
