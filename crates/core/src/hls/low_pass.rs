//! The first-order low-pass filter of P1's differentiated joint velocities (both facilities).

use nalgebra::DVector;

/// A first-order low-pass on the finite difference of a signal: each period
/// `ẏ_raw = (x_k − x_{k−1}) / dt` and `y ← y + α (ẏ_raw − y)` with `α = dt / (dt + 1/(2π f_c))`
/// (backward Euler of `τ ẏ + y = u`, `τ = 1/(2π f_c)`). P1 uses it for `q̈̃` from `q̇`.
#[derive(Clone, Debug)]
pub struct LowPass {
    cutoff_hz: f64,
    prev: DVector<f64>,
    filtered: DVector<f64>,
    next: DVector<f64>,
}

impl LowPass {
    /// A filter of `n` channels with cut-off `cutoff_hz` (positive, checked by the caller).
    pub fn new(n: usize, cutoff_hz: f64) -> Self {
        Self {
            cutoff_hz,
            prev: DVector::zeros(n),
            filtered: DVector::zeros(n),
            next: DVector::zeros(n),
        }
    }

    /// The gain `α = dt / (dt + 1/(2π f_c))` of one period `dt` (also the simulated sensors' filters).
    #[inline]
    pub fn gain(cutoff_hz: f64, dt: f64) -> f64 {
        dt / (dt + 1.0 / (2.0 * std::f64::consts::PI * cutoff_hz))
    }

    /// Starts from the signal value `x` with a zero derivative.
    pub fn reset(&mut self, x: &[f64]) {
        self.prev.copy_from_slice(x);
        self.filtered.fill(0.0);
        self.next.fill(0.0);
    }

    /// The filtered derivative for the new value `x` after `dt`, without committing it.
    pub fn peek(&mut self, x: &[f64], dt: f64) -> &[f64] {
        let a = Self::gain(self.cutoff_hz, dt);
        for i in 0..x.len() {
            let raw = (x[i] - self.prev[i]) / dt;
            self.next[i] = self.filtered[i] + a * (raw - self.filtered[i]);
        }
        self.next.as_slice()
    }

    /// Commits the last [`LowPass::peek`] with its value `x`.
    pub fn commit(&mut self, x: &[f64]) {
        self.filtered.copy_from(&self.next);
        self.prev.copy_from_slice(x);
    }
}
