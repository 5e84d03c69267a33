//! The per-contact metrics on cases with a known answer.
//!
//! - A point mass `m` hitting the compliant plane of `contact.rs` head-on at `v₀`, integrated
//!   finely (RK4 at 10 µs) and sampled at the 1 kHz of the loop: while the normal force is
//!   positive the penetration is a damped oscillation, `δ(t) = v₀/ω_d e^{−ζω_n t} sin ω_d t`;
//!   the force `k δ + c δ̇` (clipped at zero) vanishes at `t*` with
//!   `cot ω_d t* = ω_n (2ζ² − 1) / (2ζ ω_d)`, and the mass leaves at the speed it has then, so
//!   `e = e^{−ζω_n t*} (ζ/√(1−ζ²) sin ω_d t* − cos ω_d t*)` (not `e^{−ζπ/√(1−ζ²)}`: the clipping
//!   ends the contact before the spring is relaxed). The energy exchanged is
//!   `−½ m v₀² (1 − e²)` and, with no actuation, the energy created is zero.
//! - The shipped impact scenario: the reference run creates no energy in its contacts.

mod common;

use common::scenario_path;
use orbhls_core::spatial::Vec3;
use orbhls_core::{Motion, Se3};
use orbhls_sim::contact::{ContactModel, Environment, Structure};
use orbhls_sim::metrics::contacts::{ContactSample, ContactTrack};
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario;

const M: f64 = 2.0;
const K: f64 = 5.0e3;
const ZETA: f64 = 0.1;
const V0: f64 = 0.2;

fn environment() -> Environment {
    Environment {
        structure: Structure::Plane {
            point: Vec3::zeros(),
            normal: Vec3::x(),
        },
        contact: ContactModel {
            stiffness: K,
            damping: 2.0 * ZETA * (K * M).sqrt(),
            friction: 0.0,
            slip_velocity: 1e-3,
            point: Vec3::zeros(),
        },
        pushes: Vec::new(),
    }
}

/// Normal force on the mass at position `x` and velocity `v` (along the plane's normal).
fn force(env: &Environment, x: f64, v: f64) -> f64 {
    let g = Se3::from_translation(Vec3::new(x, 0.0, 0.0));
    let tw = Motion::new(Vec3::new(v, 0.0, 0.0), Vec3::zeros());
    env.wrench(0.0, &g, &tw).0.lin.x
}

fn closed_form_restitution() -> f64 {
    let wn = (K / M).sqrt();
    let wd = wn * (1.0 - ZETA * ZETA).sqrt();
    let cot = wn * (2.0 * ZETA * ZETA - 1.0) / (2.0 * ZETA * wd);
    // ω_d t* in (0, π): atan2 of (sin, cos) with cot = cos / sin, sin > 0.
    let phase = 1.0f64.atan2(cot);
    let t = phase / wd;
    (-ZETA * wn * t).exp() * (ZETA / (1.0 - ZETA * ZETA).sqrt() * phase.sin() - phase.cos())
}

#[test]
fn a_mass_on_the_compliant_plane_has_the_closed_form_restitution_and_energy() {
    let env = environment();
    let dt = 1e-3;
    let fine = 100;
    let h = dt / fine as f64;
    // Starts 3 mm in front of the plane, approaching.
    let (mut x, mut v) = (3e-3, -V0);
    let mut track = ContactTrack::new(dt);
    // The work of the contact force over the last period, by the RK4 quadrature of its power.
    let mut work = 0.0;
    for k in 0..200 {
        let t = k as f64 * dt;
        let g = Se3::from_translation(Vec3::new(x, 0.0, 0.0));
        let tw = Motion::new(Vec3::new(v, 0.0, 0.0), Vec3::zeros());
        let (_, status) = env.wrench(t, &g, &tw);
        track.update(&ContactSample {
            t,
            status,
            kinetic_energy: 0.5 * M * v * v,
            actuation_work: 0.0,
            external_work: work,
        });
        work = 0.0;
        for _ in 0..fine {
            let a = |x: f64, v: f64| force(&env, x, v) / M;
            let (k1x, k1v) = (v, a(x, v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, a(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, a(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, a(x + h * k3x, v + h * k3v));
            let p = [k1v * k1x, k2v * k2x, k3v * k3x, k4v * k4x].map(|p| p * M);
            work += h / 6.0 * (p[0] + 2.0 * p[1] + 2.0 * p[2] + p[3]);
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    track.finish();
    let e = closed_form_restitution();
    // The fine simulation leaves at the closed-form speed: RK4 at 10 µs, second order at the
    // kinks of the force at the onset and the end (observed 1.7e-5 relative).
    assert!((v - e * V0).abs() < 1e-4 * V0, "exit {v} vs {}", e * V0);
    let [c] = track.records() else {
        panic!("one contact: {:?}", track.records())
    };
    assert!(c.closed && c.touching && !c.pushing);
    // The first sample inside the plane comes up to one period after the onset, by when the
    // force (at most k·v₀·dt + c·v₀ = 5 N) has slowed the mass by at most 5 N · 1 ms / 2 kg,
    // 1.3 % of v₀: the sampled restitution is within 2 % of the closed form (observed 0.7525
    // against 0.7441).
    let r = c
        .restitution
        .expect("a structure contact has a restitution");
    assert!(
        (r - e).abs() < 0.02 * e,
        "restitution {r} vs closed form {e}"
    );
    // Energy: the work summed over the contact's periods is the closed form's up to the same
    // RK4 error (observed 4e-5 relative), and no energy is created beyond the consistency of
    // that quadrature with the state's (observed 6e-10 relative).
    let exchanged = -0.5 * M * V0 * V0 * (1.0 - e * e);
    assert!(
        (c.energy_exchanged - exchanged).abs() < 1e-3 * exchanged.abs(),
        "energy exchanged {} vs {exchanged}",
        c.energy_exchanged
    );
    assert!(
        c.energy_created.abs() < 1e-6 * exchanged.abs(),
        "energy created {} of {exchanged}",
        c.energy_created
    );
    // Impulse: the momentum change m (v_out − v_in) along the normal.
    let impulse = M * (e * V0 + V0);
    assert!(
        (c.impulse[0] - impulse).abs() < 0.03 * impulse,
        "{:?}",
        c.impulse
    );
    assert!(c.impulse[1].abs() < 1e-12 && c.impulse[2].abs() < 1e-12);
}

/// Runs a shipped scenario for its first `duration` seconds.
fn run_shipped(name: &str, duration: f64) -> orbhls_sim::metrics::Summary {
    let mut s = scenario::load(scenario_path(name)).unwrap();
    s.config.duration = duration;
    run(&s, &RunOptions::default()).unwrap()
}

#[test]
fn the_reference_creates_no_energy_in_the_shipped_push() {
    let summary = run_shipped("impact_fixed.toml", 0.7);
    let [c] = summary.contacts.as_slice() else {
        panic!("one push: {:?}", summary.contacts)
    };
    let r = c.reference.expect("the same push on the reference");
    assert!(r.pushing && !r.touching && r.restitution.is_none() && c.hls.restitution.is_none());
    // The half-sine's impulse, 2/π · 40 N · 30 ms along the tool axis, to the sampling of the
    // force at the periods' starts (1e-3 relative).
    let impulse = 2.0 / std::f64::consts::PI * 40.0 * 0.03;
    assert!((r.impulse_norm - impulse).abs() < 1e-3 * impulse, "{r:?}");
    // Observed ~1e-9 J of 0.06 J exchanged: RK4 at 0.25 ms on a smooth push.
    assert!(r.energy_exchanged > 0.01, "{r:?}");
    assert!(r.energy_created.abs() < 1e-6, "{r:?}");
}

#[test]
fn the_reference_creates_no_energy_on_the_stiff_client() {
    let summary = run_shipped("stiff_client_vehicle.toml", 1.6);
    assert!(summary.contacts.len() >= 3, "{:?}", summary.contacts);
    for c in &summary.contacts[..3] {
        let r = c.reference.expect("the reference bounces as often");
        assert!(r.touching && !r.pushing && r.closed, "{r:?}");
        // A bounce: restitution of the lightly damped plane, ~0.83 for both runs.
        let (e, e_ref) = (c.hls.restitution.unwrap(), r.restitution.unwrap());
        assert!((0.7..0.95).contains(&e_ref), "{r:?}");
        assert!((e - e_ref).abs() < 0.1, "HLS {e} vs reference {e_ref}");
        // Observed ≤ 2e-9 J of ≥ 2.7e-4 J exchanged (RK4 at 8 sub-steps on the stiff plane;
        // at 4 sub-steps it is 4e-4 J, the scenario's reason for 8).
        assert!(r.energy_exchanged < -1e-4, "{r:?}");
        assert!(
            r.energy_created.abs() < 1e-3 * r.energy_exchanged.abs(),
            "{r:?}"
        );
    }
}
