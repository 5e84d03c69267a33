//! Errors of the simulator: configuration errors (exit code 2 in the CLI) and run failures
//! (exit code 1).

use thiserror::Error;

/// What can go wrong in a scenario.
#[derive(Debug, Error)]
pub enum SimError {
    /// A scenario file that cannot be read, parsed or validated; names the file and the key.
    #[error("{file}: {message}")]
    Config {
        /// The scenario (or model) file.
        file: String,
        /// What is wrong, naming the key.
        message: String,
    },
    /// An error of the dynamics core during a run.
    #[error("at t = {t:.4} s: {source}")]
    Core {
        /// Simulated time of the failure.
        t: f64,
        /// The core's error.
        source: orbhls_core::Error,
    },
    /// A simulated quantity became non-finite or left its physical range.
    #[error("at t = {t:.4} s: {what}")]
    Diverged {
        /// Simulated time of the failure.
        t: f64,
        /// What diverged.
        what: String,
    },
    /// The adaptive integrator's error estimate is not finite even with the control period
    /// halved `halvings` times (the dynamics diverge).
    #[error(
        "at t = {t:.6} s: the integration error estimate ({estimate}) is not finite with the \
         control period halved {halvings} times (the integrator's bound; tolerance {tolerance:e})"
    )]
    Tolerance {
        /// Simulated start of the step that failed.
        t: f64,
        /// The tolerance (the scenario's `tolerance`).
        tolerance: f64,
        /// The error estimate of the smallest step.
        estimate: f64,
        /// The bound on the halvings.
        halvings: u32,
    },
    /// A network link failed: its socket, its peer or its session.
    #[error("{link} link: {message}")]
    Link {
        /// The link (`arm`, `obsw`).
        link: &'static str,
        /// What failed.
        message: String,
    },
    /// Writing a log or summary failed.
    #[error("{path}: {message}")]
    Output {
        /// The output file.
        path: String,
        /// What failed.
        message: String,
    },
}

impl SimError {
    /// A configuration error in `file` about `message`.
    pub fn config(file: impl Into<String>, message: impl Into<String>) -> Self {
        SimError::Config {
            file: file.into(),
            message: message.into(),
        }
    }
    /// A core error at simulated time `t`.
    pub fn core(t: f64, source: orbhls_core::Error) -> Self {
        SimError::Core { t, source }
    }
    /// A failure of the `link` link.
    pub fn link(link: &'static str, message: impl Into<String>) -> Self {
        SimError::Link {
            link,
            message: message.into(),
        }
    }
    /// True for configuration errors (usage, scenario, model files).
    pub fn is_config(&self) -> bool {
        matches!(self, SimError::Config { .. })
    }
}

/// Result with [`SimError`].
pub type Result<T> = std::result::Result<T, SimError>;
