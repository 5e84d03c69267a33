//! Real-time settings of a control loop's thread and the measurements of its timing.
//!
//! [`apply`] puts the calling thread in the configured state: memory locked
//! ([`memory`], `mlockall`), `SCHED_FIFO` at a priority ([`sched`]), pinned to a CPU
//! ([`affinity`]). A setting that is not permitted (no `CAP_SYS_NICE`, a small
//! `RLIMIT_MEMLOCK`, no such CPU) is left at the ordinary one with a warning in the
//! [`RealtimeReport`], never an error. The loop itself uses the absolute-deadline
//! [`clock::Ticker`], records its step times in a [`histogram::LatencyHistogram`] and counts
//! page faults with [`faults::page_faults`]; none of these allocates, locks or panics.
//!
//! Linux only: elsewhere every setting reports "not supported" and the clock falls back to
//! `std::time`.

pub mod affinity;
pub mod clock;
pub mod faults;
pub mod histogram;
pub mod machine;
pub mod memory;
pub mod poll;
pub mod sched;

use serde::Serialize;

pub use clock::Ticker;
pub use histogram::LatencyHistogram;
pub use machine::{Kernel, Machine};

/// The real-time settings to apply.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RealtimeConfig {
    /// Lock current and future memory (`mlockall`).
    pub lock_memory: bool,
    /// `SCHED_FIFO` at this priority (1 to 99 on Linux); `None` keeps ordinary scheduling.
    pub priority: Option<i32>,
    /// Pin the thread to this logical CPU.
    pub cpu: Option<usize>,
}

/// The settings in force after [`apply`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RealtimeReport {
    /// `SCHED_FIFO` or `SCHED_OTHER`.
    pub policy: &'static str,
    /// The `SCHED_FIFO` priority (`None` under `SCHED_OTHER`).
    pub priority: Option<i32>,
    /// Whether memory is locked.
    pub memory_locked: bool,
    /// The CPU the thread is pinned to (`None`: not pinned).
    pub cpu: Option<usize>,
    /// Every setting that could not be applied, and why.
    pub warnings: Vec<String>,
}

/// Applies `config` to the calling thread (memory locking to the process); see the module
/// documentation.
pub fn apply(config: &RealtimeConfig) -> RealtimeReport {
    let mut warnings = Vec::new();
    let mut memory_locked = false;
    if config.lock_memory {
        match memory::lock_all() {
            Ok(()) => memory_locked = true,
            Err(e) => warnings.push(format!("memory not locked: {e}")),
        }
    }
    let mut cpu = None;
    if let Some(c) = config.cpu {
        match affinity::pin(c) {
            Ok(()) => cpu = Some(c),
            Err(e) => warnings.push(format!("not pinned: {e}")),
        }
    }
    if let Some(p) = config.priority {
        if let Err(e) = sched::set_fifo(p) {
            warnings.push(format!("ordinary scheduling (SCHED_OTHER): {e}"));
        }
    }
    memory::prefault_stack();
    let (policy, prio) = sched::current();
    RealtimeReport {
        policy,
        priority: (policy == sched::FIFO).then_some(prio),
        memory_locked,
        cpu,
        warnings,
    }
}
