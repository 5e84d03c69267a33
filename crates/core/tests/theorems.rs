//! Theorems 1 and 2 on the LWR-4 (paper Sec. V-A), each system integrated as one ODE with
//! RKMK4 at 1 ms for 2 s, against the reference orbital robot integrated on its own with the
//! same OBSW (joint PD plus a spacecraft wrench) and the same scripted push at the tool.
//!
//! - Theorem 1 (eq. 13): a fixed-base OGFM whose link masses, centres of mass and inertias
//!   differ by up to ±40 % reproduces `q`, `q̇`, `g_b`, `V_b` to the integrator's truncation
//!   error (at most 5e-9).
//! - Theorem 2 (eq. 14): with identical arm and locked inertia the paper's vehicle map keeps
//!   `(g_b, μ)` to rounding (1e-14); on a 20 kg vehicle it keeps `μ` (1e-7) but not `g_b`
//!   (error > 0.1), while the general map keeps `g_b`, `V_b` and `q` to rounding (4e-13).

mod common;

use common::{lwr4, orbital_lwr4, pose_error, rel_err, rkmk4};
use orbhls_core::algorithms::{aba, frame_jacobian};
use orbhls_core::hls::{
    Hls, HlsConfig, Measurement, ObswCommand, VehicleMap, VehicleMeasurement, M2,
};
use orbhls_core::lp::{
    connection_times, decouple, model_accelerations, set_base_twist, set_momentum_map, shape_bias,
    LpData,
};
use orbhls_core::maps::theorem1_fixed;
use orbhls_core::spatial::{Mat3, Vec3};
use orbhls_core::{Data, Force, FrameId, Inertia, Model, Motion, Se3};

const DT: f64 = 1e-3;
const STEPS: usize = 2000;
const Q0: [f64; 7] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
const Q_GOAL: [f64; 7] = [-0.4, 0.9, 0.3, -0.6, -0.5, 0.3, 0.6];

const KP: [f64; 7] = [20.0, 20.0, 8.0, 8.0, 2.0, 1.0, 0.02];
const KD: [f64; 7] = [4.0, 4.0, 1.5, 1.5, 0.3, 0.1, 0.002];

/// The OBSW: a joint PD towards `Q_GOAL` (gains scaled to each joint's inertia) and a small
/// constant spacecraft wrench.
fn obsw(q: &[f64], qd: &[f64]) -> (Vec<f64>, Force) {
    let tau = (0..7)
        .map(|i| KP[i] * (Q_GOAL[i] - q[i]) - KD[i] * qd[i])
        .collect();
    (
        tau,
        Force::new(Vec3::new(0.5, -1.0, 0.3), Vec3::new(0.2, 0.1, -0.3)),
    )
}

/// A scripted push at the tool (in the tool frame): a half-sine from 0.5 s to 1.5 s.
fn push(t: f64) -> Force {
    if (0.5..1.5).contains(&t) {
        let s = (std::f64::consts::PI * (t - 0.5)).sin();
        Force::new(Vec3::new(2.0, -1.0, 6.0) * s, Vec3::new(0.05, 0.1, 0.0) * s)
    } else {
        Force::zero()
    }
}

/// `[F_b; τ] + Jᵀ F_e` at the tool.
fn generalized_force(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    f_b: &Force,
    tau: &[f64],
    f_e: &Force,
    tool: FrameId,
) -> Vec<f64> {
    frame_jacobian(model, data, q, tool).unwrap();
    let base = model.base_dofs();
    let mut gen = vec![0.0; model.nv()];
    if base == 6 {
        f_b.write_to(&mut gen[..6]);
    }
    gen[base..].copy_from_slice(tau);
    let fe = f_e.to_vec6();
    for (c, g) in gen.iter_mut().enumerate() {
        *g += (0..6).map(|r| data.j[(r, c)] * fe[r]).sum::<f64>();
    }
    gen
}

/// Trajectory samples `(g_b, q, q̇, V_b, μ)`.
#[derive(Clone)]
struct Sample {
    g_b: Se3,
    q: Vec<f64>,
    qd: Vec<f64>,
    v_b: Motion,
    mu: Motion,
}

/// μ = V_b + A_l q̇ of a floating model.
fn locked_velocity(model: &Model, q: &[f64], qd: &[f64], v_b: &Motion) -> Motion {
    let mut data = Data::new(model);
    let mut lp = LpData::new(model).unwrap();
    decouple(
        model,
        &mut data,
        &mut lp,
        q,
        None,
        model.frame_id("tool").unwrap(),
    )
    .unwrap();
    *v_b + connection_times(&lp, qd)
}

/// The orbital robot alone (no gravity): state z = [q; V_b; q̇].
fn reference(orbital: &Model) -> Vec<Sample> {
    let tool = orbital.frame_id("tool").unwrap();
    let mut data = Data::new(orbital);
    let mut g = Se3::identity();
    let mut z: Vec<f64> = Q0
        .iter()
        .copied()
        .chain(std::iter::repeat_n(0.0, 13))
        .collect();
    z[7..13].copy_from_slice(&[0.01, -0.02, 0.0, 0.01, 0.02, -0.01]);
    let mut out = Vec::new();
    for k in 0..=STEPS {
        let (q, v) = (&z[..7], &z[7..]);
        let v_b = Motion::from_slice(&v[..6]);
        out.push(Sample {
            g_b: g,
            q: q.to_vec(),
            qd: v[6..].to_vec(),
            v_b,
            mu: locked_velocity(orbital, q, &v[6..], &v_b),
        });
        if k == STEPS {
            break;
        }
        let t = k as f64 * DT;
        let mut stage = 0;
        rkmk4(&mut g, &mut z, DT, |_, z| {
            let ts = t + DT * [0.0, 0.5, 0.5, 1.0][stage];
            stage += 1;
            let (q, v) = (&z[..7], &z[7..]);
            let (tau, f_b) = obsw(q, &v[6..]);
            let gen = generalized_force(orbital, &mut data, q, &f_b, &tau, &push(ts), tool);
            aba(orbital, &mut data, &Se3::identity(), q, v, &gen).unwrap();
            let mut dz = v[6..].to_vec();
            dz.extend_from_slice(data.ddq.as_slice());
            (Motion::from_slice(&v[..6]), dz)
        });
    }
    out
}

/// Largest errors of a run against the reference: (q, q̇, g_b, V_b, μ).
fn errors(run: &[Sample], reference: &[Sample]) -> [f64; 5] {
    let mut e = [0.0f64; 5];
    for (a, b) in run.iter().zip(reference) {
        e[0] = e[0].max(rel_err(&a.q, &b.q));
        e[1] = e[1].max(rel_err(&a.qd, &b.qd));
        e[2] = e[2].max(pose_error(&a.g_b, &b.g_b));
        e[3] = e[3].max(rel_err(
            a.v_b.to_vec6().as_slice(),
            b.v_b.to_vec6().as_slice(),
        ));
        e[4] = e[4].max(rel_err(
            a.mu.to_vec6().as_slice(),
            b.mu.to_vec6().as_slice(),
        ));
    }
    e
}

/// The LWR-4 with each link's mass, centre of mass and inertia changed by up to ±40 %.
fn perturbed_lwr4() -> Model {
    let m = lwr4();
    let mut e = m.clone().edit();
    let factors = [1.4, 0.6, 1.25, 0.75, 1.35, 0.65, 1.2, 0.8];
    for (i, inertia) in m.inertias().iter().enumerate().skip(1) {
        let f = factors[i % factors.len()];
        let com = inertia.com().component_mul(&Vec3::new(f, 2.0 - f, f));
        let ic = inertia.inertia_at_com() * (2.0 - f);
        e.set_inertia(i, Inertia::from_com(inertia.mass * f, com, ic))
            .unwrap();
    }
    e.build().unwrap()
}

#[test]
fn theorem1_fixed_base_ogfm_with_different_arm_reproduces_orbital_robot() {
    let orbital = orbital_lwr4().with_gravity(Vec3::zeros()).unwrap();
    let ogfm = perturbed_lwr4();
    assert!(
        (ogfm.inertias()[1].mass / lwr4().inertias()[1].mass - 0.6).abs() < 1e-12,
        "the OGFM must differ"
    );
    let reference = reference(&orbital);
    let (tool_o, tool_f) = (
        orbital.frame_id("tool").unwrap(),
        ogfm.frame_id("tool").unwrap(),
    );
    let (mut od, mut fd) = (Data::new(&orbital), Data::new(&ogfm));
    let mut lp = LpData::new(&orbital).unwrap();
    // The HLS state: the OGFM's (q, q̇) and the spacecraft's (g_b, 𝒥); z = [q; q̇; 𝒥].
    let r0 = &reference[0];
    decouple(&orbital, &mut od, &mut lp, &r0.q, None, tool_o).unwrap();
    set_base_twist(&mut lp, &r0.g_b, &r0.v_b, &r0.qd);
    let mut g = r0.g_b;
    let mut z: Vec<f64> =
        r0.q.iter()
            .chain(&r0.qd)
            .copied()
            .chain(lp.momentum_map().to_vec6().iter().copied())
            .collect();
    let mut run = Vec::new();
    let mut tau1 = vec![0.0; 7];
    for k in 0..=STEPS {
        let mut stage = 0;
        let mut field =
            |g: &Se3, z: &[f64], t: f64, lp: &mut LpData, od: &mut Data, fd: &mut Data| {
                let (q, qd, jm) = (&z[..7], &z[7..14], Force::from_slice(&z[14..]));
                decouple(&orbital, od, lp, q, None, tool_o).unwrap();
                set_momentum_map(lp, g, &jm, qd);
                let (tau_hat, f_b) = obsw(q, qd);
                let f_e = push(t);
                shape_bias(&orbital, od, lp, qd);
                model_accelerations(lp, &tau_hat, &f_b, &f_e);
                theorem1_fixed(
                    &ogfm,
                    fd,
                    q,
                    qd,
                    lp.qdd().as_slice(),
                    &f_e,
                    tool_f,
                    &mut tau1,
                )
                .unwrap();
                // The facility plant feels gravity and the push.
                let gen = generalized_force(&ogfm, fd, q, &Force::zero(), &tau1, &f_e, tool_f);
                aba(&ogfm, fd, &Se3::identity(), q, qd, &gen).unwrap();
                let w_b = f_b + Force::from_vec6(&(lp.j_b().transpose() * f_e.to_vec6()));
                let mut dz = qd.to_vec();
                dz.extend_from_slice(fd.ddq.as_slice());
                dz.extend_from_slice(g.act_force(&w_b).to_vec6().as_slice());
                (lp.v_b(), dz)
            };
        let (v_b, _) = field(&g, &z, k as f64 * DT, &mut lp, &mut od, &mut fd);
        run.push(Sample {
            g_b: g,
            q: z[..7].to_vec(),
            qd: z[7..14].to_vec(),
            v_b,
            mu: lp.mu(),
        });
        if k == STEPS {
            break;
        }
        let t = k as f64 * DT;
        rkmk4(&mut g, &mut z, DT, |g, z| {
            let ts = t + DT * [0.0, 0.5, 0.5, 1.0][stage];
            stage += 1;
            field(g, z, ts, &mut lp, &mut od, &mut fd)
        });
    }
    let e = errors(&run, &reference);
    let moved = pose_error(&reference[0].g_b, &reference[STEPS].g_b);
    assert!(moved > 1e-2, "the spacecraft must move ({moved})");
    // The two systems are integrated apart, in their own coordinates, so they agree to the
    // integrator's truncation error (RKMK4 at 1 ms), not to rounding: measured q 6.5e-11,
    // q̇ 2.2e-10, g_b 5.0e-9, V_b 2.0e-9; the bounds are ten times those.
    let bounds = [1e-9, 3e-9, 5e-8, 2e-8];
    for ((name, err), bound) in ["q", "qd", "g_b", "V_b"].iter().zip(e).zip(bounds) {
        assert!(err < bound, "Theorem 1: {name} error {err:e}");
    }
    println!(
        "Theorem 1 on a ±40 % OGFM: errors q {:.1e}, q̇ {:.1e}, g_b {:.1e}, V_b {:.1e}",
        e[0], e[1], e[2], e[3]
    );
}

/// The LWR-4 on a vehicle body (floating, lab gravity): `vehicle = None` keeps the orbital
/// robot's spacecraft (identical locked inertia), otherwise the given body replaces it.
fn vehicle_manipulator(vehicle: Option<Inertia>) -> Model {
    let vm = orbital_lwr4();
    match vehicle {
        Some(body) => {
            let mut e = vm.edit();
            e.set_inertia(0, body + lwr4().inertias()[0]).unwrap();
            e.build().unwrap()
        }
        None => vm,
    }
}

/// A vehicle-manipulator under M2 with `map`, z = [q; V̄_b; q̇] (lab gravity on).
fn run_m2(vm: &Model, map: VehicleMap, reference: &[Sample]) -> Vec<Sample> {
    let orbital = orbital_lwr4();
    let config = HlsConfig {
        vehicle_map: map,
        ..HlsConfig::default()
    };
    let mut hls = M2::new(&orbital, vm, "tool", config).unwrap();
    let tool = vm.frame_id("tool").unwrap();
    let mut data = Data::new(vm);
    let r0 = &reference[0];
    let mut g = r0.g_b;
    let mut z: Vec<f64> =
        r0.q.iter()
            .copied()
            .chain(r0.v_b.to_vec6().iter().copied())
            .chain(r0.qd.iter().copied())
            .collect();
    if map == VehicleMap::Paper {
        // Assumption 1 for Theorem 2: identical μ(0), so the vehicle starts at μ − Ā_l q̇.
        let mu_bar = locked_velocity(vm, &r0.q, &r0.qd, &Motion::zero());
        let v_bar = r0.mu - mu_bar;
        v_bar.write_to(&mut z[7..13]);
    }
    let mut out = Vec::new();
    for k in 0..=STEPS {
        let (q, v) = (&z[..7], &z[7..]);
        let v_b = Motion::from_slice(&v[..6]);
        out.push(Sample {
            g_b: g,
            q: q.to_vec(),
            qd: v[6..].to_vec(),
            v_b,
            mu: locked_velocity(vm, q, &v[6..], &v_b),
        });
        if k == STEPS {
            break;
        }
        let t = k as f64 * DT;
        let mut stage = 0;
        rkmk4(&mut g, &mut z, DT, |g, z| {
            let ts = t + DT * [0.0, 0.5, 0.5, 1.0][stage];
            stage += 1;
            let (q, v) = (&z[..7], &z[7..]);
            let f_e = push(ts);
            let vehicle = VehicleMeasurement {
                pose: *g,
                twist: Motion::from_slice(&v[..6]),
            };
            let m = Measurement {
                q,
                qd: &v[6..],
                f_e,
                vehicle: Some(vehicle),
            };
            let (tau_hat, f_b_hat) = obsw(q, &v[6..]);
            let cmd = hls
                .step(
                    &m,
                    &ObswCommand {
                        tau_hat: &tau_hat,
                        f_b_hat,
                    },
                    DT,
                )
                .unwrap()
                .clone();
            let gen = generalized_force(
                vm,
                &mut data,
                q,
                &cmd.vehicle_wrench,
                cmd.tau.as_slice(),
                &f_e,
                tool,
            );
            aba(vm, &mut data, g, q, v, &gen).unwrap();
            let mut dz = v[6..].to_vec();
            dz.extend_from_slice(data.ddq.as_slice());
            (Motion::from_slice(&v[..6]), dz)
        });
    }
    out
}

fn small_vehicle() -> Inertia {
    Inertia::from_com(
        20.0,
        Vec3::new(0.0, 0.0, -0.15),
        Mat3::from_diagonal(&Vec3::new(0.4, 0.5, 0.3)),
    )
}

#[test]
fn theorem2_paper_map_with_identical_locked_inertia_keeps_pose_and_locked_velocity() {
    let reference = reference(&orbital_lwr4().with_gravity(Vec3::zeros()).unwrap());
    let run = run_m2(&vehicle_manipulator(None), VehicleMap::Paper, &reference);
    let e = errors(&run, &reference);
    // The same system in other coordinates: rounding only (measured at most 1.3e-15).
    assert!(
        e[2] < 1e-14 && e[4] < 1e-14 && e[0] < 1e-14,
        "paper map, identical: g_b {:e}, μ {:e}, q {:e}",
        e[2],
        e[4],
        e[0]
    );
}

#[test]
fn theorem2_gap_paper_map_keeps_mu_not_pose_general_map_keeps_both() {
    let reference = reference(&orbital_lwr4().with_gravity(Vec3::zeros()).unwrap());
    let vm = vehicle_manipulator(Some(small_vehicle()));
    let paper = errors(&run_m2(&vm, VehicleMap::Paper, &reference), &reference);
    // μ to the integrator's truncation (measured 1.0e-8); the pose off by 0.28 rad or m.
    assert!(paper[4] < 1e-7, "paper map keeps μ: {:e}", paper[4]);
    assert!(
        paper[2] > 0.1,
        "paper map on a different vehicle loses g_b: {:e}",
        paper[2]
    );
    let general = errors(&run_m2(&vm, VehicleMap::General, &reference), &reference);
    // The general map makes the vehicle-manipulator obey the orbital robot's own equations,
    // so only rounding separates them (measured at most 3.7e-14, for q̇).
    for (name, err) in ["q", "qd", "g_b", "V_b"].iter().zip(general) {
        assert!(err < 4e-13, "general map: {name} error {err:e}");
    }
    println!(
        "Theorem 2 gap on a 20 kg vehicle: paper map pose error {:.3}, general map {:.1e}",
        paper[2], general[2]
    );
}
