//! The preallocated workspace of the recursive algorithms.

use nalgebra::{DMatrix, DVector};

use crate::model::{Model, ModelId};
use crate::spatial::{Force, Inertia, Mat6, Motion, Se3, Vec6};

/// Workspace for one [`Model`]: allocated once by [`Data::new`], then every algorithm writes
/// into it without allocating. Per-body vectors are indexed by body (0 = root).
///
/// A workspace belongs to the model it was allocated for (and its clones): the algorithms
/// return [`Error::DataMismatch`](crate::Error::DataMismatch) for another model's.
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
    /// Body acceleration of each body, in its own frame (RNEA: gravity offset included).
    pub a: Vec<Motion>,
    /// RNEA: wrench transmitted by each body's joint, in the body frame (for a fixed base,
    /// `f[0]` is not computed).
    pub f: Vec<Force>,
    /// Joint motion subspace of each body, in the root frame.
    pub s_o: Vec<Motion>,
    /// Composite (subtree) inertia of each body, in the root frame.
    pub ycrb: Vec<Inertia>,
    /// ABA: articulated inertia of each body (body frame).
    pub ia: Vec<Mat6>,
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
    /// Generalized forces (RNEA output), length `nv`.
    pub tau: DVector<f64>,
    /// Generalized accelerations (ABA output), length `nv`.
    pub ddq: DVector<f64>,
    /// Joint-space inertia `M` (fixed base) or `M̂ = [[M_b, M_bq], [M_bqᵀ, M_q]]` (floating).
    pub m: DMatrix<f64>,
    /// Frame Jacobian (body, 6 x nv).
    pub j: DMatrix<f64>,
    /// Time derivative of the frame Jacobian (6 x nv).
    pub dj: DMatrix<f64>,
    /// Locked (composite) inertia of the whole robot at the root, `M_b`.
    pub m_b: Mat6,
    /// Its time derivative `Ṁ_b(q, q̇)`.
    pub dm_b: Mat6,
    /// Total spatial momentum at the root, in the root frame.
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
            ia: vec![Mat6::zeros(); nb],
            pa: vec![Vec6::zeros(); nb],
            u: vec![Vec6::zeros(); nb],
            d: vec![0.0; nb],
            uu: vec![0.0; nb],
            c: vec![Motion::zero(); nb],
            tau: DVector::zeros(nv),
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
