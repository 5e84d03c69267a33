//! Property-based fuzzing under `cargo test` (bounded: 256 cases per property): the URDF
//! loader on mutated valid URDFs and on random bytes, the scenario parser (and the first
//! periods of a run) on mutated TOML, and every modality's `observe`/`step`/`reset`, plain and
//! under the safety supervisor, on arbitrary inputs: random lengths, NaN/∞, huge values,
//! negative or zero `dt`, missing vehicle measurements. The properties: nothing panics; an
//! `Ok` command is finite; the supervisor always returns a finite command within the torque
//! limits.

#[path = "../crates/core/tests/common/mod.rs"]
mod common;

use common::{asset, lwr4, orbital_lwr4};
use orbhls::hls::{
    Baseline, BaselineKind, FacilityCommand, Hls, HlsConfig, Measurement, ObswCommand, VehicleMap,
    VehicleMeasurement, M1, M2, M3,
};
use orbhls::safety::{SafetyConfig, Supervisor};
use orbhls::sim::run::{RunOptions, Runner};
use orbhls::sim::scenario;
use orbhls::{model_from_urdf_str, Force, Model, Motion, Root, Se3};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        max_shrink_iters: 200,
        ..ProptestConfig::default()
    }
}

/// Replacements that a mutation splices in.
const SPLICES: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "NaN",
    "1e308",
    "-1e308",
    "1e-320",
    "-1",
    "0",
    "99999999999999999999",
    "\"x\"",
    "[]",
    "[1.0]",
    "true",
    "<",
    ">",
    "/>",
    "\"",
    "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"a\"/></joint>",
    "<link name=\"link_1\"/>",
    "\n[safety]\nmax_period = 0.0\n",
    "\n[[fault]]\nkind = \"torque_spike\"\nt = 0.0\nvalue = 1e300\n",
    "\n[[push]]\nstart = 0.0\nduration = 1e300\nforce = [1e300, 0.0, 0.0]\n",
    "duration = 1e12\n",
    "dt = 1e-5\n",
];

/// One edit of a text: (kind, position in [0, 1), length, splice).
fn mutation() -> impl Strategy<Value = (u8, f64, usize, usize)> {
    (0u8..4, 0.0..1.0f64, 0usize..40, 0..SPLICES.len())
}

/// Applies the edits byte-wise and returns the text (lossy UTF-8).
fn mutate(text: &str, edits: &[(u8, f64, usize, usize)]) -> String {
    let mut b = text.as_bytes().to_vec();
    for &(kind, pos, len, splice) in edits {
        let at = ((b.len() as f64) * pos) as usize;
        let end = (at + len).min(b.len());
        let s = SPLICES[splice].as_bytes();
        match kind {
            0 => {
                b.drain(at..end);
            }
            1 => {
                b.splice(at..at, s.iter().copied());
            }
            2 => {
                b.splice(at..end, s.iter().copied());
            }
            _ => {
                // Replace the number that starts at or after `at`.
                let start = (at..b.len()).find(|&i| b[i].is_ascii_digit() || b[i] == b'-');
                if let Some(st) = start {
                    let mut e = st + 1;
                    while e < b.len()
                        && (b[e].is_ascii_digit() || matches!(b[e], b'.' | b'e' | b'-' | b'+'))
                    {
                        e += 1;
                    }
                    b.splice(st..e, s.iter().copied());
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// A float that is often special.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -3.0..3.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(0.0),
        1 => any::<f64>(),
    ]
}

/// A vector of a usually right, sometimes wrong length.
fn vector() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        6 => prop::collection::vec(value(), 7),
        3 => prop::collection::vec(-0.5..0.5f64, 7),
        1 => prop::collection::vec(value(), 0..10),
    ]
}

fn force() -> impl Strategy<Value = Force> {
    prop::array::uniform6(value()).prop_map(|a| Force::from_slice(&a))
}

fn motion() -> impl Strategy<Value = Motion> {
    prop::array::uniform6(value()).prop_map(|a| Motion::from_slice(&a))
}

fn pose() -> impl Strategy<Value = Se3> {
    prop_oneof![
        2 => Just(Se3::identity()),
        1 => (prop::array::uniform3(value()), prop::array::uniform3(value()))
            .prop_map(|(x, r)| Se3::from_xyz_rpy(x, r)),
    ]
}

/// One period's inputs.
#[derive(Clone, Debug)]
struct Period {
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    f_e: Force,
    f_b: Force,
    vehicle: Option<(Se3, Motion)>,
    dt: f64,
    t: f64,
    reset: bool,
}

fn period() -> impl Strategy<Value = Period> {
    (
        vector(),
        vector(),
        vector(),
        prop_oneof![3 => Just(Force::zero()), 1 => force()],
        prop_oneof![3 => Just(Force::zero()), 1 => force()],
        prop_oneof![1 => Just(None), 3 => (pose(), prop_oneof![3 => Just(Motion::zero()), 1 => motion()]).prop_map(Some)],
        prop_oneof![4 => Just(1e-3), 1 => value()],
        value(),
        prop::bool::weighted(0.2),
    )
        .prop_map(|(q, qd, tau, f_e, f_b, vehicle, dt, t, reset)| Period {
            q,
            qd,
            tau,
            f_e,
            f_b,
            vehicle,
            dt,
            t,
            reset,
        })
}

/// Offsets joint vectors of the right length from a valid configuration, so that the
/// modalities get past their input checks often.
fn near_q0(x: &[f64]) -> Vec<f64> {
    const Q0: [f64; 7] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    if x.len() == 7 {
        x.iter().zip(Q0).map(|(a, b)| a * 0.1 + b).collect()
    } else {
        x.to_vec()
    }
}

fn finite(c: &FacilityCommand) -> bool {
    c.tau.iter().all(|t| t.is_finite())
        && c.vehicle_wrench.is_finite()
        && c.vehicle_pose.is_finite()
        && c.vehicle_twist.is_finite()
}

fn modalities(orbital: &Model, ogfm: &Model, vm: &Model) -> Vec<Box<dyn Hls>> {
    let cfg = HlsConfig::default();
    let paper = HlsConfig {
        vehicle_map: VehicleMap::Paper,
        ..cfg
    };
    vec![
        Box::new(M1::new(orbital, ogfm, "tool", cfg).unwrap()),
        Box::new(M2::new(orbital, vm, "tool", cfg).unwrap()),
        Box::new(M2::new(orbital, vm, "tool", paper).unwrap()),
        Box::new(M3::new(orbital, vm, "tool", cfg).unwrap()),
        Box::new(Baseline::new(BaselineKind::P0, orbital, ogfm, "tool", cfg).unwrap()),
        Box::new(Baseline::new(BaselineKind::P1, orbital, ogfm, "tool", cfg).unwrap()),
        Box::new(Baseline::on_vehicle(BaselineKind::P1, orbital, vm, "tool", cfg).unwrap()),
    ]
}

fn drive(hls: &mut dyn Hls, p: &Period, q: &[f64]) -> Option<bool> {
    let v = p
        .vehicle
        .map(|(pose, twist)| VehicleMeasurement { pose, twist });
    if p.reset {
        let (g, tw) = p.vehicle.unwrap_or((Se3::identity(), Motion::zero()));
        let _ = hls.reset(q, &p.qd, &g, &tw);
    }
    let m = Measurement {
        q,
        qd: &p.qd,
        f_e: p.f_e,
        vehicle: v,
    };
    let c = ObswCommand {
        tau_hat: &p.tau,
        f_b_hat: p.f_b,
    };
    let _ = hls.observe(&m);
    hls.step(&m, &c, p.dt).ok().map(finite)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn urdf_loader_survives_mutated_urdfs(edits in prop::collection::vec(mutation(), 1..6), floating in any::<bool>()) {
        let text = std::fs::read_to_string(asset("lwr4.urdf")).unwrap();
        let root = if floating { Root::Floating } else { Root::Fixed };
        let _ = model_from_urdf_str(&mutate(&text, &edits), root);
    }

    #[test]
    fn urdf_loader_survives_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        let _ = model_from_urdf_str(&String::from_utf8_lossy(&bytes), Root::Fixed);
        let mut xml = b"<robot name=\"r\">".to_vec();
        xml.extend(&bytes);
        xml.extend(b"</robot>");
        let _ = model_from_urdf_str(&String::from_utf8_lossy(&xml), Root::Floating);
    }

    #[test]
    fn scenario_parser_survives_mutated_toml(edits in prop::collection::vec(mutation(), 1..5), which in 0usize..4) {
        let names = [
            "scenario1_lwr4.toml",
            "scenario1_vehicle.toml",
            "scenario1_impedance.toml",
            "scenario2_vehicle.toml",
        ];
        let text = std::fs::read_to_string(asset("scenarios").join(names[which])).unwrap();
        // Model paths made absolute, so that the mutated copy loads from anywhere.
        let assets = asset("").canonicalize().unwrap();
        let text = text.replace("\"../", &format!("\"{}/", assets.display()));
        let path = std::env::temp_dir().join(format!("orbhls-fuzz-{}.toml", std::process::id()));
        std::fs::write(&path, mutate(&text, &edits)).unwrap();
        if let Ok(s) = scenario::load(&path) {
            // A checked scenario builds and runs its first periods without panicking.
            if let Ok(mut runner) = Runner::new(&s, &RunOptions::default()) {
                for k in 0..runner.steps().min(3) {
                    if runner.step(k).is_err() {
                        break;
                    }
                }
            }
        }
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn every_modality_survives_arbitrary_inputs(periods in prop::collection::vec(period(), 1..4)) {
        let (orbital, ogfm, vm) = (orbital_lwr4(), lwr4(), orbital_lwr4());
        for mut hls in modalities(&orbital, &ogfm, &vm) {
            for p in &periods {
                let q = near_q0(&p.q);
                if let Some(ok) = drive(hls.as_mut(), p, &q) {
                    prop_assert!(ok, "{:?}: a non-finite command was returned", hls.method());
                }
            }
        }
    }

    #[test]
    fn supervisor_always_returns_a_finite_command_within_limits(periods in prop::collection::vec(period(), 1..5)) {
        let (orbital, ogfm, vm) = (orbital_lwr4(), lwr4(), orbital_lwr4());
        let effort: Vec<f64> = ogfm.limits().iter().map(|l| l.effort).collect();
        let cfg = HlsConfig::default();
        // Commands held to the URDF effort limits themselves.
        let safety = || SafetyConfig { torque_scale: 1.0, ..SafetyConfig::default() };
        let mut sups: Vec<Box<Driver>> = Vec::new();
        let mut m1 = Supervisor::new(M1::new(&orbital, &ogfm, "tool", cfg).unwrap(), &orbital, &ogfm, "tool", safety()).unwrap();
        let mut m2 = Supervisor::new(M2::new(&orbital, &vm, "tool", cfg).unwrap(), &orbital, &vm, "tool", safety()).unwrap();
        let mut m3 = Supervisor::new(M3::new(&orbital, &vm, "tool", cfg).unwrap(), &orbital, &vm, "tool", safety()).unwrap();
        sups.push(Box::new(move |p, q| supervised(&mut m1, p, q)));
        sups.push(Box::new(move |p, q| supervised(&mut m2, p, q)));
        sups.push(Box::new(move |p, q| supervised(&mut m3, p, q)));
        for s in sups.iter_mut() {
            for p in &periods {
                let q = near_q0(&p.q);
                let cmd = s(p, &q);
                prop_assert!(finite(&cmd));
                for (t, e) in cmd.tau.iter().zip(&effort) {
                    prop_assert!(t.abs() <= *e, "|tau| = {} > {}", t.abs(), e);
                }
            }
        }
    }
}

/// Reproducer found by `scenario_parser_survives_mutated_toml`: a number of
/// scenario1_impedance.toml replaced by 1e308 (the duration) made the run's preallocation
/// overflow (`steps + 1`); the scenario check now refuses more than 1e8 periods.
#[test]
fn regression_huge_duration_is_a_config_error() {
    let text =
        std::fs::read_to_string(asset("scenarios").join("scenario1_impedance.toml")).unwrap();
    let assets = asset("").canonicalize().unwrap();
    let text = text.replace("\"../", &format!("\"{}/", assets.display()));
    let mutated = mutate(&text, &[(3, 0.5190943740755019, 0, 4)]);
    assert!(mutated.contains("1e308"));
    let path = std::env::temp_dir().join(format!("orbhls-fuzz-reg-{}.toml", std::process::id()));
    std::fs::write(&path, &mutated).unwrap();
    let r = scenario::load(&path);
    std::fs::remove_file(&path).unwrap();
    if let Ok(s) = r {
        // Whatever the mutation hit, building the run must not panic.
        let _ = Runner::new(&s, &RunOptions::default());
    }
    let mut text2 = text.clone();
    let i = text2.find("duration = ").unwrap();
    let end = i + text2[i..].find('\n').unwrap();
    text2.replace_range(i..end, "duration = 1e308");
    let path = std::env::temp_dir().join(format!("orbhls-fuzz-reg2-{}.toml", std::process::id()));
    std::fs::write(&path, &text2).unwrap();
    let err = scenario::load(&path).unwrap_err().to_string();
    std::fs::remove_file(&path).unwrap();
    assert!(err.contains("`duration`") && err.contains("1e8"), "{err}");
}

/// One supervised period of some modality.
type Driver = dyn FnMut(&Period, &[f64]) -> FacilityCommand;

fn supervised<H: Hls>(sup: &mut Supervisor<H>, p: &Period, q: &[f64]) -> FacilityCommand {
    let v = p
        .vehicle
        .map(|(pose, twist)| VehicleMeasurement { pose, twist });
    let m = Measurement {
        q,
        qd: &p.qd,
        f_e: p.f_e,
        vehicle: v,
    };
    if p.reset {
        let (g, tw) = p.vehicle.unwrap_or((Se3::identity(), Motion::zero()));
        let _ = sup.reset(q, &p.qd, &g, &tw);
        let _ = sup.clear_fault(&m);
    }
    let c = ObswCommand {
        tau_hat: &p.tau,
        f_b_hat: p.f_b,
    };
    let _ = sup.observe(&m);
    let step = sup.step_at(p.t, &m, &c, p.dt);
    let cmd = step.command.clone();
    let _ = step.fault.map(|f| f.to_string());
    cmd
}
