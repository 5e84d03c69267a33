//! The delay compensation on the fixed base (scenario 1, M1): with the scenarios' default
//! (`[hls] compensation = "both"`, over the loop delay they simulate), the shipped and three
//! seeded random joint-space goals of the example OBSW complete without a safety stop at 1, 5 and 10 ms of
//! loop delay with 20 % unknown arm errors (with the example OBSW's default gains, shaped by the
//! full reduced inertia); with the fragile per-joint gains of before, every goal stops at 5 ms
//! without compensation, and the compensation carries the shipped goal through.

mod common;

use common::{random_goals, scenario_path};
use orbhls_core::hls::Compensation;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::config::{GainShaping, ObswConfig};
use orbhls_sim::scenario::{self, Scenario};

/// Scenario 1 towards `goal` (a 1 s motion from 0.1 s, 2 s in all) with loop delay `d`, 20 %
/// unknown arm errors, `gains` and `compensation` (its loop delay the scenario's).
fn scenario(goal: &[f64], d: usize, gains: GainShaping, compensation: Compensation) -> Scenario {
    let path = scenario_path("scenario1_lwr4.toml");
    let mut c = scenario::load(&path).unwrap().config;
    c.duration = 2.0;
    c.sensors.measurement_delay = 1;
    c.sensors.command_delay = d - 1;
    c.hls.compensation = compensation;
    c.hls.loop_delay = d;
    c.facility.errors.mass = 0.2;
    c.facility.errors.com = 0.2;
    c.facility.errors.inertia = 0.2;
    if let ObswConfig::JointPd(j) = &mut c.obsw {
        j.q_goal = goal.to_vec();
        j.t_start = 0.1;
        j.duration = 1.0;
        j.gains = gains;
    }
    scenario::from_config(&path, c).unwrap()
}

/// Whether the run was stopped by the safety supervisor.
fn stopped(s: &Scenario) -> bool {
    let summary = Runner::new(s, &RunOptions::default())
        .unwrap()
        .run(|_| {})
        .unwrap();
    !summary.faults.is_empty()
}

#[test]
fn compensated_m1_completes_random_goals_up_to_10_ms_with_unknown_errors() {
    let s = scenario::load(scenario_path("scenario1_lwr4.toml")).unwrap();
    let ObswConfig::JointPd(shipped) = &s.config.obsw else {
        panic!("scenario 1 runs the joint PD")
    };
    let mut goals = random_goals(&s, 3, 0.6, 0.2, 2026);
    goals.push(shipped.q_goal.clone());
    for goal in &goals {
        for d in [1, 5, 10] {
            let run = scenario(goal, d, GainShaping::Full, Compensation::Both);
            assert!(!stopped(&run), "goal {goal:.3?}, {d} ms: stopped");
        }
        // The paper's method as it is: the per-joint gains do not survive 5 ms.
        let run = scenario(goal, 5, GainShaping::Diagonal, Compensation::None);
        assert!(
            stopped(&run),
            "goal {goal:.3?}: uncompensated at 5 ms completed"
        );
    }
    // The shipped goal with the per-joint gains: the compensation carries it through 5 ms.
    let run = scenario(
        &shipped.q_goal,
        5,
        GainShaping::Diagonal,
        Compensation::Both,
    );
    assert!(
        !stopped(&run),
        "shipped goal, per-joint gains, 5 ms: stopped"
    );
}
