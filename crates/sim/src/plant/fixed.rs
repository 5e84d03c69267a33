//! The fixed-base LWR-4 under gravity with a joint-torque interface.

use orbhls_core::algorithms::aba;
use orbhls_core::{Force, Motion, Se3};

use crate::contact::{ContactStatus, Environment};
use crate::error::{Result, SimError};
use crate::integrator::{Integrator, IntegratorStats, LieField, Scheme};
use crate::plant::{Actuation, Arm, BaseState, Plant, PlantStats};

/// The fixed-base facility: state `z = [q; q̇]`.
#[derive(Clone, Debug)]
pub struct FixedBase {
    arm: Arm,
    z: Vec<f64>,
    gen: Vec<f64>,
    integrator: Integrator,
    stats: PlantStats,
    work: f64,
}

impl FixedBase {
    /// The true `arm` (fixed-base model) at `(q0, qd0)`, integrated by `scheme`.
    pub fn new(arm: Arm, q0: &[f64], qd0: &[f64], scheme: Scheme) -> Self {
        let n = arm.model.nq();
        let mut z = q0.to_vec();
        z.extend_from_slice(qd0);
        Self {
            gen: vec![0.0; n],
            integrator: Integrator::new(scheme, 2 * n),
            arm,
            z,
            stats: PlantStats::default(),
            work: 0.0,
        }
    }

    /// The true arm.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }
}

/// The fixed-base vector field for one control period.
struct Field<'a> {
    arm: &'a mut Arm,
    env: &'a Environment,
    gen: &'a mut [f64],
    power: f64,
}

impl LieField for Field<'_> {
    fn eval(&mut self, t: f64, _g: &Se3, z: &[f64], dz: &mut [f64]) -> Result<Motion> {
        let n = self.gen.len();
        let (q, qd) = z.split_at(n);
        let core = |e| SimError::core(t, e);
        let (w, status) = self
            .arm
            .environment_wrench(self.env, t, &Se3::identity(), q, qd)
            .map_err(core)?;
        self.power = status.power;
        self.gen.fill(0.0);
        self.arm.add_joint_torques(qd, self.gen, 0);
        self.arm.add_tool_wrench(q, &w, self.gen).map_err(core)?;
        let arm = &mut *self.arm;
        aba(&arm.model, &mut arm.data, &Se3::identity(), q, qd, self.gen).map_err(core)?;
        dz[..n].copy_from_slice(qd);
        dz[n..].copy_from_slice(arm.data.ddq.as_slice());
        Ok(Motion::zero())
    }
    fn integrand(&self) -> f64 {
        self.power
    }
}

impl Plant for FixedBase {
    fn nq(&self) -> usize {
        self.gen.len()
    }
    fn q(&self) -> &[f64] {
        &self.z[..self.gen.len()]
    }
    fn qd(&self) -> &[f64] {
        &self.z[self.gen.len()..]
    }
    fn base(&self) -> Option<BaseState> {
        None
    }
    fn tool_pose(&mut self) -> orbhls_core::Result<Se3> {
        let n = self.gen.len();
        let (q, qd) = self.z.split_at(n);
        orbhls_core::algorithms::forward_kinematics_velocity(
            &self.arm.model,
            &mut self.arm.data,
            q,
            qd,
        )?;
        Ok(self.arm.tool_motion()?.0)
    }
    fn external_wrench(&mut self, env: &Environment, t: f64) -> (Force, ContactStatus) {
        let n = self.gen.len();
        let (q, qd) = self.z.split_at(n);
        self.arm
            .environment_wrench(env, t, &Se3::identity(), q, qd)
            .unwrap_or_default()
    }
    fn advance(&mut self, cmd: &Actuation, env: &Environment, t: f64, dt: f64) -> Result<()> {
        if self.arm.saturate(&cmd.tau) {
            self.stats.torque_saturated += 1;
        }
        let mut field = Field {
            arm: &mut self.arm,
            env,
            gen: &mut self.gen,
            power: 0.0,
        };
        let mut g = Se3::identity();
        self.work += self
            .integrator
            .advance(&mut field, t, dt, &mut g, &mut self.z)?;
        check_finite(&self.z, t + dt)
    }
    fn stats(&self) -> PlantStats {
        self.stats
    }
    fn contact_work(&self) -> f64 {
        self.work
    }
    fn integrator_stats(&self) -> IntegratorStats {
        self.integrator.stats()
    }
}

/// Fails when the state is no longer finite.
pub(crate) fn check_finite(z: &[f64], t: f64) -> Result<()> {
    if z.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SimError::Diverged {
            t,
            what: "the plant state is no longer finite".into(),
        })
    }
}
