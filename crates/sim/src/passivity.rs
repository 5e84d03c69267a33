//! The passivity observer over a run: how much energy the loop created and how much the
//! controller dissipated (from the HLS's [`PassivityState`] of every period).

use orbhls_core::hls::PassivityState;
use serde::Serialize;

/// The observer's record of a run (M1, M3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PassivitySummary {
    /// The lowest observed energy `W` (J): minus the most energy the loop had created and not
    /// dissipated at any period.
    pub observed_min: f64,
    /// The observed energy at the end (J).
    pub observed_end: f64,
    /// What the controller dissipated (J).
    pub dissipated: f64,
    /// Its largest damping (1/s).
    pub damping_max: f64,
    /// Periods with a non-zero damping.
    pub damped_periods: usize,
    /// M3: the lowest energy observed at the port between the simulated spacecraft and the
    /// vehicle (J).
    pub port_observed_min: f64,
    /// M3: what the locked-momentum damping dissipated (J).
    pub port_dissipated: f64,
}

/// Accumulates a [`PassivitySummary`].
#[derive(Clone, Copy, Debug, Default)]
pub struct PassivityTrack(Option<PassivitySummary>);

impl PassivityTrack {
    /// Adds one period's report.
    pub fn update(&mut self, p: &PassivityState) {
        let s = self.0.get_or_insert(PassivitySummary {
            observed_min: f64::INFINITY,
            port_observed_min: f64::INFINITY,
            ..PassivitySummary::default()
        });
        s.observed_min = s.observed_min.min(p.observed);
        s.observed_end = p.observed;
        s.dissipated = p.dissipated;
        s.damping_max = s.damping_max.max(p.damping);
        s.damped_periods += usize::from(p.damping > 0.0);
        s.port_observed_min = s.port_observed_min.min(p.port_observed);
        s.port_dissipated = p.port_dissipated;
    }

    /// The summary, if the HLS has an observer.
    pub fn summary(&self) -> Option<PassivitySummary> {
        self.0
    }
}
