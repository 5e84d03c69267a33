//! The predictor over the known loop delay (`docs/method.md` § Delay compensation):
//! `q ← q + h q̇ + ½ h² q̈*_j`, `q̇ ← q̇ + h q̈*_j` over the last `d` commanded accelerations,
//! oldest first.

use nalgebra::DVector;

use crate::hls::Measurement;

/// Propagates the measured joints over the last `d` control periods with the accelerations
/// `q̈*` the HLS commanded in them: the state the facility is in when the command issued now
/// reaches it, for a facility that follows `q̈*` and a loop delay of `d` periods (measurement
/// and command delays together). Exact for a plant that holds each period's acceleration.
#[derive(Clone, Debug)]
pub struct Predictor {
    delay: usize,
    /// `delay` rows of `n` accelerations, oldest at `head`.
    acc: Vec<f64>,
    /// The period of each row; NaN before the first steps after a reset.
    dts: Vec<f64>,
    head: usize,
    last_dt: f64,
    q: DVector<f64>,
    qd: DVector<f64>,
}

impl Predictor {
    /// A predictor over `delay` periods for `n` joints (zero delay: the measurement as it is).
    pub fn new(n: usize, delay: usize) -> Self {
        Self {
            delay,
            acc: vec![0.0; delay * n],
            dts: vec![f64::NAN; delay],
            head: 0,
            last_dt: f64::NAN,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
        }
    }

    /// The loop delay (periods).
    pub fn delay(&self) -> usize {
        self.delay
    }

    /// Forgets the commanded accelerations (at rest after a reset: zero, over periods not yet
    /// known).
    pub fn reset(&mut self) {
        self.acc.fill(0.0);
        self.dts.fill(f64::NAN);
        self.head = 0;
        self.last_dt = f64::NAN;
    }

    /// The measurement with its joints predicted over the delay. Periods of the delay line not
    /// yet stepped count with the last period seen (none before the first step).
    pub fn measurement<'a>(&'a mut self, m: &Measurement<'a>) -> Measurement<'a> {
        if self.delay == 0 {
            return *m;
        }
        let n = self.q.len();
        self.q.copy_from_slice(m.q);
        self.qd.copy_from_slice(m.qd);
        for k in 0..self.delay {
            let row = (self.head + k) % self.delay;
            let h = if self.dts[row].is_nan() {
                self.last_dt
            } else {
                self.dts[row]
            };
            if h.is_nan() {
                continue;
            }
            let a = &self.acc[row * n..(row + 1) * n];
            for i in 0..n {
                self.q[i] += h * self.qd[i] + 0.5 * h * h * a[i];
                self.qd[i] += h * a[i];
            }
        }
        Measurement {
            q: self.q.as_slice(),
            qd: self.qd.as_slice(),
            f_e: m.f_e,
            vehicle: m.vehicle,
        }
    }

    /// Records the acceleration commanded for the period `dt` starting now.
    pub fn record(&mut self, qdd: &[f64], dt: f64) {
        self.last_dt = dt;
        if self.delay == 0 {
            return;
        }
        let n = self.q.len();
        self.acc[self.head * n..(self.head + 1) * n].copy_from_slice(qdd);
        self.dts[self.head] = dt;
        self.head = (self.head + 1) % self.delay;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Force;

    #[test]
    fn replays_the_commanded_accelerations_over_the_delay() {
        let mut p = Predictor::new(2, 3);
        let (q, qd) = ([0.1, -0.2], [0.5, 0.0]);
        let m = Measurement {
            q: &q,
            qd: &qd,
            f_e: Force::zero(),
            vehicle: None,
        };
        // Before any step: no period known, the measurement as it is.
        assert_eq!(p.measurement(&m).q, &q);
        let dt = 0.01;
        for a in [[1.0, 2.0], [3.0, -1.0], [0.0, 4.0], [-2.0, 1.0]] {
            p.record(&a, dt);
        }
        // The last three: [3, −1], [0, 4], [−2, 1], oldest first.
        let (mut x, mut v) = (q, qd);
        for a in [[3.0, -1.0], [0.0, 4.0], [-2.0, 1.0]] {
            for i in 0..2 {
                x[i] += dt * v[i] + 0.5 * dt * dt * a[i];
                v[i] += dt * a[i];
            }
        }
        let pm = p.measurement(&m);
        for i in 0..2 {
            assert!((pm.q[i] - x[i]).abs() < 1e-15);
            assert!((pm.qd[i] - v[i]).abs() < 1e-15);
        }
        // Closed form for the first joint: q + 3 dt q̇ + dt² (5/2·3 + 3/2·0 + 1/2·(−2)).
        let closed = 0.1 + 3.0 * dt * 0.5 + dt * dt * (2.5 * 3.0 + 1.5 * 0.0 + 0.5 * -2.0);
        assert!((pm.q[0] - closed).abs() < 1e-15);
        p.reset();
        assert_eq!(p.measurement(&m).q, &q);
    }

    #[test]
    fn zero_delay_is_the_measurement() {
        let mut p = Predictor::new(1, 0);
        p.record(&[5.0], 0.001);
        let m = Measurement {
            q: &[0.3],
            qd: &[1.0],
            f_e: Force::zero(),
            vehicle: None,
        };
        assert_eq!(p.measurement(&m).q, &[0.3]);
    }
}
