//! The wrenches as arrows, one `foxglove.SceneUpdate` per `/tf` message: the contact point
//! (a sphere at `contact.tool_point` in the tool frame, red while the contact is active), the
//! true contact wrench of the facility and of the reference (its force from the contact
//! point, its moment from the tool frame's origin, where the wrench is reduced) and the F/T
//! sensor's measured wrench (from the tool frame's origin, thinner). Every entity is attached
//! to a tool frame of `/tf` (`frame_locked`), its arrow along the vector in that frame.
//!
//! Scale: [`FORCE_SCALE`] m per N and [`MOMENT_SCALE`] m per N m, the arrow's length
//! `shaft_length + head_length` (head a quarter of it); a vector below the F/T sensor's
//! contact thresholds (`sensors.ft_force_threshold`, `sensors.ft_torque_threshold`) has no
//! arrow (an entity without primitives). The message is built in place: after the first,
//! an update allocates nothing.

use foxglove::messages::{
    ArrowPrimitive, Pose, Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector3 as FoxVector3,
};
use nalgebra::{UnitQuaternion, Vector3};

use super::primitives::color;
use super::robot::entity;
use crate::log::messages::{Contact, Measurement};

/// Arrow length per newton (m/N): 10 N is 0.1 m.
pub const FORCE_SCALE: f64 = 0.01;

/// Arrow length per newton metre (m/(N m)): 1 N m is 0.1 m.
pub const MOMENT_SCALE: f64 = 0.1;

const CONTACT_RADIUS: f64 = 0.012;
const CONTACT_SHAFT: f64 = 0.012;
const FT_SHAFT: f64 = 0.006;
const ACTIVE: [f64; 4] = [0.9, 0.1, 0.1, 1.0];
const IDLE: [f64; 4] = [0.6, 0.6, 0.6, 1.0];
const FORCE: [f64; 4] = [0.9, 0.15, 0.15, 1.0];
const MOMENT: [f64; 4] = [0.75, 0.2, 0.85, 1.0];
const FT_FORCE: [f64; 4] = [0.1, 0.75, 0.2, 1.0];
const FT_MOMENT: [f64; 4] = [0.1, 0.6, 0.8, 1.0];
/// The reference's colours: translucent.
const GHOST_ALPHA: f64 = 0.4;

/// The entities, in the order of [`Wrenches::update`].
const FACILITY_POINT: usize = 0;
const REFERENCE_POINT: usize = 1;

fn ghost(mut c: [f64; 4]) -> [f64; 4] {
    c[3] = GHOST_ALPHA;
    c
}

/// One arrow's entity: where it starts, its scale, threshold and look.
#[derive(Clone, Copy, Debug)]
struct Arrow {
    from: Vector3<f64>,
    scale: f64,
    threshold: f64,
    shaft: f64,
    color: [f64; 4],
}

/// The scene's `/scene/wrenches` message, built in place.
#[derive(Clone, Debug)]
pub(crate) struct Wrenches {
    update: SceneUpdate,
    arrows: [Arrow; 6],
}

impl Wrenches {
    /// The entities on the tool frames `facility/{ee}` and `reference/{ee}`, the contact
    /// point `point` in the tool frame, the F/T thresholds (N, N m).
    pub(crate) fn new(ee: &str, point: [f64; 3], thresholds: (f64, f64)) -> Self {
        let (fac, refr) = (format!("facility/{ee}"), format!("reference/{ee}"));
        let point = Vector3::from(point);
        let zero = Vector3::zeros();
        let (f, n) = thresholds;
        let a = |from, scale, threshold, shaft, color| Arrow {
            from,
            scale,
            threshold,
            shaft,
            color,
        };
        let arrows = [
            a(point, FORCE_SCALE, f, CONTACT_SHAFT, FORCE),
            a(zero, MOMENT_SCALE, n, CONTACT_SHAFT, MOMENT),
            a(zero, FORCE_SCALE, f, FT_SHAFT, FT_FORCE),
            a(zero, MOMENT_SCALE, n, FT_SHAFT, FT_MOMENT),
            a(point, FORCE_SCALE, f, CONTACT_SHAFT, ghost(FORCE)),
            a(zero, MOMENT_SCALE, n, CONTACT_SHAFT, ghost(MOMENT)),
        ];
        let ids = [
            ("facility/contact_point", &fac),
            ("reference/contact_point", &refr),
            ("facility/contact_force", &fac),
            ("facility/contact_moment", &fac),
            ("facility/ft_force", &fac),
            ("facility/ft_moment", &fac),
            ("reference/contact_force", &refr),
            ("reference/contact_moment", &refr),
        ];
        let mut entities: Vec<SceneEntity> = ids
            .iter()
            .map(|(id, frame)| {
                let mut e = entity(id.to_string(), frame.to_string());
                e.arrows.reserve(1);
                e
            })
            .collect();
        for i in [FACILITY_POINT, REFERENCE_POINT] {
            super::primitives::ball(&mut entities[i], &point, CONTACT_RADIUS, IDLE);
        }
        Self {
            update: SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
            arrows,
        }
    }

    /// The message of a period: its contact and measurement, stamped `ts`.
    pub(crate) fn update(
        &mut self,
        ts: Timestamp,
        contact: &Contact,
        measurement: &Measurement,
    ) -> &SceneUpdate {
        let (fac, refr) = (&contact.facility, &contact.reference);
        let vectors = [
            &fac.wrench[..3],
            &fac.wrench[3..],
            &measurement.f_e[..3],
            &measurement.f_e[3..],
            &refr.wrench[..3],
            &refr.wrench[3..],
        ];
        let entities = &mut self.update.entities;
        for e in entities.iter_mut() {
            e.timestamp = Some(ts);
        }
        for (i, active) in [(FACILITY_POINT, fac.active), (REFERENCE_POINT, refr.active)] {
            let mut c = if active { ACTIVE } else { IDLE };
            if i == REFERENCE_POINT {
                c = ghost(c);
            }
            if let Some(s) = entities[i].spheres.first_mut() {
                s.color = Some(color(c));
            }
        }
        for ((e, a), v) in entities[2..].iter_mut().zip(&self.arrows).zip(vectors) {
            e.arrows.clear();
            if let Some(arrow) = arrow(a, &Vector3::new(v[0], v[1], v[2])) {
                e.arrows.push(arrow);
            }
        }
        &self.update
    }
}

/// The arrow of `v`: along `v` from `a.from`, `|v| a.scale` long; none below the threshold.
fn arrow(a: &Arrow, v: &Vector3<f64>) -> Option<ArrowPrimitive> {
    let n = v.norm();
    if !(n >= a.threshold && n > 0.0) {
        return None;
    }
    let d = v / n;
    let q = UnitQuaternion::rotation_between(&Vector3::x(), &d).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    });
    let length = n * a.scale;
    Some(ArrowPrimitive {
        pose: Some(Pose {
            position: Some(FoxVector3 {
                x: a.from.x,
                y: a.from.y,
                z: a.from.z,
            }),
            orientation: Some(Quaternion {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            }),
        }),
        shaft_length: 0.75 * length,
        shaft_diameter: a.shaft,
        head_length: 0.25 * length,
        head_diameter: 2.5 * a.shaft,
        color: Some(color(a.color)),
    })
}
