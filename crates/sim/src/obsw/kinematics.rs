//! End-effector kinematics and inertia of the orbital robot for the Cartesian controllers,
//! with preallocated buffers (no allocation per command).

use nalgebra::DMatrix;
use orbhls_core::linalg::{cholesky_in_place, cholesky_solve_in_place};
use orbhls_core::spatial::{Mat6, Vec6};
use orbhls_core::{Error, Force, Model, Motion, OrbitalRobot, OrbitalState, Se3};

/// Which Jacobian maps a task wrench to joint torques.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskJacobian {
    /// The generalized Jacobian `J_g = J − J_b A_l` (free-floating).
    Generalized,
    /// The manipulator Jacobian `J` (base held by its own controller).
    Manipulator,
}

/// The orbital robot's end-effector quantities at the joints of the last
/// [`update`](Self::update), copied out of its [`OrbitalRobot`] so that they stay readable
/// between updates.
#[derive(Clone, Debug)]
pub struct EeKinematics {
    robot: OrbitalRobot,
    /// Pose of the end-effector in `{B}`.
    ee_in_base: Se3,
    m_b: Mat6,
    j_b: Mat6,
    j: DMatrix<f64>,
    j_g: DMatrix<f64>,
    lambda_q: DMatrix<f64>,
    lam: DMatrix<f64>,
    x: DMatrix<f64>,
}

impl EeKinematics {
    /// Buffers for the floating `orbital` model with the end-effector `ee_frame`.
    pub fn new(orbital: &Model, ee_frame: &str) -> orbhls_core::Result<Self> {
        let robot = OrbitalRobot::new(orbital, ee_frame)?;
        let n = robot.nq();
        Ok(Self {
            robot,
            ee_in_base: Se3::identity(),
            m_b: Mat6::identity(),
            j_b: Mat6::zeros(),
            j: DMatrix::zeros(6, n),
            j_g: DMatrix::zeros(6, n),
            lambda_q: DMatrix::zeros(n, n),
            lam: DMatrix::zeros(n, n),
            x: DMatrix::zeros(n, 6),
        })
    }

    /// Decouples at the state's joints and factors the reduced inertia `Λ_q`.
    pub fn update(&mut self, s: &OrbitalState) -> orbhls_core::Result<()> {
        self.update_at(s.q.as_slice())
    }

    /// As [`EeKinematics::update`], at the joint positions `q`.
    pub fn update_at(&mut self, q: &[f64]) -> orbhls_core::Result<()> {
        let c = self.robot.configure(q)?.with_jacobians();
        let lp = c.lp();
        self.ee_in_base = c.ee_pose();
        self.m_b = lp.m_b();
        self.j_b = lp.j_b();
        self.j.copy_from(lp.j());
        self.j_g.copy_from(lp.j_g());
        self.lambda_q.copy_from(lp.lambda_q());
        self.lam.copy_from(lp.lambda_q());
        cholesky_in_place(&mut self.lam, "reduced inertia")
    }

    /// The locked inertia `M_b` (after `update`).
    pub fn m_b(&self) -> &Mat6 {
        &self.m_b
    }

    /// The reduced inertia `Λ_q` (after `update`).
    pub fn lambda_q(&self) -> &DMatrix<f64> {
        &self.lambda_q
    }

    /// Pose of the end-effector in the inertial frame (after `update`).
    pub fn ee_pose(&self, g_b: &Se3) -> Se3 {
        g_b.compose(&self.ee_in_base)
    }

    /// Body twist of the end-effector, `V_e = J_b V_b + J q̇` (after `update`).
    pub fn ee_twist(&self, s: &OrbitalState) -> Motion {
        let mut v: Vec6 = self.j_b * s.v_b.to_vec6();
        for (c, qd) in s.qd.iter().enumerate() {
            for r in 0..6 {
                v[r] += self.j[(r, c)] * qd;
            }
        }
        Motion::from_vec6(&v)
    }

    /// `X = Λ_q⁻¹ Jᵀ` (n x 6) for the chosen Jacobian, and `J X` (after `update`).
    fn task_mobility(&mut self, which: TaskJacobian) -> Mat6 {
        let n = self.lam.nrows();
        let j = match which {
            TaskJacobian::Generalized => &self.j_g,
            TaskJacobian::Manipulator => &self.j,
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
            .m_b
            .cholesky()
            .ok_or(Error::NotPositiveDefinite("locked inertia"))?
            .solve(&self.j_b.transpose());
        let base = self.j_b * base;
        Ok(self.task_mobility(TaskJacobian::Generalized) + (base + base.transpose()) * 0.5)
    }

    fn jac(&self, which: TaskJacobian) -> &DMatrix<f64> {
        match which {
            TaskJacobian::Generalized => &self.j_g,
            TaskJacobian::Manipulator => &self.j,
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
