//! The fixed-base M1 loop linearized at a configuration at rest.
//!
//! At rest (`q̇ = 0`, zero momentum map, no contact) the velocity-product terms of every
//! model vanish to first order, and so do the changes of `M(q)` and `Λ_q(q)` times the small
//! torques of the equilibrium. What is left, for deviations `δq` from `q*`:
//!
//! - the true facility arm: `M_f δq̈ = δτ − G_f δq − B δq̇`, `G_f = ∂g_f/∂q` its gravity
//!   stiffness and `B` its friction's damping;
//! - the HLS (M1, Theorem 1, eq. 13, with the orbital robot's `q̈* = Λ_q⁻¹ τ̂` from eq. 12 at
//!   zero momentum): `δτ = M̂_f Λ_q⁻¹ δτ̂ + Ĝ_f δq_m`, with the HLS's own (unperturbed) model
//!   of the facility;
//! - the OBSW's PD on the measured state: `δτ̂ = −K_p δq_m − K_d δq̇_m`, with its gains at
//!   `q*` (scheduled gains `K(q)` add `∂K/∂q · e`, zero to first order at rest, `e ≈ 0`).

use nalgebra::DMatrix;
use orbhls_core::algorithms::{crba, generalized_gravity};
use orbhls_core::hls::LowPass;
use orbhls_core::{Data, Model, OrbitalRobot, Se3};

use crate::error::{Result, SimError};
use crate::scenario::config::{FacilityKind, ObswConfig};
use crate::scenario::{build, Scenario};

/// How the plant's friction enters the linear model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FrictionModel {
    /// The viscous part `b` alone: the smoothed Coulomb term `c tanh(q̇/v_c)` is a bounded
    /// torque whose damping vanishes once the velocity swings past `v_c` (0.01 rad/s by
    /// default), so a growing oscillation soon sees only `b`.
    #[default]
    Viscous,
    /// `b + c/v_c`, the slope of the friction at `q̇ = 0` (small oscillations only).
    Tangent,
    /// No friction.
    None,
}

/// Every linear piece of the loop at one configuration (`n` joints).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearParts {
    /// The configuration `q*`.
    pub q: Vec<f64>,
    /// Control period (s).
    pub dt: f64,
    /// The true arm's joint-space inertia `M_f(q*)`.
    pub m_f: DMatrix<f64>,
    /// The true arm's gravity stiffness `G_f = ∂g_f/∂q` at `q*`.
    pub g_f: DMatrix<f64>,
    /// The true arm's friction damping `B` (diagonal).
    pub b: DMatrix<f64>,
    /// The HLS's model of the arm: `M̂_f(q*)`.
    pub m_hat: DMatrix<f64>,
    /// The HLS's gravity stiffness `Ĝ_f` at `q*`.
    pub g_hat: DMatrix<f64>,
    /// The orbital robot's reduced inertia `Λ_q(q*)`.
    pub lambda_q: DMatrix<f64>,
    /// The OBSW's proportional gains `K_p`.
    pub kp: DMatrix<f64>,
    /// The OBSW's derivative gains `K_d`.
    pub kd: DMatrix<f64>,
    /// Gain `α` of the joint-velocity low-pass per period.
    pub velocity_gain: f64,
}

impl LinearParts {
    /// The parts of scenario `s` (a fixed-base facility with the joint PD) at `q`.
    pub fn of(s: &Scenario, q: &[f64], friction: FrictionModel) -> Result<Self> {
        let c = &s.config;
        let file = || s.path.display().to_string();
        if c.facility.kind != FacilityKind::FixedBase {
            return Err(SimError::config(
                file(),
                "the loop analysis needs a fixed-base facility (`facility.kind = \"fixed_base\"`)",
            ));
        }
        let ObswConfig::JointPd(j) = &c.obsw else {
            return Err(SimError::config(
                file(),
                "the loop analysis needs the joint PD (`obsw.kind = \"joint_pd\"`)",
            ));
        };
        if q.len() != c.orbital.q0.len() {
            return Err(SimError::config(
                file(),
                format!(
                    "the configuration has {} joints, the arm {}",
                    q.len(),
                    c.orbital.q0.len()
                ),
            ));
        }
        let core = |e| SimError::core(0.0, e);
        let arm = build::true_arm(s).map_err(core)?;
        let (m_f, g_f) = inertia_and_gravity_stiffness(&arm.model, q).map_err(core)?;
        let (m_hat, g_hat) = inertia_and_gravity_stiffness(&s.facility, q).map_err(core)?;
        let fr = &arm.friction;
        let b = DMatrix::from_fn(q.len(), q.len(), |r, k| {
            if r != k {
                return 0.0;
            }
            match friction {
                FrictionModel::Viscous => fr.viscous[r],
                FrictionModel::Tangent => fr.viscous[r] + fr.coulomb[r] / fr.velocity,
                FrictionModel::None => 0.0,
            }
        });
        let mut robot = OrbitalRobot::new(&s.orbital, &c.orbital.ee_frame).map_err(core)?;
        let lambda_q = robot.configure(q).map_err(core)?.lp().lambda_q().clone();
        let (kp, kd) = build::joint_pd_gains(s, j, q).map_err(core)?;
        Ok(Self {
            q: q.to_vec(),
            dt: c.dt,
            m_f,
            g_f,
            b,
            m_hat,
            g_hat,
            lambda_q,
            kp,
            kd,
            velocity_gain: LowPass::gain(c.sensors.velocity_cutoff_hz, c.dt),
        })
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.q.len()
    }

    /// The HLS and the OBSW together, `δτ = F_q δq_m + F_v δq̇_m`: returns `(F_q, F_v)` with
    /// `F_q = Ĝ_f − M̂_f Λ_q⁻¹ K_p`, `F_v = −M̂_f Λ_q⁻¹ K_d`.
    pub fn feedback(&self) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let chol = self.lambda_q.clone().cholesky().ok_or_else(|| {
            SimError::core(
                0.0,
                orbhls_core::Error::NotPositiveDefinite("the reduced inertia"),
            )
        })?;
        let h_p = &self.m_hat * chol.solve(&self.kp);
        let h_d = &self.m_hat * chol.solve(&self.kd);
        Ok((&self.g_hat - h_p, -h_d))
    }

    /// The closed loop of the free orbital arm alone, `ë = −Λ_q⁻¹ (K_p e + K_d ė)`: the
    /// eigenvalues of `Λ_q⁻¹ K_p` (the squares of its modes' natural frequencies, rad²/s²) and
    /// of `Λ_q⁻¹ K_d` (its velocity loop's rates, 1/s), each ascending.
    pub fn orbital_gain_eigenvalues(&self) -> Result<(Vec<f64>, Vec<f64>)> {
        let chol = self.lambda_q.clone().cholesky().ok_or_else(|| {
            SimError::core(
                0.0,
                orbhls_core::Error::NotPositiveDefinite("the reduced inertia"),
            )
        })?;
        let eig = |k: &DMatrix<f64>| {
            let mut ev: Vec<f64> = chol
                .solve(k)
                .complex_eigenvalues()
                .iter()
                .map(|z| z.re)
                .collect();
            ev.sort_by(|a, b| a.total_cmp(b));
            ev
        };
        Ok((eig(&self.kp), eig(&self.kd)))
    }
}

/// `M(q)` and `∂g/∂q` (central differences of the generalized gravity) of a fixed-base model.
fn inertia_and_gravity_stiffness(
    model: &Model,
    q: &[f64],
) -> orbhls_core::Result<(DMatrix<f64>, DMatrix<f64>)> {
    let mut data = Data::new(model);
    crba(model, &mut data, q)?;
    let n = q.len();
    let m = data.m.clone();
    let h = 1e-6;
    let mut g = DMatrix::zeros(n, n);
    let mut qp = q.to_vec();
    for k in 0..n {
        qp[k] = q[k] + h;
        generalized_gravity(model, &mut data, &Se3::identity(), &qp)?;
        let plus = data.g.clone();
        qp[k] = q[k] - h;
        generalized_gravity(model, &mut data, &Se3::identity(), &qp)?;
        g.set_column(k, &((plus - &data.g) / (2.0 * h)));
        qp[k] = q[k];
    }
    Ok((m, g))
}
