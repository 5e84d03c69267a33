//! Pinning the calling thread to one CPU (`sched_setaffinity`).
#![allow(unsafe_code)]

/// Pins the calling thread to logical CPU `cpu`. `Err` says why not (no such CPU, or a CPU
/// outside the process's allowed set).
#[cfg(target_os = "linux")]
pub fn pin(cpu: usize) -> Result<(), String> {
    let max = libc::CPU_SETSIZE as usize;
    if cpu >= max {
        return Err(format!("CPU {cpu} is beyond the CPU set size {max}"));
    }
    // SAFETY: cpu_set_t is a plain bit array for which all-zero bytes are a valid (empty) set.
    let mut set: libc::cpu_set_t = unsafe { std::mem::zeroed() };
    // SAFETY: `cpu < CPU_SETSIZE` (checked above), so CPU_SET writes inside `set`.
    unsafe { libc::CPU_SET(cpu, &mut set) };
    let size = std::mem::size_of::<libc::cpu_set_t>();
    // SAFETY: `set` is a valid cpu_set_t of `size` bytes that outlives the call; pid 0 is the
    // calling thread.
    let rc = unsafe { libc::sched_setaffinity(0, size, &set) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!(
            "pinning to CPU {cpu} failed: {} (the machine has {} logical CPUs)",
            std::io::Error::last_os_error(),
            std::thread::available_parallelism().map_or(0, |n| n.get())
        ))
    }
}

/// Not supported outside Linux.
#[cfg(not(target_os = "linux"))]
pub fn pin(_cpu: usize) -> Result<(), String> {
    Err("CPU affinity is not supported on this platform".to_string())
}
