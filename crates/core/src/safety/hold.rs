//! The safe command of a latched fault: a gravity hold with damping for the arm, the last valid
//! pose for a position-controlled vehicle, the gravity wrench minus damping for a
//! wrench-controlled one.

use nalgebra::DVector;

use crate::algorithms::{crba, generalized_gravity};
use crate::data::Data;
use crate::hls::{FacilityCommand, Measurement};
use crate::model::Model;
use crate::spatial::{Force, Motion, Se3};

/// The facility model and workspace of the safe hold.
#[derive(Clone, Debug)]
pub(super) struct SafeHold {
    facility: Model,
    data: Data,
    pub damping: DVector<f64>,
    vehicle_damping: [f64; 2],
    /// The control period of the last supervised step (s): it bounds the joint damping.
    pub dt: Option<f64>,
}

impl SafeHold {
    pub fn new(facility: &Model, damping: DVector<f64>, vehicle_damping: [f64; 2]) -> Self {
        Self {
            data: Data::new(facility),
            facility: facility.clone(),
            damping,
            vehicle_damping,
            dt: None,
        }
    }

    /// The safe command for the measurement `m` into `out`: `τ = g(q) − D q̇` clamped to
    /// `effort` (zero torque when `q` is not usable), with each `D_i` at most
    /// `M_ii(q) / (2 dt)` once the control period `dt` is known: the damping acts on a
    /// measured velocity held over the period, `Δq̇_i ≈ −(D_i dt / M_ii) q̇_i`, which past
    /// `D_i dt / M_ii = 2` reverses and grows the velocity (a light wrist joint at 1 kHz
    /// reaches it with a few N m s/rad); the bound removes at most half of it per period;
    /// a vehicle holds `hold_pose` with zero
    /// twist; a wrench-controlled vehicle (`setpoints` false) gets its gravity wrench minus
    /// damping on the measured twist.
    pub fn command(
        &mut self,
        m: &Measurement,
        hold_pose: Option<Se3>,
        effort: &DVector<f64>,
        setpoints: bool,
        out: &mut FacilityCommand,
    ) {
        let n = effort.len();
        let vehicle = self.facility.is_floating();
        out.tau.fill(0.0);
        out.vehicle_wrench = Force::zero();
        out.vehicle_twist = Motion::zero();
        out.vehicle_pose = hold_pose.unwrap_or_else(Se3::identity);
        let q_ok = m.q.len() == n && m.q.iter().all(|q| q.is_finite());
        if !q_ok {
            return;
        }
        let base = if vehicle {
            m.vehicle
                .map(|v| v.pose)
                .filter(|p| p.is_finite())
                .or(hold_pose)
                .unwrap_or_else(Se3::identity)
        } else {
            Se3::identity()
        };
        if generalized_gravity(&self.facility, &mut self.data, &base, m.q).is_err() {
            return;
        }
        let dt = self.dt.filter(|dt| *dt > 0.0 && dt.is_finite());
        let bounded = dt.is_some() && crba(&self.facility, &mut self.data, m.q).is_ok();
        let g = self.data.g.as_slice();
        let off = self.facility.base_dofs();
        let qd_ok = m.qd.len() == n;
        for i in 0..n {
            let qd = if qd_ok && m.qd[i].is_finite() {
                m.qd[i]
            } else {
                0.0
            };
            let d = match (bounded, dt) {
                (true, Some(dt)) => {
                    self.damping[i].min(self.data.m[(off + i, off + i)] / (2.0 * dt))
                }
                _ => self.damping[i],
            };
            let tau = g[off + i] - d * qd;
            let e = effort[i];
            out.tau[i] = if tau.is_finite() {
                tau.clamp(-e, e)
            } else {
                0.0
            };
        }
        if vehicle && !setpoints {
            let mut w = Force::from_slice(&g[..6]);
            if let Some(v) = m.vehicle.filter(|v| v.twist.is_finite()) {
                let [dl, da] = self.vehicle_damping;
                w -= Force::new(v.twist.lin * dl, v.twist.ang * da);
            }
            if w.is_finite() {
                out.vehicle_wrench = w;
            }
        }
    }
}
