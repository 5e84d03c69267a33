//! Exact discretization of a linear plant with the input held over the period.

use nalgebra::DMatrix;

/// `(Φ, Γ)` of `ẋ = A x + B u` over `dt` with `u` held (zero-order hold): `Φ = e^{A dt}`,
/// `Γ = ∫₀^dt e^{A s} ds B`, from the exponential of the augmented matrix `[[A, B], [0, 0]] dt`.
pub fn discretize(a: &DMatrix<f64>, b: &DMatrix<f64>, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut aug = DMatrix::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    let e = aug.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_force_on_a_mass_gives_the_parabola() {
        // ẍ = u: Φ = [[1, dt], [0, 1]], Γ = [dt²/2, dt].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (phi, gamma) = discretize(&a, &b, 0.1);
        let want_phi = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
        assert!((phi - want_phi).norm() < 1e-14);
        assert!((gamma[0] - 0.005).abs() < 1e-15 && (gamma[1] - 0.1).abs() < 1e-15);
    }

    #[test]
    fn an_oscillator_matches_its_closed_form() {
        // ẍ = −ω² x + u.
        let (w, dt) = (30.0_f64, 0.01);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (phi, gamma) = discretize(&a, &b, dt);
        let (c, s) = ((w * dt).cos(), (w * dt).sin());
        let want = DMatrix::from_row_slice(2, 2, &[c, s / w, -w * s, c]);
        assert!((phi - want).norm() < 1e-12);
        assert!((gamma[0] - (1.0 - c) / (w * w)).abs() < 1e-14);
        assert!((gamma[1] - s / w).abs() < 1e-14);
    }
}
