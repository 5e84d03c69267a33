//! Allocation-free dense Cholesky factorization for the joint-space matrices.

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// Factors the symmetric positive definite `a = L Lᵀ` in place: on return the lower
/// triangle holds `L` (the strict upper triangle is left as it was).
pub fn cholesky_in_place(a: &mut DMatrix<f64>, what: &'static str) -> Result<()> {
    let n = a.nrows();
    let s = a.as_mut_slice(); // column-major: a(i, j) = s[i + j n]
    for j in 0..n {
        let mut d = s[j + j * n];
        for k in 0..j {
            d -= s[j + k * n] * s[j + k * n];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::NotPositiveDefinite(what));
        }
        let d = d.sqrt();
        s[j + j * n] = d;
        for i in j + 1..n {
            let mut v = s[i + j * n];
            for k in 0..j {
                v -= s[i + k * n] * s[j + k * n];
            }
            s[i + j * n] = v / d;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place with the factor from [`cholesky_in_place`].
pub fn cholesky_solve_in_place(l: &DMatrix<f64>, b: &mut [f64]) {
    let n = l.nrows();
    let s = l.as_slice();
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            v -= s[i + k * n] * b[k];
        }
        b[i] = v / s[i + i * n];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in i + 1..n {
            v -= s[k + i * n] * b[k];
        }
        b[i] = v / s[i + i * n];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_spd_system_and_rejects_indefinite() {
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let mut l = a.clone();
        cholesky_in_place(&mut l, "a").unwrap();
        let mut x = [1.0, 2.0, 3.0];
        cholesky_solve_in_place(&l, &mut x);
        let r = &a * nalgebra::DVector::from_column_slice(&x)
            - nalgebra::DVector::from_column_slice(&[1.0, 2.0, 3.0]);
        assert!(r.norm() < 1e-14);
        let mut bad = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert_eq!(
            cholesky_in_place(&mut bad, "b"),
            Err(Error::NotPositiveDefinite("b"))
        );
    }
}
