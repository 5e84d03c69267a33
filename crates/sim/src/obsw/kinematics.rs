//! End-effector kinematics and inertia of the orbital robot for the Cartesian controllers,
//! with preallocated buffers (no allocation per command).

use nalgebra::DMatrix;
use orbhls_core::algorithms::frame_pose;
use orbhls_core::hls::OrbitalState;
use orbhls_core::linalg::{cholesky_in_place, cholesky_solve_in_place};
use orbhls_core::lp::{decouple, LpData};
use orbhls_core::spatial::{Mat6, Vec3, Vec6};
use orbhls_core::{Data, Error, Force, FrameId, Model, Motion, Se3};

/// Which Jacobian maps a task wrench to joint torques.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskJacobian {
    /// The generalized Jacobian `J_g = J − J_b A_l` (free-floating).
    Generalized,
    /// The manipulator Jacobian `J` (base held by its own controller).
    Manipulator,
}

/// The orbital robot's end-effector quantities at the current joints.
#[derive(Clone, Debug)]
pub struct EeKinematics {
    /// The orbital model (no gravity).
    pub model: Model,
    /// Its workspace.
    pub data: Data,
    /// Its Lagrange-Poincaré decoupling at the last [`update`](Self::update).
    pub lp: LpData,
    /// The end-effector frame.
    pub ee: FrameId,
    lam: DMatrix<f64>,
    x: DMatrix<f64>,
}

impl EeKinematics {
    /// Buffers for the floating `orbital` model with the end-effector `ee_frame`.
    pub fn new(orbital: &Model, ee_frame: &str) -> orbhls_core::Result<Self> {
        let model = orbital.clone().with_gravity(Vec3::zeros())?;
        let n = model.nq();
        Ok(Self {
            ee: model.frame_id(ee_frame)?,
            data: Data::new(&model),
            lp: LpData::new(&model)?,
            lam: DMatrix::zeros(n, n),
            x: DMatrix::zeros(n, 6),
            model,
        })
    }

    /// Decouples at the state's joints and factors the reduced inertia `Λ_q`.
    pub fn update(&mut self, s: &OrbitalState) -> orbhls_core::Result<()> {
        decouple(
            &self.model,
            &mut self.data,
            &mut self.lp,
            s.q.as_slice(),
            None,
            self.ee,
        )?;
        self.lam.copy_from(&self.lp.lambda_q);
        cholesky_in_place(&mut self.lam, "reduced inertia")
    }

    /// Pose of the end-effector in the inertial frame (after `update`).
    pub fn ee_pose(&self, g_b: &Se3) -> orbhls_core::Result<Se3> {
        Ok(g_b.compose(&frame_pose(&self.model, &self.data, self.ee)?))
    }

    /// Body twist of the end-effector, `V_e = J_b V_b + J q̇` (after `update`).
    pub fn ee_twist(&self, s: &OrbitalState) -> Motion {
        let mut v: Vec6 = self.lp.j_b * s.v_b.to_vec6();
        for (c, qd) in s.qd.iter().enumerate() {
            for r in 0..6 {
                v[r] += self.lp.j[(r, c)] * qd;
            }
        }
        Motion::from_vec6(&v)
    }

    /// `X = Λ_q⁻¹ Jᵀ` (n x 6) for the chosen Jacobian, and `J X` (after `update`).
    fn task_mobility(&mut self, which: TaskJacobian) -> Mat6 {
        let n = self.lam.nrows();
        let j = match which {
            TaskJacobian::Generalized => &self.lp.j_g,
            TaskJacobian::Manipulator => &self.lp.j,
        };
        for c in 0..6 {
            for i in 0..n {
                self.x[(i, c)] = j[(c, i)];
            }
            cholesky_solve_in_place(&self.lam, self.x.column_mut(c).as_mut_slice());
        }
        let mut m = Mat6::zeros();
        for r in 0..6 {
            for c in 0..6 {
                m[(r, c)] = (0..n).map(|i| j[(r, i)] * self.x[(i, c)]).sum::<f64>();
            }
        }
        (m + m.transpose()) * 0.5
    }

    /// The end-effector mobility of the free orbital robot (after `update`):
    /// `J_g Λ_q⁻¹ J_gᵀ + J_b M_b⁻¹ J_bᵀ`, the end-effector acceleration per unit wrench.
    pub fn free_ee_mobility(&mut self) -> orbhls_core::Result<Mat6> {
        let base = self
            .lp
            .m_b
            .cholesky()
            .ok_or(Error::NotPositiveDefinite("locked inertia"))?
            .solve(&self.lp.j_b.transpose());
        let base = self.lp.j_b * base;
        Ok(self.task_mobility(TaskJacobian::Generalized) + (base + base.transpose()) * 0.5)
    }

    fn jac(&self, which: TaskJacobian) -> &DMatrix<f64> {
        match which {
            TaskJacobian::Generalized => &self.lp.j_g,
            TaskJacobian::Manipulator => &self.lp.j,
        }
    }

    /// `τ += Jᵀ F` for the chosen Jacobian.
    pub fn add_jt(&self, which: TaskJacobian, f: &Force, tau: &mut [f64]) {
        let (j, fv) = (self.jac(which), f.to_vec6());
        for (i, t) in tau.iter_mut().enumerate() {
            *t += (0..6).map(|r| j[(r, i)] * fv[r]).sum::<f64>();
        }
    }

    /// Projects the joint torques `x` on the dynamically consistent null space of the task,
    /// `x ← x − Jᵀ (J Λ_q⁻¹ Jᵀ)⁻¹ J Λ_q⁻¹ x`, so that they cause no task acceleration (after
    /// `update`; the inverse is regularized near singularities).
    pub fn project_null(&mut self, which: TaskJacobian, x: &mut [f64]) {
        let n = x.len();
        let a = self.task_mobility(which) + Mat6::identity() * 1e-9;
        let mut jx = Vec6::zeros();
        for r in 0..6 {
            jx[r] = (0..n).map(|i| self.x[(i, r)] * x[i]).sum();
        }
        let Some(ch) = a.cholesky() else { return };
        let y = ch.solve(&jx);
        let j = self.jac(which);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi -= (0..6).map(|r| j[(r, i)] * y[r]).sum::<f64>();
        }
    }
}
