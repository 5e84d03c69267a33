//! The true facility arm: its perturbed model, friction and torque limits.

use orbhls_core::algorithms::{
    forward_kinematics_velocity, frame_jacobian, frame_pose, frame_twist,
};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Force, FrameId, Inertia, Model, ModelResult, Motion, Se3};

use crate::contact::{ContactStatus, Environment};

/// How the true plant differs from the HLS's model. Link `i` (1-based along the chain) gets
/// the mass factor `1 + mass·sᵢ`, each coordinate `k` of its centre of mass scaled by
/// `1 + com·u_{i,k}` (a relative error: a centre of mass on a joint axis stays on it) and its
/// rotational inertia about the centre of mass scaled by `1 + inertia·s'ᵢ`, with fixed
/// patterns `sᵢ, s'ᵢ, u_{i,k} ∈ [−1, 1]` (deterministic: the plant does not depend on the
/// seed).
/// The plant's gravity is `1 + gravity` times the model's: an uncompensated payload or a
/// calibration error of the gravity compensation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ModelErrors {
    /// Relative error of the link masses.
    pub mass: f64,
    /// Relative error of the centre-of-mass coordinates.
    pub com: f64,
    /// Relative error of the rotational inertias.
    pub inertia: f64,
    /// Relative gravity-compensation error.
    pub gravity: f64,
}

const MASS_PATTERN: [f64; 7] = [1.0, -0.6, 0.8, -1.0, 0.5, -0.8, 0.7];
const INERTIA_PATTERN: [f64; 7] = [-0.7, 1.0, -0.5, 0.9, -1.0, 0.6, -0.8];

/// The true model: `model` with every moving link perturbed by `e` (an edit of `model`: the
/// perturbed inertias are checked, and the result is a model of its own).
pub fn perturbed(model: &Model, e: &ModelErrors) -> ModelResult<Model> {
    let mut m = model.clone().edit();
    m.set_gravity(model.gravity() * (1.0 + e.gravity))?;
    for (i, inertia) in model.inertias().iter().enumerate().skip(1) {
        let k = (i - 1) % MASS_PATTERN.len();
        let u = Vec3::new((k as f64).cos(), (k as f64).sin(), INERTIA_PATTERN[k]);
        let mass = inertia.mass * (1.0 + e.mass * MASS_PATTERN[k]);
        let ic = inertia.inertia_at_com() * (1.0 + e.inertia * INERTIA_PATTERN[k]);
        let com = inertia
            .com()
            .component_mul(&(Vec3::repeat(1.0) + u * e.com));
        m.set_inertia(i, Inertia::from_com(mass, com, ic))?;
    }
    m.build()
}

/// Joint friction `τ_f = b q̇ + c tanh(q̇ / v_c)` (viscous plus smoothed Coulomb).
#[derive(Clone, Debug, PartialEq)]
pub struct Friction {
    /// Viscous coefficients `b` (N m s/rad).
    pub viscous: Vec<f64>,
    /// Coulomb levels `c` (N m).
    pub coulomb: Vec<f64>,
    /// Smoothing velocity `v_c` of the Coulomb term (rad/s).
    pub velocity: f64,
}

impl Friction {
    /// No friction on `n` joints.
    pub fn none(n: usize) -> Self {
        Self {
            viscous: vec![0.0; n],
            coulomb: vec![0.0; n],
            velocity: 1.0,
        }
    }
    /// The friction torque of joint `i` at velocity `qd`.
    #[inline]
    pub fn torque(&self, i: usize, qd: f64) -> f64 {
        self.viscous[i] * qd + self.coulomb_torque(i, qd)
    }

    /// `c tanh(q̇ / v_c)` of joint `i`. With no Coulomb level (`c = ±0`), `v_c > 0` and a
    /// finite `q̇`, it is the zero `c q̇` (`tanh` keeps the sign of `q̇ / v_c`, which is that
    /// of `q̇`): the same value, without the `tanh`.
    #[inline]
    fn coulomb_torque(&self, i: usize, qd: f64) -> f64 {
        let c = self.coulomb[i];
        if c == 0.0 && self.velocity > 0.0 && qd.is_finite() {
            c * qd
        } else {
            c * (qd / self.velocity).tanh()
        }
    }
}

/// The true arm with its workspace.
#[derive(Clone, Debug)]
pub struct Arm {
    /// The true model (fixed or floating root).
    pub model: Model,
    /// Its workspace.
    pub data: Data,
    /// The tool frame.
    pub tool: FrameId,
    /// Joint friction.
    pub friction: Friction,
    /// Torque limits (the URDF efforts).
    pub effort: Vec<f64>,
    /// The saturated command of the current period.
    pub tau: Vec<f64>,
}

impl Arm {
    /// The true arm `model` with `friction`; torque limits from the model's efforts.
    pub fn new(model: Model, tool: FrameId, friction: Friction) -> Self {
        let effort = model.limits().iter().map(|l| l.effort).collect();
        let n = model.nq();
        Self {
            data: Data::new(&model),
            model,
            tool,
            friction,
            effort,
            tau: vec![0.0; n],
        }
    }

    /// Saturates the commanded torques into `self.tau`; true when a limit was hit.
    pub fn saturate(&mut self, tau: &[f64]) -> bool {
        let mut hit = false;
        for ((t, &c), &e) in self.tau.iter_mut().zip(tau).zip(&self.effort) {
            *t = c.clamp(-e, e);
            hit |= t.abs() < c.abs();
        }
        hit
    }

    /// `gen[offset + i] += τᵢ − τ_f,i(q̇ᵢ)` for the saturated command.
    pub fn add_joint_torques(&self, qd: &[f64], gen: &mut [f64], offset: usize) {
        for i in 0..qd.len() {
            gen[offset + i] += self.tau[i] - self.friction.torque(i, qd[i]);
        }
    }

    /// Tool pose in the root frame and its body twist, after a velocity pass on `data`.
    pub fn tool_motion(&self) -> orbhls_core::Result<(Se3, Motion)> {
        Ok((
            frame_pose(&self.model, &self.data, self.tool)?,
            frame_twist(&self.model, &self.data, self.tool)?,
        ))
    }

    /// The environment's wrench at the tool for the base pose `base` in the lab, at
    /// `(q, v)` (`v` of length `nv`); runs a velocity pass on `data`, unless the environment
    /// cannot act at `t` (then the wrench is zero, with no kinematics).
    pub fn environment_wrench(
        &mut self,
        env: &Environment,
        t: f64,
        base: &Se3,
        q: &[f64],
        v: &[f64],
    ) -> orbhls_core::Result<(Force, ContactStatus)> {
        if !env.acts_at(t) {
            return Ok((Force::zero(), ContactStatus::default()));
        }
        forward_kinematics_velocity(&self.model, &mut self.data, q, v)?;
        let (g, v_e) = self.tool_motion()?;
        Ok(env.wrench(t, &base.compose(&g), &v_e))
    }

    /// `gen += Jᵀ w` for the wrench `w` at the tool (tool frame); skips the Jacobian for zero.
    pub fn add_tool_wrench(
        &mut self,
        q: &[f64],
        w: &Force,
        gen: &mut [f64],
    ) -> orbhls_core::Result<()> {
        if *w == Force::zero() {
            return Ok(());
        }
        frame_jacobian(&self.model, &mut self.data, q, self.tool)?;
        let wv = w.to_vec6();
        for (c, g) in gen.iter_mut().enumerate() {
            *g += (0..6).map(|r| self.data.j[(r, c)] * wv[r]).sum::<f64>();
        }
        Ok(())
    }
}
