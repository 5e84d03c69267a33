//! The orbital robot: its model in free fall, the Lagrange-Poincaré decoupling at the measured
//! joints, and the state that the OBSW sees (`docs/method.md`, § The decoupled equations).
//!
//! Every part of orbhls that simulates or scores the orbital robot (each HLS modality, the
//! safety supervisor's momentum predictor, the simulator's reference run and example OBSW)
//! holds one [`OrbitalRobot`]. Its quantities are computed in three stages, and the type
//! system keeps them in order, so no caller has to remember to invalidate anything:
//!
//! 1. [`OrbitalRobot::configure`] at the joint positions `q`: the configuration-dependent
//!    quantities `M_b`, `M_bq`, `A_l`, `Λ_q` (eq. 4). It returns a [`Configured`] borrow, and
//!    recomputes only when `q` differs from the last call's.
//! 2. From it, with the joint velocities and one base quantity (the momentum map `𝒥` of the
//!    momentum-consistent modalities, a base twist, or a locked velocity): `μ`, `V_b`, `p`, `𝒥`
//!    (eq. 8), and `Ṁ_b` where asked for. This returns a [`Moving`] borrow and writes the state
//!    reported to the OBSW.
//! 3. From it, with the OBSW command `(F̂_b, τ̂)` and the external wrench `F_e`: the shape bias
//!    `b_q`, the projected wrench and the model accelerations `q̈*`, `V̇_b*` (eqs. 5, 7), in an
//!    [`Accelerated`] borrow.
//!
//! A stage's values can only be read through the borrow that computed them.

use nalgebra::DVector;

use crate::algorithms::jacobian::{jacobian_from_poses, transpose_mul_from_poses};
use crate::algorithms::kinematics::poses;
use crate::algorithms::momentum::locked_inertia_derivative_after_composites;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::lp::{
    decouple_dynamics, generalized_jacobian, project_external_wrench, set_base_twist,
    set_locked_velocity, set_momentum_map, shape_bias, LpData,
};
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Motion, Se3, Vec3};
use crate::validate::check_len;

/// The orbital robot's state, as the OBSW sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitalState {
    /// Spacecraft pose `g_b`.
    pub g_b: Se3,
    /// Spacecraft body twist `V_b`.
    pub v_b: Motion,
    /// Locked velocity `μ`.
    pub mu: Motion,
    /// Momentum map `𝒥` (inertial frame).
    pub momentum_map: Force,
    /// Joint positions.
    pub q: DVector<f64>,
    /// Joint velocities.
    pub qd: DVector<f64>,
}

impl OrbitalState {
    /// The state of an `n`-joint robot at rest at the origin.
    pub fn new(n: usize) -> Self {
        Self {
            g_b: Se3::identity(),
            v_b: Motion::zero(),
            mu: Motion::zero(),
            momentum_map: Force::zero(),
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
        }
    }
}

/// The orbital robot in free fall (its model's gravity removed), with its workspaces.
#[derive(Clone, Debug)]
pub struct OrbitalRobot {
    model: Model,
    data: Data,
    lp: LpData,
    ee: FrameId,
    with_dm_b: bool,
    /// The joint positions the configuration-dependent quantities in `lp` hold.
    configured_at: DVector<f64>,
    configured: bool,
    /// The inputs the velocity-dependent quantities in `lp` hold, if current.
    moving_at: Option<(BaseInput, Se3)>,
    state: OrbitalState,
}

/// The base quantity a velocity stage starts from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum BaseInput {
    MomentumMap(Force),
    Twist(Motion),
    LockedVelocity(Motion),
}

impl OrbitalRobot {
    /// The floating-base `orbital` model in free fall, with the external wrench `F_e` acting
    /// at its frame `ee_frame` (the F/T sensor's frame). Allocates every workspace.
    pub fn new(orbital: &Model, ee_frame: &str) -> Result<Self> {
        if !orbital.is_floating() {
            return Err(Error::NeedsFloatingBase("the orbital robot model"));
        }
        let model = orbital.clone().with_gravity(Vec3::zeros())?;
        let ee = model.frame_id(ee_frame)?;
        let n = model.nq();
        Ok(Self {
            data: Data::new(&model),
            lp: LpData::new(&model)?,
            ee,
            with_dm_b: false,
            configured_at: DVector::zeros(n),
            configured: false,
            moving_at: None,
            state: OrbitalState::new(n),
            model,
        })
    }

    /// Also computes `Ṁ_b(q, q̇)` in the velocity stage (Theorem 2 needs it).
    pub fn with_locked_inertia_derivative(mut self) -> Self {
        self.with_dm_b = true;
        self
    }

    /// The orbital model (no gravity).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Number of joints.
    pub fn nq(&self) -> usize {
        self.model.nq()
    }

    /// The frame where the external wrench acts.
    pub fn ee_frame(&self) -> FrameId {
        self.ee
    }

    /// The state written by the last velocity stage.
    pub fn state(&self) -> &OrbitalState {
        &self.state
    }

    /// The configuration-dependent quantities at `q` (eq. 4): `M_b`, `M_bq`, `A_l = M_b⁻¹ M_bq`,
    /// `Λ_q = M_q − M_bqᵀ A_l` and its factor, from one pose pass. Recomputed only when `q`
    /// differs from the last call's.
    pub fn configure(&mut self, q: &[f64]) -> Result<Configured<'_>> {
        check_len("q", q, self.model.nq())?;
        if !(self.configured && self.configured_at.as_slice() == q) {
            self.configured = false;
            self.moving_at = None;
            decouple_dynamics(&self.model, &mut self.data, &mut self.lp, q, None)?;
            self.configured_at.copy_from_slice(q);
            self.configured = true;
        }
        Ok(Configured { robot: self })
    }

    /// The joint positions of the last configuration and its configuration-dependent
    /// quantities (`M_b`, `M_bq`, `A_l`, `Λ_q`, eq. 4), while they are current (`None` before
    /// the first [`OrbitalRobot::configure`], after a failed one or after a pose pass at other
    /// joints). Reads them without recomputing anything.
    pub fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        self.configured
            .then_some((self.configured_at.as_slice(), &self.lp))
    }

    /// `J_bᵀ F_e`, the external wrench at the end-effector frame carried to `{B}` (in `{B}`),
    /// at the joint positions `q`, from a pose pass alone.
    pub fn external_wrench_at_base(&mut self, q: &[f64], f_e: &Force) -> Result<Force> {
        check_len("q", q, self.model.nq())?;
        self.configured = false;
        self.moving_at = None;
        poses(&self.model, &mut self.data, q);
        let scratch = self.lp.jgt_fe.as_mut_slice();
        Ok(transpose_mul_from_poses(
            &self.model,
            &self.data,
            self.ee,
            f_e,
            scratch,
        ))
    }
}

/// The orbital robot decoupled at one configuration (see [`OrbitalRobot::configure`]).
#[derive(Debug)]
pub struct Configured<'a> {
    robot: &'a mut OrbitalRobot,
}

impl<'a> Configured<'a> {
    /// The decoupled quantities; only the configuration-dependent ones (`M_b`, `M_bq`, `A_l`,
    /// `Λ_q`) are current.
    pub fn lp(&self) -> &LpData {
        &self.robot.lp
    }

    /// The workspace, with the poses at this configuration.
    pub fn data(&self) -> &Data {
        &self.robot.data
    }

    /// The decoupled quantities, for as long as the robot's borrow lasts.
    pub fn into_lp(self) -> &'a LpData {
        &self.robot.lp
    }

    /// Pose of the end-effector frame in `{B}` at this configuration.
    pub fn ee_pose(&self) -> Se3 {
        let r = &*self.robot;
        let f = &r.model.frames()[r.ee.index()];
        r.data.o_m_i[f.body].compose(&f.placement)
    }

    /// The joint positions of this configuration.
    pub fn q(&self) -> &[f64] {
        self.robot.configured_at.as_slice()
    }

    /// Also fills the frame Jacobian at the end-effector frame, `J_b`, `J` and
    /// `J_g = J − J_b A_l` (eq. 7), from the poses of this configuration.
    pub fn with_jacobians(self) -> Self {
        let r = &mut *self.robot;
        jacobian_from_poses(&r.model, &mut r.data, r.ee);
        generalized_jacobian(&mut r.lp, &r.data.j);
        self
    }

    /// The velocity stage from the momentum map `𝒥` (inertial) and the base pose:
    /// `p = Ad_{g_b}ᵀ 𝒥`, `μ = M_b⁻¹ p`, `V_b = μ − A_l q̇` (eq. 8).
    pub fn with_momentum_map(
        self,
        g_b: &Se3,
        momentum_map: &Force,
        qd: &[f64],
    ) -> Result<Moving<'a>> {
        let input = BaseInput::MomentumMap(*momentum_map);
        self.velocity_stage(input, g_b, qd, |lp| {
            set_momentum_map(lp, g_b, momentum_map, qd)
        })
    }

    /// The velocity stage from the base twist: `μ = V_b + A_l q̇`, `p = M_b μ`,
    /// `𝒥 = Ad_{g_b}^{-T} p`.
    pub fn with_base_twist(self, g_b: &Se3, v_b: &Motion, qd: &[f64]) -> Result<Moving<'a>> {
        let input = BaseInput::Twist(*v_b);
        self.velocity_stage(input, g_b, qd, |lp| set_base_twist(lp, g_b, v_b, qd))
    }

    /// The velocity stage from the locked velocity: `p = M_b μ`, `V_b = μ − A_l q̇`,
    /// `𝒥 = Ad_{g_b}^{-T} p`.
    pub fn with_locked_velocity(self, g_b: &Se3, mu: &Motion, qd: &[f64]) -> Result<Moving<'a>> {
        let input = BaseInput::LockedVelocity(*mu);
        self.velocity_stage(input, g_b, qd, |lp| set_locked_velocity(lp, g_b, mu, qd))
    }

    /// Sets the velocity-dependent quantities with `set`, unless they already hold these
    /// inputs at this configuration.
    fn velocity_stage(
        self,
        input: BaseInput,
        g_b: &Se3,
        qd: &[f64],
        set: impl FnOnce(&mut LpData),
    ) -> Result<Moving<'a>> {
        let r = self.robot;
        check_len("qd", qd, r.model.nq())?;
        if r.moving_at == Some((input, *g_b)) && r.state.qd.as_slice() == qd {
            return Ok(Moving { robot: r });
        }
        r.moving_at = None;
        set(&mut r.lp);
        if r.with_dm_b {
            r.lp.dm_b = locked_inertia_derivative_after_composites(&r.model, &mut r.data, qd);
        }
        let s = &mut r.state;
        s.g_b = *g_b;
        s.v_b = r.lp.v_b;
        s.mu = r.lp.mu;
        s.momentum_map = r.lp.momentum_map;
        s.q.copy_from(&r.configured_at);
        s.qd.copy_from_slice(qd);
        r.moving_at = Some((input, *g_b));
        Ok(Moving { robot: r })
    }
}

/// The orbital robot at one configuration and velocity (see [`Configured::with_momentum_map`]).
#[derive(Debug)]
pub struct Moving<'a> {
    robot: &'a mut OrbitalRobot,
}

impl<'a> Moving<'a> {
    /// The decoupled quantities; the configuration- and velocity-dependent ones are current
    /// (`Ṁ_b` only where the robot was made
    /// [`with_locked_inertia_derivative`](OrbitalRobot::with_locked_inertia_derivative)).
    pub fn lp(&self) -> &LpData {
        &self.robot.lp
    }

    /// The state for the OBSW.
    pub fn state(&self) -> &OrbitalState {
        &self.robot.state
    }

    /// The acceleration stage for the OBSW command `(F̂_b, τ̂)` and the external wrench `F_e`
    /// at the end-effector frame (in that frame): `b_q` (eq. 7), `J_bᵀ F_e`, `J_gᵀ F_e`, and the
    /// model accelerations `q̈* = Λ_q⁻¹ (τ̂ − A_lᵀ F̂_b + J_gᵀ F_e − b_q)` and
    /// `V̇_b* = M_b⁻¹ (F̂_b + J_bᵀ F_e − M_bq q̈* − c_b)`.
    pub fn accelerations(
        self,
        tau_hat: &[f64],
        f_b_hat: &Force,
        f_e: &Force,
    ) -> Result<Accelerated<'a>> {
        let r = self.robot;
        check_len("tau_hat", tau_hat, r.model.nq())?;
        let qd = r.state.qd.as_slice();
        shape_bias(&r.model, &mut r.data, &mut r.lp, qd);
        project_external_wrench(&r.model, &r.data, &mut r.lp, r.ee, f_e, tau_hat, f_b_hat);
        Ok(Accelerated { robot: r })
    }
}

/// The orbital robot with its model accelerations (see [`Moving::accelerations`]).
#[derive(Debug)]
pub struct Accelerated<'a> {
    robot: &'a mut OrbitalRobot,
}

impl Accelerated<'_> {
    /// The decoupled quantities, all current.
    pub fn lp(&self) -> &LpData {
        &self.robot.lp
    }

    /// The workspace (the poses of this configuration).
    pub fn data(&self) -> &Data {
        &self.robot.data
    }

    /// The state for the OBSW.
    pub fn state(&self) -> &OrbitalState {
        &self.robot.state
    }

    /// `F̂_b + J_bᵀ F_e`, the wrench on the spacecraft in `{B}` (eq. 5).
    pub fn base_wrench(&self, f_b_hat: &Force) -> Force {
        *f_b_hat + self.robot.lp.jt_fe_b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::locked_inertia_derivative;
    use crate::model::Root;
    use crate::urdf::model_from_urdf_file;

    fn orbital() -> Model {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/orbital_lwr4.urdf"
        );
        model_from_urdf_file(path, Root::Floating).unwrap()
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// What a fresh robot gives at `q`: `(M_b, A_l, Λ_q)` flattened.
    fn fresh(q: &[f64]) -> Vec<f64> {
        let mut r = OrbitalRobot::new(&orbital(), "tool").unwrap();
        let c = r.configure(q).unwrap();
        let lp = c.lp();
        let mut v = lp.m_b.as_slice().to_vec();
        v.extend_from_slice(lp.a_l.as_slice());
        v.extend_from_slice(lp.lambda_q.as_slice());
        v
    }

    fn current(c: &Configured) -> Vec<f64> {
        let lp = c.lp();
        let mut v = lp.m_b.as_slice().to_vec();
        v.extend_from_slice(lp.a_l.as_slice());
        v.extend_from_slice(lp.lambda_q.as_slice());
        v
    }

    #[test]
    fn every_configuration_is_current_whatever_came_before() {
        let q1 = [0.1, 0.5, -0.3, -1.1, 0.2, 0.7, 0.0];
        let q2 = [-0.4, 0.2, 0.6, -0.5, -0.3, 0.1, 0.9];
        let mut r = OrbitalRobot::new(&orbital(), "tool").unwrap();
        assert_eq!(current(&r.configure(&q1).unwrap()), fresh(&q1));
        assert_eq!(current(&r.configure(&q2).unwrap()), fresh(&q2));
        // The same q again: served from the last configuration, unchanged.
        assert_eq!(current(&r.configure(&q2).unwrap()), fresh(&q2));
        // A pose pass at another configuration in between does not leave stale poses.
        let f_e = Force::new(Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.1, 0.2, -0.3));
        r.external_wrench_at_base(&q1, &f_e).unwrap();
        let c = r.configure(&q2).unwrap();
        assert_eq!(current(&c), fresh(&q2));
        let pose_q2 = c.ee_pose();
        let mut other = OrbitalRobot::new(&orbital(), "tool").unwrap();
        assert_eq!(other.configure(&q2).unwrap().ee_pose(), pose_q2);
    }

    #[test]
    fn the_velocity_stage_reads_the_configuration_it_is_built_on() {
        let model = orbital();
        let q = [0.3, -0.2, 0.4, -0.9, 0.5, 0.3, -0.6];
        let qd = [0.2, -0.1, 0.3, 0.05, -0.2, 0.1, 0.4];
        let mut r = OrbitalRobot::new(&model, "tool")
            .unwrap()
            .with_locked_inertia_derivative();
        // Configure elsewhere first, then at q: Ṁ_b must be the one at q.
        r.configure(&[0.0; 7]).unwrap();
        let g_b = Se3::from_translation(Vec3::new(0.1, 0.2, 0.3));
        let v_b = Motion::new(Vec3::new(0.01, 0.0, -0.02), Vec3::new(0.0, 0.03, 0.0));
        let moving = r
            .configure(&q)
            .unwrap()
            .with_base_twist(&g_b, &v_b, &qd)
            .unwrap();
        let mut data = Data::new(&model);
        let want = locked_inertia_derivative(&model, &mut data, &q, &qd).unwrap();
        assert!(max_diff(moving.lp().dm_b.as_slice(), want.as_slice()) < 1e-12);
        assert_eq!(moving.state().q.as_slice(), &q);
        assert_eq!(moving.state().v_b, v_b);
        // The momentum map round-trips through the other base quantity.
        let jm = moving.state().momentum_map;
        let back = r
            .configure(&q)
            .unwrap()
            .with_momentum_map(&g_b, &jm, &qd)
            .unwrap();
        let dv = (back.state().v_b - v_b).to_vec6().norm();
        assert!(dv < 1e-12, "V_b from 𝒥 differs by {dv}");
    }

    #[test]
    fn a_velocity_stage_is_redone_whenever_one_of_its_inputs_changes() {
        let q = [0.3, -0.2, 0.4, -0.9, 0.5, 0.3, -0.6];
        let qd = [0.2, -0.1, 0.3, 0.05, -0.2, 0.1, 0.4];
        let g = Se3::identity();
        let v1 = Motion::new(Vec3::new(0.01, 0.0, 0.0), Vec3::zeros());
        let v2 = Motion::new(Vec3::new(0.0, 0.02, 0.0), Vec3::zeros());
        let mut r = OrbitalRobot::new(&orbital(), "tool").unwrap();
        let fresh = |g: &Se3, v: &Motion, qd: &[f64]| {
            let mut f = OrbitalRobot::new(&orbital(), "tool").unwrap();
            let m = f.configure(&q).unwrap().with_base_twist(g, v, qd).unwrap();
            m.state().clone()
        };
        let qd2 = [0.0; 7];
        let g2 = Se3::from_translation(Vec3::new(1.0, 0.0, 0.0));
        for (g, v, qd) in [
            (&g, &v1, &qd[..]),
            (&g, &v1, &qd[..]),
            (&g, &v2, &qd[..]),
            (&g, &v2, &qd2[..]),
            (&g2, &v2, &qd2[..]),
            (&g, &v1, &qd[..]),
        ] {
            let want = fresh(g, v, qd);
            let got = r.configure(&q).unwrap().with_base_twist(g, v, qd).unwrap();
            assert_eq!(got.state(), &want);
        }
    }

    #[test]
    fn bad_lengths_are_errors() {
        let mut r = OrbitalRobot::new(&orbital(), "tool").unwrap();
        assert!(matches!(
            r.configure(&[0.0; 6]),
            Err(Error::Dimension { what: "q", .. })
        ));
        let c = r.configure(&[0.0; 7]).unwrap();
        assert!(matches!(
            c.with_base_twist(&Se3::identity(), &Motion::zero(), &[0.0; 3]),
            Err(Error::Dimension { what: "qd", .. })
        ));
        let fixed = model_from_urdf_file(
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/lwr4.urdf"),
            Root::Fixed,
        )
        .unwrap();
        assert!(matches!(
            OrbitalRobot::new(&fixed, "tool"),
            Err(Error::NeedsFloatingBase(_))
        ));
    }
}
