//! The machine and kernel a measurement ran on, from `/proc` (empty fields elsewhere).

use serde::Serialize;

/// The CPU of the machine.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Machine {
    /// The CPU model (`model name` of `/proc/cpuinfo`; "unknown" when absent).
    pub cpu_model: String,
    /// Logical cores available to the process.
    pub logical_cores: usize,
}

/// The kernel (as `uname -r` and `uname -v`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Kernel {
    /// The release (`/proc/sys/kernel/osrelease`).
    pub release: String,
    /// The version (`/proc/sys/kernel/version`).
    pub version: String,
}

fn read_trimmed(path: &str) -> String {
    std::fs::read_to_string(path).map_or_else(|_| "unknown".to_string(), |s| s.trim().to_string())
}

impl Machine {
    /// This machine.
    pub fn this() -> Self {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let model = cpuinfo
            .lines()
            .filter_map(|l| l.split_once(':'))
            .find(|(k, _)| matches!(k.trim(), "model name" | "Model" | "cpu model"))
            .map_or_else(|| "unknown".to_string(), |(_, v)| v.trim().to_string());
        Self {
            cpu_model: model,
            logical_cores: std::thread::available_parallelism().map_or(0, |n| n.get()),
        }
    }
}

impl Kernel {
    /// The running kernel.
    pub fn this() -> Self {
        Self {
            release: read_trimmed("/proc/sys/kernel/osrelease"),
            version: read_trimmed("/proc/sys/kernel/version"),
        }
    }
}
