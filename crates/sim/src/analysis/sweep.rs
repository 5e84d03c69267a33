//! The loop's spectrum over a range of total loop delays, and the first unstable delay.

use std::ops::RangeInclusive;

use serde::Serialize;

use crate::analysis::linearize::{FrictionModel, LinearParts};
use crate::analysis::loop_model::LoopModel;
use crate::error::{Result, SimError};
use crate::scenario::config::ObswConfig;
use crate::scenario::Scenario;

/// The configuration the loop is linearized at.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Point {
    /// The start, `orbital.q0` (where the gains are shaped).
    #[default]
    Start,
    /// The joint PD's goal, `obsw.q_goal`.
    Goal,
    /// Any configuration.
    At(Vec<f64>),
}

/// What to analyze.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalysisOptions {
    /// Total loop delays `D` (periods).
    pub delays: RangeInclusive<usize>,
    /// Where to linearize.
    pub at: Point,
    /// How the plant's friction enters.
    pub friction: FrictionModel,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            delays: 0..=12,
            at: Point::Start,
            friction: FrictionModel::Viscous,
        }
    }
}

/// The spectrum for one total loop delay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DelayRow {
    /// Total loop delay `D = d_m + d_c` (periods).
    pub total_delay: usize,
    /// The measurement delay of the model (periods).
    pub measurement_delay: usize,
    /// The command delay of the model (periods).
    pub command_delay: usize,
    /// Largest eigenvalue modulus.
    pub spectral_radius: f64,
    /// Frequency of the eigenvalue of largest modulus (Hz).
    pub dominant_hz: f64,
    /// Largest modulus among the eigenvalues above 20 Hz.
    pub fast_mode_modulus: f64,
    /// Its frequency (Hz).
    pub fast_mode_hz: f64,
    /// Every eigenvalue `[re, im]`, by decreasing modulus.
    pub eigenvalues: Vec<[f64; 2]>,
}

/// The loop analysis of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoopAnalysis {
    /// The scenario's name.
    pub scenario: String,
    /// The configuration of the linearization.
    pub q: Vec<f64>,
    /// Control period (s).
    pub dt: f64,
    /// Natural frequencies of the free orbital arm under the OBSW's PD, `√eig(Λ_q⁻¹ K_p) / 2π`
    /// (Hz), ascending.
    pub orbital_hz: Vec<f64>,
    /// Rates of the free orbital arm's velocity loop, `eig(Λ_q⁻¹ K_d)` (1/s), ascending: the
    /// stated `2ζω` in every direction for the full gains.
    pub orbital_damping_rates: Vec<f64>,
    /// One row per total loop delay.
    pub rows: Vec<DelayRow>,
    /// The smallest total loop delay of the range with a spectral radius above 1.
    pub first_unstable_delay: Option<usize>,
}

/// The spectrum of the linearized loop of `s` for every total loop delay of `opts.delays`:
/// the model keeps the scenario's measurement delay (up to `D`) and puts the rest of `D` on
/// the command (only the sum matters).
pub fn analyze(s: &Scenario, opts: &AnalysisOptions) -> Result<LoopAnalysis> {
    let c = &s.config;
    let q = match &opts.at {
        Point::Start => c.orbital.q0.clone(),
        Point::Goal => match &c.obsw {
            ObswConfig::JointPd(j) => j.q_goal.clone(),
            _ => {
                return Err(SimError::config(
                    s.path.display().to_string(),
                    "the loop analysis needs the joint PD (`obsw.kind = \"joint_pd\"`)",
                ))
            }
        },
        Point::At(q) => q.clone(),
    };
    let p = LinearParts::of(s, &q, opts.friction)?;
    let (stiffness, orbital_damping_rates) = p.orbital_gain_eigenvalues()?;
    let orbital_hz = stiffness
        .iter()
        .map(|k| k.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    let mut rows = Vec::new();
    for d in opts.delays.clone() {
        let dm = c.sensors.measurement_delay.min(d);
        let model = LoopModel::new(&p, dm, d - dm)?;
        let sp = model.spectrum()?;
        rows.push(DelayRow {
            total_delay: d,
            measurement_delay: dm,
            command_delay: d - dm,
            spectral_radius: sp.spectral_radius,
            dominant_hz: sp.dominant_hz,
            fast_mode_modulus: sp.fast_mode.0,
            fast_mode_hz: sp.fast_mode.1,
            eigenvalues: sp.eigenvalues.iter().map(|z| [z.re, z.im]).collect(),
        });
    }
    let first_unstable_delay = rows
        .iter()
        .find(|r| r.spectral_radius > 1.0)
        .map(|r| r.total_delay);
    Ok(LoopAnalysis {
        scenario: s.name.clone(),
        q,
        dt: c.dt,
        orbital_hz,
        orbital_damping_rates,
        rows,
        first_unstable_delay,
    })
}
