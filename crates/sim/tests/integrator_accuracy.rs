//! The adaptive integrator (the default) against the fixed-step RKMK4 it replaced (4
//! sub-steps per control period unless the scenario says otherwise), same scenario, same seed:
//! the largest difference over the run of the facility's joints, the reference's joints and
//! the reference's base pose (`log(g₁⁻¹ g₂)`, rad and m).
//!
//! The facility's difference has a floor of about 1e-7 rad that does not come from the
//! integration: the encoders quantize at 1e-6 rad, so a state that differs by 1e-12 reads one
//! quantum differently now and then, and the HLS's command follows (RKMK4 at 1 or 2 sub-steps
//! against 4 differs by as much). The reference reads its exact state.

mod common;

use common::scenario_path;
use orbhls_core::spatial::log_se3;
use orbhls_core::Se3;
use orbhls_sim::integrator::IntegratorStats;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::config::IntegratorKind;
use orbhls_sim::scenario::{self, ScenarioConfig};

/// Per period: facility joints, reference joints, reference base pose.
type Trace = Vec<(Vec<f64>, Vec<f64>, Se3)>;

fn trace(
    file: &str,
    duration: f64,
    edit: impl Fn(&mut ScenarioConfig),
) -> (Trace, IntegratorStats, IntegratorStats) {
    let path = scenario_path(file);
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = duration;
    edit(&mut config);
    let s = scenario::from_config(&path, config).unwrap();
    let mut out = Vec::new();
    let mut runner = Runner::new(&s, &RunOptions::default()).unwrap();
    for k in 0..runner.steps() {
        let faulted = runner
            .step_with(k, &mut |r| {
                out.push((
                    r.plant_q.to_vec(),
                    r.reference.q.as_slice().to_vec(),
                    r.reference.g_b,
                ))
            })
            .unwrap();
        assert!(!faulted, "{:?}", runner.faults());
    }
    let (f, r) = runner.integrator_stats();
    (out, f, r)
}

fn max_diff(a: &Trace, b: &Trace) -> (f64, f64, f64) {
    assert_eq!(a.len(), b.len());
    let d = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    let mut m = (0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        m.0 = m.0.max(d(&x.0, &y.0));
        m.1 = m.1.max(d(&x.1, &y.1));
        let e = log_se3(&x.2.inv_compose(&y.2)).to_vec6();
        m.2 = m.2.max(e.amax());
    }
    m
}

fn rkmk4(c: &mut ScenarioConfig) {
    c.integrator = IntegratorKind::Rkmk4;
}

fn adaptive(c: &mut ScenarioConfig) {
    assert_eq!(c.integrator, IntegratorKind::Adaptive, "the default");
}

#[test]
fn scenario1_matches_rkmk4_within_a_microradian() {
    // The whole run: the motion (0.5 s to 5.5 s) and both pushes (8 s, 10.5 s).
    let file = "scenario1_lwr4.toml";
    let (old, f_old, r_old) = trace(file, 14.0, rkmk4);
    let (new, f_new, r_new) = trace(file, 14.0, adaptive);
    let (q_f, q_r, base) = max_diff(&old, &new);
    println!(
        "scenario 1: facility {q_f:e} rad, reference {q_r:e} rad, base {base:e}; \
         evaluations per period: facility {} -> {}, reference {} -> {}; {f_new:?} {r_new:?}",
        f_old.evaluations_per_period(),
        f_new.evaluations_per_period(),
        r_old.evaluations_per_period(),
        r_new.evaluations_per_period(),
    );
    // Measured: facility 1.1e-7 rad, reference 9.4e-10 rad, base 8.7e-10; 4.20 and 3.00
    // evaluations per period against 16 and 16.
    assert!(q_f <= 1e-6, "facility {q_f:e}");
    assert!(q_r <= 1e-6, "reference {q_r:e}");
    assert!(base <= 1e-6, "base {base:e}");
    // The point of it: fewer evaluations of the dynamics (a quarter at most).
    let evals = f_new.evaluations_per_period() + r_new.evaluations_per_period();
    assert!(evals <= 8.0, "{evals} evaluations per period");
}

#[test]
fn impacts_match_rkmk4_within_a_microradian() {
    // Two short, hard pushes (0.1 s and 0.03 s) on the fixed base.
    let file = "impact_fixed.toml";
    let (old, _, _) = trace(file, 1.5, rkmk4);
    let (new, f, r) = trace(file, 1.5, adaptive);
    let (q_f, q_r, base) = max_diff(&old, &new);
    println!(
        "impact_fixed: facility {q_f:e} rad, reference {q_r:e} rad, base {base:e}; {f:?} {r:?}"
    );
    // Measured: facility 8.2e-8 rad, reference 2.3e-10 rad, base 1.6e-10 (4.3 and 3.2
    // evaluations per period).
    assert!(q_f <= 1e-6 && q_r <= 1e-6 && base <= 1e-6);
}

#[test]
fn stiff_client_is_closer_to_the_converged_run_than_rkmk4() {
    // A 1e5 N/m plane with friction on the position-controlled vehicle: RKMK4 at the
    // scenario's 8 sub-steps is itself 3e-4 rad (facility) and 9e-6 rad (reference) from RKMK4
    // at 32, so the comparison is against the converged run.
    let file = "stiff_client_vehicle.toml";
    let (old, _, _) = trace(file, 3.0, rkmk4);
    let (fine, _, _) = trace(file, 3.0, |c| {
        rkmk4(c);
        c.substeps = 32;
    });
    let (new, f, r) = trace(file, 3.0, adaptive);
    let d_old = max_diff(&old, &fine);
    let d_new = max_diff(&new, &fine);
    println!(
        "stiff_client_vehicle against RKMK4 x32: RKMK4 x8 {d_old:?}, adaptive {d_new:?}; \
         adaptive vs RKMK4 x8 {:?}; {f:?} {r:?}",
        max_diff(&old, &new)
    );
    // Measured against RKMK4 x32: RKMK4 x8 2.9e-4 rad (facility), 8.9e-6 rad (reference),
    // 4.7e-8 (base); adaptive 5.8e-5, 1.6e-6, 2.1e-8 (adaptive against RKMK4 x8: 2.6e-4,
    // 7.3e-6, 2.6e-8), with 61.7 (facility) and 5.6 (reference) evaluations per period
    // against 32 and 32: where the contact is stiff, the tolerance costs more than 8 fixed
    // sub-steps, and is closer to the converged run.
    assert!(d_new.0 <= d_old.0, "facility {d_new:?} vs {d_old:?}");
    assert!(d_new.1 <= d_old.1, "reference {d_new:?} vs {d_old:?}");
    assert!(d_new.2 <= d_old.2, "base {d_new:?} vs {d_old:?}");
}
