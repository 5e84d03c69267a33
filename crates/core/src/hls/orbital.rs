//! The simulated orbital robot shared by every modality: its model (in free fall), the
//! decoupled quantities at the measured joints, and the state reported to the OBSW.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{Error, Result};
use crate::hls::{ObswCommand, OrbitalState, VehicleMeasurement};
use crate::integrate::SpacecraftState;
use crate::lp::{
    decouple_dynamics, project_external_wrench, set_base_twist, set_momentum_map, shape_bias,
    LpData,
};
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Motion, Se3, Vec3};

/// The orbital robot's model and workspaces.
#[derive(Clone, Debug)]
pub(crate) struct OrbitalSim {
    pub model: Model,
    pub data: Data,
    pub lp: LpData,
    pub ee: FrameId,
    pub state: OrbitalState,
    /// Whether the decoupling also computes `Ṁ_b` (Theorem 2 needs it).
    pub needs_dm_b: bool,
    cache: Cache,
}

/// What the decoupling in `lp` was last computed for.
#[derive(Clone, Debug)]
struct Cache {
    valid: bool,
    q: DVector<f64>,
    qd: DVector<f64>,
    vehicle: Option<VehicleMeasurement>,
}

impl OrbitalSim {
    /// Copies the orbital model (gravity removed) and allocates its workspaces.
    pub fn new(orbital: &Model, facility: &Model, ee_frame: &str) -> Result<Self> {
        if !orbital.is_floating() {
            return Err(Error::NeedsFloatingBase("the orbital robot model"));
        }
        if orbital.nq() != facility.nq() {
            return Err(Error::ModelMismatch(
                "the orbital robot and the facility arm have different joint counts",
            ));
        }
        facility.frame_id(ee_frame)?;
        let model = orbital.clone().with_gravity(Vec3::zeros())?;
        let ee = model.frame_id(ee_frame)?;
        let n = model.nq();
        Ok(Self {
            data: Data::new(&model),
            lp: LpData::new(&model)?,
            ee,
            state: OrbitalState::new(n),
            needs_dm_b: false,
            cache: Cache {
                valid: false,
                q: DVector::zeros(n),
                qd: DVector::zeros(n),
                vehicle: None,
            },
            model,
        })
    }

    /// Decouples at `(q, q̇)` unless the last call was for the same inputs; returns whether it
    /// recomputed.
    pub fn decouple_at(
        &mut self,
        q: &[f64],
        qd: &[f64],
        vehicle: Option<&VehicleMeasurement>,
    ) -> Result<bool> {
        let c = &self.cache;
        if c.valid && c.q.as_slice() == q && c.qd.as_slice() == qd && c.vehicle.as_ref() == vehicle
        {
            return Ok(false);
        }
        self.cache.valid = false;
        let dm_qd = if self.needs_dm_b { Some(qd) } else { None };
        decouple_dynamics(&self.model, &mut self.data, &mut self.lp, q, dm_qd)?;
        self.cache.q.copy_from_slice(q);
        self.cache.qd.copy_from_slice(qd);
        self.cache.vehicle = vehicle.copied();
        self.cache.valid = true;
        Ok(true)
    }

    /// Sets the orbital state from a base twist (Assumption 1) and returns it as `(g_b, 𝒥)`;
    /// the caller has checked the inputs.
    pub fn reset_from_twist(
        &mut self,
        q: &[f64],
        qd: &[f64],
        g_b: &Se3,
        v_b: &Motion,
    ) -> Result<SpacecraftState> {
        self.invalidate();
        self.decouple_at(q, qd, None)?;
        set_base_twist(&mut self.lp, g_b, v_b, qd);
        self.snapshot(g_b, q, qd);
        self.invalidate();
        Ok(SpacecraftState {
            g_b: *g_b,
            momentum_map: self.lp.momentum_map,
        })
    }

    /// The orbital state at `(q, q̇)` from the simulated `(g_b, 𝒥)` (eq. 8: `V_b = μ − A_l q̇`).
    pub fn observe_momentum(&mut self, sc: &SpacecraftState, q: &[f64], qd: &[f64]) -> Result<()> {
        if self.decouple_at(q, qd, None)? {
            set_momentum_map(&mut self.lp, &sc.g_b, &sc.momentum_map, qd);
            self.snapshot(&sc.g_b, q, qd);
        }
        Ok(())
    }

    /// The orbital state at `(q, q̇)` from a simulated base pose and twist (Hamel form).
    pub fn observe_twist(&mut self, g_b: &Se3, v_b: &Motion, q: &[f64], qd: &[f64]) -> Result<()> {
        if self.decouple_at(q, qd, None)? {
            set_base_twist(&mut self.lp, g_b, v_b, qd);
            self.snapshot(g_b, q, qd);
        }
        Ok(())
    }

    /// Forgets the cached decoupling (after the spacecraft state changed).
    pub fn invalidate(&mut self) {
        self.cache.valid = false;
    }

    /// Copies the base state from `lp` and the joints into the reported state.
    pub fn snapshot(&mut self, g_b: &Se3, q: &[f64], qd: &[f64]) {
        let s = &mut self.state;
        s.g_b = *g_b;
        s.v_b = self.lp.v_b;
        s.mu = self.lp.mu;
        s.momentum_map = self.lp.momentum_map;
        s.q.copy_from_slice(q);
        s.qd.copy_from_slice(qd);
    }

    /// `q̈*`, `V̇_b*` (into `lp`) for the OBSW command and the external wrench, once the base
    /// state is set in `lp`.
    pub fn accelerations(&mut self, qd: &[f64], c: &ObswCommand, f_e: &Force) {
        shape_bias(&self.model, &mut self.data, &mut self.lp, qd);
        project_external_wrench(
            &self.model,
            &self.data,
            &mut self.lp,
            self.ee,
            f_e,
            c.tau_hat,
            &c.f_b_hat,
        );
    }

    /// `F̂_b + J_bᵀ F_e`, the wrench on the spacecraft in `{B}` (eq. 5), after
    /// [`OrbitalSim::accelerations`].
    pub fn base_wrench(&self, c: &ObswCommand) -> Force {
        c.f_b_hat + self.lp.jt_fe_b
    }
}
