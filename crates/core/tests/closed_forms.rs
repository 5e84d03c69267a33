//! The recursive algorithms against hand-derived closed-form dynamics:
//!
//! 1. a single pendulum (fixed base, one revolute joint): `crba`, `rnea`,
//!    `generalized_gravity`, `aba`, kinetic and potential energy;
//! 2. the planar double pendulum: the textbook `M(q)`, Coriolis and gravity terms against
//!    `crba`, `bias_forces`, `generalized_gravity`, `rnea`, `aba` and the energies;
//! 3. a free rigid body (floating base, no joints): Euler's and Newton's equations in the
//!    body frame, the general body-frame equation `M V̇ − ad_Vᵀ M V = F` with the centre of
//!    mass off the origin, `crba`, `momentum`, kinetic energy, conservation of `|I ω|` and of
//!    the kinetic energy over a 1 s RK4 run of torque-free motion, and free fall.
//!
//! Tolerance: 1e-12 on the largest absolute error relative to max(1, largest |expected|),
//! except for the RK4 run, where the conserved quantities must stay within 1e-9 of their
//! initial values, relative to those values.

use nalgebra::{Matrix2, Matrix3, Matrix6, Rotation3, Vector2, Vector3, Vector6};
use orbhls_core::algorithms::*;
use orbhls_core::{Data, Inertia, JointKind, JointLimits, Model, ModelBuilder, Root, Se3};

const TOL: f64 = 1e-12;
/// Drift allowed on the conserved quantities of the RK4 run.
const DRIFT_TOL: f64 = 1e-9;
/// Magnitude of gravity, which points along −z.
const G0: f64 = 9.81;
/// States tried per test.
const STATES: usize = 12;

/// Asserts that the largest absolute error, relative to max(1, largest |want|), is at most
/// `tol`.
#[track_caller]
fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length mismatch");
    assert!(
        got.iter().all(|x| x.is_finite()),
        "{what}: non-finite {got:?}"
    );
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale;
    assert!(
        err <= tol,
        "{what}: relative error {err:e} > {tol:e}\n got  {got:?}\n want {want:?}"
    );
}

/// Deterministic uniform samples (64-bit LCG with Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn vec3(&mut self, r: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-r, r),
            self.uniform(-r, r),
            self.uniform(-r, r),
        )
    }

    fn vec6(&mut self, r_lin: f64, r_ang: f64) -> Vector6<f64> {
        let (l, a) = (self.vec3(r_lin), self.vec3(r_ang));
        Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
    }
}

/// `â` with `â b = a × b`.
fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The 6x6 matrix `[[a, b], [c, d]]`.
fn blocks(a: &Matrix3<f64>, b: &Matrix3<f64>, c: &Matrix3<f64>, d: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(d);
    m
}

/// `ad_V = [[ω̂, v̂], [0, ω̂]]` for `V = [v; ω]`.
fn ad(v: &Vector6<f64>) -> Matrix6<f64> {
    let lin = skew(&v.fixed_rows::<3>(0).into());
    let ang = skew(&v.fixed_rows::<3>(3).into());
    blocks(&ang, &lin, &Matrix3::zeros(), &ang)
}

/// A symmetric tensor from its diagonal and its (xy, xz, yz) products.
fn tensor(diag: [f64; 3], off: [f64; 3]) -> Matrix3<f64> {
    Matrix3::new(
        diag[0], off[0], off[1], off[0], diag[1], off[2], off[1], off[2], diag[2],
    )
}

fn revolute_y() -> JointKind {
    JointKind::Revolute { axis: Vector3::y() }
}

fn fixed_builder(name: &str) -> ModelBuilder {
    let mut b = ModelBuilder::new(name, "world", Root::Fixed, Inertia::zero()).unwrap();
    b.gravity(Vector3::new(0.0, 0.0, -G0)).unwrap();
    b
}

/// Hinge about y at `origin` in the world; a link of mass `m` with its centre of mass at
/// `(0, d, −l)` (hanging down at `q = 0`, offset by `d` along the axis, which changes
/// nothing) and rotational inertia `i_c` about it, products of inertia included.
struct Pendulum {
    m: f64,
    l: f64,
    d: f64,
    i_c: Matrix3<f64>,
    origin: Vector3<f64>,
}

impl Pendulum {
    fn model(&self) -> Model {
        let mut b = fixed_builder("pendulum");
        let com = Vector3::new(0.0, self.d, -self.l);
        b.add_joint(
            "world",
            "hinge",
            revolute_y(),
            Se3::from_translation(self.origin),
            "link",
            Inertia::from_com(self.m, com, self.i_c),
            JointLimits::default(),
        )
        .unwrap();
        b.build().unwrap()
    }

    /// `M = I_yy + m l²`.
    fn inertia(&self) -> f64 {
        self.i_c[(1, 1)] + self.m * self.l * self.l
    }

    /// The centre of mass is at height `z₀ − l cos q`: `U = m g₀ (z₀ − l cos q)`.
    fn potential(&self, q: f64) -> f64 {
        self.m * G0 * (self.origin.z - self.l * q.cos())
    }

    /// `g(q) = ∂U/∂q = m g₀ l sin q`.
    fn gravity(&self, q: f64) -> f64 {
        self.m * G0 * self.l * q.sin()
    }
}

#[test]
fn single_pendulum_matches_closed_form() {
    let p = Pendulum {
        m: 1.7,
        l: 0.45,
        d: 0.06,
        i_c: tensor([0.10, 0.09, 0.07], [0.01, -0.02, 0.015]),
        origin: Vector3::new(0.2, -0.1, 1.3),
    };
    let model = p.model();
    let mut data = Data::new(&model);
    let base = Se3::identity();
    let mut rng = Lcg(1);
    for _ in 0..STATES {
        let q = rng.uniform(-3.0, 3.0);
        let qd = rng.uniform(-4.0, 4.0);
        let qdd = rng.uniform(-10.0, 10.0);
        let tau = rng.uniform(-10.0, 10.0);

        crba(&model, &mut data, &[q]).unwrap();
        assert_close("M", data.m.as_slice(), &[p.inertia()], TOL);
        generalized_gravity(&model, &mut data, &base, &[q]).unwrap();
        assert_close("g", data.g.as_slice(), &[p.gravity(q)], TOL);
        // No velocity term for a single hinge: the centrifugal force passes through the axis.
        rnea(&model, &mut data, &base, &[q], &[qd], &[qdd]).unwrap();
        let want = p.inertia() * qdd + p.gravity(q);
        assert_close("rnea", data.tau.as_slice(), &[want], TOL);
        aba(&model, &mut data, &base, &[q], &[qd], &[tau]).unwrap();
        let want = (tau - p.gravity(q)) / p.inertia();
        assert_close("aba", data.ddq.as_slice(), &[want], TOL);
        let t = kinetic_energy(&model, &mut data, &[q], &[qd]).unwrap();
        assert_close("T", &[t], &[0.5 * p.inertia() * qd * qd], TOL);
        let u = potential_energy(&model, &mut data, &base, &[q]).unwrap();
        assert_close("U", &[u], &[p.potential(q)], TOL);
    }
}

/// Two hinges about y, both hanging down at `q = 0`: the first at `origin`, the second at
/// `(0, e, −l1)` in link 1. Link `k` has mass `mk`, its centre of mass at `(0, dk, −ck)` and
/// rotational inertia `i_ck` about it. The offsets `e`, `dk` along the axis and the
/// products of inertia do not enter the planar dynamics; `Ik` below is `i_ck[yy]`.
struct DoublePendulum {
    m1: f64,
    m2: f64,
    l1: f64,
    c1: f64,
    c2: f64,
    d1: f64,
    d2: f64,
    e: f64,
    i_c1: Matrix3<f64>,
    i_c2: Matrix3<f64>,
    origin: Vector3<f64>,
}

impl DoublePendulum {
    fn model(&self) -> Model {
        let mut b = fixed_builder("double_pendulum");
        b.add_joint(
            "world",
            "hinge1",
            revolute_y(),
            Se3::from_translation(self.origin),
            "link1",
            Inertia::from_com(self.m1, Vector3::new(0.0, self.d1, -self.c1), self.i_c1),
            JointLimits::default(),
        )
        .unwrap();
        b.add_joint(
            "link1",
            "hinge2",
            revolute_y(),
            Se3::from_translation(Vector3::new(0.0, self.e, -self.l1)),
            "link2",
            Inertia::from_com(self.m2, Vector3::new(0.0, self.d2, -self.c2), self.i_c2),
            JointLimits::default(),
        )
        .unwrap();
        b.build().unwrap()
    }

    /// `M11 = I1 + I2 + m1 c1² + m2 (l1² + c2² + 2 l1 c2 cos q2)`,
    /// `M12 = I2 + m2 (c2² + l1 c2 cos q2)`, `M22 = I2 + m2 c2²`.
    fn mass_matrix(&self, q: &[f64; 2]) -> Matrix2<f64> {
        let k = self.m2 * self.l1 * self.c2 * q[1].cos();
        let m22 = self.i_c2[(1, 1)] + self.m2 * self.c2 * self.c2;
        let m11 = self.i_c1[(1, 1)]
            + self.m1 * self.c1 * self.c1
            + self.m2 * self.l1 * self.l1
            + m22
            + 2.0 * k;
        Matrix2::new(m11, m22 + k, m22 + k, m22)
    }

    /// `C q̇ = [−h (2 q̇1 q̇2 + q̇2²), h q̇1²]` with `h = m2 l1 c2 sin q2`.
    fn coriolis(&self, q: &[f64; 2], qd: &[f64; 2]) -> Vector2<f64> {
        let h = self.m2 * self.l1 * self.c2 * q[1].sin();
        Vector2::new(
            -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            h * qd[0] * qd[0],
        )
    }

    /// `U = m1 g₀ (z₀ − c1 cos q1) + m2 g₀ (z₀ − l1 cos q1 − c2 cos(q1 + q2))`.
    fn potential(&self, q: &[f64; 2]) -> f64 {
        let z0 = self.origin.z;
        self.m1 * G0 * (z0 - self.c1 * q[0].cos())
            + self.m2 * G0 * (z0 - self.l1 * q[0].cos() - self.c2 * (q[0] + q[1]).cos())
    }

    /// `g = ∂U/∂q = g₀ [(m1 c1 + m2 l1) sin q1 + m2 c2 sin(q1 + q2), m2 c2 sin(q1 + q2)]`.
    fn gravity(&self, q: &[f64; 2]) -> Vector2<f64> {
        let s12 = (q[0] + q[1]).sin();
        Vector2::new(
            G0 * ((self.m1 * self.c1 + self.m2 * self.l1) * q[0].sin() + self.m2 * self.c2 * s12),
            G0 * self.m2 * self.c2 * s12,
        )
    }
}

#[test]
fn double_pendulum_matches_textbook_equations() {
    let p = DoublePendulum {
        m1: 2.3,
        m2: 1.4,
        l1: 0.8,
        c1: 0.35,
        c2: 0.3,
        d1: 0.04,
        d2: -0.05,
        e: 0.12,
        i_c1: tensor([0.10, 0.09, 0.07], [0.01, -0.02, 0.015]),
        i_c2: tensor([0.05, 0.06, 0.04], [-0.005, 0.008, 0.01]),
        origin: Vector3::new(-0.3, 0.25, 2.0),
    };
    let model = p.model();
    let mut data = Data::new(&model);
    let base = Se3::identity();
    let mut rng = Lcg(2);
    for _ in 0..STATES {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let qd = [rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0)];
        let qdd = Vector2::new(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0));
        let tau = Vector2::new(rng.uniform(-20.0, 20.0), rng.uniform(-10.0, 10.0));
        let mass = p.mass_matrix(&q);
        let bias = p.coriolis(&q, &qd);
        let grav = p.gravity(&q);

        crba(&model, &mut data, &q).unwrap();
        assert_close("M", data.m.as_slice(), mass.as_slice(), TOL);
        bias_forces(&model, &mut data, &q, &qd).unwrap();
        assert_close("C qd", data.nle.as_slice(), bias.as_slice(), TOL);
        generalized_gravity(&model, &mut data, &base, &q).unwrap();
        assert_close("g", data.g.as_slice(), grav.as_slice(), TOL);
        rnea(&model, &mut data, &base, &q, &qd, qdd.as_slice()).unwrap();
        let want = mass * qdd + bias + grav;
        assert_close("rnea", data.tau.as_slice(), want.as_slice(), TOL);
        aba(&model, &mut data, &base, &q, &qd, tau.as_slice()).unwrap();
        let want = mass.try_inverse().unwrap() * (tau - bias - grav);
        assert_close("aba", data.ddq.as_slice(), want.as_slice(), TOL);
        let qd_v = Vector2::from(qd);
        let t = kinetic_energy(&model, &mut data, &q, &qd).unwrap();
        assert_close("T", &[t], &[0.5 * qd_v.dot(&(mass * qd_v))], TOL);
        let u = potential_energy(&model, &mut data, &base, &q).unwrap();
        assert_close("U", &[u], &[p.potential(&q)], TOL);
    }
}

/// A free rigid body of mass `m`, centre of mass `c` in the body frame and rotational
/// inertia `i_c` about it.
struct Body {
    m: f64,
    c: Vector3<f64>,
    i_c: Matrix3<f64>,
}

impl Body {
    fn asymmetric(c: Vector3<f64>) -> Self {
        Self {
            m: 3.2,
            c,
            i_c: tensor([0.9, 0.6, 0.4], [0.05, -0.03, 0.02]),
        }
    }

    fn model(&self, gravity: Vector3<f64>) -> Model {
        let inertia = Inertia::from_com(self.m, self.c, self.i_c);
        let mut b = ModelBuilder::new("free", "body", Root::Floating, inertia).unwrap();
        b.gravity(gravity).unwrap();
        b.build().unwrap()
    }

    /// `[[m 1, −m ĉ], [m ĉ, I_c − m ĉ ĉ]]`.
    fn spatial_inertia(&self) -> Matrix6<f64> {
        let ch = skew(&self.c);
        blocks(
            &(Matrix3::identity() * self.m),
            &(-ch * self.m),
            &(ch * self.m),
            &(self.i_c - ch * ch * self.m),
        )
    }

    /// `M V̇ − ad_Vᵀ (M V)`: the body wrench that produces `V̇` at twist `V`.
    fn newton_euler(&self, v: &Vector6<f64>, dv: &Vector6<f64>) -> Vector6<f64> {
        let mm = self.spatial_inertia();
        mm * dv - ad(v).transpose() * (mm * v)
    }
}

/// `V̇ = aba(V, F)` of a single-body floating model.
fn free_body_aba(
    model: &Model,
    data: &mut Data,
    base: &Se3,
    v: &Vector6<f64>,
    f: &Vector6<f64>,
) -> Vector6<f64> {
    aba(model, data, base, &[], v.as_slice(), f.as_slice()).unwrap();
    Vector6::from_column_slice(data.ddq.as_slice())
}

#[test]
fn free_body_with_com_at_origin_obeys_euler_and_newton() {
    let body = Body::asymmetric(Vector3::zeros());
    let model = body.model(Vector3::zeros());
    assert_eq!((model.nq(), model.nv()), (0, 6));
    let mut data = Data::new(&model);
    let mut rng = Lcg(3);
    for _ in 0..STATES {
        let v = rng.vec6(2.0, 3.0);
        let f = rng.vec6(10.0, 5.0);
        let dv = free_body_aba(&model, &mut data, &Se3::identity(), &v, &f);
        let (lin, ang) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
        let (dlin, dang) = (dv.fixed_rows::<3>(0), dv.fixed_rows::<3>(3));
        // m (v̇ + ω × v) = f and I ω̇ + ω × (I ω) = n.
        let newton = (dlin + ang.cross(&lin)) * body.m;
        let euler = body.i_c * dang + ang.cross(&(body.i_c * ang));
        assert_close("Newton", newton.as_slice(), &f.as_slice()[..3], TOL);
        assert_close("Euler", euler.as_slice(), &f.as_slice()[3..], TOL);
    }
}

#[test]
fn free_body_with_com_offset_obeys_body_frame_equation() {
    let body = Body::asymmetric(Vector3::new(0.12, -0.07, 0.2));
    let model = body.model(Vector3::zeros());
    let mut data = Data::new(&model);
    let base = Se3::identity();
    let mm = body.spatial_inertia();

    crba(&model, &mut data, &[]).unwrap();
    assert_close("M", data.m.as_slice(), mm.as_slice(), TOL);
    let mut rng = Lcg(4);
    for _ in 0..STATES {
        let v = rng.vec6(2.0, 3.0);
        let f = rng.vec6(10.0, 5.0);
        let dv = rng.vec6(5.0, 5.0);

        let got = free_body_aba(&model, &mut data, &base, &v, &f);
        assert_close(
            "aba",
            body.newton_euler(&v, &got).as_slice(),
            f.as_slice(),
            TOL,
        );
        rnea(&model, &mut data, &base, &[], v.as_slice(), dv.as_slice()).unwrap();
        let want = body.newton_euler(&v, &dv);
        assert_close("rnea", data.tau.as_slice(), want.as_slice(), TOL);
        let p = momentum(&model, &mut data, &[], v.as_slice()).unwrap();
        assert_close("momentum", p.to_vec6().as_slice(), (mm * v).as_slice(), TOL);
        let t = kinetic_energy(&model, &mut data, &[], v.as_slice()).unwrap();
        assert_close("T", &[t], &[0.5 * v.dot(&(mm * v))], TOL);
    }
}

#[test]
fn torque_free_rk4_conserves_angular_momentum_and_energy() {
    let body = Body::asymmetric(Vector3::zeros());
    let model = body.model(Vector3::zeros());
    let mut data = Data::new(&model);
    let (base, zero) = (Se3::identity(), Vector6::zeros());
    let mut deriv = |v: &Vector6<f64>| free_body_aba(&model, &mut data, &base, v, &zero);
    let invariants = |v: &Vector6<f64>| {
        let (lin, ang) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
        let i_w = body.i_c * ang;
        let energy = 0.5 * (body.m * lin.norm_squared() + ang.dot(&i_w));
        (i_w.norm(), energy)
    };
    // A tumbling state, spinning about all three axes.
    let start = Vector6::new(0.4, -0.3, 0.2, 1.1, -2.3, 1.7);
    let mut v = start;
    let (h0, e0) = invariants(&v);
    let dt = 1e-3;
    for _ in 0..1000 {
        let k1 = deriv(&v);
        let k2 = deriv(&(v + k1 * (dt / 2.0)));
        let k3 = deriv(&(v + k2 * (dt / 2.0)));
        let k4 = deriv(&(v + k3 * dt));
        v += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    // The twist itself must have moved a lot, or conservation would prove nothing.
    let moved = (v - start).norm();
    assert!(moved > 0.5, "the twist barely changed: {moved}");
    let (h1, e1) = invariants(&v);
    assert!((h1 - h0).abs() <= DRIFT_TOL * h0, "|I w|: {h0} -> {h1}");
    assert!((e1 - e0).abs() <= DRIFT_TOL * e0, "T: {e0} -> {e1}");
}

#[test]
fn free_body_falls_freely_under_gravity() {
    let body = Body::asymmetric(Vector3::zeros());
    let g = Vector3::new(0.0, 0.0, -G0);
    let model = body.model(Vector3::zeros()).with_gravity(g).unwrap();
    let mut data = Data::new(&model);
    let i_inv = body.i_c.try_inverse().unwrap();
    let mut rng = Lcg(5);
    for _ in 0..STATES {
        let rot = Rotation3::from_scaled_axis(rng.vec3(2.0)).into_inner();
        let base = Se3::new(rot, rng.vec3(5.0));
        let v = rng.vec6(2.0, 3.0);
        let (lin, ang) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
        // v̇ = Rᵀ g − ω × v, ω̇ = −I⁻¹ (ω × I ω).
        let dlin = rot.transpose() * g - ang.cross(&lin);
        let dang = -i_inv * ang.cross(&(body.i_c * ang));
        let want = Vector6::new(dlin.x, dlin.y, dlin.z, dang.x, dang.y, dang.z);
        let got = free_body_aba(&model, &mut data, &base, &v, &Vector6::zeros());
        assert_close("free fall", got.as_slice(), want.as_slice(), TOL);
    }
}
