//! The delay compensation of M1 (`docs/method.md` § Delay compensation): on a noise-free plant
//! with a known loop delay, the predictor reproduces the delay-free run; the passivity
//! observer balances the orbital robot's energy; bad settings are typed errors.

mod common;

use common::{lwr4, orbital_lwr4};
use orbhls_core::algorithms::aba;
use orbhls_core::hls::{Compensation, Hls, HlsConfig, Measurement, ObswCommand, M1};
use orbhls_core::{Data, Error, Force, Model, Motion, Se3};

const DT: f64 = 1e-3;
const Q0: [f64; 7] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
const Q_GOAL: [f64; 7] = [-0.4, 0.9, 0.3, -0.6, -0.5, 0.3, 0.6];
const KP: [f64; 7] = [20.0, 20.0, 8.0, 8.0, 2.0, 1.0, 0.02];
const KD: [f64; 7] = [4.0, 4.0, 1.5, 1.5, 0.3, 0.1, 0.002];

/// Joint PD along a ramp from `Q0` to `Q_GOAL` starting at 20 ms (time-dependent).
fn obsw(t: f64, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let s = ((t - 0.02) / 0.3).clamp(0.0, 1.0);
    (0..7)
        .map(|i| KP[i] * (Q0[i] + s * (Q_GOAL[i] - Q0[i]) - q[i]) - KD[i] * qd[i])
        .collect()
}

/// A noise-free plant that holds each period's acceleration: `q̈ = M⁻¹(τ − h)` at the start
/// of the period, then `q ← q + h q̇ + ½ h² q̈`, `q̇ ← q̇ + h q̈`.
struct HeldAcceleration {
    model: Model,
    data: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
}

impl HeldAcceleration {
    fn new(model: Model) -> Self {
        Self {
            data: Data::new(&model),
            model,
            q: Q0.to_vec(),
            qd: vec![0.0; 7],
        }
    }
    fn advance(&mut self, tau: &[f64]) {
        aba(
            &self.model,
            &mut self.data,
            &Se3::identity(),
            &self.q,
            &self.qd,
            tau,
        )
        .unwrap();
        for i in 0..7 {
            let a = self.data.ddq[i];
            self.q[i] += DT * self.qd[i] + 0.5 * DT * DT * a;
            self.qd[i] += DT * a;
        }
    }
}

/// The plant's joints at every period of a run with `meas` periods of measurement delay and
/// `cmd` of command delay (the command delay line starts filled with the first command), and
/// the HLS's spacecraft poses.
fn run(config: HlsConfig, meas: usize, cmd: usize, steps: usize) -> (Vec<Vec<f64>>, Vec<Se3>) {
    let (orbital, ogfm) = (orbital_lwr4(), lwr4());
    let mut hls = M1::new(&orbital, &ogfm, "tool", config).unwrap();
    hls.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
        .unwrap();
    let mut plant = HeldAcceleration::new(ogfm);
    let mut readings: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    let mut commands: Vec<Vec<f64>> = Vec::new();
    let (mut joints, mut poses) = (Vec::new(), Vec::new());
    for k in 0..steps {
        joints.push(plant.q.clone());
        readings.push((plant.q.clone(), plant.qd.clone()));
        let (q, qd) = &readings[k.saturating_sub(meas)];
        let m = Measurement {
            q,
            qd,
            f_e: Force::zero(),
            vehicle: None,
        };
        let s = hls.observe(&m).unwrap();
        let tau_hat = obsw(k as f64 * DT, s.q.as_slice(), s.qd.as_slice());
        let c = ObswCommand {
            tau_hat: &tau_hat,
            f_b_hat: Force::zero(),
        };
        let tau = hls.step(&m, &c, DT).unwrap().tau.as_slice().to_vec();
        poses.push(hls.spacecraft().g_b);
        commands.push(tau);
        let applied = &commands[k.saturating_sub(cmd)];
        plant.advance(&applied.clone());
    }
    (joints, poses)
}

fn max_shifted_error(a: &[Vec<f64>], b: &[Vec<f64>], shift: usize) -> f64 {
    (0..a.len() - shift)
        .flat_map(|j| (0..7).map(move |i| (a[j + shift][i] - b[j][i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn prediction_reproduces_the_delay_free_run_on_a_noise_free_plant() {
    let steps = 400;
    let (free, free_poses) = run(HlsConfig::default(), 0, 0, steps);
    // 2 periods of measurement delay and 1 of command delay: a loop delay of 3.
    let predicted = HlsConfig {
        compensation: Compensation::Prediction,
        loop_delay: 3,
        ..HlsConfig::default()
    };
    let (delayed, delayed_poses) = run(predicted, 2, 1, steps);
    // The command reaches the plant one period later: the run is the delay-free one shifted
    // by the command delay.
    let err = max_shifted_error(&delayed, &free, 1);
    assert!(err < 1e-9, "predicted run differs by {err:e} rad");
    // The HLS acts on the state the plant will have when its command arrives: its simulated
    // spacecraft goes through the delay-free run's poses period by period.
    for j in 0..steps {
        let d = (delayed_poses[j].to_homogeneous() - free_poses[j].to_homogeneous()).norm();
        assert!(d < 1e-9, "spacecraft pose at period {j} differs by {d:e}");
    }
    // Without the predictor the same delays change the motion by orders of magnitude more.
    let (uncompensated, _) = run(HlsConfig::default(), 2, 1, steps);
    let err = max_shifted_error(&uncompensated, &free, 1);
    assert!(err > 1e-5, "uncompensated run differs by only {err:e} rad");
}

#[test]
fn observed_energy_stays_balanced_without_delay() {
    // Delay-free and noise-free on the plant of the model: the loop creates no energy, so
    // the observer stays at zero up to the integration error of one period's power.
    let (orbital, ogfm) = (orbital_lwr4(), lwr4());
    let mut hls = M1::new(&orbital, &ogfm, "tool", HlsConfig::default()).unwrap();
    hls.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
        .unwrap();
    let mut plant = HeldAcceleration::new(ogfm);
    let mut worst: f64 = 0.0;
    let mut kinetic: f64 = 0.0;
    for k in 0..400 {
        let m = Measurement {
            q: &plant.q.clone(),
            qd: &plant.qd.clone(),
            f_e: Force::zero(),
            vehicle: None,
        };
        let s = hls.observe(&m).unwrap();
        let tau_hat = obsw(k as f64 * DT, s.q.as_slice(), s.qd.as_slice());
        let c = ObswCommand {
            tau_hat: &tau_hat,
            f_b_hat: Force::zero(),
        };
        let tau = hls.step(&m, &c, DT).unwrap().tau.as_slice().to_vec();
        let p = *hls.passivity().unwrap();
        worst = worst.max(p.observed.abs());
        kinetic = kinetic.max(p.kinetic_energy);
        assert_eq!(p.damping, 0.0, "the controller is off by default");
        plant.advance(&tau);
    }
    assert!(
        kinetic > 1e-3,
        "the arm moved: peak kinetic energy {kinetic} J"
    );
    assert!(
        worst < 1e-3 * kinetic,
        "observer off balance by {worst:e} J (peak kinetic energy {kinetic:e} J)"
    );
}

#[test]
fn bad_compensation_settings_are_typed_errors() {
    let (orbital, ogfm) = (orbital_lwr4(), lwr4());
    let bad = [
        HlsConfig {
            max_damping: f64::NAN,
            ..HlsConfig::default()
        },
        HlsConfig {
            max_damping: -1.0,
            ..HlsConfig::default()
        },
        HlsConfig {
            vehicle_delay: f64::INFINITY,
            ..HlsConfig::default()
        },
        HlsConfig {
            loop_delay: 5000,
            ..HlsConfig::default()
        },
    ];
    let names = ["max_damping", "max_damping", "vehicle_delay", "loop_delay"];
    for (c, name) in bad.iter().zip(names) {
        match M1::new(&orbital, &ogfm, "tool", *c) {
            Err(Error::OutOfRange { what, .. }) => assert_eq!(what, name),
            other => panic!("{name}: expected OutOfRange, got {other:?}"),
        }
    }
}
