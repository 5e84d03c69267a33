//! The fixed-base OGFM side shared by M1 and the baselines: Theorem 1, eq. (13).

use crate::algorithms::kinematics::local_poses;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::hls::orbital::OrbitalSim;
use crate::hls::Measurement;
use crate::maps::theorem1_fixed_after_poses;
use crate::model::{FrameId, Model};

/// A fixed-base facility arm with its workspace.
#[derive(Clone, Debug)]
pub(crate) struct FixedFacility {
    pub model: Model,
    data: Data,
    ee: FrameId,
    /// The arm has the orbital arm's kinematics: its poses are the orbital robot's.
    shared_kinematics: bool,
}

impl FixedFacility {
    pub fn new(ogfm: &Model, orbital: &Model, ee_frame: &str, what: &'static str) -> Result<Self> {
        if ogfm.is_floating() {
            return Err(Error::NeedsFixedBase(what));
        }
        Ok(Self {
            ee: ogfm.frame_id(ee_frame)?,
            data: Data::new(ogfm),
            shared_kinematics: orbital.same_kinematics(ogfm),
            model: ogfm.clone(),
        })
    }

    /// Theorem 1 (eq. 13) at the measurement, after the orbital robot's accelerations.
    pub fn torques(&mut self, orb: &OrbitalSim, m: &Measurement, tau: &mut [f64]) {
        if self.shared_kinematics {
            self.data.li_m_i.copy_from_slice(&orb.data.li_m_i);
        } else {
            local_poses(&self.model, &mut self.data, m.q);
        }
        let qdd = orb.lp.qdd.as_slice();
        theorem1_fixed_after_poses(&self.model, &mut self.data, m.qd, qdd, &m.f_e, self.ee, tau);
    }
}
