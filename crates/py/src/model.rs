//! `orbhls.Model`: a kinematic tree from URDF and its rigid-body algorithms.

use std::sync::{Mutex, MutexGuard};

use numpy::{PyArray1, PyArray2, PyArray3};
use orbhls_core::algorithms as alg;
use orbhls_core::lp::{decouple, LpData};
use orbhls_core::spatial::{Mat3, Se3, Vec3};
use orbhls_core::{
    model_from_urdf_file, Data, Error, FrameId, Model, OrbitalBuilder, Root, Spacecraft,
};
use pyo3::prelude::*;

use crate::batch;
use crate::convert::{
    bool_arg, core_err, dmat_out, f64_arg, force_out, mat6_out, matrix, path_arg, pose_or_identity,
    pose_out, str_arg, vec_out, vector, vector_or_zeros,
};
use crate::OrbhlsError;

/// The preallocated workspaces of one model.
#[derive(Debug)]
struct Workspace {
    data: Data,
    lp: Option<LpData>,
}

/// A robot model loaded from URDF, fixed-base or floating-base.
///
/// Conventions: twists ``[v; w]`` linear first, wrenches ``[f; n]`` force first, body frames.
/// For a floating base, ``v = [V_b; qdot]`` (V_b the base body twist in the base frame) and
/// generalized forces are ``[F_b; tau]`` (F_b the wrench at the base, in the base frame).
/// Units: SI (m, kg, s, rad, N, N m).
#[pyclass(name = "Model", module = "orbhls", frozen)]
#[derive(Debug)]
pub struct PyModel {
    pub(crate) model: Model,
    ws: Mutex<Workspace>,
}

impl PyModel {
    fn new(model: Model) -> PyResult<Self> {
        let lp = if model.is_floating() {
            Some(LpData::new(&model).map_err(core_err)?)
        } else {
            None
        };
        Ok(Self {
            ws: Mutex::new(Workspace {
                data: Data::new(&model),
                lp,
            }),
            model,
        })
    }

    /// The workspace; a poisoned lock (impossible without a panic) is recovered.
    fn lock(&self) -> MutexGuard<'_, Workspace> {
        self.ws.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn q(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        vector(q, "q", self.model.nq())
    }

    fn v(&self, v: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
        vector(v, name, self.model.nv())
    }

    pub(crate) fn frame(&self, frame: &Bound<'_, PyAny>) -> PyResult<FrameId> {
        let name = str_arg(frame, "frame")?;
        self.model.frame_id(&name).map_err(|e| {
            let known: Vec<&str> = self
                .model
                .frames()
                .iter()
                .map(|f| f.name.as_str())
                .collect();
            OrbhlsError::new_err(format!("{e} (known frames: {})", known.join(", ")))
        })
    }

    fn needs_floating(&self, what: &'static str) -> PyResult<()> {
        if self.model.is_floating() {
            Ok(())
        } else {
            Err(OrbhlsError::new_err(format!(
                "{} (load the URDF with Model.from_urdf(path, floating_base=True))",
                Error::NeedsFloatingBase(what)
            )))
        }
    }

    /// Runs `f` on the workspace with the GIL released.
    fn with_ws<T: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&Model, &mut Workspace) -> orbhls_core::Result<T> + Send,
    ) -> PyResult<T> {
        py.detach(|| {
            let mut ws = self.lock();
            f(&self.model, &mut ws)
        })
        .map_err(core_err)
    }

    /// Runs `f` on the algorithms' workspace with the GIL released (the batched calls).
    pub(crate) fn with_data<T: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&Model, &mut Data) -> T + Send,
    ) -> T {
        py.detach(|| f(&self.model, &mut self.lock().data))
    }

    /// Runs the decoupling at `q` for `frame` and hands the result to `f`.
    fn with_lp<T: Send>(
        &self,
        py: Python<'_>,
        what: &'static str,
        q: Vec<f64>,
        frame: FrameId,
        f: impl FnOnce(&LpData) -> T + Send,
    ) -> PyResult<T> {
        self.needs_floating(what)?;
        self.with_ws(py, |m, ws| {
            let Workspace { data, lp } = ws;
            let lp = lp.as_mut().ok_or(Error::NeedsFloatingBase(what))?;
            decouple(m, data, lp, &q, None, frame)?;
            Ok(f(lp))
        })
    }
}

#[pymethods]
impl PyModel {
    /// Loads a URDF file.
    ///
    /// ``floating_base=True`` makes the root link a free rigid body (the spacecraft), with
    /// ``nv = 6 + nq``. ``gravity`` is the gravity vector in the world frame (m/s^2); ``None``
    /// means ``(0, 0, -9.81)``. Raises ``OrbhlsError`` if the file cannot be read or the model
    /// is invalid.
    #[staticmethod]
    #[pyo3(
        signature = (path, floating_base = None, gravity = None),
        text_signature = "(path, floating_base=False, gravity=(0.0, 0.0, -9.81))"
    )]
    fn from_urdf(
        py: Python<'_>,
        path: &Bound<'_, PyAny>,
        floating_base: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let path = path_arg(path, "path")?;
        let floating_base = match floating_base {
            Some(b) if !b.is_none() => bool_arg(b, "floating_base")?,
            _ => false,
        };
        let g = match gravity {
            Some(g) if !g.is_none() => vector(g, "gravity", 3)?,
            _ => vec![0.0, 0.0, -9.81],
        };
        let root = if floating_base {
            Root::Floating
        } else {
            Root::Fixed
        };
        let model = py
            .detach(|| model_from_urdf_file(&path, root))
            .map_err(core_err)?
            .with_gravity(Vec3::new(g[0], g[1], g[2]))
            .map_err(core_err)?;
        Self::new(model)
    }

    /// An orbital robot composed in one call: the arm of the URDF file ``arm_urdf`` (loaded
    /// fixed-base) mounted on a spacecraft body, returned as a floating-base model.
    ///
    /// ``mass`` (kg), ``com`` (shape (3,), m, in the spacecraft frame {B}) and ``inertia``
    /// (shape (3, 3), kg m^2, about the centre of mass, axes of {B}) are the spacecraft's;
    /// ``mount`` (4x4, identity by default) is the pose of the arm's root link in {B}; the
    /// arm's root link keeps its mass, merged into the spacecraft body. ``gravity`` is zero by
    /// default. The root link is named ``spacecraft_link``. Raises ``OrbhlsError`` naming the
    /// argument for a non-physical spacecraft or mount, or a spacecraft link name the arm uses.
    #[staticmethod]
    #[pyo3(
        signature = (arm_urdf, mass, com, inertia, mount = None, gravity = None, spacecraft_link = None),
        text_signature = "(arm_urdf, mass, com, inertia, mount=numpy.eye(4), gravity=(0.0, 0.0, 0.0), spacecraft_link='spacecraft')"
    )]
    #[allow(clippy::too_many_arguments)]
    fn orbital(
        py: Python<'_>,
        arm_urdf: &Bound<'_, PyAny>,
        mass: &Bound<'_, PyAny>,
        com: &Bound<'_, PyAny>,
        inertia: &Bound<'_, PyAny>,
        mount: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
        spacecraft_link: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let path = path_arg(arm_urdf, "arm_urdf")?;
        let mass = f64_arg(mass, "mass")?;
        let com = vector(com, "com", 3)?;
        let inertia = Mat3::from_row_slice(&matrix(inertia, "inertia", 3, 3)?);
        let mount = pose_or_identity(mount, "mount")?;
        let g = vector_or_zeros(gravity, "gravity", 3)?;
        let link = match spacecraft_link {
            Some(l) if !l.is_none() => str_arg(l, "spacecraft_link")?,
            _ => "spacecraft".to_string(),
        };
        let spacecraft = Spacecraft::new(mass, Vec3::new(com[0], com[1], com[2]), inertia);
        let model = py
            .detach(|| {
                OrbitalBuilder::from_urdf(&path, spacecraft)?
                    .spacecraft_link(&link)
                    .mount(mount)
                    .gravity(Vec3::new(g[0], g[1], g[2]))
                    .build()
            })
            .map_err(core_err)?;
        Self::new(model)
    }

    /// The robot's name (from the URDF).
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Number of joint coordinates (movable joints).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Number of generalized velocities: ``nq`` (fixed base) or ``6 + nq`` (floating base).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// True for a floating-base model.
    #[getter]
    fn is_floating(&self) -> bool {
        self.model.is_floating()
    }

    /// Names of the movable joints, in the order of ``q``.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names().to_vec()
    }

    /// Names of every frame: each URDF link, plus extra named frames.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// Gravity in the world frame (m/s^2), shape (3,).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.gravity().as_slice())
    }

    /// Lower position limits (rad or m), shape (nq,); ``-inf`` where none is given.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let x: Vec<f64> = self.model.limits().iter().map(|l| l.lower).collect();
        vec_out(py, &x)
    }

    /// Upper position limits (rad or m), shape (nq,); ``inf`` where none is given.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let x: Vec<f64> = self.model.limits().iter().map(|l| l.upper).collect();
        vec_out(py, &x)
    }

    /// Velocity limits (rad/s or m/s), shape (nq,); ``inf`` where none is given.
    #[getter]
    fn velocity_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let x: Vec<f64> = self.model.limits().iter().map(|l| l.velocity).collect();
        vec_out(py, &x)
    }

    /// Effort limits (N m or N), shape (nq,); ``inf`` where none is given.
    #[getter]
    fn effort_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let x: Vec<f64> = self.model.limits().iter().map(|l| l.effort).collect();
        vec_out(py, &x)
    }

    /// Total mass (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Joint-space inertia ``M(q)``, shape (nv, nv); for a floating base
    /// ``[[M_b, M_bq], [M_bq^T, M_q]]`` at the base.
    fn crba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q)?;
        let m = self.with_ws(py, |m, ws| {
            alg::crba(m, &mut ws.data, &q)?;
            Ok(ws.data.m.clone())
        })?;
        Ok(dmat_out(py, &m))
    }

    /// Inverse dynamics with gravity: generalized forces, shape (nv,), that produce the
    /// acceleration ``a`` at ``(q, v)``. ``base_pose`` (4x4, world) matters only for gravity.
    #[pyo3(signature = (q, v, a, base_pose = None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        base_pose: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, a) = (self.q(q)?, self.v(v, "v")?, self.v(a, "a")?);
        let base = pose_or_identity(base_pose, "base_pose")?;
        let tau = self.with_ws(py, |m, ws| {
            alg::rnea(m, &mut ws.data, &base, &q, &v, &a)?;
            Ok(ws.data.tau.as_slice().to_vec())
        })?;
        Ok(vec_out(py, &tau))
    }

    /// Forward dynamics with gravity (articulated-body algorithm): the generalized
    /// acceleration, shape (nv,), under the generalized forces ``tau``.
    #[pyo3(signature = (q, v, tau, base_pose = None))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        base_pose: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, tau) = (self.q(q)?, self.v(v, "v")?, self.v(tau, "tau")?);
        let base = pose_or_identity(base_pose, "base_pose")?;
        let a = self.with_ws(py, |m, ws| {
            alg::aba(m, &mut ws.data, &base, &q, &v, &tau)?;
            Ok(ws.data.ddq.as_slice().to_vec())
        })?;
        Ok(vec_out(py, &a))
    }

    /// Generalized gravity forces ``g(q)``, shape (nv,): the forces that hold the robot
    /// still against gravity (for a floating base, the base wrench too).
    #[pyo3(signature = (q, base_pose = None))]
    fn gravity_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        base_pose: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.q(q)?;
        let base = pose_or_identity(base_pose, "base_pose")?;
        let g = self.with_ws(py, |m, ws| {
            alg::generalized_gravity(m, &mut ws.data, &base, &q)?;
            Ok(ws.data.g.as_slice().to_vec())
        })?;
        Ok(vec_out(py, &g))
    }

    /// Velocity bias ``c(q, v)`` (Coriolis and centrifugal forces, no gravity), shape (nv,).
    fn bias_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v) = (self.q(q)?, self.v(v, "v")?);
        let c = self.with_ws(py, |m, ws| {
            alg::bias_forces(m, &mut ws.data, &q, &v)?;
            Ok(ws.data.nle.as_slice().to_vec())
        })?;
        Ok(vec_out(py, &c))
    }

    /// Pose of ``frame`` in the world, a 4x4 homogeneous matrix; ``base_pose`` is the pose
    /// of the root in the world (identity by default).
    #[pyo3(signature = (q, frame, base_pose = None))]
    fn frame_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &Bound<'py, PyAny>,
        base_pose: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q)?;
        let fid = self.frame(frame)?;
        let base = pose_or_identity(base_pose, "base_pose")?;
        let g: Se3 = self.with_ws(py, |m, ws| {
            alg::forward_kinematics(m, &mut ws.data, &q)?;
            Ok(base.compose(&alg::frame_pose(m, &ws.data, fid)?))
        })?;
        Ok(pose_out(py, &g))
    }

    /// Body Jacobian of ``frame``, shape (6, nv), linear rows first: the frame's body twist
    /// is ``J @ v``. For a floating base the first six columns map the base twist.
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q)?;
        let fid = self.frame(frame)?;
        let j = self.with_ws(py, |m, ws| {
            alg::frame_jacobian(m, &mut ws.data, &q, fid)?;
            Ok(ws.data.j.clone())
        })?;
        Ok(dmat_out(py, &j))
    }

    /// Total spatial momentum ``[linear; angular]`` at the root, in the root frame (the base
    /// frame for a floating base: ``p = M_b V_b + M_bq qdot``), shape (6,).
    fn momentum<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v) = (self.q(q)?, self.v(v, "v")?);
        let p = self.with_ws(py, |m, ws| alg::momentum(m, &mut ws.data, &q, &v))?;
        Ok(force_out(py, &p))
    }

    /// Kinetic energy ``v^T M v / 2`` (J).
    fn kinetic_energy(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let (q, v) = (self.q(q)?, self.v(v, "v")?);
        self.with_ws(py, |m, ws| alg::kinetic_energy(m, &mut ws.data, &q, &v))
    }

    /// Gravitational potential energy (J), zero at the world origin's height; for a fixed
    /// base the root link is left out.
    #[pyo3(signature = (q, base_pose = None))]
    fn potential_energy(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        base_pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        let q = self.q(q)?;
        let base = pose_or_identity(base_pose, "base_pose")?;
        self.with_ws(py, |m, ws| {
            alg::potential_energy(m, &mut ws.data, &base, &q)
        })
    }

    /// Locked inertia ``M_b(q)`` of the whole robot at the base, in the base frame, 6x6
    /// (floating base only).
    fn locked_inertia<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.needs_floating("locked_inertia")?;
        let q = self.q(q)?;
        let m_b = self.with_ws(py, |m, ws| alg::locked_inertia(m, &mut ws.data, &q))?;
        Ok(mat6_out(py, &m_b))
    }

    /// Mechanical connection ``A_l = M_b^{-1} M_bq``, shape (6, nq) (floating base only).
    fn mechanical_connection<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.needs_floating("mechanical_connection")?;
        let q = self.q(q)?;
        let root = self.model.root_frame_id();
        let a_l = self.with_lp(py, "mechanical_connection", q, root, |lp| lp.a_l().clone())?;
        Ok(dmat_out(py, &a_l))
    }

    /// Reduced inertia ``Lambda_q = M_q - M_bq^T A_l``, shape (nq, nq) (floating base only).
    fn reduced_inertia<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.needs_floating("reduced_inertia")?;
        let q = self.q(q)?;
        let root = self.model.root_frame_id();
        let l = self.with_lp(py, "reduced_inertia", q, root, |lp| lp.lambda_q().clone())?;
        Ok(dmat_out(py, &l))
    }

    /// Generalized Jacobian ``J_g = J - J_b A_l`` of ``frame``, shape (6, nq), linear rows
    /// first (floating base only).
    fn generalized_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.needs_floating("generalized_jacobian")?;
        let q = self.q(q)?;
        let fid = self.frame(frame)?;
        let j_g = self.with_lp(py, "generalized_jacobian", q, fid, |lp| lp.j_g().clone())?;
        Ok(dmat_out(py, &j_g))
    }

    /// Inverse dynamics at ``N`` states at once: row ``k`` of the result, shape (N, nv), is
    /// ``rnea(q[k], v[k], a[k], base_pose[k])``. ``q`` has shape (N, nq), ``v`` and ``a``
    /// (N, nv); ``base_pose`` is one 4x4 pose for all states or one per state, (N, 4, 4).
    #[pyo3(signature = (q, v, a, base_pose = None))]
    fn rnea_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        base_pose: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        batch::rnea(self, py, q, v, a, base_pose)
    }

    /// Forward dynamics at ``N`` states at once: row ``k`` of the result, shape (N, nv), is
    /// ``aba(q[k], v[k], tau[k], base_pose[k])`` (shapes as in ``rnea_batch``).
    #[pyo3(signature = (q, v, tau, base_pose = None))]
    fn aba_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        base_pose: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        batch::aba(self, py, q, v, tau, base_pose)
    }

    /// Joint-space inertia at ``N`` states at once, shape (N, nv, nv), from ``q`` of shape
    /// (N, nq).
    fn crba_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        batch::crba(self, py, q)
    }

    /// Body Jacobian of ``frame`` at ``N`` states at once, shape (N, 6, nv), from ``q`` of
    /// shape (N, nq).
    fn frame_jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        batch::frame_jacobian(self, py, q, frame)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, {}, nq={}, nv={})",
            self.model.name(),
            if self.model.is_floating() {
                "floating"
            } else {
                "fixed"
            },
            self.model.nq(),
            self.model.nv()
        )
    }
}
