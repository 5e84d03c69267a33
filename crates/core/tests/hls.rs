//! The HLS modalities in a 1 kHz loop with a simulated plant (zero-order hold on commands),
//! their momentum consistency under measurement noise, and their input checks.

mod common;

use common::{lwr4, orbital_lwr4, pose_error, rel_err, rkmk4, Rng};
use orbhls_core::algorithms::{aba, frame_jacobian};
use orbhls_core::hls::{
    Baseline, BaselineKind, Hls, HlsConfig, Measurement, ObswCommand, OrbitalState,
    VehicleMeasurement, M1,
};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Error, Force, Model, ModelError, Motion, Se3};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 4;
const Q0: [f64; 7] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
const Q_GOAL: [f64; 7] = [-0.4, 0.9, 0.3, -0.6, -0.5, 0.3, 0.6];
const KP: [f64; 7] = [20.0, 20.0, 8.0, 8.0, 2.0, 1.0, 0.02];
const KD: [f64; 7] = [4.0, 4.0, 1.5, 1.5, 0.3, 0.1, 0.002];

/// Joint PD towards `Q_GOAL`; no spacecraft actuation (free-floating OBSW, Scenario 1).
fn obsw(q: &[f64], qd: &[f64]) -> Vec<f64> {
    (0..7)
        .map(|i| KP[i] * (Q_GOAL[i] - q[i]) - KD[i] * qd[i])
        .collect()
}

/// A push at the tool from 0.5 s to 1.0 s (half-sine), in the tool frame.
fn push(t: f64) -> Force {
    if (0.5..1.0).contains(&t) {
        Force::new(
            Vec3::new(3.0, -2.0, 5.0) * (2.0 * std::f64::consts::PI * (t - 0.5)).sin(),
            Vec3::zeros(),
        )
    } else {
        Force::zero()
    }
}

/// Forward dynamics of a fixed-base plant under `tau` and the push.
fn plant_acceleration(
    plant: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    f_e: &Force,
) -> Vec<f64> {
    let tool = plant.frame_id("tool").unwrap();
    frame_jacobian(plant, data, q, tool).unwrap();
    let fe = f_e.to_vec6();
    let gen: Vec<f64> = (0..7)
        .map(|c| tau[c] + (0..6).map(|r| data.j[(r, c)] * fe[r]).sum::<f64>())
        .collect();
    aba(plant, data, &Se3::identity(), q, qd, &gen).unwrap();
    data.ddq.as_slice().to_vec()
}

/// Integrates a fixed-base plant over one control period with `tau` held.
fn plant_period(plant: &Model, data: &mut Data, z: &mut Vec<f64>, tau: &[f64], t: f64) {
    let h = DT / SUBSTEPS as f64;
    let mut g = Se3::identity();
    for s in 0..SUBSTEPS {
        let t0 = t + s as f64 * h;
        let mut stage = 0;
        rkmk4(&mut g, z, h, |_, z| {
            let ts = t0 + h * [0.0, 0.5, 0.5, 1.0][stage];
            stage += 1;
            let acc = plant_acceleration(plant, data, &z[..7], &z[7..], tau, &push(ts));
            (Motion::zero(), z[7..].iter().copied().chain(acc).collect())
        });
    }
}

/// The reference orbital robot with the OBSW at 1 kHz (zero-order hold), z = [q; V_b; q̇].
fn reference_zoh(steps: usize) -> Vec<(Se3, Vec<f64>, Vec<f64>, Motion)> {
    let orbital = orbital_lwr4().with_gravity(Vec3::zeros()).unwrap();
    let tool = orbital.frame_id("tool").unwrap();
    let mut data = Data::new(&orbital);
    let mut g = Se3::identity();
    let mut z: Vec<f64> = Q0
        .iter()
        .copied()
        .chain(std::iter::repeat_n(0.0, 13))
        .collect();
    let mut out = Vec::new();
    let h = DT / SUBSTEPS as f64;
    for k in 0..=steps {
        out.push((
            g,
            z[..7].to_vec(),
            z[13..].to_vec(),
            Motion::from_slice(&z[7..13]),
        ));
        let tau = obsw(&z[..7], &z[13..]);
        for s in 0..SUBSTEPS {
            let t0 = k as f64 * DT + s as f64 * h;
            let mut stage = 0;
            rkmk4(&mut g, &mut z, h, |_, z| {
                let ts = t0 + h * [0.0, 0.5, 0.5, 1.0][stage];
                stage += 1;
                let (q, v) = (&z[..7], &z[7..]);
                frame_jacobian(&orbital, &mut data, q, tool).unwrap();
                let fe = push(ts).to_vec6();
                let mut gen = vec![0.0; 13];
                for c in 0..13 {
                    gen[c] = if c >= 6 { tau[c - 6] } else { 0.0 }
                        + (0..6).map(|r| data.j[(r, c)] * fe[r]).sum::<f64>();
                }
                aba(&orbital, &mut data, &Se3::identity(), q, v, &gen).unwrap();
                (
                    Motion::from_slice(&v[..6]),
                    v[6..]
                        .iter()
                        .copied()
                        .chain(data.ddq.iter().copied())
                        .collect(),
                )
            });
        }
    }
    out
}

/// Runs an HLS on the fixed-base LWR-4 plant at 1 kHz; returns the states it reported.
fn run_fixed(
    hls: &mut dyn Hls,
    plant: &Model,
    steps: usize,
    noise: Option<(f64, f64, u64)>,
) -> Vec<OrbitalState> {
    let mut data = Data::new(plant);
    let mut z: Vec<f64> = Q0.iter().copied().chain([0.0; 7]).collect();
    hls.reset(&z[..7], &z[7..], &Se3::identity(), &Motion::zero())
        .unwrap();
    let mut rng = Rng(noise.map_or(0, |n| n.2));
    let mut out = Vec::new();
    for k in 0..=steps {
        let t = k as f64 * DT;
        let (mut q, mut qd) = (z[..7].to_vec(), z[7..].to_vec());
        if let Some((sq, sqd, _)) = noise {
            q.iter_mut().for_each(|x| *x += sq * gaussian(&mut rng));
            qd.iter_mut().for_each(|x| *x += sqd * gaussian(&mut rng));
        }
        let m = Measurement {
            q: &q,
            qd: &qd,
            f_e: push(t),
            vehicle: None,
        };
        let state = hls.observe(&m).unwrap().clone();
        let tau_hat = obsw(state.q.as_slice(), state.qd.as_slice());
        let cmd = ObswCommand {
            tau_hat: &tau_hat,
            f_b_hat: Force::zero(),
        };
        let tau = hls.step(&m, &cmd, DT).unwrap().tau.as_slice().to_vec();
        out.push(state);
        plant_period(plant, &mut data, &mut z, &tau, t);
    }
    out
}

fn gaussian(rng: &mut Rng) -> f64 {
    let (u1, u2) = (rng.uniform(1e-12, 1.0), rng.uniform(0.0, 1.0));
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Bound of M1 at a 1 kHz zero-order hold against the reference orbital robot at the same
/// hold, over 2 s with a push: q 1e-3 rad, q̇ 3e-3 rad/s, g_b 1.5e-4 (rad or m), V_b 2e-4
/// (relative to max(1, |V_b|)). The hold makes the error first order in the period (the map is
/// exact in continuous time, crates/core/tests/theorems.rs); the measured errors are printed. Facility
/// arms: the orbital arm, its links' inertias off by up to ±40 %, and its links 20 % longer.
#[test]
fn m1_at_1khz_zoh_tracks_the_reference_within_stated_bound() {
    let steps = 2000;
    let reference = reference_zoh(steps);
    let orbital = orbital_lwr4();
    let mut longer = lwr4().edit();
    for (i, x) in lwr4().placements().iter().enumerate().skip(2) {
        longer
            .set_placement(i, Se3::new(x.rot, x.trans * 1.2))
            .unwrap();
    }
    let longer = longer.build().unwrap();
    assert!(!orbital.same_kinematics(&longer) && orbital.same_kinematics(&lwr4()));
    for (label, plant) in [
        ("same arm", lwr4()),
        ("arm +-40%", perturbed_lwr4()),
        ("links 20% longer", longer),
    ] {
        let mut m1 = M1::new(&orbital, &plant, "tool", HlsConfig::default()).unwrap();
        let run = run_fixed(&mut m1, &plant, steps, None);
        let mut e = [0.0f64; 4];
        for (s, r) in run.iter().zip(&reference) {
            e[0] = e[0].max(rel_err(s.q.as_slice(), &r.1));
            e[1] = e[1].max(rel_err(s.qd.as_slice(), &r.2));
            e[2] = e[2].max(pose_error(&s.g_b, &r.0));
            e[3] = e[3].max(rel_err(
                s.v_b.to_vec6().as_slice(),
                r.3.to_vec6().as_slice(),
            ));
        }
        println!(
            "M1 at 1 kHz ZOH ({label}): q {:.1e}, q̇ {:.1e}, g_b {:.1e}, V_b {:.1e}",
            e[0], e[1], e[2], e[3]
        );
        let moved = pose_error(&reference[0].0, &reference[steps].0);
        assert!(moved > 1e-2, "the spacecraft must move ({moved})");
        for (name, (err, bound)) in ["q", "qd", "g_b", "V_b"]
            .iter()
            .zip(e.iter().zip([1e-3, 3e-3, 1.5e-4, 2e-4]))
        {
            assert!(
                *err < bound,
                "{label}: {name} error {err:e} over bound {bound:e}"
            );
        }
    }
}

/// The LWR-4 with masses, centres of mass and inertias changed by up to ±40 %.
fn perturbed_lwr4() -> Model {
    let m = lwr4();
    let mut e = m.clone().edit();
    let factors = [1.4, 0.6, 1.25, 0.75, 1.35, 0.65, 1.2, 0.8];
    for (i, inertia) in m.inertias().iter().enumerate().skip(1) {
        let f = factors[i % factors.len()];
        let com = inertia.com().component_mul(&Vec3::new(f, 2.0 - f, f));
        let ic = inertia.inertia_at_com() * (2.0 - f);
        e.set_inertia(i, orbhls_core::Inertia::from_com(inertia.mass * f, com, ic))
            .unwrap();
    }
    e.build().unwrap()
}

fn momentum_deviation(states: &[OrbitalState], until: usize) -> f64 {
    let j0 = states[0].momentum_map.to_vec6();
    states[..until]
        .iter()
        .map(|s| (s.momentum_map.to_vec6() - j0).norm())
        .fold(0.0, f64::max)
}

/// With noisy encoders (σ_q = 1e-4 rad, σ_q̇ = 1e-3 rad/s) M1 keeps 𝒥 to 1e-9 during free
/// motion (before the push at 0.5 s); P1 under the same noise does not (printed; > 1e-3).
#[test]
fn m1_keeps_momentum_map_under_noise_p1_does_not() {
    let orbital = orbital_lwr4();
    let plant = lwr4();
    let noise = Some((1e-4, 1e-3, 7));
    let free = 500;
    let mut m1 = M1::new(&orbital, &plant, "tool", HlsConfig::default()).unwrap();
    let m1_dev = momentum_deviation(&run_fixed(&mut m1, &plant, free, noise), free);
    let mut p1 = Baseline::new(
        BaselineKind::P1,
        &orbital,
        &plant,
        "tool",
        HlsConfig::default(),
    )
    .unwrap();
    let p1_dev = momentum_deviation(&run_fixed(&mut p1, &plant, free, noise), free);
    println!("max |𝒥(t) − 𝒥(0)| before contact, noisy encoders: M1 {m1_dev:.1e} N s, P1 {p1_dev:.1e} N s");
    assert!(m1_dev <= 1e-9, "M1 momentum deviation {m1_dev:e}");
    assert!(
        p1_dev > 1e-3,
        "P1 should show non-physical momentum, got {p1_dev:e}"
    );
}

/// P0 integrates the OBSW torques: a constant residual torque (0.1 N m, as the paper saw at
/// rest) makes its spacecraft drift while M1, with the arm at rest, keeps it still.
#[test]
fn p0_drifts_with_residual_torque_m1_does_not() {
    let orbital = orbital_lwr4();
    let plant = lwr4();
    let q: Vec<f64> = Q0.to_vec();
    let qd = [0.0; 7];
    let tau_hat = [0.1; 7];
    let m = Measurement {
        q: &q,
        qd: &qd,
        f_e: Force::zero(),
        vehicle: None,
    };
    let c = ObswCommand {
        tau_hat: &tau_hat,
        f_b_hat: Force::zero(),
    };
    let mut p0 = Baseline::new(
        BaselineKind::P0,
        &orbital,
        &plant,
        "tool",
        HlsConfig::default(),
    )
    .unwrap();
    let mut m1 = M1::new(&orbital, &plant, "tool", HlsConfig::default()).unwrap();
    for hls in [&mut p0 as &mut dyn Hls, &mut m1] {
        hls.reset(&q, &qd, &Se3::identity(), &Motion::zero())
            .unwrap();
        for _ in 0..1000 {
            hls.step(&m, &c, DT).unwrap();
        }
    }
    let p0_pose = pose_error(&Se3::identity(), &p0.observe(&m).unwrap().g_b);
    let m1_pose = pose_error(&Se3::identity(), &m1.observe(&m).unwrap().g_b);
    println!("spacecraft drift after 1 s at rest with 0.1 N m residual: P0 {p0_pose:.2e}, M1 {m1_pose:.2e}");
    assert!(p0_pose > 1e-4, "P0 should drift, got {p0_pose:e}");
    assert_eq!(m1_pose, 0.0);
}

#[test]
fn bad_inputs_give_typed_errors_and_leave_the_state_unchanged() {
    let orbital = orbital_lwr4();
    let plant = lwr4();
    let mut m1 = M1::new(&orbital, &plant, "tool", HlsConfig::default()).unwrap();
    let q = Q0.to_vec();
    let qd = vec![0.1; 7];
    m1.reset(
        &q,
        &qd,
        &Se3::identity(),
        &Motion::new(Vec3::new(0.01, 0.0, 0.0), Vec3::zeros()),
    )
    .unwrap();
    let tau = vec![0.0; 7];
    let good = Measurement {
        q: &q,
        qd: &qd,
        f_e: Force::zero(),
        vehicle: None,
    };
    let cmd = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    m1.step(&good, &cmd, DT).unwrap();
    let before = (m1.state().clone(), *m1.spacecraft());
    let short = vec![0.0; 6];
    let mut nan_q = q.clone();
    nan_q[2] = f64::NAN;
    let mut far = q.clone();
    far[1] = 2.5; // limit ±2.094 rad
    let nan_fe = Force::new(Vec3::new(f64::INFINITY, 0.0, 0.0), Vec3::zeros());
    let cases: Vec<(Measurement, ObswCommand, f64)> = vec![
        (Measurement { q: &short, ..good }, cmd, DT),
        (Measurement { qd: &short, ..good }, cmd, DT),
        (Measurement { q: &nan_q, ..good }, cmd, DT),
        (Measurement { q: &far, ..good }, cmd, DT),
        (
            Measurement {
                f_e: nan_fe,
                ..good
            },
            cmd,
            DT,
        ),
        (
            good,
            ObswCommand {
                tau_hat: &short,
                ..cmd
            },
            DT,
        ),
        (
            good,
            ObswCommand {
                f_b_hat: nan_fe,
                ..cmd
            },
            DT,
        ),
        (good, cmd, 0.0),
        (good, cmd, -1e-3),
        (good, cmd, f64::NAN),
    ];
    let expected = [
        Error::Dimension {
            what: "q",
            expected: 7,
            got: 6,
        },
        Error::Dimension {
            what: "qd",
            expected: 7,
            got: 6,
        },
        Error::NonFinite {
            what: "q",
            index: 2,
        },
        Error::JointLimit {
            index: 1,
            value: 2.5,
            lower: -2.0943951023931953,
            upper: 2.0943951023931953,
        },
        Error::NonFinite {
            what: "f_e",
            index: 0,
        },
        Error::Dimension {
            what: "tau_hat",
            expected: 7,
            got: 6,
        },
        Error::NonFinite {
            what: "f_b_hat",
            index: 0,
        },
    ];
    for (i, (m, c, dt)) in cases.iter().enumerate() {
        let err = m1.step(m, c, *dt).unwrap_err();
        if let Some(want) = expected.get(i) {
            assert_eq!(&err, want, "case {i}");
        } else {
            assert!(
                matches!(err, Error::OutOfRange { what: "dt", .. }),
                "case {i}: {err}"
            );
        }
        assert_eq!(
            (m1.state().clone(), *m1.spacecraft()),
            before,
            "case {i} changed the state"
        );
    }
    let bad_reset = m1
        .reset(&q, &short, &Se3::identity(), &Motion::zero())
        .unwrap_err();
    assert_eq!(
        bad_reset,
        Error::Dimension {
            what: "qd",
            expected: 7,
            got: 6
        }
    );
    // Construction checks: facility type, joint counts and frames.
    assert!(matches!(
        M1::new(&orbital, &orbital, "tool", HlsConfig::default()),
        Err(Error::NeedsFixedBase(_))
    ));
    assert!(matches!(
        M1::new(&plant, &plant, "tool", HlsConfig::default()),
        Err(Error::NeedsFloatingBase(_))
    ));
    assert!(matches!(
        M1::new(&orbital, &plant, "nope", HlsConfig::default()),
        Err(Error::Model(ModelError::UnknownName { .. }))
    ));
}

/// P1 on a position-controlled vehicle goes through the same checks as every modality: a
/// negative or NaN `dt` (which once integrated backwards), NaN joints, joints past their limits
/// and a missing vehicle measurement are typed errors that leave its state and set-point as
/// they were; a valid period moves the set-point by one Lie-Euler step of the simulated base.
#[test]
fn p1_on_a_vehicle_checks_its_inputs_like_every_modality() {
    let orbital = orbital_lwr4();
    let vm = orbital_lwr4();
    let mut p1 = Baseline::on_vehicle(
        BaselineKind::P1,
        &orbital,
        &vm,
        "tool",
        HlsConfig::default(),
    )
    .unwrap();
    assert_eq!(p1.method(), orbhls_core::hls::Method::P1);
    let q = Q0.to_vec();
    let qd = vec![0.05; 7];
    let v0 = Motion::new(Vec3::new(0.01, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.02));
    p1.reset(&q, &qd, &Se3::identity(), &v0).unwrap();
    let tau = vec![0.1; 7];
    let vehicle = VehicleMeasurement {
        pose: Se3::identity(),
        twist: v0,
    };
    let good = Measurement {
        q: &q,
        qd: &qd,
        f_e: Force::zero(),
        vehicle: Some(vehicle),
    };
    let cmd = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    let first = p1.step(&good, &cmd, DT).unwrap().clone();
    assert!(
        first.vehicle_pose.trans.x > 0.0,
        "the set-point moves with V_b"
    );
    let before = (p1.state().clone(), p1.base());
    let mut nan_q = q.clone();
    nan_q[3] = f64::NAN;
    let mut far = q.clone();
    far[1] = 2.5;
    let no_vehicle = Measurement {
        vehicle: None,
        ..good
    };
    let bad: Vec<(Measurement, f64, Error)> = vec![
        (
            good,
            -DT,
            Error::OutOfRange {
                what: "dt",
                value: -DT,
                reason: "the time step must be positive and finite",
            },
        ),
        (
            Measurement { q: &nan_q, ..good },
            DT,
            Error::NonFinite {
                what: "q",
                index: 3,
            },
        ),
        (
            Measurement { q: &far, ..good },
            DT,
            Error::JointLimit {
                index: 1,
                value: 2.5,
                lower: -2.0943951023931953,
                upper: 2.0943951023931953,
            },
        ),
        (no_vehicle, DT, Error::Missing("vehicle pose and twist")),
    ];
    for (i, (m, dt, want)) in bad.iter().enumerate() {
        assert_eq!(&p1.step(m, &cmd, *dt).unwrap_err(), want, "case {i}");
        assert_eq!((p1.state().clone(), p1.base()), before, "case {i}");
    }
    assert!(p1.step(&good, &cmd, f64::NAN).is_err());
    assert_eq!((p1.state().clone(), p1.base()), before);
    // The next valid period continues from the first: the set-point is the simulated base.
    let next = p1.step(&good, &cmd, DT).unwrap().clone();
    assert_eq!(next.vehicle_pose, p1.base().0);
    assert_eq!(next.vehicle_twist, p1.base().1);
    assert!(next.vehicle_pose.trans.x > first.vehicle_pose.trans.x);
    // Construction checks: a fixed-base facility is not a vehicle.
    assert!(matches!(
        Baseline::on_vehicle(
            BaselineKind::P1,
            &orbital,
            &lwr4(),
            "tool",
            HlsConfig::default()
        ),
        Err(Error::NeedsFloatingBase(_))
    ));
}
