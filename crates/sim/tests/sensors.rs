//! The sensors produce the configured statistics, seeded and reproducible.
//!
//! With N = 40000 samples the sample standard deviation has a relative standard error of
//! 1/√(2N) = 0.35 %: tolerances of 2 % (about 6 standard errors) cannot be met by a wrong
//! noise level; means must lie within 5 σ/√N of the truth.

use orbhls_core::spatial::Vec3;
use orbhls_core::{Force, Motion};
use orbhls_sim::plant::BaseState;
use orbhls_sim::sensors::{
    mean_std, Delay, EncoderParams, FtParams, Reading, SensorParams, Sensors,
};

const N: usize = 40_000;
const DT: f64 = 1e-3;

fn params(resolution: f64) -> SensorParams {
    SensorParams {
        encoder: EncoderParams {
            resolution,
            noise: 3e-5,
        },
        velocity_cutoff_hz: 50.0,
        ft: FtParams {
            force_noise: 0.05,
            torque_noise: 0.002,
            force_bias: Vec3::new(0.3, -0.2, 0.5),
            torque_bias: Vec3::new(0.01, -0.02, 0.005),
            tare_samples: 0,
            force_threshold: 0.0,
            torque_threshold: 0.0,
        },
        vehicle_twist_cutoff_hz: 10.0,
    }
}

fn check(what: &str, x: &[f64], mean: f64, std: f64) {
    let (m, s) = mean_std(x);
    assert!((s / std - 1.0).abs() < 0.02, "{what}: std {s} vs {std}");
    let tol = 5.0 * std / (x.len() as f64).sqrt();
    assert!(
        (m - mean).abs() < tol,
        "{what}: mean {m} vs {mean} (±{tol})"
    );
}

#[test]
fn encoder_and_ft_noise_have_the_configured_statistics() {
    let mut s = Sensors::new(params(0.0), 7, DT, 42, false);
    let q: Vec<f64> = (0..N).map(|_| s.encoder(0.7)).collect();
    check("encoder", &q, 0.7, 3e-5);
    let w = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.1, 0.2, 0.3));
    let r: Vec<Force> = (0..N).map(|_| s.raw_ft(&w)).collect();
    let p = params(0.0).ft;
    for k in 0..3 {
        let f: Vec<f64> = r.iter().map(|x| x.lin[k]).collect();
        check("force", &f, w.lin[k] + p.force_bias[k], p.force_noise);
        let n: Vec<f64> = r.iter().map(|x| x.ang[k]).collect();
        check("torque", &n, w.ang[k] + p.torque_bias[k], p.torque_noise);
    }
}

#[test]
fn encoder_quantizes_to_its_resolution() {
    let res = 1e-4;
    let mut s = Sensors::new(params(res), 7, DT, 3, false);
    for i in 0..1000 {
        let x = s.encoder(0.1 + i as f64 * 1.3e-5);
        let k = x / res;
        assert!(
            (k - k.round()).abs() < 1e-6,
            "{x} is not a multiple of {res}"
        );
    }
}

#[test]
fn tare_removes_the_bias_and_the_threshold_zeroes_noise() {
    let mut p = params(0.0);
    p.ft.tare_samples = 2000;
    p.ft.force_threshold = 0.5;
    p.ft.torque_threshold = 0.02;
    let mut s = Sensors::new(p, 7, DT, 9, false);
    let q = [0.0; 7];
    s.start(&q, &q, None, &Force::zero());
    for _ in 0..5000 {
        assert_eq!(s.sample(&q, None, &Force::zero()).f_e, Force::zero());
    }
    let push = Force::new(Vec3::new(0.0, 0.0, 5.0), Vec3::zeros());
    let f = s.sample(&q, None, &push).f_e;
    // Tare error ~ σ/√2000 = 1 mN; noise 50 mN.
    assert!((f.lin - push.lin).norm() < 0.3, "contact reading {f:?}");
}

#[test]
fn velocity_and_vehicle_twist_estimates_converge_to_the_truth() {
    let mut s = Sensors::new(params(1e-6), 1, DT, 5, true);
    let twist = Motion::new(Vec3::new(0.1, -0.05, 0.02), Vec3::new(0.0, 0.2, -0.1));
    let base = |t: f64| BaseState {
        pose: orbhls_core::spatial::exp_se3(&(twist * t)),
        twist,
    };
    let (rate, q0) = (0.4, 0.2);
    s.start(&[q0], &[rate], Some(base(0.0)), &Force::zero());
    let mut qd = Vec::new();
    let mut last = Reading::new(1, true);
    for k in 1..=3000 {
        let t = k as f64 * DT;
        let r = s.sample(&[q0 + rate * t], Some(base(t)), &Force::zero());
        qd.push(r.qd[0]);
        last = r.clone();
    }
    // Differenced noise σ√2/dt = 0.042 rad/s, filtered (α = 0.24): σ ≈ 0.015 rad/s.
    let (m, _) = mean_std(&qd[1000..]);
    assert!((m - rate).abs() < 2e-3, "velocity estimate {m}");
    let v = last.vehicle.unwrap();
    assert!(
        (v.twist.to_vec6() - twist.to_vec6()).norm() < 1e-9,
        "twist estimate {:?}",
        v.twist
    );
    assert_eq!(v.pose, base(3.0).pose);
}

#[test]
fn same_seed_same_readings_other_seed_other_readings() {
    let read = |seed| {
        let mut s = Sensors::new(params(0.0), 7, DT, seed, false);
        (0..10).map(|_| s.encoder(0.0)).collect::<Vec<_>>()
    };
    assert_eq!(read(1), read(1));
    assert_ne!(read(1), read(2));
}

#[test]
fn delay_line_delays_by_its_length() {
    let r = |x: f64| {
        let mut r = Reading::new(1, false);
        r.q[0] = x;
        r
    };
    let mut d = Delay::new(3, &r(-1.0));
    let out: Vec<f64> = (0..6).map(|k| d.push(&r(k as f64)).q[0]).collect();
    assert_eq!(out, vec![-1.0, -1.0, -1.0, 0.0, 1.0, 2.0]);
    let mut d0 = Delay::new(0, &r(-1.0));
    assert_eq!(d0.push(&r(5.0)).q[0], 5.0);
}
