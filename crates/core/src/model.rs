//! The kinematic tree: an immutable [`Model`] and the [`ModelBuilder`] that makes one.
//!
//! Bodies are numbered in topological order, body 0 being the root (the fixed base, or the
//! floating spacecraft / vehicle body `{B}`). Body `i ≥ 1` is moved by one single-degree-of-
//! freedom joint whose coordinate is `q[i − 1]`. Fixed joints are merged into their parent
//! body: their inertia is added to it and their frame is kept as a named [`Frame`].
//!
//! Generalized velocities: `v = q̇` for a fixed base, `v = [V_b; q̇]` for a floating base, with
//! `V_b` the base body twist, linear first, in `{B}` (NOTES.md).

use crate::error::{Error, Result};
use crate::joint_shape::JointShape;
use crate::spatial::{Force, Inertia, Mat3, Motion, Se3, Vec3};

/// The motion a joint allows, about or along a unit axis in the joint frame.
///
/// A revolute joint about a coordinate axis `±e_k` behind a pure-translation placement is
/// recognized by the builder, and the recursive passes then use sparse formulas for its pose
/// (no Rodrigues formula, four products per rotated 3-vector instead of nine).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Revolute about a unit axis `a`: motion subspace `S = [0; a]`.
    Revolute {
        /// Unit axis in the joint frame.
        axis: Vec3,
    },
    /// Prismatic along a unit axis `a`: motion subspace `S = [a; 0]`.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vec3,
    },
}

impl JointKind {
    /// The motion subspace `S` (a unit twist in the body frame).
    #[inline]
    pub fn subspace(&self) -> Motion {
        match self {
            JointKind::Revolute { axis } => Motion::new(Vec3::zeros(), *axis),
            JointKind::Prismatic { axis } => Motion::new(*axis, Vec3::zeros()),
        }
    }

    /// `S q̇`, the joint's contribution to the body twist.
    #[inline]
    pub fn motion(&self, qd: f64) -> Motion {
        match self {
            JointKind::Revolute { axis } => Motion::new(Vec3::zeros(), axis * qd),
            JointKind::Prismatic { axis } => Motion::new(axis * qd, Vec3::zeros()),
        }
    }

    /// `V × S q̇` (the velocity-product acceleration), without the products by zero.
    #[inline]
    pub fn velocity_product(&self, v: &Motion, qd: f64) -> Motion {
        match self {
            JointKind::Revolute { axis } => {
                let w = axis * qd;
                Motion::new(v.lin.cross(&w), v.ang.cross(&w))
            }
            JointKind::Prismatic { axis } => Motion::new(v.ang.cross(&(axis * qd)), Vec3::zeros()),
        }
    }

    /// `Sᵀ F`, the wrench's component along the joint.
    #[inline]
    pub fn project(&self, f: &Force) -> f64 {
        match self {
            JointKind::Revolute { axis } => axis.dot(&f.ang),
            JointKind::Prismatic { axis } => axis.dot(&f.lin),
        }
    }

    /// The joint's displacement `exp(S q)` from the joint frame to the body frame.
    #[inline]
    pub fn transform(&self, q: f64) -> Se3 {
        match self {
            JointKind::Revolute { axis } => Se3::new(axis_rotation(axis, q), Vec3::zeros()),
            JointKind::Prismatic { axis } => Se3::from_translation(axis * q),
        }
    }
}

/// Rotation by angle `q` about the unit axis `a`: `R = c 1 + s â + (1 − c) a aᵀ` (Rodrigues),
/// written out so that no matrix product is formed.
#[inline]
fn axis_rotation(a: &Vec3, q: f64) -> Mat3 {
    let (s, c) = crate::sincos::sin_cos(q);
    let t = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Mat3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// Joint limits as given in the URDF; `±∞` where none is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
    /// Effort limit (N m or N).
    pub effort: f64,
}

impl Default for JointLimits {
    fn default() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

/// Index of a named frame in [`Model::frames`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

/// A named frame rigidly attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The frame's name (a URDF link name, or a name given to the builder).
    pub name: String,
    /// The body it is attached to.
    pub body: usize,
    /// Its pose in the body frame.
    pub placement: Se3,
}

/// How the root body is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Root {
    /// The root is the world (a fixed-base manipulator).
    Fixed,
    /// The root is a free rigid body with pose `g_b ∈ SE(3)` (orbital robot, vehicle).
    Floating,
}

/// An immutable kinematic tree with inertias, limits and named frames.
///
/// Made by [`ModelBuilder`] (or the URDF loader); its fields are public for reading. Changing
/// `joints` or `placements` afterwards is not supported: the builder derives the sparse pose
/// forms of the recursive passes from them.
#[derive(Clone, Debug)]
pub struct Model {
    /// The robot's name.
    pub name: String,
    /// Fixed or floating root.
    pub root: Root,
    /// Gravity in the world frame (m/s²).
    pub gravity: Vec3,
    /// Parent body of each body (`parents[0] = 0`, unused).
    pub parents: Vec<usize>,
    /// Pose of each body's joint frame in its parent body (`placements[0]` unused).
    pub placements: Vec<Se3>,
    /// The joint moving each body (`joints[0]` unused).
    pub joints: Vec<JointKind>,
    /// Spatial inertia of each body in its own frame, merged fixed links included.
    pub inertias: Vec<Inertia>,
    /// Name of each body (its URDF link).
    pub body_names: Vec<String>,
    /// Name of each movable joint, in the order of `q`.
    pub joint_names: Vec<String>,
    /// Limits of each movable joint, in the order of `q`.
    pub limits: Vec<JointLimits>,
    /// Named frames: every link under its own name, plus extra frames.
    pub frames: Vec<Frame>,
    /// Sparse form of each body's parent-relative pose, derived from `joints` and
    /// `placements` by the builder (`shapes[0]` unused).
    pub(crate) shapes: Vec<JointShape>,
}

impl Model {
    /// Number of bodies, the root included.
    #[inline]
    pub fn nbodies(&self) -> usize {
        self.parents.len()
    }
    /// Number of joint coordinates `n`.
    #[inline]
    pub fn nq(&self) -> usize {
        self.parents.len() - 1
    }
    /// Number of generalized velocities: `n` (fixed base) or `6 + n` (floating base).
    #[inline]
    pub fn nv(&self) -> usize {
        self.nq() + self.base_dofs()
    }
    /// 6 for a floating base, 0 for a fixed one.
    #[inline]
    pub fn base_dofs(&self) -> usize {
        match self.root {
            Root::Fixed => 0,
            Root::Floating => 6,
        }
    }
    /// True for a floating base.
    #[inline]
    pub fn is_floating(&self) -> bool {
        self.root == Root::Floating
    }
    /// Index in `v` of the joint moving body `i ≥ 1`.
    #[inline]
    pub fn v_index(&self, body: usize) -> usize {
        self.base_dofs() + body - 1
    }
    /// Pose of body `i ≥ 1` in its parent at joint coordinate `q`:
    /// `X_T(i) ∘ exp(S_i q)`, without the products that are known to be trivial (a revolute
    /// joint does not translate, a prismatic one does not rotate, most placements are pure
    /// translations).
    #[inline(always)]
    pub fn joint_pose(&self, i: usize, q: f64) -> Se3 {
        match self.shapes[i].pose(&self.placements[i], q) {
            Some(pose) => pose,
            None => self.general_joint_pose(i, q),
        }
    }
    /// [`Model::joint_pose`] by the dense formulas.
    fn general_joint_pose(&self, i: usize, q: f64) -> Se3 {
        let x = &self.placements[i];
        let pure_translation = x.rot == Mat3::identity();
        match &self.joints[i] {
            JointKind::Revolute { axis } => {
                let r = axis_rotation(axis, q);
                Se3::new(if pure_translation { r } else { x.rot * r }, x.trans)
            }
            JointKind::Prismatic { axis } => {
                let d = if pure_translation {
                    axis * q
                } else {
                    x.rot * (axis * q)
                };
                Se3::new(x.rot, x.trans + d)
            }
        }
    }
    /// The frame with this name.
    pub fn frame_id(&self, name: &str) -> Result<FrameId> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .map(FrameId)
            .ok_or_else(|| Error::UnknownName {
                kind: "frame",
                name: name.to_string(),
            })
    }
    /// The index in `q` of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joint_names
            .iter()
            .position(|j| j == name)
            .ok_or_else(|| Error::UnknownName {
                kind: "joint",
                name: name.to_string(),
            })
    }
    /// True when `other` has the same joints, in the same tree, at the same placements (its
    /// inertias may differ): then both share every parent-relative pose at the same `q`.
    pub fn same_kinematics(&self, other: &Model) -> bool {
        self.parents == other.parents
            && self.joints[1..] == other.joints[1..]
            && self.placements[1..] == other.placements[1..]
    }
    /// Total mass of the robot.
    pub fn total_mass(&self) -> f64 {
        self.inertias.iter().map(|i| i.mass).sum()
    }
    /// A copy with the gravity vector replaced.
    pub fn with_gravity(mut self, gravity: Vec3) -> Self {
        self.gravity = gravity;
        self
    }
}

/// Builds a [`Model`] in code; the URDF loader uses it too.
///
/// Parents are named by link (frame) name, so a joint may hang from a fixed link: its
/// placement is then composed with that link's frame.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
}

impl ModelBuilder {
    /// A tree with only the root body `root_link`. For a fixed base the root's inertia is
    /// kept but plays no role in the dynamics.
    pub fn new(name: &str, root_link: &str, root: Root, root_inertia: Inertia) -> Result<Self> {
        check_inertia(root_link, &root_inertia, root == Root::Floating)?;
        Ok(Self {
            model: Model {
                name: name.to_string(),
                root,
                gravity: Vec3::new(0.0, 0.0, -9.81),
                parents: vec![0],
                placements: vec![Se3::identity()],
                joints: vec![JointKind::Revolute { axis: Vec3::z() }],
                inertias: vec![root_inertia],
                body_names: vec![root_link.to_string()],
                joint_names: Vec::new(),
                limits: Vec::new(),
                shapes: vec![JointShape::General],
                frames: vec![Frame {
                    name: root_link.to_string(),
                    body: 0,
                    placement: Se3::identity(),
                }],
            },
        })
    }

    /// Sets the gravity vector (world frame).
    pub fn gravity(&mut self, g: Vec3) -> Result<&mut Self> {
        if !g.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFiniteModel {
                element: "model",
                name: self.model.name.clone(),
                field: "gravity",
            });
        }
        self.model.gravity = g;
        Ok(self)
    }

    fn parent_frame(&self, parent: &str) -> Result<(usize, Se3)> {
        let f = self
            .model
            .frames
            .iter()
            .find(|f| f.name == parent)
            .ok_or_else(|| Error::UnknownName {
                kind: "link",
                name: parent.to_string(),
            })?;
        Ok((f.body, f.placement))
    }

    fn check_new_names(&self, joint: &str, link: &str) -> Result<()> {
        if self.model.frames.iter().any(|f| f.name == link) {
            return Err(Error::DuplicateName(link.to_string()));
        }
        if self.model.joint_names.iter().any(|j| j == joint) {
            return Err(Error::DuplicateName(joint.to_string()));
        }
        Ok(())
    }

    /// Adds a body `link` moved by a revolute or prismatic joint from the link `parent`.
    /// `origin` is the joint frame in the parent link's frame; `kind`'s axis is normalized.
    #[allow(clippy::too_many_arguments)]
    pub fn add_joint(
        &mut self,
        parent: &str,
        joint: &str,
        kind: JointKind,
        origin: Se3,
        link: &str,
        inertia: Inertia,
        limits: JointLimits,
    ) -> Result<usize> {
        self.check_new_names(joint, link)?;
        check_pose("joint", joint, &origin)?;
        let kind = normalized_kind(joint, kind)?;
        check_limits(joint, &limits)?;
        check_inertia(link, &inertia, true)?;
        let (pbody, pframe) = self.parent_frame(parent)?;
        let m = &mut self.model;
        let body = m.parents.len();
        m.parents.push(pbody);
        let placement = pframe.compose(&origin);
        m.shapes.push(JointShape::of(&kind, &placement));
        m.placements.push(placement);
        m.joints.push(kind);
        m.inertias.push(inertia);
        m.body_names.push(link.to_string());
        m.joint_names.push(joint.to_string());
        m.limits.push(limits);
        m.frames.push(Frame {
            name: link.to_string(),
            body,
            placement: Se3::identity(),
        });
        Ok(body)
    }

    /// Adds a link rigidly attached to `parent` by a fixed joint: its inertia (given in its
    /// own frame) is merged into the parent's body, its frame kept under its name.
    pub fn add_fixed(
        &mut self,
        parent: &str,
        joint: &str,
        origin: Se3,
        link: &str,
        inertia: Inertia,
    ) -> Result<FrameId> {
        if self.model.frames.iter().any(|f| f.name == link) {
            return Err(Error::DuplicateName(link.to_string()));
        }
        check_pose("joint", joint, &origin)?;
        check_inertia(link, &inertia, false)?;
        let (pbody, pframe) = self.parent_frame(parent)?;
        let placement = pframe.compose(&origin);
        let m = &mut self.model;
        m.inertias[pbody] += inertia.transformed(&placement);
        m.frames.push(Frame {
            name: link.to_string(),
            body: pbody,
            placement,
        });
        Ok(FrameId(m.frames.len() - 1))
    }

    /// Adds a massless named frame on the link `parent` (a tool point, a sensor frame).
    pub fn add_frame(&mut self, parent: &str, name: &str, placement: Se3) -> Result<FrameId> {
        self.add_fixed(parent, name, placement, name, Inertia::zero())
    }

    /// Checks the whole tree and returns the model.
    pub fn build(self) -> Result<Model> {
        let m = self.model;
        for (i, inertia) in m.inertias.iter().enumerate() {
            let moving = i > 0 || m.root == Root::Floating;
            if moving && inertia.mass <= 0.0 {
                return Err(Error::InvalidInertia {
                    link: m.body_names[i].clone(),
                    reason: "a moving body needs a positive mass (missing <inertial>?)".into(),
                });
            }
            if moving {
                check_inertia(&m.body_names[i], inertia, true)?;
            }
        }
        Ok(m)
    }
}

fn normalized_kind(joint: &str, kind: JointKind) -> Result<JointKind> {
    let unit = |a: Vec3| {
        let n = a.norm();
        if n.is_finite() && n > 1e-12 {
            Ok(a / n)
        } else {
            Err(Error::InvalidAxis {
                joint: joint.to_string(),
            })
        }
    };
    Ok(match kind {
        JointKind::Revolute { axis } => JointKind::Revolute { axis: unit(axis)? },
        JointKind::Prismatic { axis } => JointKind::Prismatic { axis: unit(axis)? },
    })
}

fn check_pose(element: &'static str, name: &str, g: &Se3) -> Result<()> {
    if g.is_finite() {
        Ok(())
    } else {
        Err(Error::NonFiniteModel {
            element,
            name: name.to_string(),
            field: "origin",
        })
    }
}

fn check_limits(joint: &str, l: &JointLimits) -> Result<()> {
    let bad = |reason: &str| {
        Err(Error::InvalidLimits {
            joint: joint.to_string(),
            reason: reason.into(),
        })
    };
    if l.lower.is_nan() || l.upper.is_nan() || l.velocity.is_nan() || l.effort.is_nan() {
        return Err(Error::NonFiniteModel {
            element: "joint",
            name: joint.to_string(),
            field: "limit",
        });
    }
    if l.lower > l.upper {
        return bad("lower > upper");
    }
    if l.velocity <= 0.0 || l.effort <= 0.0 {
        return bad("velocity and effort limits must be positive");
    }
    Ok(())
}

/// Physical consistency of a spatial inertia: finite, mass ≥ 0 (> 0 when `needs_mass`), the
/// rotational inertia at the centre of mass symmetric positive definite and its principal
/// moments obeying the triangle inequality. A massless inertia must be zero.
pub fn check_inertia(link: &str, i: &Inertia, needs_mass: bool) -> Result<()> {
    let bad = |reason: &str| {
        Err(Error::InvalidInertia {
            link: link.to_string(),
            reason: reason.into(),
        })
    };
    if !(i.mass.is_finite()
        && i.h.iter().all(|x| x.is_finite())
        && i.i_o.iter().all(|x| x.is_finite()))
    {
        return Err(Error::NonFiniteModel {
            element: "link",
            name: link.to_string(),
            field: "inertial",
        });
    }
    if i.mass < 0.0 {
        return bad("negative mass");
    }
    if i.mass == 0.0 {
        if needs_mass {
            return bad("a moving body needs a positive mass (missing <inertial>?)");
        }
        if i.i_o.norm() > 0.0 || i.h.norm() > 0.0 {
            return bad("zero mass with a non-zero inertia tensor");
        }
        return Ok(());
    }
    let ic = i.inertia_at_com();
    let scale = ic.norm().max(f64::MIN_POSITIVE);
    if (ic - ic.transpose()).norm() > 1e-12 * scale {
        return bad("inertia tensor is not symmetric");
    }
    let eig = nalgebra::SymmetricEigen::new(ic).eigenvalues;
    if eig.iter().any(|&e| e <= 0.0) {
        return bad("inertia tensor is not positive definite");
    }
    let tol = 1e-9 * scale;
    if eig[0] > eig[1] + eig[2] + tol
        || eig[1] > eig[0] + eig[2] + tol
        || eig[2] > eig[0] + eig[1] + tol
    {
        return bad("principal moments violate the triangle inequality");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rod() -> Inertia {
        Inertia::from_com(
            1.0,
            Vec3::new(0.0, 0.0, 0.5),
            Mat3::from_diagonal(&Vec3::new(0.1, 0.1, 0.01)),
        )
    }

    #[test]
    fn builder_merges_fixed_links_and_keeps_frames() {
        let mut b = ModelBuilder::new("t", "base", Root::Fixed, Inertia::zero()).unwrap();
        let axis = JointKind::Revolute {
            axis: Vec3::new(0.0, 0.0, 2.0),
        };
        b.add_joint(
            "base",
            "j1",
            axis,
            Se3::identity(),
            "l1",
            rod(),
            JointLimits::default(),
        )
        .unwrap();
        let tip = Se3::from_translation(Vec3::new(0.0, 0.0, 1.0));
        b.add_fixed("l1", "tipj", tip, "tip", rod()).unwrap();
        let m = b.build().unwrap();
        assert_eq!(m.nq(), 1);
        assert!((m.inertias[1].mass - 2.0).abs() < 1e-15);
        let f = m.frame_id("tip").unwrap();
        assert_eq!(m.frames[f.0].body, 1);
        assert!(
            matches!(m.joints[1], JointKind::Revolute { axis } if (axis - Vec3::z()).norm() < 1e-15)
        );
    }

    #[test]
    fn builder_rejects_bad_input() {
        let mut b = ModelBuilder::new("t", "base", Root::Fixed, Inertia::zero()).unwrap();
        let zero_axis = JointKind::Revolute {
            axis: Vec3::zeros(),
        };
        let e = b.add_joint(
            "base",
            "j1",
            zero_axis,
            Se3::identity(),
            "l1",
            rod(),
            JointLimits::default(),
        );
        assert!(matches!(e, Err(Error::InvalidAxis { joint }) if joint == "j1"));
        let ok = JointKind::Revolute { axis: Vec3::x() };
        let e = b.add_joint(
            "base",
            "j1",
            ok,
            Se3::identity(),
            "l1",
            Inertia::zero(),
            JointLimits::default(),
        );
        assert!(matches!(e, Err(Error::InvalidInertia { link, .. }) if link == "l1"));
        let flat = Inertia::from_com(
            1.0,
            Vec3::zeros(),
            Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 3.0)),
        );
        let e = b.add_joint(
            "base",
            "j1",
            ok,
            Se3::identity(),
            "l1",
            flat,
            JointLimits::default(),
        );
        assert!(
            matches!(e, Err(Error::InvalidInertia { reason, .. }) if reason.contains("triangle"))
        );
        let e = b.add_joint(
            "nowhere",
            "j1",
            ok,
            Se3::identity(),
            "l1",
            rod(),
            JointLimits::default(),
        );
        assert!(matches!(e, Err(Error::UnknownName { .. })));
    }
}
