//! The facility's sensors, seeded: joint encoders (Gaussian noise, then quantization), joint
//! velocities by differencing and a first-order low-pass, the F/T sensor at the flange (bias,
//! Gaussian noise, a tare before the run and a contact threshold), the vehicle's pose and its
//! twist from differencing with a first-order low-pass (10 Hz in the paper), and delay lines
//! for measurements and commands.

use orbhls_core::hls::{LowPass, VehicleMeasurement};
use orbhls_core::spatial::{log_se3, Vec3};
use orbhls_core::Force;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

use crate::plant::BaseState;

/// Encoder model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderParams {
    /// Quantization step (rad); zero for none.
    pub resolution: f64,
    /// Standard deviation of the Gaussian noise (rad).
    pub noise: f64,
}

/// F/T sensor model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FtParams {
    /// Standard deviation of the force noise, per axis (N).
    pub force_noise: f64,
    /// Standard deviation of the moment noise, per axis (N m).
    pub torque_noise: f64,
    /// Force bias (N, sensor frame = tool frame).
    pub force_bias: Vec3,
    /// Moment bias (N m).
    pub torque_bias: Vec3,
    /// Readings averaged by the tare before the run (0: no tare).
    pub tare_samples: usize,
    /// Contact threshold on the force norm (N): below it, and below the moment threshold, the
    /// reading is taken as no contact and zeroed.
    pub force_threshold: f64,
    /// Contact threshold on the moment norm (N m).
    pub torque_threshold: f64,
}

/// Every sensor parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorParams {
    /// Joint encoders.
    pub encoder: EncoderParams,
    /// Cut-off of the joint-velocity low-pass (Hz).
    pub velocity_cutoff_hz: f64,
    /// The F/T sensor.
    pub ft: FtParams,
    /// Cut-off of the vehicle-twist low-pass (Hz).
    pub vehicle_twist_cutoff_hz: f64,
}

/// One period's measurements, as the HLS receives them.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// The external wrench at the tool, in the tool frame.
    pub f_e: Force,
    /// The vehicle's pose and twist estimate.
    pub vehicle: Option<VehicleMeasurement>,
}

impl Reading {
    /// A zero reading for `n` joints.
    pub fn new(n: usize, vehicle: bool) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            f_e: Force::zero(),
            vehicle: vehicle.then(VehicleMeasurement::default),
        }
    }
    /// The core's view of this reading.
    pub fn measurement(&self) -> orbhls_core::hls::Measurement<'_> {
        orbhls_core::hls::Measurement {
            q: &self.q,
            qd: &self.qd,
            f_e: self.f_e,
            vehicle: self.vehicle,
        }
    }
}

/// Values that a [`Delay`] can copy in place.
pub trait CopyInto {
    /// Overwrites `self` with `other` without allocating.
    fn copy_in(&mut self, other: &Self);
}

impl CopyInto for Reading {
    fn copy_in(&mut self, o: &Self) {
        self.q.copy_from_slice(&o.q);
        self.qd.copy_from_slice(&o.qd);
        self.f_e = o.f_e;
        self.vehicle = o.vehicle;
    }
}

impl CopyInto for crate::plant::Actuation {
    fn copy_in(&mut self, o: &Self) {
        self.copy_from(o);
    }
}

/// A delay of `d` samples: `push` returns the value pushed `d` calls before (the first value
/// until then).
#[derive(Clone, Debug)]
pub struct Delay<T> {
    ring: Vec<T>,
    head: usize,
}

impl<T: Clone + CopyInto> Delay<T> {
    /// A delay of `d` samples, filled with `initial`.
    pub fn new(d: usize, initial: &T) -> Self {
        Self {
            ring: vec![initial.clone(); d + 1],
            head: 0,
        }
    }
    /// The value returned by the last `push`.
    pub fn current(&self) -> &T {
        &self.ring[self.head]
    }
    /// Stores `x` and returns the value from `d` samples ago.
    pub fn push(&mut self, x: &T) -> &T {
        let n = self.ring.len();
        self.ring[self.head].copy_in(x);
        self.head = (self.head + 1) % n;
        &self.ring[self.head]
    }
}

/// The sensor chain with its filters and its generator.
#[derive(Clone, Debug)]
pub struct Sensors {
    p: SensorParams,
    dt: f64,
    rng: Xoshiro256PlusPlus,
    q_prev: Vec<f64>,
    tare: Force,
    vehicle_prev: Option<orbhls_core::Se3>,
    out: Reading,
}

impl Sensors {
    /// Sensors for `n` joints at period `dt`, seeded.
    pub fn new(p: SensorParams, n: usize, dt: f64, seed: u64, vehicle: bool) -> Self {
        Self {
            p,
            dt,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            q_prev: vec![0.0; n],
            tare: Force::zero(),
            vehicle_prev: None,
            out: Reading::new(n, vehicle),
        }
    }

    /// Initializes the filters at the initial state and tares the F/T sensor with the wrench
    /// `w0` acting (none, normally); returns the first reading.
    pub fn start(
        &mut self,
        q: &[f64],
        qd: &[f64],
        base: Option<BaseState>,
        w0: &Force,
    ) -> &Reading {
        for i in 0..q.len() {
            self.q_prev[i] = self.encoder(q[i]);
        }
        self.out.qd.copy_from_slice(qd);
        self.tare = Force::zero();
        let k = self.p.ft.tare_samples;
        for _ in 0..k {
            let r = self.raw_ft(w0);
            self.tare += r * (1.0 / k as f64);
        }
        if let (Some(b), Some(v)) = (base, self.out.vehicle.as_mut()) {
            v.twist = b.twist;
        }
        self.vehicle_prev = base.map(|b| b.pose);
        self.sample(q, base, w0)
    }

    /// The readings of one period from the true joints, base and external wrench.
    pub fn sample(&mut self, q: &[f64], base: Option<BaseState>, w: &Force) -> &Reading {
        let a = LowPass::gain(self.p.velocity_cutoff_hz, self.dt);
        for i in 0..q.len() {
            let qm = self.encoder(q[i]);
            let raw = (qm - self.q_prev[i]) / self.dt;
            self.out.q[i] = qm;
            self.out.qd[i] += a * (raw - self.out.qd[i]);
            self.q_prev[i] = qm;
        }
        let f = self.raw_ft(w) - self.tare;
        self.out.f_e = self.gate(f);
        if let Some(b) = base {
            self.vehicle(&b);
        }
        &self.out
    }

    /// The last reading.
    pub fn reading(&self) -> &Reading {
        &self.out
    }

    fn normal(&mut self) -> f64 {
        self.rng.sample(StandardNormal)
    }

    /// One encoder reading: noise, then quantization.
    pub fn encoder(&mut self, q: f64) -> f64 {
        let e = self.p.encoder;
        let x = q + e.noise * self.normal();
        if e.resolution > 0.0 {
            (x / e.resolution).round() * e.resolution
        } else {
            x
        }
    }

    /// One raw F/T reading (bias and noise, before tare and threshold).
    pub fn raw_ft(&mut self, w: &Force) -> Force {
        let ft = self.p.ft;
        let mut n = [0.0; 6];
        for x in n.iter_mut() {
            *x = self.normal();
        }
        let nf = Vec3::new(n[0], n[1], n[2]) * ft.force_noise;
        let nt = Vec3::new(n[3], n[4], n[5]) * ft.torque_noise;
        *w + Force::new(ft.force_bias + nf, ft.torque_bias + nt)
    }

    /// Zeroes a tared reading below both contact thresholds.
    fn gate(&self, f: Force) -> Force {
        let ft = &self.p.ft;
        if f.lin.norm() < ft.force_threshold && f.ang.norm() < ft.torque_threshold {
            Force::zero()
        } else {
            f
        }
    }

    /// The vehicle's pose (exact) and its differenced, low-pass filtered twist.
    fn vehicle(&mut self, b: &BaseState) {
        let a = LowPass::gain(self.p.vehicle_twist_cutoff_hz, self.dt);
        let prev = self.vehicle_prev.unwrap_or(b.pose);
        let raw = log_se3(&prev.inv_compose(&b.pose)) * (1.0 / self.dt);
        if let Some(v) = self.out.vehicle.as_mut() {
            v.pose = b.pose;
            v.twist = v.twist + (raw - v.twist) * a;
        }
        self.vehicle_prev = Some(b.pose);
    }
}

/// The mean and the standard deviation of samples.
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}
