//! The 3D scene of the log, `foxglove.SceneUpdate` messages for the Foxglove app's 3D panel:
//! every entity is attached to a frame of `/tf` (`frame_locked`), so that its geometry is
//! sent rarely and its motion comes from `/tf`.
//!
//! - [`SCENE_TOPIC`] (`/scene`): the geometry, at `t = 0` and then every second of simulated
//!   time (a view that joins a live run late gets it within a second): the HLS's orbital
//!   robot (`hls/LINK`), the reference robot as a translucent ghost in the same place
//!   (`reference/LINK`) and the facility arm (`facility/LINK`), one entity per URDF link
//!   (a link by its visual geometry, else its collision geometry, else capsules between its
//!   frame and its child links' frames); the spacecraft as the box of its inertia
//!   (`hls/spacecraft`, `reference/spacecraft`), translucent, so that what lies inside it
//!   (the facility arm's base) shows; the vehicle of a vehicle facility (`vehicle`, on the
//!   facility's root frame: the impedance vehicle as the box of the
//!   inertia of `facility.vehicle_body`, the admittance vehicle as a flange disc, 0.25 m
//!   across and 0.05 m thick, under the arm's base); and the client structure of
//!   `[contact]` (`client`, frame `world`: a box as given, a plane as a 1.5 m square plate
//!   1 cm thick behind its surface, centred on the projection of the spacecraft's initial
//!   position `orbital.base_xyz`).
//! - [`WRENCHES_TOPIC`] (`/scene/wrenches`): the contact points and the contact and F/T
//!   wrenches as arrows, with every `/tf`: [`FORCE_SCALE`] m per N, [`MOMENT_SCALE`] m per
//!   N m, no arrow below the F/T sensor's contact thresholds.

mod links;
mod primitives;
mod robot;
mod wrenches;

use super::safety_state::SafetyGauge;
use std::path::Path;

use foxglove::messages::{SceneEntity, SceneUpdate, Timestamp};
use nalgebra::{Matrix3, Vector3};
use orbhls_core::Se3;

use crate::error::{Result, SimError};
use crate::log::messages::{Contact, Measurement};
use crate::scenario::config::{FacilityKind, StructureKind};
use crate::scenario::Scenario;
use links::{Inertial, Link};
use robot::Style;
use wrenches::Wrenches;
pub use wrenches::{FORCE_SCALE, MOMENT_SCALE};

/// The channel of the scene's geometry.
pub const SCENE_TOPIC: &str = "/scene";

/// The channel of the contact points and wrenches.
pub const WRENCHES_TOPIC: &str = "/scene/wrenches";

// The capsules' radii (m): the HLS's orbital robot about half the LWR-4's link radius, the
// facility arm inside it where the two coincide (as they do on a vehicle facility), the ghost
// around both, so that where the HLS's robot leaves the reference's it shows.
const HLS: Style = Style {
    color: [0.25, 0.5, 0.85, 1.0],
    body: [0.85, 0.7, 0.3, 0.3],
    radius: 0.035,
    own_colors: true,
    override_mesh: false,
};
const REFERENCE: Style = Style {
    color: [0.85, 0.85, 0.85, 0.3],
    body: [0.85, 0.85, 0.85, 0.15],
    radius: 0.045,
    own_colors: false,
    override_mesh: true,
};
const FACILITY: Style = Style {
    color: [0.95, 0.55, 0.15, 1.0],
    body: [0.5, 0.5, 0.55, 1.0],
    radius: 0.03,
    own_colors: true,
    override_mesh: false,
};
const CLIENT: [f64; 4] = [0.4, 0.75, 0.45, 0.5];
/// The side and thickness of a client plane's plate (m).
const PLATE: (f64, f64) = (1.5, 0.01);
/// The admittance vehicle's flange disc: diameter and thickness (m).
const FLANGE: (f64, f64) = (0.25, 0.05);

/// The scene of a run: its geometry, built once, and its wrenches, updated in place.
#[derive(Clone, Debug)]
pub struct Scene {
    update: SceneUpdate,
    wrenches: Wrenches,
    gauge: SafetyGauge,
}

fn links_of(file: &str, key: &str, path: &Path) -> Result<Vec<Link>> {
    links::read(path).map_err(|e| SimError::config(file, format!("`{key}`: {e}")))
}

impl Scene {
    /// The scene of scenario `s`: its URDFs read again for their geometry.
    pub fn of(s: &Scenario) -> Result<Self> {
        let c = &s.config;
        let file = s.path.display().to_string();
        let dir = s.path.parent().unwrap_or(Path::new("."));
        let spacecraft = s.orbital.body_names()[0].clone();
        let orbital = match (&c.orbital.urdf, &c.orbital.arm_urdf) {
            (Some(urdf), _) => links_of(&file, "orbital.urdf", &dir.join(urdf))?,
            (None, Some(arm)) => {
                let arm = links_of(&file, "orbital.arm_urdf", &dir.join(arm))?;
                let o = &c.orbital;
                let inertia = o.inertia.unwrap_or_default();
                let body = Link {
                    name: spacecraft.clone(),
                    visuals: Vec::new(),
                    collisions: Vec::new(),
                    inertial: Some(Inertial {
                        mass: o.mass.unwrap_or(0.0),
                        frame: Se3::from_translation(Vector3::from(o.com.unwrap_or_default())),
                        inertia: Matrix3::from_fn(|i, j| inertia[i][j]),
                    }),
                    children: vec![Vector3::from(o.mount_xyz.unwrap_or_default())],
                };
                std::iter::once(body).chain(arm).collect()
            }
            (None, None) => Vec::new(),
        };
        let arm = links_of(&file, "facility.arm_urdf", &dir.join(&c.facility.arm_urdf))?;
        let mut entities = Vec::new();
        let sc = Some(spacecraft.as_str());
        robot::entities("hls", &orbital, sc, &HLS, &mut entities);
        robot::entities("reference", &orbital, sc, &REFERENCE, &mut entities);
        robot::entities("facility", &arm, None, &FACILITY, &mut entities);
        let root = format!("facility/{}", s.facility.body_names()[0]);
        entities.extend(vehicle(s, root));
        entities.extend(client(s));
        let sensors = &c.sensors;
        Ok(Self {
            update: SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
            wrenches: Wrenches::new(
                &c.orbital.ee_frame,
                c.contact.tool_point,
                (sensors.ft_force_threshold, sensors.ft_torque_threshold),
            ),
            gauge: SafetyGauge::of(s),
        })
    }

    /// The supervisor's limits and what the periods used of them, for `/safety/state`.
    pub(crate) fn gauge(&mut self) -> &mut SafetyGauge {
        &mut self.gauge
    }

    /// The geometry stamped `ts`.
    pub(crate) fn geometry(&mut self, ts: Timestamp) -> &SceneUpdate {
        for e in self.update.entities.iter_mut() {
            e.timestamp = Some(ts);
        }
        &self.update
    }

    /// The wrenches of a period stamped `ts`.
    pub(crate) fn wrenches(
        &mut self,
        ts: Timestamp,
        contact: &Contact,
        measurement: &Measurement,
    ) -> &SceneUpdate {
        self.wrenches.update(ts, contact, measurement)
    }

    /// Number of entities of the geometry.
    pub fn len(&self) -> usize {
        self.update.entities.len()
    }

    /// True when the geometry has no entity.
    pub fn is_empty(&self) -> bool {
        self.update.entities.is_empty()
    }
}

/// The vehicle of a vehicle facility, on the facility's root frame `root`.
fn vehicle(s: &Scenario, root: String) -> Option<SceneEntity> {
    let mut e = robot::entity("vehicle".into(), root);
    match s.config.facility.kind {
        FacilityKind::FixedBase => return None,
        FacilityKind::ImpedanceVehicle => {
            let b = &s.config.facility.vehicle_body;
            let i = Inertial {
                mass: b.mass,
                frame: Se3::from_translation(Vector3::from(b.com)),
                inertia: Matrix3::from_diagonal(&Vector3::from(b.inertia)),
            };
            primitives::body_box(&mut e, &i, FACILITY.body);
        }
        FacilityKind::AdmittanceVehicle => {
            let (d, h) = FLANGE;
            let s = links::Shape {
                origin: Se3::from_translation(Vector3::new(0.0, 0.0, -h / 2.0)),
                geometry: links::Geometry::Cylinder {
                    radius: d / 2.0,
                    length: h,
                },
                rgba: None,
            };
            primitives::shape(&mut e, &s, FACILITY.body, false, false);
        }
    }
    Some(e)
}

/// The client structure of `[contact]`, in the frame `world`.
fn client(s: &Scenario) -> Option<SceneEntity> {
    let c = &s.config.contact;
    let (origin, size) = match c.structure {
        StructureKind::None => return None,
        StructureKind::Box => (
            Se3::from_xyz_rpy(c.center, c.rpy),
            c.half_extents.map(|h| 2.0 * h),
        ),
        StructureKind::Plane => {
            let n = Vector3::from(c.normal).normalize();
            let (side, thick) = PLATE;
            let z = primitives::z_to(&n);
            let p = Vector3::from(c.point);
            let base = Vector3::from(s.config.orbital.base_xyz);
            let at = base - n * (n.dot(&(base - p)) + thick / 2.0);
            (Se3::new(z, at), [side, side, thick])
        }
    };
    let mut e = robot::entity("client".into(), "world".into());
    let shape = links::Shape {
        origin,
        geometry: links::Geometry::Box(size),
        rgba: None,
    };
    primitives::shape(&mut e, &shape, CLIENT, false, false);
    Some(e)
}
