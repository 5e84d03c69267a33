//! The M1 step of orbhls written with dynibo calls, the same computation as `M1Pinocchio` in
//! pinocchio_bench.cpp: decoupling of the orbital robot (mass matrix, base Cholesky, locked
//! inertia `Λ`), the base twist from the momentum, `q̈*` from Theorem 1, the OGFM torque by
//! inverse dynamics minus `Jᵀ F_e`, and the momentum-map integration.
//!
//! Quantities are in dynibo's order (base angular first, wrenches torque first). dynibo's
//! Jacobians are world-aligned at the tool, so the tool wrench, given in the tool frame, is
//! rotated once into the world with the tool pose of the OGFM; the orbital arm hangs from
//! `{B}` through an identity mount, so at the base identity its tool has that same pose.
//! dynibo's velocity-product forces hold the base at zero *classical* acceleration where
//! Pinocchio's `nonLinearEffects` holds it at zero *spatial* acceleration; the two differ by
//! `M[:, b] δ` for a `δ` of the state alone, which the reduction `b_q = c_q − A_lᵀ c_b`
//! cancels (`A_lᵀ M_bb = M_qb`), so `q̈*` and the torque are the same.

use dynibo::{BaseState, Error, FloatingRobot, Frame, LinkId, Robot, Twist};
use nalgebra::{
    Cholesky, DMatrix, DVector, DVectorView, Dyn, Isometry3, Matrix6, OMatrix, Translation3,
    UnitQuaternion, Vector3, Vector6, U6,
};

/// Preallocated M1 state and workspace; [`M1Dynibo::step`] allocates nothing.
pub struct M1Dynibo {
    orb: FloatingRobot,
    ogfm: Robot,
    tool_o: LinkId,
    tool_f: LinkId,
    n: usize,
    at_rest: BaseState,
    m: DMatrix<f64>,
    jo: DMatrix<f64>,
    jf: DMatrix<f64>,
    al: OMatrix<f64, U6, Dyn>,
    jg: OMatrix<f64, U6, Dyn>,
    lambda: DMatrix<f64>,
    nle: DVector<f64>,
    bq: DVector<f64>,
    rhs: DVector<f64>,
    qdd: DVector<f64>,
    tau_f: DVector<f64>,
    tau1: DVector<f64>,
    /// Spacecraft pose in the inertial frame.
    g_b: Isometry3<f64>,
    /// Spatial momentum `[n; f]` in the inertial frame.
    jm: Vector6<f64>,
}

fn singular(what: &'static str) -> Error {
    Error::NumericalFailure { operation: what }
}

/// `exp` of the body twist `[ω; v]` (angular first) on SE(3).
fn exp6(xi: &Vector6<f64>) -> Isometry3<f64> {
    let w = Vector3::new(xi[0], xi[1], xi[2]);
    let v = Vector3::new(xi[3], xi[4], xi[5]);
    let th2 = w.norm_squared();
    let th = th2.sqrt();
    let (a, b) = if th < 1e-4 {
        (0.5 - th2 / 24.0, 1.0 / 6.0 - th2 / 120.0)
    } else {
        ((1.0 - th.cos()) / th2, (th - th.sin()) / (th2 * th))
    };
    let wv = w.cross(&v);
    let t = v + wv * a + w.cross(&wv) * b;
    Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(w))
}

/// The wrench `[n; f]` given in the frame of `g`, expressed in the frame `g` is posed in.
fn act_force(g: &Isometry3<f64>, w: &Vector6<f64>) -> Vector6<f64> {
    let f = g.rotation * Vector3::new(w[3], w[4], w[5]);
    let n = g.rotation * Vector3::new(w[0], w[1], w[2]) + g.translation.vector.cross(&f);
    Vector6::new(n.x, n.y, n.z, f.x, f.y, f.z)
}

/// The wrench `[n; f]` given in the frame `g` is posed in, expressed in the frame of `g`.
fn act_inv_force(g: &Isometry3<f64>, w: &Vector6<f64>) -> Vector6<f64> {
    let f = Vector3::new(w[3], w[4], w[5]);
    let n = Vector3::new(w[0], w[1], w[2]) - g.translation.vector.cross(&f);
    let (n, f) = (g.rotation.inverse() * n, g.rotation.inverse() * f);
    Vector6::new(n.x, n.y, n.z, f.x, f.y, f.z)
}

impl M1Dynibo {
    /// The M1 step of the floating `orbital` robot (its URDF) on the fixed-base `ogfm` (its
    /// URDF), the wrench measured at the link "tool" of both; spacecraft at rest at the origin.
    pub fn new(orbital: &str, ogfm: &str) -> dynibo::Result<Self> {
        let orb = FloatingRobot::from_urdf(orbital)?;
        let ogfm = Robot::from_urdf(ogfm)?;
        let n = ogfm.generalized_count();
        let nv = orb.generalized_count();
        Ok(Self {
            tool_o: orb.link_id("tool")?,
            tool_f: ogfm.link_id("tool")?,
            orb,
            ogfm,
            n,
            at_rest: BaseState::stationary(Frame::identity())?,
            m: DMatrix::zeros(nv, nv),
            jo: DMatrix::zeros(6, nv),
            jf: DMatrix::zeros(6, n),
            al: OMatrix::<f64, U6, Dyn>::zeros(n),
            jg: OMatrix::<f64, U6, Dyn>::zeros(n),
            lambda: DMatrix::zeros(n, n),
            nle: DVector::zeros(nv),
            bq: DVector::zeros(n),
            rhs: DVector::zeros(n),
            qdd: DVector::zeros(n),
            tau_f: DVector::zeros(n),
            tau1: DVector::zeros(n),
            g_b: Isometry3::identity(),
            jm: Vector6::zeros(),
        })
    }

    /// Puts the spacecraft at rest at the origin with the arm at `(q, q̇)`: the momentum is
    /// then the arm's part `M_bq q̇` alone.
    pub fn reset(&mut self, q: &[f64], qd: &[f64]) -> dynibo::Result<()> {
        self.orb
            .mass_matrix(&self.at_rest, q, self.m.as_mut_slice())?;
        self.jm.gemv(
            1.0,
            &self.m.view((0, 6), (6, self.n)),
            &DVectorView::from_slice(qd, self.n),
            0.0,
        );
        self.g_b = Isometry3::identity();
        Ok(())
    }

    /// One step of `dt` at the measured `(q, q̇)` with the commanded torque `tau_hat` and the
    /// tool wrench `fe = [f; n]` in the tool frame (orbhls's order); returns the OGFM torque.
    pub fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau_hat: &[f64],
        fe: &Vector6<f64>,
        dt: f64,
    ) -> dynibo::Result<&[f64]> {
        let n = self.n;
        self.orb
            .mass_matrix(&self.at_rest, q, self.m.as_mut_slice())?;
        let mbb: Matrix6<f64> = self.m.fixed_view::<6, 6>(0, 0).into_owned();
        let llt_b = mbb.cholesky().ok_or(singular("base inertia"))?;
        self.al.copy_from(&self.m.view((0, 6), (6, n)));
        llt_b.solve_mut(&mut self.al);
        self.lambda.copy_from(&self.m.view((6, 6), (n, n)));
        self.lambda
            .gemm_tr(-1.0, &self.m.view((0, 6), (6, n)), &self.al, 1.0);
        let lambda = std::mem::replace(&mut self.lambda, DMatrix::zeros(0, 0));
        let Some(llt_l) = Cholesky::new(lambda) else {
            self.lambda = DMatrix::zeros(n, n);
            return Err(singular("locked arm inertia"));
        };

        let p = act_inv_force(&self.g_b, &self.jm);
        let mut vb = llt_b.solve(&p);
        let qd_view = DVectorView::from_slice(qd, n);
        vb.gemv(-1.0, &self.al, &qd_view, 1.0);
        let moving = BaseState::new(
            Frame::identity(),
            Twist::new(vb.fixed_rows::<3>(0).into(), vb.fixed_rows::<3>(3).into()),
            Twist::zeros(),
        )?;
        self.orb
            .velocity_product_forces(&moving, q, qd, self.nle.as_mut_slice())?;
        let tool = self.ogfm.forward_kinematics(q, self.tool_f)?.rotation;
        let force = tool * Vector3::new(fe[0], fe[1], fe[2]);
        let torque = tool * Vector3::new(fe[3], fe[4], fe[5]);
        let w = Vector6::new(torque.x, torque.y, torque.z, force.x, force.y, force.z);
        self.orb
            .jacobian(&self.at_rest, q, self.tool_o, self.jo.as_mut_slice())?;

        self.bq.copy_from(&self.nle.rows(6, n));
        self.bq
            .gemv_tr(-1.0, &self.al, &self.nle.fixed_rows::<6>(0), 1.0);
        self.jg.copy_from(&self.jo.columns(6, n));
        // Column by column: nalgebra's dynamic-size `gemm` allocates packing buffers.
        for c in 0..n {
            self.jg.column_mut(c).gemv(
                -1.0,
                &self.jo.fixed_columns::<6>(0),
                &self.al.column(c),
                1.0,
            );
        }
        self.rhs.copy_from_slice(tau_hat);
        self.rhs -= &self.bq;
        self.rhs.gemv_tr(1.0, &self.jg, &w, 1.0);
        self.qdd.copy_from(&self.rhs);
        llt_l.solve_mut(&mut self.qdd);
        self.lambda = llt_l.unpack_dirty();

        self.ogfm
            .inverse_dynamics(q, qd, self.qdd.as_slice(), &[], self.tau_f.as_mut_slice())?;
        self.ogfm.jacobian(q, self.tool_f, self.jf.as_mut_slice())?;
        self.tau1.copy_from(&self.tau_f);
        self.tau1.gemv_tr(-1.0, &self.jf, &w, 1.0);

        let mut wb = Vector6::zeros();
        wb.gemv_tr(1.0, &self.jo.fixed_columns::<6>(0), &w, 0.0);
        let g_mid = self.g_b * exp6(&(vb * (0.5 * dt)));
        self.jm += act_force(&g_mid, &wb) * dt;
        self.g_b *= exp6(&(vb * dt));
        Ok(self.tau1.as_slice())
    }
}
