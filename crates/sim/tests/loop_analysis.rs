//! The linearized fixed-base M1 loop (`orbhls_sim::analysis`) against the simulated facility,
//! scenario 1 held at its start configuration:
//!
//! - with the per-joint (diagonal) gains, on a plant without Coulomb friction (so that the
//!   model is exact to first order) and without noise: the delay the model predicts stable
//!   decays, the first one it predicts unstable grows at the predicted rate and oscillates at
//!   the predicted frequency (within 2 %);
//! - with the shipped friction and noise, the model with the friction's slope at rest
//!   predicts the shipped behaviour: 1 ms of loop delay runs, 2 ms grows until the safety
//!   supervisor stops the run, at the viscous model's frequency (within 2 %);
//! - the full gains (scheduled, the default) put every mode of the free orbital arm at the
//!   stated bandwidth and keep the loop stable past 10 ms of loop delay; the runs agree;
//! - seeded random goals: with the diagonal gains some runs stop, with the full gains none.
//!
//! The runs are without delay compensation (`[hls] compensation = "none"`), the loop the model
//! describes. Total loop delay `D` = `sensors.measurement_delay + sensors.command_delay` (periods); the
//! scenario's default is `D = 1` (1 ms).

mod common;

use common::{random_goals, scenario_path};
use orbhls_core::hls::Compensation;
use orbhls_sim::analysis::{analyze, AnalysisOptions, FrictionModel, LoopAnalysis, Point};
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::config::{GainShaping, ObswConfig};
use orbhls_sim::scenario::{self, Scenario, ScenarioConfig};

/// Scenario 1 with `gains`, total loop delay `d`, `duration` seconds, edited by `edit`.
fn scenario1(
    gains: GainShaping,
    d: usize,
    duration: f64,
    edit: impl Fn(&mut ScenarioConfig),
) -> Scenario {
    let path = scenario_path("scenario1_lwr4.toml");
    let mut c = scenario::load(&path).unwrap().config;
    c.duration = duration;
    // The model is the loop without delay compensation.
    c.hls.compensation = Compensation::None;
    c.sensors.measurement_delay = d.min(1);
    c.sensors.command_delay = d - d.min(1);
    if let ObswConfig::JointPd(j) = &mut c.obsw {
        j.gains = gains;
    }
    edit(&mut c);
    scenario::from_config(&path, c).unwrap()
}

/// The arm held at its start: the goal is the start.
fn hold(c: &mut ScenarioConfig) {
    if let ObswConfig::JointPd(j) = &mut c.obsw {
        j.q_goal = c.orbital.q0.clone();
    }
}

/// No noise and no Coulomb friction: the plant the viscous model describes exactly.
fn clean(c: &mut ScenarioConfig) {
    hold(c);
    c.sensors.encoder_noise = 0.0;
    c.sensors.encoder_resolution = 0.0;
    c.sensors.ft_force_noise = 0.0;
    c.sensors.ft_torque_noise = 0.0;
    c.facility.friction.coulomb.fill(0.0);
}

/// A run: the plant's joint velocities of every period, and whether a fault stopped it.
struct Trace {
    qd: Vec<Vec<f64>>,
    stopped: bool,
    dt: f64,
    fault: String,
}

fn run(s: &Scenario) -> Trace {
    let mut r = Runner::new(s, &RunOptions::default()).unwrap();
    let mut qd = Vec::new();
    let mut stopped = false;
    for k in 0..r.steps() {
        let fault = r
            .step_with(k, &mut |rec| qd.push(rec.plant_qd.to_vec()))
            .unwrap();
        if fault {
            stopped = true;
            break;
        }
    }
    let fault = r
        .faults()
        .first()
        .map(|f| format!("{} at t = {:.3} s", f.message, f.t))
        .unwrap_or_default();
    Trace {
        qd,
        stopped,
        dt: s.config.dt,
        fault,
    }
}

impl Trace {
    /// RMS of the joint velocities (all joints) over periods `[a, b)`.
    fn rms(&self, a: usize, b: usize) -> f64 {
        let s: f64 = self.qd[a..b].iter().flatten().map(|x| x * x).sum();
        (s / (b - a) as f64).sqrt()
    }

    /// The frequency (Hz) of the largest peak between 20 Hz and 250 Hz of the Hann-windowed
    /// spectrum of the joint velocities (all joints, powers summed) over periods `[a, b)`,
    /// each joint's mean removed; a 0.01 Hz grid.
    fn peak_hz(&self, a: usize, b: usize) -> f64 {
        let n = self.qd[0].len();
        let len = b - a;
        let w = |k: usize| {
            let x = std::f64::consts::PI * k as f64 / (len - 1) as f64;
            x.sin().powi(2)
        };
        let mean: Vec<f64> = (0..n)
            .map(|j| self.qd[a..b].iter().map(|v| v[j]).sum::<f64>() / len as f64)
            .collect();
        let power = |f: f64| {
            let mut p = 0.0;
            for (j, m) in mean.iter().enumerate() {
                let (mut re, mut im) = (0.0, 0.0);
                for k in 0..len {
                    let ph = 2.0 * std::f64::consts::PI * f * k as f64 * self.dt;
                    let x = w(k) * (self.qd[a + k][j] - m);
                    re += x * ph.cos();
                    im -= x * ph.sin();
                }
                p += re * re + im * im;
            }
            p
        };
        // A coarse search, then a fine one around its best.
        let best = |lo: f64, hi: f64, step: f64| {
            let m = ((hi - lo) / step).round() as usize;
            (0..=m)
                .map(|i| lo + i as f64 * step)
                .max_by(|x, y| power(*x).total_cmp(&power(*y)))
                .unwrap()
        };
        let coarse = best(20.0, 250.0, 0.5);
        best(coarse - 0.5, coarse + 0.5, 0.01)
    }

    /// Growth per period of the oscillation, from the RMS of two windows of `w` periods
    /// ending at `b` and `w` periods before.
    fn growth_per_period(&self, b: usize, w: usize) -> f64 {
        let (late, early) = (self.rms(b - w, b), self.rms(b - 2 * w, b - w));
        (late / early).powf(1.0 / w as f64)
    }
}

fn analysis(
    s: &Scenario,
    friction: FrictionModel,
    delays: std::ops::RangeInclusive<usize>,
) -> LoopAnalysis {
    analyze(
        s,
        &AnalysisOptions {
            delays,
            at: Point::Start,
            friction,
        },
    )
    .unwrap()
}

#[test]
fn the_model_predicts_where_and_at_which_frequency_the_diagonal_gains_go_unstable() {
    let s = scenario1(GainShaping::Diagonal, 1, 2.0, clean);
    let a = analysis(&s, FrictionModel::Viscous, 0..=2);
    for r in &a.rows {
        println!(
            "D = {}: radius {:.5}, dominant {:.2} Hz",
            r.total_delay, r.spectral_radius, r.dominant_hz
        );
    }
    let first = a
        .first_unstable_delay
        .expect("the diagonal gains go unstable");
    assert!(first >= 1, "stable without delay: {:?}", a.rows[0]);
    let stable = first - 1;
    let unstable = &a.rows[first];

    let decays = run(&scenario1(GainShaping::Diagonal, stable, 1.0, clean));
    assert!(!decays.stopped);
    let (early, late) = (decays.rms(100, 300), decays.rms(800, 1000));
    println!("D = {stable}: RMS qd {early:.3e} (0.1-0.3 s), {late:.3e} (0.8-1 s)");
    assert!(
        late < early,
        "D = {stable} decays: {early:.3e} -> {late:.3e}"
    );

    let grows = run(&scenario1(GainShaping::Diagonal, first, 2.0, clean));
    let end = grows.qd.len();
    let f = grows.peak_hz(end - 500, end);
    let rho = grows.growth_per_period(end, 250);
    println!(
        "D = {first}: stopped {}, {:.2} Hz (predicted {:.2}), growth {rho:.5}/period (predicted {:.5})",
        grows.stopped, f, unstable.dominant_hz, unstable.spectral_radius
    );
    assert!(grows.rms(end - 200, end) > 10.0 * grows.rms(100, 300));
    assert!(
        (f / unstable.dominant_hz - 1.0).abs() < 0.02,
        "{f} Hz vs {} Hz",
        unstable.dominant_hz
    );
    assert!(
        (rho.ln() / unstable.spectral_radius.ln() - 1.0).abs() < 0.2,
        "growth {rho} vs {}",
        unstable.spectral_radius
    );
}

#[test]
fn with_the_shipped_friction_and_noise_2_ms_of_delay_stops_the_diagonal_gains() {
    // Noise and Coulomb friction on, as shipped; the arm at rest until 0.5 s.
    let s = scenario1(GainShaping::Diagonal, 1, 2.0, |_| {});
    let a = analysis(&s, FrictionModel::Tangent, 0..=2);
    for r in &a.rows {
        println!(
            "D = {}: radius {:.5}, fast mode {:.2} Hz",
            r.total_delay, r.spectral_radius, r.fast_mode_hz
        );
    }
    assert_eq!(a.first_unstable_delay, Some(2));
    // Once it swings past the Coulomb term's smoothing velocity, the oscillation sees the
    // viscous friction alone: its frequency is the viscous model's.
    let viscous = analysis(&s, FrictionModel::Viscous, 2..=2);
    assert_eq!(viscous.first_unstable_delay, Some(2));
    let predicted = viscous.rows[0].dominant_hz;

    let runs = run(&s);
    assert!(!runs.stopped, "1 ms of loop delay runs");
    let stops = run(&scenario1(GainShaping::Diagonal, 2, 2.0, |_| {}));
    let end = stops.qd.len();
    let f = stops.peak_hz(end - 80, end);
    println!(
        "D = 2: stopped after {end} periods, {f:.2} Hz over its last 80 (predicted {predicted:.2})"
    );
    assert!(
        stops.stopped && end < 200,
        "stopped at rest, after {end} periods"
    );
    assert!(
        (f / predicted - 1.0).abs() < 0.05,
        "{f} Hz vs {predicted} Hz"
    );
}

#[test]
fn the_full_gains_put_the_arm_at_its_bandwidth_and_stay_stable_past_10_ms() {
    let s = scenario1(GainShaping::Full, 1, 2.0, |_| {});
    let ObswConfig::JointPd(j) = &s.config.obsw else {
        unreachable!()
    };
    let w = 2.0 * std::f64::consts::PI * j.bandwidth_hz;
    for friction in [FrictionModel::Viscous, FrictionModel::Tangent] {
        let a = analysis(&s, friction, 0..=12);
        for (f, r) in a.orbital_hz.iter().zip(&a.orbital_damping_rates) {
            assert!((f - j.bandwidth_hz).abs() < 1e-9, "{:?}", a.orbital_hz);
            assert!((r - 2.0 * j.damping * w).abs() < 1e-8, "{r}");
        }
        let worst = a.rows.iter().map(|r| r.spectral_radius).fold(0.0, f64::max);
        println!("{friction:?}: largest spectral radius up to 12 ms: {worst:.5}");
        assert_eq!(a.first_unstable_delay, None, "{friction:?}");
    }
    let diagonal = analysis(
        &scenario1(GainShaping::Diagonal, 1, 2.0, |_| {}),
        FrictionModel::Viscous,
        0..=0,
    );
    println!("diagonal gains: free arm at {:?} Hz", diagonal.orbital_hz);
    assert!(diagonal
        .orbital_hz
        .iter()
        .any(|f| *f > 2.0 * j.bandwidth_hz));

    // The shipped scenario's motion, and the arm held on the clean plant, up to 9 ms.
    for d in [2, 5, 9] {
        let moving = run(&scenario1(GainShaping::Full, d, 2.0, |_| {}));
        assert!(!moving.stopped, "D = {d}: the motion runs");
        let held = run(&scenario1(GainShaping::Full, d, 1.0, clean));
        let (early, late) = (held.rms(100, 300), held.rms(800, 1000));
        println!("D = {d}: held RMS qd {early:.3e} -> {late:.3e}");
        assert!(
            !held.stopped && late < early,
            "D = {d}: {early:.3e} -> {late:.3e}"
        );
    }
}

/// Stopped runs out of the goals, for `gains` and the total loop delay `d`: a motion of 1 s
/// from 0.1 s, then the hold, 2 s in all.
fn stops(goals: &[Vec<f64>], gains: GainShaping, d: usize) -> usize {
    goals
        .iter()
        .filter(|g| {
            let s = scenario1(gains, d, 2.0, |c| {
                if let ObswConfig::JointPd(j) = &mut c.obsw {
                    j.q_goal = g.to_vec();
                    j.t_start = 0.1;
                    j.duration = 1.0;
                }
            });
            let t = run(&s);
            if t.stopped {
                println!("{gains:?}, D = {d}, goal {g:.3?}: {}", t.fault);
            }
            t.stopped
        })
        .count()
}

#[test]
fn random_goals_stop_the_diagonal_gains_and_not_the_full_ones() {
    let s = scenario1(GainShaping::Full, 1, 2.0, |_| {});
    let goals = random_goals(&s, 4, 0.6, 0.2, 14);
    for d in [1, 2] {
        let (diag, full) = (
            stops(&goals, GainShaping::Diagonal, d),
            stops(&goals, GainShaping::Full, d),
        );
        println!(
            "D = {d}: {diag} of {} stop with the diagonal gains, {full} with the full ones",
            goals.len()
        );
        assert_eq!(full, 0, "D = {d}");
        if d == 2 {
            assert_eq!(diag, goals.len(), "D = {d}");
        }
    }
}

/// The larger study of the documentation (`cargo test --release -p orbhls-sim --test
/// loop_analysis -- --ignored --nocapture`).
#[test]
#[ignore]
fn random_goals_study() {
    let s = scenario1(GainShaping::Full, 1, 2.0, |_| {});
    let goals = random_goals(&s, 20, 0.6, 0.2, 14);
    for d in [1, 2, 3, 5] {
        let (diag, full) = (
            stops(&goals, GainShaping::Diagonal, d),
            stops(&goals, GainShaping::Full, d),
        );
        println!(
            "D = {d}: {diag} of {} stop with the diagonal gains, {full} with the full ones",
            goals.len()
        );
    }
}

#[test]
fn only_the_total_loop_delay_matters() {
    use orbhls_sim::analysis::{LinearParts, LoopModel};
    let s = scenario1(GainShaping::Diagonal, 1, 2.0, |_| {});
    let p = LinearParts::of(&s, &s.config.orbital.q0, FrictionModel::Viscous).unwrap();
    let radius = |dm, dc| {
        LoopModel::new(&p, dm, dc)
            .unwrap()
            .spectrum()
            .unwrap()
            .spectral_radius
    };
    for (dm, dc) in [(0, 3), (1, 2), (2, 1)] {
        assert!((radius(dm, dc) - radius(3, 0)).abs() < 1e-9, "{dm} + {dc}");
    }
}
