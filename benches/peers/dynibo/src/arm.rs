//! The operations timed on each model, written with dynibo calls into preallocated outputs,
//! behind one trait so that the cross-check and the timing loop serve both base kinds.

use std::hint::black_box;

use dynibo::{BaseState, FloatingRobot, Frame, LinkId, Robot};
use nalgebra::Matrix3;

use crate::convert::{base_state, swap_base};
use crate::states::{states, State};

/// A model with its states and output buffers (dynibo's conventions).
pub trait Arm {
    /// Size of the generalized vectors.
    fn nv(&self) -> usize;
    /// True for a floating base.
    fn floating(&self) -> bool;
    /// The states, in orbhls's conventions.
    fn states(&self) -> &[State];
    /// Inverse dynamics at state `i`, into [`Arm::forces`].
    fn rnea(&mut self, i: usize);
    /// Mass matrix at state `i` (column-major), into [`Arm::mass`].
    fn crba(&mut self, i: usize);
    /// Forward dynamics at state `i`, into [`Arm::accelerations`].
    fn aba(&mut self, i: usize);
    /// World-aligned Jacobian of the tool at state `i` (column-major), into [`Arm::jacobian`].
    fn frame_jacobian(&mut self, i: usize);
    /// Velocity bias `C(q, v) v` at state `i` (floating base only), into [`Arm::forces`].
    fn bias(&mut self, i: usize) -> bool;
    /// Pose of the tool in the world at state `i`.
    fn tool_pose(&mut self, i: usize) -> Frame;
    /// Last generalized forces.
    fn forces(&self) -> &[f64];
    /// Last mass matrix.
    fn mass(&self) -> &[f64];
    /// Last generalized accelerations.
    fn accelerations(&self) -> &[f64];
    /// Last Jacobian.
    fn jacobian(&self) -> &[f64];
}

/// Output buffers of one model.
struct Outputs {
    tau: Vec<f64>,
    m: Vec<f64>,
    ddq: Vec<f64>,
    j: Vec<f64>,
}

impl Outputs {
    fn new(nv: usize) -> Self {
        Self {
            tau: vec![0.0; nv],
            m: vec![0.0; nv * nv],
            ddq: vec![0.0; nv],
            j: vec![0.0; 6 * nv],
        }
    }
}

/// The fixed-base LWR-4.
pub struct FixedArm {
    robot: Robot,
    tool: LinkId,
    s: Vec<State>,
    out: Outputs,
}

impl FixedArm {
    /// Loads `urdf` with a fixed root.
    pub fn new(urdf: &str) -> dynibo::Result<Self> {
        let robot = Robot::from_urdf(urdf)?;
        let tool = robot.link_id("tool")?;
        let n = robot.generalized_count();
        Ok(Self {
            s: states(n, 0),
            out: Outputs::new(n),
            robot,
            tool,
        })
    }
}

impl Arm for FixedArm {
    fn nv(&self) -> usize {
        self.robot.generalized_count()
    }
    fn floating(&self) -> bool {
        false
    }
    fn states(&self) -> &[State] {
        &self.s
    }
    fn rnea(&mut self, i: usize) {
        let s = &self.s[i];
        self.robot
            .inverse_dynamics(black_box(&s.q), &s.v, &s.a, &[], &mut self.out.tau)
            .unwrap();
    }
    fn crba(&mut self, i: usize) {
        self.robot
            .mass_matrix(black_box(&self.s[i].q), &mut self.out.m)
            .unwrap();
    }
    fn aba(&mut self, i: usize) {
        let s = &self.s[i];
        self.robot
            .forward_dynamics(black_box(&s.q), &s.v, &s.tau, &[], &mut self.out.ddq)
            .unwrap();
    }
    fn frame_jacobian(&mut self, i: usize) {
        self.robot
            .jacobian(black_box(&self.s[i].q), self.tool, &mut self.out.j)
            .unwrap();
    }
    fn bias(&mut self, _i: usize) -> bool {
        false
    }
    fn tool_pose(&mut self, i: usize) -> Frame {
        self.robot
            .forward_kinematics(&self.s[i].q, self.tool)
            .unwrap()
    }
    fn forces(&self) -> &[f64] {
        &self.out.tau
    }
    fn mass(&self) -> &[f64] {
        &self.out.m
    }
    fn accelerations(&self) -> &[f64] {
        &self.out.ddq
    }
    fn jacobian(&self) -> &[f64] {
        &self.out.j
    }
}

/// The orbital LWR-4 on its free-flying spacecraft, base at the identity pose.
pub struct FloatingArm {
    robot: FloatingRobot,
    tool: LinkId,
    s: Vec<State>,
    /// The base at rest at the identity (kinematics, mass matrix).
    at_rest: BaseState,
    /// Base velocity and classical acceleration of each state (inverse dynamics).
    moving: Vec<BaseState>,
    /// Generalized forces of each state in dynibo's order (forward dynamics).
    tau: Vec<Vec<f64>>,
    out: Outputs,
}

impl FloatingArm {
    /// Loads `urdf` with a floating root.
    pub fn new(urdf: &str) -> dynibo::Result<Self> {
        let robot = FloatingRobot::from_urdf(urdf)?;
        let tool = robot.link_id("tool")?;
        let n = robot.generalized_count();
        let s = states(robot.joint_count(), 6);
        let moving = s.iter().map(|s| base_state(&s.v, &s.a)).collect();
        let tau = s
            .iter()
            .map(|s| {
                let mut t = vec![0.0; n];
                swap_base(&s.tau, &mut t);
                t
            })
            .collect();
        Ok(Self {
            at_rest: BaseState::stationary(Frame::identity())?,
            moving,
            tau,
            s,
            out: Outputs::new(n),
            robot,
            tool,
        })
    }
}

impl Arm for FloatingArm {
    fn nv(&self) -> usize {
        self.robot.generalized_count()
    }
    fn floating(&self) -> bool {
        true
    }
    fn states(&self) -> &[State] {
        &self.s
    }
    fn rnea(&mut self, i: usize) {
        let s = &self.s[i];
        self.robot
            .inverse_dynamics(
                &self.moving[i],
                black_box(&s.q),
                &s.v[6..],
                &s.a[6..],
                &[],
                &mut self.out.tau,
            )
            .unwrap();
    }
    fn crba(&mut self, i: usize) {
        self.robot
            .mass_matrix(&self.at_rest, black_box(&self.s[i].q), &mut self.out.m)
            .unwrap();
    }
    fn aba(&mut self, i: usize) {
        let s = &self.s[i];
        self.robot
            .forward_dynamics(
                &self.moving[i],
                black_box(&s.q),
                &s.v[6..],
                &self.tau[i],
                &[],
                &mut self.out.ddq,
            )
            .unwrap();
    }
    fn frame_jacobian(&mut self, i: usize) {
        self.robot
            .jacobian(
                &self.at_rest,
                black_box(&self.s[i].q),
                self.tool,
                &mut self.out.j,
            )
            .unwrap();
    }
    fn bias(&mut self, i: usize) -> bool {
        let s = &self.s[i];
        self.robot
            .velocity_product_forces(&self.moving[i], &s.q, &s.v[6..], &mut self.out.tau)
            .unwrap();
        true
    }
    fn tool_pose(&mut self, i: usize) -> Frame {
        self.robot
            .forward_kinematics(&self.at_rest, &self.s[i].q, self.tool)
            .unwrap()
    }
    fn forces(&self) -> &[f64] {
        &self.out.tau
    }
    fn mass(&self) -> &[f64] {
        &self.out.m
    }
    fn accelerations(&self) -> &[f64] {
        &self.out.ddq
    }
    fn jacobian(&self) -> &[f64] {
        &self.out.j
    }
}

/// Rotation part of a pose.
pub fn rotation(pose: &Frame) -> Matrix3<f64> {
    *pose.rotation.to_rotation_matrix().matrix()
}
