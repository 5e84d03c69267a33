//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use nalgebra::DMatrix;
use orbhls_core::spatial::{exp_se3, exp_so3, Mat3, Vec3};
use orbhls_core::{
    model_from_urdf_file, Inertia, JointKind, JointLimits, Model, ModelBuilder, Motion, Root, Se3,
};

/// Path of a file in `assets/`.
pub fn asset(name: &str) -> PathBuf {
    // The core's tests run from `crates/core`; the root crate's include this module too.
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = if here.join("assets").is_dir() {
        here
    } else {
        here.join("../..")
    };
    root.join("assets").join(name)
}

/// The fixed-base LWR-4.
pub fn lwr4() -> Model {
    model_from_urdf_file(asset("lwr4.urdf"), Root::Fixed).expect("lwr4.urdf loads")
}

/// The orbital LWR-4 (105 kg spacecraft, floating).
pub fn orbital_lwr4() -> Model {
    model_from_urdf_file(asset("orbital_lwr4.urdf"), Root::Floating)
        .expect("orbital_lwr4.urdf loads")
}

/// Largest absolute difference, relative to max(1, largest |want|); infinite when any value
/// is not finite.
pub fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "length mismatch");
    if got.iter().chain(want).any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Asserts `rel_err(got, want) <= tol`.
#[track_caller]
pub fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    let e = rel_err(got, want);
    assert!(
        e <= tol,
        "{what}: relative error {e:e} > {tol:e}\n got  {got:?}\n want {want:?}"
    );
}

/// Row-major flattening of a matrix.
pub fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.len());
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            out.push(m[(r, c)]);
        }
    }
    out
}

/// A small deterministic generator (SplitMix64) for building random models and states.
pub struct Rng(pub u64);

impl Rng {
    /// Next raw 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform index in [0, n).
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// A vector with entries uniform in [lo, hi).
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
    /// A 3-vector with entries uniform in [lo, hi).
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
    /// A random rotation.
    pub fn rotation(&mut self) -> Mat3 {
        exp_so3(&self.vec3(-3.0, 3.0))
    }
    /// A random pose within a 1 m cube.
    pub fn pose(&mut self) -> Se3 {
        Se3::new(self.rotation(), self.vec3(-0.5, 0.5))
    }
    /// A random physically consistent inertia: principal moments from a random ellipsoid of
    /// mass (so the triangle inequality holds), random axes and centre of mass.
    pub fn inertia(&mut self) -> Inertia {
        let m = self.uniform(0.2, 5.0);
        let (a, b, c) = (
            self.uniform(0.05, 0.4),
            self.uniform(0.05, 0.4),
            self.uniform(0.05, 0.4),
        );
        let d = Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 5.0);
        let r = self.rotation();
        let ic = r * Mat3::from_diagonal(&d) * r.transpose();
        Inertia::from_com(m, self.vec3(-0.3, 0.3), ic)
    }
    /// A random axis: axis-aligned (either sign) one time in three, otherwise general.
    pub fn axis(&mut self) -> Vec3 {
        if self.index(3) == 0 {
            let mut a = Vec3::zeros();
            a[self.index(3)] = if self.index(2) == 0 { 1.0 } else { -1.0 };
            a
        } else {
            self.vec3(-1.0, 1.0).normalize()
        }
    }
}

/// A random tree of `n` moving bodies (revolute and prismatic joints about random axes,
/// random branching), some fixed links and a frame named `ee` on the last body.
pub fn random_model(seed: u64, n: usize, floating: bool) -> Model {
    let mut rng = Rng(seed);
    let root = if floating {
        Root::Floating
    } else {
        Root::Fixed
    };
    let root_inertia = if floating {
        rng.inertia()
    } else {
        Inertia::zero()
    };
    let mut b = ModelBuilder::new("random", "l0", root, root_inertia).unwrap();
    let mut links = vec!["l0".to_string()];
    for i in 1..=n {
        let parent = links[if rng.index(3) == 0 {
            rng.index(links.len())
        } else {
            links.len() - 1
        }]
        .clone();
        let axis = rng.axis();
        let kind = if rng.index(4) == 0 {
            JointKind::Prismatic { axis }
        } else {
            JointKind::Revolute { axis }
        };
        let name = format!("l{i}");
        let (origin, inertia) = (rng.pose(), rng.inertia());
        b.add_joint(
            &parent,
            &format!("j{i}"),
            kind,
            origin,
            &name,
            inertia,
            JointLimits::default(),
        )
        .unwrap();
        if rng.index(4) == 0 {
            let fixed = format!("f{i}");
            let (fo, fi) = (rng.pose(), rng.inertia());
            b.add_fixed(&name, &format!("fj{i}"), fo, &fixed, fi)
                .unwrap();
            links.push(fixed);
        }
        links.push(name);
    }
    let last = links.last().unwrap().clone();
    let ee = rng.pose();
    b.add_frame(&last, "ee", ee).unwrap();
    b.build().unwrap()
}

/// One Runge-Kutta-Munthe-Kaas step (fourth order) of `ġ = g V(g, z)^`, `ż = f(g, z)` on
/// SE(3) x R^m, with `deriv(g, z) -> (V, ż)`.
pub fn rkmk4<F>(g: &mut Se3, z: &mut Vec<f64>, dt: f64, mut deriv: F)
where
    F: FnMut(&Se3, &[f64]) -> (Motion, Vec<f64>),
{
    // ξ̇ = dexp⁻¹_{−ξ} V ≈ V + ½ [ξ, V] + 1/12 [ξ, [ξ, V]] for g = g₀ exp(ξ).
    let dexp_inv = |xi: &Motion, v: &Motion| {
        let b = xi.cross_motion(v);
        *v + b * 0.5 + xi.cross_motion(&b) * (1.0 / 12.0)
    };
    let axpy = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let weights = [1.0, 2.0, 2.0, 1.0];
    let fractions = [0.5, 0.5, 1.0];
    let (mut xi, mut gs, mut zs) = (Motion::zero(), *g, z.clone());
    let (mut sum_xi, mut sum_z) = (Motion::zero(), vec![0.0; z.len()]);
    for stage in 0..4 {
        let (v, kz) = deriv(&gs, &zs);
        let kxi = dexp_inv(&xi, &v);
        sum_xi += kxi * weights[stage];
        sum_z = axpy(&sum_z, &kz, weights[stage]);
        if stage < 3 {
            let h = fractions[stage] * dt;
            xi = kxi * h;
            gs = g.compose(&exp_se3(&xi));
            zs = axpy(z, &kz, h);
        }
    }
    *g = g.compose(&exp_se3(&(sum_xi * (dt / 6.0))));
    *z = axpy(z, &sum_z, dt / 6.0);
}

/// Distance between two poses: `|log(a⁻¹ b)|` (mixed rad and m, as in `docs/method.md` § Conventions).
pub fn pose_error(a: &Se3, b: &Se3) -> f64 {
    orbhls_core::spatial::log_se3(&a.inv_compose(b))
        .to_vec6()
        .norm()
}
