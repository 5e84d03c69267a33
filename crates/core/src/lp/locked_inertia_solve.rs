//! `M_b⁻¹` in closed form. The locked inertia (eq. 4) is the spatial inertia of the whole
//! robot at `{B}`, `M_b = [[m 1, −ĥ], [ĥ, I_o]]`, so with its centre of mass `c = h / m` and
//! its rotational inertia about it, `I_c = I_o − m ((c·c) 1 − c cᵀ)`, the system
//! `M_b (v, ω) = (f, n)` becomes `I_c ω = n − c × f`, `v = f / m − ω × c`: one 3x3
//! Cholesky factor per configuration instead of a 6x6 one.

use crate::spatial::{cross, mul_add, Force, Mat6, Motion, Vec3, Vec6};

/// The factored locked inertia: `1/m`, `c` and the Cholesky factor of `I_c`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LockedInertiaSolve {
    inv_mass: f64,
    com: Vec3,
    /// Lower factor `L` of `I_c = L Lᵀ`: `l10, l20, l21` below the diagonal.
    below: [f64; 3],
    /// `1 / L_ii`.
    inv_diag: [f64; 3],
}

impl LockedInertiaSolve {
    /// Factors `m_b` (a spatial inertia, as the decoupling fills it); `None` unless it is
    /// positive definite (`m > 0` and `I_c` positive definite).
    pub(crate) fn new(m_b: &Mat6) -> Option<Self> {
        let m = m_b[(0, 0)];
        if !(m > 0.0 && m.is_finite()) {
            return None;
        }
        // The block `ĥ` sits at rows 3..6, columns 0..3.
        let h = Vec3::new(m_b[(5, 1)], m_b[(3, 2)], m_b[(4, 0)]);
        let c = h / m;
        let io = |r: usize, k: usize| m_b[(3 + r, 3 + k)];
        // I_c = I_o − m (c·c) 1 + m c cᵀ, entry by entry.
        let cc = c.norm_squared();
        let ic = |r: usize, k: usize| {
            let d = if r == k { cc } else { 0.0 };
            io(r, k) - m * (d - c[r] * c[k])
        };
        let d0 = ic(0, 0);
        let l00 = pivot(d0)?;
        let (l10, l20) = (ic(1, 0) / l00, ic(2, 0) / l00);
        let l11 = pivot(ic(1, 1) - l10 * l10)?;
        let l21 = (ic(2, 1) - l20 * l10) / l11;
        let l22 = pivot(ic(2, 2) - l20 * l20 - l21 * l21)?;
        Some(Self {
            inv_mass: 1.0 / m,
            com: c,
            below: [l10, l20, l21],
            inv_diag: [1.0 / l00, 1.0 / l11, 1.0 / l22],
        })
    }

    /// `I_c⁻¹ r` by forward and back substitution.
    #[inline]
    fn solve_ic(&self, r: &Vec3) -> Vec3 {
        let [l10, l20, l21] = self.below;
        let [i0, i1, i2] = self.inv_diag;
        let y0 = r.x * i0;
        let y1 = mul_add(-l10, y0, r.y) * i1;
        let y2 = mul_add(-l21, y1, mul_add(-l20, y0, r.z)) * i2;
        let w2 = y2 * i2;
        let w1 = mul_add(-l21, w2, y1) * i1;
        let w0 = mul_add(-l20, w2, mul_add(-l10, w1, y0)) * i0;
        Vec3::new(w0, w1, w2)
    }

    /// The twist `M_b⁻¹ F`.
    #[inline]
    pub(crate) fn solve_force(&self, f: &Force) -> Motion {
        let w = self.solve_ic(&(f.ang - cross(&self.com, &f.lin)));
        Motion::new(f.lin * self.inv_mass - cross(&w, &self.com), w)
    }

    /// `M_b⁻¹ x` for a 6-vector (force first).
    #[inline]
    pub(crate) fn solve(&self, x: &Vec6) -> Vec6 {
        self.solve_force(&Force::from_vec6(x)).to_vec6()
    }
}

impl Default for LockedInertiaSolve {
    /// The factor of the identity.
    fn default() -> Self {
        Self {
            inv_mass: 1.0,
            com: Vec3::zeros(),
            below: [0.0; 3],
            inv_diag: [1.0; 3],
        }
    }
}

/// `√d` for a positive, finite pivot.
#[inline]
fn pivot(d: f64) -> Option<f64> {
    (d > 0.0 && d.is_finite()).then(|| d.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{Inertia, Mat3};

    fn inertia() -> Mat6 {
        Inertia::from_com(
            730.0,
            Vec3::new(0.12, -0.31, 0.47),
            Mat3::new(90.0, 3.1, -2.2, 3.1, 75.0, 4.4, -2.2, 4.4, 60.0),
        )
        .to_matrix()
    }

    #[test]
    fn solves_the_spatial_inertia() {
        let m = inertia();
        let s = LockedInertiaSolve::new(&m).unwrap();
        let x = Vec6::new(1.0, -2.0, 0.5, 3.0, -0.7, 1.9);
        let y = s.solve(&x);
        let dense = m.cholesky().unwrap().solve(&x);
        assert!(
            (y - dense).norm() <= 1e-15 * dense.norm() * 10.0,
            "{y} vs {dense}"
        );
        assert!((m * y - x).norm() <= 1e-12 * x.norm());
    }

    #[test]
    fn refuses_what_is_not_positive_definite() {
        let mut m = inertia();
        m[(0, 0)] = 0.0;
        assert!(LockedInertiaSolve::new(&m).is_none());
        let mut m = inertia();
        m[(5, 5)] = -1.0;
        assert!(LockedInertiaSolve::new(&m).is_none());
        let mut m = inertia();
        m[(3, 3)] = f64::NAN;
        assert!(LockedInertiaSolve::new(&m).is_none());
        let s = LockedInertiaSolve::default();
        let x = Vec6::new(1.0, -2.0, 0.5, 3.0, -0.7, 1.9);
        assert_eq!(s.solve(&x), x);
    }
}
