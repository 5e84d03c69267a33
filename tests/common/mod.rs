//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use nalgebra::DMatrix;
use orbhls::{model_from_urdf_file, Model, Root};

/// Path of a file in `assets/`.
pub fn asset(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("assets")
        .join(name)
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

/// Largest absolute difference, relative to max(1, largest |want|).
pub fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "length mismatch");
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
