//! One control period of the linearized fixed-base M1 loop, and its spectrum.
//!
//! The order is the runner's (`crate::run`): in period `k` the sensors read the plant's
//! `q_k`; the reading enters the measurement delay, which gives the HLS the reading of period
//! `k − d_m`; the HLS and the OBSW compute the command, which enters the command delay; the
//! plant is integrated over `[k dt, (k+1) dt]` under the command of period `k − d_c`, held.
//! The sensors are those of `crate::sensors` without noise: the encoder exact,
//! `q̇_m,k = q̇_m,k−1 + α ((q_k − q_k−1)/dt − q̇_m,k−1)`.
//!
//! The state of the loop at the start of period `k` is
//! `x_k = [q_k; q̇_k; q_k−1; q̇_m,k−1; r_k−1 … r_k−d_m; τ_k−1 … τ_k−d_c]` (deviations from
//! the rest point), `r = [q_m; q̇_m]` a reading, of dimension `4n + 2n d_m + n d_c`. The HLS
//! and the OBSW are static maps, so the spectrum depends on `d_m + d_c` alone.

use nalgebra::{Complex, DMatrix};

use crate::analysis::linearize::LinearParts;
use crate::analysis::zoh;
use crate::error::Result;

/// The loop's period map `x_{k+1} = A x_k` for a measurement delay `d_m` and a command delay
/// `d_c` (periods).
#[derive(Clone, Debug, PartialEq)]
pub struct LoopModel {
    /// The period map `A`.
    pub a: DMatrix<f64>,
    /// Measurement delay (periods).
    pub measurement_delay: usize,
    /// Command delay (periods).
    pub command_delay: usize,
    /// Control period (s).
    pub dt: f64,
}

/// The eigenvalues of a period map and what they say.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Every eigenvalue, by decreasing modulus.
    pub eigenvalues: Vec<Complex<f64>>,
    /// The largest modulus: the loop is asymptotically stable when it is below 1.
    pub spectral_radius: f64,
    /// Frequency of the eigenvalue of largest modulus, `|arg λ| / (2π dt)` (Hz).
    pub dominant_hz: f64,
    /// The largest modulus among the oscillating eigenvalues (`|arg λ| > 2π · 20 Hz · dt`,
    /// above the OBSW's and the plant's slow modes), and its frequency (Hz).
    pub fast_mode: (f64, f64),
}

impl LoopModel {
    /// The period map of `p` with `measurement_delay` and `command_delay` periods of delay.
    pub fn new(p: &LinearParts, measurement_delay: usize, command_delay: usize) -> Result<Self> {
        let (n, dt, alpha) = (p.n(), p.dt, p.velocity_gain);
        let (dm, dc) = (measurement_delay, command_delay);
        // Plant: ẋ = [[0, I], [−M⁻¹G, −M⁻¹B]] x + [0; M⁻¹] τ, held over the period.
        let m_inv = p.m_f.clone().try_inverse().ok_or_else(|| {
            crate::SimError::core(0.0, orbhls_core::Error::NotPositiveDefinite("M_f"))
        })?;
        let mut ac = DMatrix::zeros(2 * n, 2 * n);
        ac.view_mut((0, n), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        ac.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * &p.g_f));
        ac.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * &p.b));
        let mut bc = DMatrix::zeros(2 * n, n);
        bc.view_mut((n, 0), (n, n)).copy_from(&m_inv);
        let (phi, gamma) = zoh::discretize(&ac, &bc, dt);
        let (f_q, f_v) = p.feedback()?;

        // Offsets in the state.
        let (iq, iprev, iv, ir, it) = (0, 2 * n, 3 * n, 4 * n, 4 * n + 2 * n * dm);
        let dim = it + n * dc;
        let eye = DMatrix::<f64>::identity(n, n);
        // This period's reading r_k = R x_k.
        let mut r = DMatrix::zeros(2 * n, dim);
        r.view_mut((0, iq), (n, n)).copy_from(&eye);
        r.view_mut((n, iq), (n, n))
            .copy_from(&(&eye * (alpha / dt)));
        r.view_mut((n, iprev), (n, n))
            .copy_from(&(&eye * (-alpha / dt)));
        r.view_mut((n, iv), (n, n))
            .copy_from(&(&eye * (1.0 - alpha)));
        // The reading the HLS is given: r_k−d_m.
        let given = if dm == 0 {
            r.clone()
        } else {
            let mut g = DMatrix::zeros(2 * n, dim);
            g.view_mut((0, ir + 2 * n * (dm - 1)), (2 * n, 2 * n))
                .copy_from(&DMatrix::identity(2 * n, 2 * n));
            g
        };
        // This period's command τ_k = F given.
        let mut f = DMatrix::zeros(n, 2 * n);
        f.view_mut((0, 0), (n, n)).copy_from(&f_q);
        f.view_mut((0, n), (n, n)).copy_from(&f_v);
        let tau = &f * &given;
        // The command the plant gets: τ_k−d_c.
        let applied = if dc == 0 {
            tau.clone()
        } else {
            let mut g = DMatrix::zeros(n, dim);
            g.view_mut((0, it + n * (dc - 1)), (n, n)).copy_from(&eye);
            g
        };

        let mut a = DMatrix::zeros(dim, dim);
        // Plant.
        a.view_mut((0, 0), (2 * n, 2 * n)).copy_from(&phi);
        let forced = &gamma * &applied;
        a.rows_mut(0, 2 * n).zip_apply(&forced, |x, y| *x += y);
        // Sensor memory: q_k and q̇_m,k.
        a.view_mut((iprev, iq), (n, n)).copy_from(&eye);
        a.rows_mut(iv, n).copy_from(&r.rows(n, n));
        // Measurement delay line: r_k, then the older readings shifted by one.
        if dm > 0 {
            a.rows_mut(ir, 2 * n).copy_from(&r);
            for k in 1..dm {
                let (to, from) = (ir + 2 * n * k, ir + 2 * n * (k - 1));
                a.view_mut((to, from), (2 * n, 2 * n))
                    .copy_from(&DMatrix::identity(2 * n, 2 * n));
            }
        }
        // Command delay line.
        if dc > 0 {
            a.rows_mut(it, n).copy_from(&tau);
            for k in 1..dc {
                let (to, from) = (it + n * k, it + n * (k - 1));
                a.view_mut((to, from), (n, n)).copy_from(&eye);
            }
        }
        Ok(Self {
            a,
            measurement_delay: dm,
            command_delay: dc,
            dt,
        })
    }

    /// Total loop delay `d_m + d_c` (periods).
    pub fn total_delay(&self) -> usize {
        self.measurement_delay + self.command_delay
    }

    /// The eigenvalues of the period map (of its balanced form, see [`eigenvalues`]).
    pub fn spectrum(&self) -> Result<Spectrum> {
        let mut ev = eigenvalues(&self.a)?;
        ev.sort_by(|x, y| y.norm().total_cmp(&x.norm()));
        let hz = |z: &Complex<f64>| z.arg().abs() / (2.0 * std::f64::consts::PI * self.dt);
        let (spectral_radius, dominant_hz) = ev.first().map_or((0.0, 0.0), |z| (z.norm(), hz(z)));
        let fast_mode = ev
            .iter()
            .find(|z| hz(z) > 20.0)
            .map_or((0.0, 0.0), |z| (z.norm(), hz(z)));
        Ok(Spectrum {
            eigenvalues: ev,
            spectral_radius,
            dominant_hz,
            fast_mode,
        })
    }
}

/// The eigenvalues of `a` from the real Schur form of its balanced form `D⁻¹ a D` (a diagonal
/// similarity in powers of two, Osborne's iteration: the loop's states span radians, rad/s
/// and N m), with a bounded number of QR iterations, relaxing the tolerance when they do not
/// converge.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    let mut b = a.clone();
    let n = b.nrows();
    for _ in 0..50 {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| b[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| b[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            while c * f < r / f / 4.0 {
                f *= 2.0;
            }
            while c * f > 4.0 * r / f {
                f /= 2.0;
            }
            if c * f + r / f < 0.95 * (c + r) {
                done = false;
                b.row_mut(i).scale_mut(1.0 / f);
                b.column_mut(i).scale_mut(f);
            }
        }
        if done {
            break;
        }
    }
    for eps in [f64::EPSILON, 1e-13, 1e-11] {
        if let Some(schur) = nalgebra::Schur::try_new(b.clone(), eps, 100 * n.max(10)) {
            return Ok(schur.complex_eigenvalues().iter().copied().collect());
        }
    }
    Err(crate::SimError::Diverged {
        t: 0.0,
        what: "the QR iteration for the loop's eigenvalues did not converge".into(),
    })
}
