//! The environment at the end-effector: a compliant passive client structure fixed in the lab
//! (inertial) frame, and scripted pushes standing for the paper's manual contacts.
//!
//! Contact is a spring-damper on the penetration of the contact point (a point fixed in the
//! tool frame) into the structure, `f_n = max(0, k δ + c δ̇)`, so the normal force never pulls,
//! with a regularized Coulomb friction `f_t = −μ f_n v_t / √(|v_t|² + v_s²)` opposing the
//! sliding velocity. Pushes are wrenches given in the tool frame, so the same push acts on the
//! facility arm and on the reference orbital robot whatever their base motion.
//!
//! Every wrench returned here is the total external wrench at the tool frame origin, in the
//! tool frame (what the F/T sensor at the flange measures).

use orbhls_core::spatial::Vec3;
use orbhls_core::{Force, Motion, Se3};

/// A passive client structure, fixed in the lab frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Structure {
    /// No structure.
    None,
    /// The half-space behind a plane through `point` with outward unit `normal`.
    Plane {
        /// A point of the surface (lab frame, m).
        point: Vec3,
        /// Outward unit normal (towards free space).
        normal: Vec3,
    },
    /// A box with pose `pose` (lab frame) and half extents `half` along its own axes.
    Box {
        /// Pose of the box centre in the lab frame.
        pose: Se3,
        /// Half extents (m).
        half: Vec3,
    },
}

impl Structure {
    /// Penetration depth `δ > 0` and outward unit normal (lab frame) of a point, if inside.
    pub fn penetration(&self, x: &Vec3) -> Option<(f64, Vec3)> {
        match self {
            Structure::None => None,
            Structure::Plane { point, normal } => {
                let d = (point - x).dot(normal);
                (d > 0.0).then_some((d, *normal))
            }
            Structure::Box { pose, half } => box_penetration(pose, half, x),
        }
    }
}

/// Penetration of a point into a box: the depth below the nearest face and that face's normal.
fn box_penetration(pose: &Se3, half: &Vec3, x: &Vec3) -> Option<(f64, Vec3)> {
    let local = pose.inv_compose(&Se3::from_translation(*x)).trans;
    let mut best: Option<(f64, Vec3)> = None;
    for axis in 0..3 {
        let depth = half[axis] - local[axis].abs();
        if depth <= 0.0 {
            return None;
        }
        if best.is_none_or(|(d, _)| depth < d) {
            let mut n = Vec3::zeros();
            n[axis] = local[axis].signum();
            best = Some((depth, pose.rot * n));
        }
    }
    best
}

/// Parameters of the compliant contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactModel {
    /// Normal stiffness `k` (N/m).
    pub stiffness: f64,
    /// Normal damping `c` (N s/m).
    pub damping: f64,
    /// Coulomb friction coefficient `μ`.
    pub friction: f64,
    /// Regularization velocity `v_s` of the friction (m/s).
    pub slip_velocity: f64,
    /// The contact point in the tool frame (m).
    pub point: Vec3,
}

/// What the environment does at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactStatus {
    /// The contact point is inside the structure.
    pub touching: bool,
    /// A scripted push is active.
    pub pushing: bool,
    /// Penetration depth (m), zero when not touching.
    pub depth: f64,
    /// Normal force (N), never negative.
    pub normal_force: f64,
    /// Velocity of the contact point relative to the structure along the outward normal
    /// (m/s, negative while approaching), zero when not touching.
    pub normal_velocity: f64,
    /// Force part of the total external wrench, in the lab (inertial) frame (N).
    pub force: Vec3,
    /// Power of the total external wrench on the tool, `F_e · V_e` with both at the tool
    /// frame in that frame (W; positive when the environment gives energy to the robot).
    pub power: f64,
}

impl ContactStatus {
    /// True when any external wrench acts.
    pub fn active(&self) -> bool {
        self.touching || self.pushing
    }
}

impl ContactModel {
    /// The contact wrench at the tool (in the tool frame) for the tool pose `g_e` in the lab
    /// and its body twist `v_e`.
    pub fn wrench(&self, s: &Structure, g_e: &Se3, v_e: &Motion) -> (Force, ContactStatus) {
        let x = g_e.act_point(&self.point);
        let Some((depth, n)) = s.penetration(&x) else {
            return (Force::zero(), ContactStatus::default());
        };
        let v = g_e.rot * (v_e.lin + v_e.ang.cross(&self.point));
        let vn = v.dot(&n);
        let f_n = (self.stiffness * depth - self.damping * vn).max(0.0);
        let v_t = v - n * vn;
        let reg = (v_t.norm_squared() + self.slip_velocity * self.slip_velocity).sqrt();
        let f_lab = n * f_n - v_t * (self.friction * f_n / reg);
        let f = g_e.rot.tr_mul(&f_lab);
        let status = ContactStatus {
            touching: true,
            pushing: false,
            depth,
            normal_force: f_n,
            normal_velocity: vn,
            force: f_lab,
            power: 0.0,
        };
        (Force::new(f, self.point.cross(&f)), status)
    }
}

/// The time profile of a push.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    /// `sin(π s)` over the window, `s ∈ [0, 1]`.
    HalfSine,
    /// Constant over the window.
    Constant,
}

/// A scripted push at the tool: a wrench in the tool frame over a time window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// Start time (s).
    pub start: f64,
    /// Duration (s), positive.
    pub duration: f64,
    /// Peak wrench in the tool frame.
    pub peak: Force,
    /// Time profile.
    pub profile: Profile,
}

impl Push {
    /// The push's wrench at `t` (zero outside its window).
    pub fn at(&self, t: f64) -> Force {
        let s = (t - self.start) / self.duration;
        if !(0.0..1.0).contains(&s) {
            return Force::zero();
        }
        match self.profile {
            Profile::HalfSine => self.peak * (std::f64::consts::PI * s).sin(),
            Profile::Constant => self.peak,
        }
    }
    /// True inside the push's window.
    pub fn active(&self, t: f64) -> bool {
        (self.start..self.start + self.duration).contains(&t)
    }
}

/// The client structure, its contact model and the pushes.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The structure.
    pub structure: Structure,
    /// Its contact model.
    pub contact: ContactModel,
    /// The scripted pushes.
    pub pushes: Vec<Push>,
}

impl Environment {
    /// The total external wrench at the tool (tool frame) at time `t`, for the tool pose in
    /// the lab and its body twist; the status carries its force in the lab and its power.
    pub fn wrench(&self, t: f64, g_e: &Se3, v_e: &Motion) -> (Force, ContactStatus) {
        let (mut w, mut status) = self.contact.wrench(&self.structure, g_e, v_e);
        for p in &self.pushes {
            if p.active(t) {
                w += p.at(t);
                status.pushing = true;
            }
        }
        if status.active() {
            status.force = g_e.rot * w.lin;
            status.power = v_e.dot(&w);
        }
        (w, status)
    }

    /// True when the environment may act on the tool at `t` (a structure, or a push active
    /// at `t`); otherwise its wrench is zero wherever the tool is.
    pub fn acts_at(&self, t: f64) -> bool {
        self.has_structure() || self.pushes.iter().any(|p| p.active(t))
    }

    /// True when the environment can only act through pushes at `t` (no structure).
    pub fn has_structure(&self) -> bool {
        self.structure != Structure::None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ContactModel {
        ContactModel {
            stiffness: 5e3,
            damping: 40.0,
            friction: 0.4,
            slip_velocity: 1e-3,
            point: Vec3::new(0.0, 0.0, 0.05),
        }
    }

    fn plane() -> Structure {
        Structure::Plane {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        }
    }

    #[test]
    fn normal_force_never_pulls_even_when_separating_fast() {
        let m = model();
        // Tool 1 mm inside, moving out at 1 m/s: the damper alone would pull with 40 N.
        let g = Se3::from_translation(Vec3::new(0.0, 0.0, -0.051));
        let v = Motion::new(Vec3::new(0.0, 0.0, 1.0), Vec3::zeros());
        let (w, s) = m.wrench(&plane(), &g, &v);
        assert!(s.touching);
        assert_eq!(s.normal_force, 0.0);
        assert_eq!(w, Force::zero());
    }

    #[test]
    fn friction_opposes_sliding_and_is_bounded_by_coulomb() {
        let m = model();
        let g = Se3::from_translation(Vec3::new(0.0, 0.0, -0.052));
        let v = Motion::new(Vec3::new(0.3, -0.4, 0.0), Vec3::zeros());
        let (w, s) = m.wrench(&plane(), &g, &v);
        let f_t = Vec3::new(w.lin.x, w.lin.y, 0.0);
        assert!((s.normal_force - 10.0).abs() < 1e-9, "{}", s.normal_force);
        assert!(f_t.dot(&v.lin) < 0.0);
        assert!(f_t.norm() <= m.friction * s.normal_force);
        assert!(f_t.norm() > 0.99 * m.friction * s.normal_force);
        // The moment is that of the force at the contact point.
        assert!((w.ang - m.point.cross(&w.lin)).norm() < 1e-12);
    }

    #[test]
    fn box_normal_is_nearest_face() {
        let b = Structure::Box {
            pose: Se3::from_translation(Vec3::new(1.0, 0.0, 0.0)),
            half: Vec3::new(0.1, 0.2, 0.3),
        };
        let (d, n) = b.penetration(&Vec3::new(0.92, 0.05, 0.0)).unwrap();
        assert!((d - 0.02).abs() < 1e-12 && (n + Vec3::x()).norm() < 1e-12);
        assert!(b.penetration(&Vec3::new(0.85, 0.0, 0.0)).is_none());
    }

    #[test]
    fn half_sine_push_peaks_mid_window_and_vanishes_outside() {
        let p = Push {
            start: 1.0,
            duration: 0.5,
            peak: Force::new(Vec3::new(0.0, 0.0, 10.0), Vec3::zeros()),
            profile: Profile::HalfSine,
        };
        assert!((p.at(1.25).lin.z - 10.0).abs() < 1e-12);
        assert_eq!(p.at(0.99), Force::zero());
        assert_eq!(p.at(1.5), Force::zero());
    }
}
