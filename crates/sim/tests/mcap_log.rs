//! An MCAP log from a run reads back with the mcap crate: every channel present, one message
//! per channel per control period (`/tf` every 10 ms) stamped with the simulated time, every message decoded
//! with the protobuf schema of its channel, the values equal to the run's own records, and a
//! summary section with the counts; the chunks are zstd-compressed. The scene's channels:
//! `/scene/wrenches` with every `/tf`, `/scene` every second.

mod common;
#[path = "common/log.rs"]
mod log_reader;

use std::collections::BTreeMap;

use common::{scenario_path, temp_path};
use log_reader::{decode_log, field, flag, list, num, nums, text, Decoded};
use orbhls_core::hls::Method;
use orbhls_core::{Force, Motion};
use orbhls_sim::log::{PASSIVITY_TOPIC, SAFETY_STATE_TOPIC, SCENE_TOPIC, TOPICS, WRENCHES_TOPIC};
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario;

/// What the run itself gives for one period, copied from its records.
#[derive(Clone, Debug)]
struct Period {
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    g_b: [f64; 3],
    v_b: Vec<f64>,
    momentum: Vec<f64>,
    ref_q: Vec<f64>,
    tau_hat: Vec<f64>,
    f_b_hat: Vec<f64>,
    tau: Vec<f64>,
    given_q: Vec<f64>,
    f_e: Vec<f64>,
    vehicle: Option<[f64; 3]>,
    wrench: Vec<f64>,
    touching: bool,
    ref_wrench: Vec<f64>,
    plant_q: Vec<f64>,
    power: f64,
    ref_kinetic: f64,
    observed: Option<f64>,
    damping: Option<f64>,
    /// The largest `|q̇ᵢ| / q̇ᵢ,max` of the measured velocities and `|τᵢ| / τᵢ,max` of the
    /// command, against the supervisor's limits: of this period, then (see `log_of`) of
    /// the periods since the last `/safety/state` up to this one.
    usage: (f64, f64),
}

fn f6(f: &Force) -> Vec<f64> {
    vec![f.lin.x, f.lin.y, f.lin.z, f.ang.x, f.ang.y, f.ang.z]
}

fn m6(m: &Motion) -> Vec<f64> {
    vec![m.lin.x, m.lin.y, m.lin.z, m.ang.x, m.ang.y, m.ang.z]
}

struct Logged {
    bytes: Vec<u8>,
    periods: Vec<Period>,
}

fn log_of(name: &str, method: Method, steps: usize) -> Logged {
    let path = scenario_path(name);
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = steps as f64 * config.dt;
    let s = scenario::from_config(&path, config).unwrap();
    let out = temp_path(&format!("{name}-{}.mcap", method.name()));
    let opts = RunOptions {
        method: Some(method),
        mcap: Some(out.clone()),
        ..RunOptions::default()
    };
    let mut periods = Vec::new();
    let safety = &s.config.safety;
    let limits = s.facility.limits();
    let velocity: Vec<f64> = limits
        .iter()
        .map(|l| l.velocity * safety.velocity_scale)
        .collect();
    let effort: Vec<f64> = limits
        .iter()
        .map(|l| l.effort * safety.torque_scale)
        .collect();
    let usage = |x: &[f64], l: &[f64]| {
        x.iter()
            .zip(l)
            .map(|(x, l)| x.abs() / l)
            .fold(0.0, f64::max)
    };
    let summary = Runner::new(&s, &opts)
        .unwrap()
        .run_with(
            |_| {},
            |r| {
                periods.push(Period {
                    t: r.t,
                    q: r.hls.q.as_slice().to_vec(),
                    qd: r.hls.qd.as_slice().to_vec(),
                    g_b: [r.hls.g_b.trans.x, r.hls.g_b.trans.y, r.hls.g_b.trans.z],
                    v_b: m6(&r.hls.v_b),
                    momentum: f6(&r.hls.momentum_map),
                    ref_q: r.reference.q.as_slice().to_vec(),
                    tau_hat: r.obsw.tau_hat.clone(),
                    f_b_hat: f6(&r.obsw.f_b_hat),
                    tau: r.facility.tau.clone(),
                    given_q: r.measurement.q.clone(),
                    f_e: f6(&r.measurement.f_e),
                    vehicle: r
                        .measurement
                        .vehicle
                        .map(|v| [v.pose.trans.x, v.pose.trans.y, v.pose.trans.z]),
                    wrench: f6(&r.contact.0),
                    touching: r.contact.1.touching,
                    ref_wrench: f6(&r.ref_contact.0),
                    plant_q: r.plant_q.to_vec(),
                    power: r.energy.0.power,
                    ref_kinetic: r.energy.1.kinetic,
                    observed: r.passivity.map(|p| p.observed),
                    damping: r.passivity.map(|p| p.damping),
                    usage: (
                        usage(&r.measurement.qd, &velocity),
                        usage(&r.facility.tau, &effort),
                    ),
                });
            },
        )
        .unwrap();
    assert_eq!(summary.steps, steps);
    // `/safety/state` at the periods of `/tf` (every 10 ms) gives the largest usage of the
    // periods after the last one up to its own.
    let every = (0.01 / s.config.dt).round() as usize;
    for k in (0..periods.len()).step_by(every).rev() {
        let (qd, tau) = periods[k.saturating_sub(every - 1)..=k]
            .iter()
            .fold((0.0f64, 0.0f64), |m, p| {
                (m.0.max(p.usage.0), m.1.max(p.usage.1))
            });
        periods[k].usage = (qd, tau);
    }
    let bytes = std::fs::read(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    Logged { bytes, periods }
}

/// The schema of every channel.
fn schema_of(topic: &str) -> &'static str {
    match topic {
        "/orbital_state" | "/reference_state" => "orbhls.OrbitalState",
        "/obsw_command" => "orbhls.ObswCommand",
        "/facility_command" => "orbhls.FacilityCommand",
        "/measurement" => "orbhls.Measurement",
        "/contact" => "orbhls.Contact",
        "/plant_state" => "orbhls.PlantState",
        "/tf" => "foxglove.FrameTransforms",
        "/contact/power" => "orbhls.ContactPower",
        "/hls/passivity" => "orbhls.Passivity",
        "/scene" | "/scene/wrenches" => "foxglove.SceneUpdate",
        "/safety/state" => "orbhls.SafetyState",
        other => panic!("unexpected channel {other}"),
    }
}

/// Checks one message against the run's record of its period.
fn check_message(d: &Decoded, p: &Period) {
    let m = &d.msg;
    if !matches!(d.topic.as_str(), "/tf" | "/scene" | "/scene/wrenches") {
        assert_eq!(num(m, "t"), p.t, "{}", d.topic);
    }
    match d.topic.as_str() {
        "/orbital_state" => {
            assert_eq!(nums(m, "q"), p.q);
            assert_eq!(nums(m, "qd"), p.qd);
            assert_eq!(nums(m, "g_b.position"), p.g_b);
            let n: f64 = ["x", "y", "z", "w"]
                .iter()
                .map(|k| num(m, &format!("g_b.orientation.{k}")).powi(2))
                .sum();
            assert!((n - 1.0).abs() < 1e-12, "unit quaternion");
            assert_eq!(nums(m, "v_b"), p.v_b);
            assert_eq!(nums(m, "momentum_map"), p.momentum);
            assert_eq!(nums(m, "mu").len(), 6);
        }
        "/reference_state" => assert_eq!(nums(m, "q"), p.ref_q),
        "/obsw_command" => {
            assert_eq!(nums(m, "tau_hat"), p.tau_hat);
            assert_eq!(nums(m, "f_b_hat"), p.f_b_hat);
        }
        "/facility_command" => {
            assert_eq!(nums(m, "tau"), p.tau);
            assert_eq!(nums(m, "vehicle_wrench").len(), 6);
            assert_eq!(nums(m, "vehicle_pose.position").len(), 3);
        }
        "/measurement" => {
            assert_eq!(nums(m, "q"), p.given_q);
            assert_eq!(nums(m, "f_e"), p.f_e);
            match p.vehicle {
                Some(v) => assert_eq!(nums(m, "vehicle.pose.position"), v),
                None => assert!(field(m, "vehicle").is_none(), "no vehicle"),
            }
        }
        "/contact" => {
            assert_eq!(nums(m, "facility.wrench"), p.wrench);
            assert_eq!(flag(m, "facility.touching"), p.touching);
            assert_eq!(nums(m, "reference.wrench"), p.ref_wrench);
            assert!(num(m, "facility.depth").is_finite());
        }
        "/plant_state" => assert_eq!(nums(m, "q"), p.plant_q),
        "/contact/power" => {
            assert_eq!(num(m, "hls.power").to_bits(), p.power.to_bits());
            assert_eq!(
                num(m, "reference.kinetic_energy").to_bits(),
                p.ref_kinetic.to_bits()
            );
            for side in ["hls", "reference"] {
                for key in ["energy_exchanged", "actuation_work", "energy_created"] {
                    num(m, &format!("{side}.{key}"));
                }
            }
        }
        "/hls/passivity" => {
            assert_eq!(Some(num(m, "observed")), p.observed);
            assert_eq!(Some(num(m, "damping")), p.damping);
            for k in ["kinetic_energy", "dissipated", "port_observed"] {
                assert!(num(m, k).is_finite(), "{k}");
            }
        }
        "/tf" => {
            let tf = list(m, "transforms");
            let child = |e: &prost_reflect::DynamicMessage| text(e, "child_frame_id");
            assert!(tf.iter().any(|e| child(e) == "hls/spacecraft"));
            assert!(tf.iter().any(|e| child(e) == "reference/link_7"));
            let root = tf
                .iter()
                .find(|e| child(e).starts_with("hls/"))
                .expect("the HLS's tree");
            assert_eq!(text(root, "parent_frame_id"), "world");
            let pos = [
                num(root, "translation.x"),
                num(root, "translation.y"),
                num(root, "translation.z"),
            ];
            assert_eq!(pos, p.g_b, "the HLS's spacecraft at its pose");
            for e in &tf {
                let n: f64 = ["x", "y", "z", "w"]
                    .iter()
                    .map(|k| num(e, &format!("rotation.{k}")).powi(2))
                    .sum();
                assert!((n - 1.0).abs() < 1e-12, "unit quaternion");
                let ts = field(e, "timestamp").map(|v| match v {
                    prost_reflect::Value::Message(ts) => ts,
                    other => panic!("{other:?}"),
                });
                let ts = ts.expect("a time stamp");
                // google.protobuf.Timestamp.
                let sec = ts.get_field_by_name("seconds").unwrap().as_i64().unwrap();
                let nsec = ts.get_field_by_name("nanos").unwrap().as_i32().unwrap();
                assert_eq!(sec as u64 * 1_000_000_000 + nsec as u64, d.log_time);
            }
        }
        "/safety/state" => {
            // Running, and the usages of the supervisor's limits, in f32 (a relative
            // rounding of 2⁻²⁴).
            let number = |path| match field(m, path) {
                Some(prost_reflect::Value::U32(x)) => f64::from(x),
                Some(prost_reflect::Value::F32(x)) => f64::from(x),
                other => panic!("{path}: {other:?}"),
            };
            assert_eq!(number("state"), 0.0);
            let (qd, tau) = (number("qd_usage"), number("tau_usage"));
            assert!(
                (qd - p.usage.0).abs() <= 1e-7 * p.usage.0,
                "{qd} {:?}",
                p.usage
            );
            assert!(
                (tau - p.usage.1).abs() <= 1e-7 * p.usage.1,
                "{tau} {:?}",
                p.usage
            );
            assert!(p.usage.0 > 0.0 && p.usage.1 > 0.0);
        }
        "/scene" | "/scene/wrenches" => {
            let entities = list(m, "entities");
            assert!(!entities.is_empty(), "{}", d.topic);
            for e in &entities {
                assert!(flag(e, "frame_locked"), "{}", text(e, "id"));
                assert!(!text(e, "frame_id").is_empty());
            }
        }
        other => panic!("unexpected channel {other}"),
    }
}

fn check_log(logged: &Logged, steps: usize, dt_ns: u64) {
    let decoded = decode_log(&logged.bytes);
    let mut per_topic: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    for d in &decoded {
        assert_eq!(d.schema, schema_of(&d.topic), "{}", d.topic);
        let k = (d.log_time / dt_ns) as usize;
        check_message(d, &logged.periods[k]);
        per_topic
            .entry(d.topic.clone())
            .or_default()
            .push(d.log_time);
    }
    let topics: Vec<&str> = per_topic.keys().map(|s| s.as_str()).collect();
    // M1 and M3 log their passivity observer as well.
    let mut expected: Vec<&str> = TOPICS.to_vec();
    expected.extend([
        PASSIVITY_TOPIC,
        SCENE_TOPIC,
        WRENCHES_TOPIC,
        SAFETY_STATE_TOPIC,
    ]);
    expected.sort();
    assert_eq!(topics, expected);
    // `/tf` at 100 Hz: the periods at t = 0, 10 ms, 20 ms, ...
    let tf_every = (10_000_000 / dt_ns) as usize;
    let tf_count = steps.div_ceil(tf_every);
    // `/scene` every second.
    let scene_every = (1_000_000_000 / dt_ns) as usize;
    let scene_count = steps.div_ceil(scene_every);
    for (topic, times) in &per_topic {
        let (every, count) = match topic.as_str() {
            "/tf" | "/scene/wrenches" | "/safety/state" => (tf_every, tf_count),
            "/scene" => (scene_every, scene_count),
            _ => (1, steps),
        };
        assert_eq!(times.len(), count, "{topic}");
        let want: Vec<u64> = (0..count as u64)
            .map(|k| k * every as u64 * dt_ns)
            .collect();
        assert_eq!(times, &want, "{topic}: one message per {every} periods");
    }
    let summary = mcap::read::Summary::read(&logged.bytes)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.expect("statistics");
    assert_eq!(
        stats.message_count,
        (steps * TOPICS.len() + 3 * tf_count + scene_count) as u64
    );
    assert_eq!(stats.channel_count as usize, TOPICS.len() + 4);
    assert!(!summary.chunk_indexes.is_empty());
    for c in &summary.chunk_indexes {
        assert_eq!(c.compression, "zstd", "compressed chunks");
    }
}

#[test]
fn fixed_base_log_reads_back() {
    let logged = log_of("scenario1_lwr4.toml", Method::M1, 150);
    assert_eq!(logged.periods.len(), 150);
    check_log(&logged, 150, 1_000_000);
}

#[test]
fn vehicle_log_reads_back_with_vehicle_fields() {
    let logged = log_of("scenario1_vehicle.toml", Method::M3, 120);
    assert!(logged.periods.iter().all(|p| p.vehicle.is_some()));
    check_log(&logged, 120, 1_000_000);
}
