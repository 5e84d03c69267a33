//! The reference run: the orbital robot alone, in free fall (no facility, no gravity), with the
//! same OBSW, the same pushes and the same client structure (fixed in the inertial frame), the
//! OBSW seeing its exact state at the same control rate. Every HLS run is scored against it.

use orbhls_core::hls::OrbitalState;
use orbhls_core::lp::{decouple, set_base_twist, LpData};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Force, Model, Motion, Se3};

use crate::contact::{ContactStatus, Environment};
use crate::error::{Result, SimError};
use crate::obsw::{Obsw, ObswOutput};
use crate::plant::{Actuation, Arm, Friction, ImpedanceVehicle, Plant};

/// The reference orbital robot with its own OBSW instance.
pub struct Reference {
    robot: ImpedanceVehicle,
    obsw: Box<dyn Obsw>,
    out: ObswOutput,
    act: Actuation,
    model: Model,
    data: Data,
    lp: LpData,
    ee: orbhls_core::FrameId,
    state: OrbitalState,
    wrench: Force,
    status: ContactStatus,
}

impl Reference {
    /// The reference for the floating `orbital` model (its gravity is ignored) starting at
    /// `(q0, qd0, g_b0, v_b0)`, with `substeps` integration steps per control period.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        orbital: &Model,
        ee_frame: &str,
        obsw: Box<dyn Obsw>,
        q0: &[f64],
        qd0: &[f64],
        g_b0: &Se3,
        v_b0: &Motion,
        substeps: usize,
    ) -> orbhls_core::Result<Self> {
        let model = orbital.clone().with_gravity(Vec3::zeros())?;
        let ee = model.frame_id(ee_frame)?;
        let n = model.nq();
        let arm = Arm::new(model.clone(), ee, Friction::none(n));
        Ok(Self {
            robot: ImpedanceVehicle::new(arm, *g_b0, v_b0, q0, qd0, substeps),
            obsw,
            out: ObswOutput::new(n),
            act: Actuation::new(n, *g_b0),
            data: Data::new(&model),
            lp: LpData::new(&model)?,
            ee,
            state: OrbitalState {
                g_b: *g_b0,
                v_b: *v_b0,
                mu: Motion::zero(),
                momentum_map: Force::zero(),
                q: nalgebra::DVector::from_column_slice(q0),
                qd: nalgebra::DVector::from_column_slice(qd0),
            },
            model,
            wrench: Force::zero(),
            status: ContactStatus::default(),
        })
    }

    /// Updates the state (with `μ` and `𝒥`) and the environment's wrench at time `t`.
    pub fn observe(&mut self, env: &Environment, t: f64) -> Result<&OrbitalState> {
        let base = self
            .robot
            .base()
            .expect("the orbital robot has a floating base");
        let s = &mut self.state;
        s.q.copy_from_slice(self.robot.q());
        s.qd.copy_from_slice(self.robot.qd());
        decouple(
            &self.model,
            &mut self.data,
            &mut self.lp,
            s.q.as_slice(),
            None,
            self.ee,
        )
        .map_err(|e| SimError::core(t, e))?;
        set_base_twist(&mut self.lp, &base.pose, &base.twist, s.qd.as_slice());
        s.g_b = base.pose;
        s.v_b = base.twist;
        s.mu = self.lp.mu;
        s.momentum_map = self.lp.momentum_map;
        (self.wrench, self.status) = self.robot.external_wrench(env, t);
        Ok(&self.state)
    }

    /// Runs the OBSW on the last observed state and advances by `dt`.
    pub fn advance(&mut self, env: &Environment, t: f64, dt: f64) -> Result<()> {
        self.obsw
            .command(t, &self.state, &mut self.out)
            .map_err(|e| SimError::core(t, e))?;
        self.act.tau.copy_from_slice(&self.out.tau_hat);
        self.act.vehicle_wrench = self.out.f_b_hat;
        self.robot.advance(&self.act, env, t, dt)
    }

    /// The last observed state.
    pub fn state(&self) -> &OrbitalState {
        &self.state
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
    /// The orbital model (no gravity).
    pub fn model(&self) -> &Model {
        &self.model
    }
}
