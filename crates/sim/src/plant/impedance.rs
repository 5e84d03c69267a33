//! The LWR-4 on a wrench-controlled (impedance) vehicle: one floating multibody, the vehicle
//! body `{B}` with its own inertia carrying the arm, under lab gravity. The command is the
//! wrench on the vehicle body (in `{B}`) and the arm torques; forward dynamics by the
//! articulated-body algorithm.

use orbhls_core::algorithms::aba;
use orbhls_core::{Force, Motion, Se3};

use crate::contact::{ContactStatus, Environment};
use crate::error::{Result, SimError};
use crate::integrator::{Integrator, IntegratorStats, LieField, Scheme};
use crate::plant::fixed::check_finite;
use crate::plant::{Actuation, Arm, BaseState, Plant, PlantStats};

/// The impedance vehicle: pose `g` of `{B}` in the lab, `z = [q; V_b; q̇]`.
#[derive(Clone, Debug)]
pub struct ImpedanceVehicle {
    arm: Arm,
    g: Se3,
    z: Vec<f64>,
    gen: Vec<f64>,
    integrator: Integrator,
    stats: PlantStats,
    work: f64,
}

impl ImpedanceVehicle {
    /// The true vehicle-manipulator `arm` (floating model whose root inertia includes the
    /// vehicle body) at `pose`, with base twist `v_b` and joints `(q0, qd0)`, integrated by
    /// `scheme`.
    pub fn new(arm: Arm, pose: Se3, v_b: &Motion, q0: &[f64], qd0: &[f64], scheme: Scheme) -> Self {
        let n = arm.model.nq();
        let mut z = q0.to_vec();
        z.extend_from_slice(v_b.to_vec6().as_slice());
        z.extend_from_slice(qd0);
        Self {
            gen: vec![0.0; n + 6],
            integrator: Integrator::new(scheme, 6 + 2 * n),
            arm,
            g: pose,
            z,
            stats: PlantStats::default(),
            work: 0.0,
        }
    }

    /// The true vehicle-manipulator.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }
}

struct Field<'a> {
    arm: &'a mut Arm,
    env: &'a Environment,
    wrench: Force,
    gen: &'a mut [f64],
    power: f64,
}

impl LieField for Field<'_> {
    fn eval(&mut self, t: f64, g: &Se3, z: &[f64], dz: &mut [f64]) -> Result<Motion> {
        let n = self.gen.len() - 6;
        let (q, v) = z.split_at(n);
        let core = |e| SimError::core(t, e);
        let (w, status) = self
            .arm
            .environment_wrench(self.env, t, g, q, v)
            .map_err(core)?;
        self.power = status.power;
        self.gen.fill(0.0);
        self.wrench.write_to(&mut self.gen[..6]);
        self.arm.add_joint_torques(&v[6..], self.gen, 6);
        self.arm.add_tool_wrench(q, &w, self.gen).map_err(core)?;
        let arm = &mut *self.arm;
        aba(&arm.model, &mut arm.data, g, q, v, self.gen).map_err(core)?;
        dz[..n].copy_from_slice(&v[6..]);
        dz[n..].copy_from_slice(arm.data.ddq.as_slice());
        Ok(Motion::from_slice(&v[..6]))
    }
    fn integrand(&self) -> f64 {
        self.power
    }
}

impl Plant for ImpedanceVehicle {
    fn nq(&self) -> usize {
        self.gen.len() - 6
    }
    fn q(&self) -> &[f64] {
        &self.z[..self.nq()]
    }
    fn qd(&self) -> &[f64] {
        &self.z[self.nq() + 6..]
    }
    fn base(&self) -> Option<BaseState> {
        let n = self.nq();
        Some(BaseState {
            pose: self.g,
            twist: Motion::from_slice(&self.z[n..n + 6]),
        })
    }
    fn tool_pose(&mut self) -> orbhls_core::Result<Se3> {
        let n = self.nq();
        orbhls_core::algorithms::forward_kinematics(
            &self.arm.model,
            &mut self.arm.data,
            &self.z[..n],
        )?;
        Ok(self.g.compose(&orbhls_core::algorithms::frame_pose(
            &self.arm.model,
            &self.arm.data,
            self.arm.tool,
        )?))
    }
    fn external_wrench(&mut self, env: &Environment, t: f64) -> (Force, ContactStatus) {
        let n = self.nq();
        let (q, v) = self.z.split_at(n);
        self.arm
            .environment_wrench(env, t, &self.g, q, v)
            .unwrap_or_default()
    }
    fn advance(&mut self, cmd: &Actuation, env: &Environment, t: f64, dt: f64) -> Result<()> {
        if self.arm.saturate(&cmd.tau) {
            self.stats.torque_saturated += 1;
        }
        let mut field = Field {
            arm: &mut self.arm,
            env,
            wrench: cmd.vehicle_wrench,
            gen: &mut self.gen,
            power: 0.0,
        };
        self.work += self
            .integrator
            .advance(&mut field, t, dt, &mut self.g, &mut self.z)?;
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
