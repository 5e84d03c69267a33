//! The preallocated workspace of the recursive algorithms.

use nalgebra::{DMatrix, DVector};

use crate::model::{Model, ModelId};
use crate::spatial::{ArticulatedInertia, Force, Inertia, Mat6, Motion, Se3, Vec6};

/// Workspace for one [`Model`]: allocated once by [`Data::new`], then every algorithm writes
/// into it without allocating. Per-body vectors are indexed by body (0 = root).
///
/// Each algorithm writes its result into its own field (`tau`, `nle`, `g`, `ddq`, `m`, `j`,
/// ...), so the outputs of different algorithms can be kept side by side. A workspace belongs
/// to the model it was allocated for (and its clones): the algorithms return
/// [`Error::DataMismatch`](crate::Error::DataMismatch) for another model's.
#[derive(Clone, Debug)]
pub struct Data {
    /// The model this workspace was allocated for.
    model: ModelId,
    /// Pose of each body in its parent body.
    pub li_m_i: Vec<Se3>,
    /// Pose of each body in the root frame (the world for a fixed base, `{B}` for a floating
    /// one).
    pub o_m_i: Vec<Se3>,
    /// Pose of each named frame in the root frame (filled by `update_frames`).
    pub o_m_f: Vec<Se3>,
    /// Body twist of each body, in its own frame.
    pub v: Vec<Motion>,
    /// Body acceleration of each body, in its own frame (RNEA, generalized gravity, ABA:
    /// gravity offset included).
    pub a: Vec<Motion>,
    /// RNEA (and the bias and gravity passes): wrench transmitted by each body's joint, in the
    /// body frame (for a fixed base, `f[0]` is not computed).
    pub f: Vec<Force>,
    /// Joint motion subspace of each body, in the root frame.
    pub s_o: Vec<Motion>,
    /// Composite (subtree) inertia of each body, in the root frame.
    pub ycrb: Vec<Inertia>,
    /// ABA: articulated inertia of each body (body frame).
    pub ia: Vec<ArticulatedInertia>,
    /// ABA: articulated bias force of each body (body frame).
    pub pa: Vec<Vec6>,
    /// ABA: `U = I^A S` of each joint.
    pub u: Vec<Vec6>,
    /// ABA: `D = Sᵀ U` of each joint.
    pub d: Vec<f64>,
    /// ABA: `u = τ − Sᵀ p^A` of each joint.
    pub uu: Vec<f64>,
    /// ABA: velocity-product acceleration `c = V × S q̇` of each joint.
    pub c: Vec<Motion>,
    /// Generalized forces `M a + c + g` of [`rnea`](crate::algorithms::rnea()) (and of the
    /// actuation maps built on it, e.g. [`theorem1_fixed`](crate::maps::theorem1_fixed)),
    /// length `nv`; for a floating base `tau[0..6]` is the base wrench.
    pub tau: DVector<f64>,
    /// Velocity bias `c(q, v)` of [`bias_forces`](crate::algorithms::bias_forces) (and of the
    /// decoupling's shape bias), length `nv`. Gravity is not included (unlike Pinocchio's
    /// `nle = c + g`): it is in [`Data::g`].
    pub nle: DVector<f64>,
    /// Generalized gravity `g(q)` of
    /// [`generalized_gravity`](crate::algorithms::generalized_gravity), length `nv`: the forces
    /// that hold the robot still against gravity (for a floating base, the base wrench too).
    pub g: DVector<f64>,
    /// Generalized accelerations of [`aba`](crate::algorithms::aba()), length `nv`.
    pub ddq: DVector<f64>,
    /// Joint-space inertia of [`crba`](crate::algorithms::crba()): `M` (fixed base) or
    /// `M̂ = [[M_b, M_bq], [M_bqᵀ, M_q]]` (floating).
    pub m: DMatrix<f64>,
    /// Frame Jacobian (6 x nv) of [`frame_jacobian`](crate::algorithms::frame_jacobian)
    /// (body), [`spatial_frame_jacobian`](crate::algorithms::spatial_frame_jacobian) (spatial)
    /// and [`frame_jacobian_time_derivative`](crate::algorithms::frame_jacobian_time_derivative).
    pub j: DMatrix<f64>,
    /// Time derivative of the body frame Jacobian (6 x nv), of
    /// [`frame_jacobian_time_derivative`](crate::algorithms::frame_jacobian_time_derivative).
    pub dj: DMatrix<f64>,
    /// Locked (composite) inertia of the whole robot at the root, `M_b`, of
    /// [`locked_inertia`](crate::algorithms::locked_inertia) and
    /// [`crba`](crate::algorithms::crba()).
    pub m_b: Mat6,
    /// Its time derivative `Ṁ_b(q, q̇)`, of
    /// [`locked_inertia_derivative`](crate::algorithms::locked_inertia_derivative).
    pub dm_b: Mat6,
    /// Total spatial momentum at the root, in the root frame, of
    /// [`momentum`](crate::algorithms::momentum()).
    pub momentum: Force,
}

impl Data {
    /// Allocates the workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let nv = model.nv();
        Self {
            model: model.id(),
            li_m_i: vec![Se3::identity(); nb],
            o_m_i: vec![Se3::identity(); nb],
            o_m_f: vec![Se3::identity(); model.frames().len()],
            v: vec![Motion::zero(); nb],
            a: vec![Motion::zero(); nb],
            f: vec![Force::zero(); nb],
            s_o: vec![Motion::zero(); nb],
            ycrb: vec![Inertia::zero(); nb],
            ia: vec![ArticulatedInertia::zero(); nb],
            pa: vec![Vec6::zeros(); nb],
            u: vec![Vec6::zeros(); nb],
            d: vec![0.0; nb],
            uu: vec![0.0; nb],
            c: vec![Motion::zero(); nb],
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            g: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            m: DMatrix::zeros(nv, nv),
            j: DMatrix::zeros(6, nv),
            dj: DMatrix::zeros(6, nv),
            m_b: Mat6::zeros(),
            dm_b: Mat6::zeros(),
            momentum: Force::zero(),
        }
    }

    /// The id of the model this workspace was allocated for.
    #[inline]
    pub fn model_id(&self) -> ModelId {
        self.model
    }
}
