//! The reference run: the orbital robot alone, in free fall (no facility, no gravity), with the
//! same OBSW, the same pushes and the same client structure (fixed in the inertial frame), the
//! OBSW seeing its exact state at the same control rate. Every HLS run is scored against it.

use orbhls_core::{Force, Model, Motion, OrbitalRobot, OrbitalState, Se3};

use crate::contact::{ContactStatus, Environment};
use crate::energy::kinetic_energy;
use crate::error::{Result, SimError};
use crate::integrator::{IntegratorStats, Scheme};
use crate::obsw::{Obsw, ObswOutput};
use crate::plant::{Actuation, Arm, Friction, ImpedanceVehicle, Plant};

/// The reference orbital robot with its own OBSW instance.
pub struct Reference {
    robot: ImpedanceVehicle,
    obsw: Box<dyn Obsw>,
    out: ObswOutput,
    act: Actuation,
    orbital: OrbitalRobot,
    wrench: Force,
    status: ContactStatus,
    /// The joints and joint velocities of the last observed state (scratch).
    observed: (Vec<f64>, Vec<f64>),
}

impl Reference {
    /// The reference for the floating `orbital` model (its gravity is ignored) starting at
    /// `(q0, qd0, g_b0, v_b0)`, integrated by `scheme`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        orbital: &Model,
        ee_frame: &str,
        obsw: Box<dyn Obsw>,
        q0: &[f64],
        qd0: &[f64],
        g_b0: &Se3,
        v_b0: &Motion,
        scheme: Scheme,
    ) -> orbhls_core::Result<Self> {
        let mut robot = OrbitalRobot::new(orbital, ee_frame)?;
        robot.configure(q0)?.with_base_twist(g_b0, v_b0, qd0)?;
        let model = robot.model().clone();
        let n = model.nq();
        let arm = Arm::new(model, robot.ee_frame(), Friction::none(n));
        Ok(Self {
            robot: ImpedanceVehicle::new(arm, *g_b0, v_b0, q0, qd0, scheme),
            obsw,
            out: ObswOutput::new(n),
            act: Actuation::new(n, *g_b0),
            orbital: robot,
            wrench: Force::zero(),
            status: ContactStatus::default(),
            observed: (vec![0.0; n], vec![0.0; n]),
        })
    }

    /// Updates the state (with `μ` and `𝒥`) and the environment's wrench at time `t`.
    pub fn observe(&mut self, env: &Environment, t: f64) -> Result<&OrbitalState> {
        let base = self
            .robot
            .base()
            .expect("the orbital robot has a floating base");
        let core = |e| SimError::core(t, e);
        self.orbital
            .configure(self.robot.q())
            .and_then(|c| c.with_base_twist(&base.pose, &base.twist, self.robot.qd()))
            .map_err(core)?;
        (self.wrench, self.status) = self.robot.external_wrench(env, t);
        Ok(self.orbital.state())
    }

    /// Runs the OBSW on the last observed state and advances by `dt`. The OBSW is given the
    /// orbital robot configured at that state (served from the observation, not recomputed).
    pub fn advance(&mut self, env: &Environment, t: f64, dt: f64) -> Result<()> {
        let core = |e| SimError::core(t, e);
        let s = self.orbital.state();
        let (g_b, v_b) = (s.g_b, s.v_b);
        let (q, qd) = &mut self.observed;
        q.copy_from_slice(s.q.as_slice());
        qd.copy_from_slice(s.qd.as_slice());
        let moving = self
            .orbital
            .configure(q)
            .and_then(|c| c.with_base_twist(&g_b, &v_b, qd))
            .map_err(core)?;
        self.obsw.external_wrench(&self.wrench);
        self.obsw
            .command_configured(t, moving.state(), moving.lp(), &mut self.out)
            .map_err(core)?;
        self.act.tau.copy_from_slice(&self.out.tau_hat);
        self.act.vehicle_wrench = self.out.f_b_hat;
        self.robot.advance(&self.act, env, t, dt)
    }

    /// The last observed state.
    pub fn state(&self) -> &OrbitalState {
        self.orbital.state()
    }
    /// The external wrench at the tool (tool frame) and the contact status at the last
    /// observation.
    pub fn contact(&self) -> (Force, ContactStatus) {
        (self.wrench, self.status)
    }
    /// The last OBSW command.
    pub fn command(&self) -> &ObswOutput {
        &self.out
    }
    /// The work of the environment's wrench on the orbital robot since the start (J).
    pub fn contact_work(&self) -> f64 {
        self.robot.contact_work()
    }
    /// The kinetic energy of the last observed state (J).
    pub fn kinetic_energy(&mut self) -> orbhls_core::Result<f64> {
        let mu = self.orbital.state().mu;
        kinetic_energy(&mut self.orbital, self.robot.q(), &mu, self.robot.qd())
    }
    /// The integration work so far.
    pub fn integrator_stats(&self) -> IntegratorStats {
        self.robot.integrator_stats()
    }
    /// The statistics of the reference OBSW's link, if it is remote (the link is closed).
    pub fn obsw_link_summary(&mut self) -> Option<crate::link::LinkSummary> {
        self.obsw.link_summary()
    }
    /// The orbital model (no gravity).
    pub fn model(&self) -> &Model {
        self.orbital.model()
    }
}
