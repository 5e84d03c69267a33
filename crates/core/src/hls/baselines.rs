//! The baselines of Sec. VI, with the same interface as the proposed modalities; the arm is
//! driven by Theorem 1 (eq. 13) as in M1, only the spacecraft simulation differs.
//!
//! - P0: the full Hamel equations (3) with state `(g_b, V_b)` and actuation `[F̂_b; τ̂]`:
//!   `V̇_b` is the orbital robot's model acceleration, so residual torques in `τ̂` (for example
//!   gravity-compensation error) make the spacecraft drift.
//! - P1: only the first row of (3), `M_b V̇_b = F̂_b + J_bᵀ F_e − M_bq q̈̃ − c_b`, with `q̈̃`
//!   from numerically differentiated `q̇` and a first-order low-pass (cut-off
//!   [`HlsConfig::p1_cutoff_hz`], 10 Hz by default): it injects non-physical momentum.

use nalgebra::DVector;

use crate::error::{Error, Result};
use crate::hls::facility::FixedFacility;
use crate::hls::orbital::OrbitalSim;
use crate::hls::{
    check_command, check_measurement, check_reset, FacilityCommand, Hls, HlsConfig, Measurement,
    Method, ObswCommand, OrbitalState,
};
use crate::integrate::integrate_base_twist;
use crate::model::Model;
use crate::spatial::{Motion, Se3, Vec6};

/// Which baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaselineKind {
    /// P0: full Hamel equations.
    P0,
    /// P1: first row of the Hamel equations with filtered `q̈̃`.
    P1,
}

/// A baseline HLS (P0 or P1) on a fixed-base OGFM.
#[derive(Clone, Debug)]
pub struct Baseline {
    kind: BaselineKind,
    orb: OrbitalSim,
    facility: FixedFacility,
    g_b: Se3,
    v_b: Motion,
    config: HlsConfig,
    cmd: FacilityCommand,
    prev_qd: DVector<f64>,
    qdd_filtered: DVector<f64>,
    qdd_next: DVector<f64>,
}

impl Baseline {
    /// A P0 or P1 HLS of `orbital` on the fixed-base `ogfm`.
    pub fn new(
        kind: BaselineKind,
        orbital: &Model,
        ogfm: &Model,
        ee_frame: &str,
        config: HlsConfig,
    ) -> Result<Self> {
        let facility = FixedFacility::new(ogfm, orbital, ee_frame, "the baseline facility (OGFM)")?;
        if !(config.p1_cutoff_hz.is_finite() && config.p1_cutoff_hz > 0.0) {
            return Err(Error::OutOfRange {
                what: "p1_cutoff_hz",
                value: config.p1_cutoff_hz,
                reason: "must be positive",
            });
        }
        let orb = OrbitalSim::new(orbital, ogfm, ee_frame)?;
        let n = ogfm.nq();
        Ok(Self {
            kind,
            facility,
            g_b: Se3::identity(),
            v_b: Motion::zero(),
            config,
            cmd: FacilityCommand::new(n),
            prev_qd: DVector::zeros(n),
            qdd_filtered: DVector::zeros(n),
            qdd_next: DVector::zeros(n),
            orb,
        })
    }

    /// P1's filtered joint acceleration `q̈̃` for this period, into `qdd_next`.
    fn filtered_acceleration(&mut self, qd: &[f64], dt: f64) {
        let tau_f = 1.0 / (2.0 * std::f64::consts::PI * self.config.p1_cutoff_hz);
        let alpha = dt / (dt + tau_f);
        for i in 0..qd.len() {
            let raw = (qd[i] - self.prev_qd[i]) / dt;
            self.qdd_next[i] = self.qdd_filtered[i] + alpha * (raw - self.qdd_filtered[i]);
        }
    }

    /// P1's base acceleration from the first row of (3) with `q̈̃`.
    fn p1_base_acceleration(&self, c: &ObswCommand) -> Motion {
        let lp = &self.orb.lp;
        let mut rhs: Vec6 = self.orb.base_wrench(c).to_vec6() - lp.c_b.to_vec6();
        for (k, qdd) in self.qdd_next.iter().enumerate() {
            for r in 0..6 {
                rhs[r] -= lp.m_bq[(r, k)] * qdd;
            }
        }
        Motion::from_vec6(&lp.solve_m_b(&rhs))
    }
}

impl Hls for Baseline {
    fn method(&self) -> Method {
        match self.kind {
            BaselineKind::P0 => Method::P0,
            BaselineKind::P1 => Method::P1,
        }
    }

    fn nq(&self) -> usize {
        self.facility.model.nq()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        check_reset(self.nq(), q, qd, g_b, v_b)?;
        self.orb.reset_from_twist(q, qd, g_b, v_b)?;
        self.g_b = *g_b;
        self.v_b = *v_b;
        self.prev_qd.copy_from_slice(qd);
        self.qdd_filtered.fill(0.0);
        Ok(())
    }

    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        check_measurement(&self.facility.model, m, self.config.limit_tolerance, false)?;
        self.orb.observe_twist(&self.g_b, &self.v_b, m.q, m.qd)?;
        Ok(&self.orb.state)
    }

    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        check_command(self.nq(), c, dt)?;
        self.observe(m)?;
        self.orb.accelerations(m.qd, c, &m.f_e);
        self.facility
            .torques(&self.orb, m, self.cmd.tau.as_mut_slice());
        self.cmd.check_finite()?;
        let vdot_b = match self.kind {
            BaselineKind::P0 => self.orb.lp.vdot_b,
            BaselineKind::P1 => {
                self.filtered_acceleration(m.qd, dt);
                self.p1_base_acceleration(c)
            }
        };
        if !vdot_b.is_finite() {
            return Err(Error::NonFinite {
                what: "baseline base acceleration",
                index: 0,
            });
        }
        integrate_base_twist(&mut self.g_b, &mut self.v_b, &vdot_b, dt);
        if self.kind == BaselineKind::P1 {
            self.qdd_filtered.copy_from(&self.qdd_next);
            self.prev_qd.copy_from_slice(m.qd);
        }
        self.orb.invalidate();
        Ok(&self.cmd)
    }

    fn state(&self) -> &OrbitalState {
        &self.orb.state
    }
}
