//! An MCAP log from a run reads back with the mcap crate: every channel present, one message
//! per channel per control period stamped with the simulated time, JSON messages matching
//! their JSON-schema schemas' required keys, and a summary section with the counts.

mod common;

use std::collections::BTreeMap;

use common::{scenario_path, temp_path};
use orbhls_core::hls::Method;
use orbhls_sim::log::{PASSIVITY_TOPIC, TOPICS};
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario;

fn log_of(name: &str, method: Method, steps: usize) -> Vec<u8> {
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
    let summary = run(&s, &opts).unwrap();
    assert_eq!(summary.steps, steps);
    let bytes = std::fs::read(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    bytes
}

fn check_log(bytes: &[u8], steps: usize, dt_ns: u64) {
    let mut per_topic: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, m.publish_time);
        assert_eq!(m.channel.message_encoding, "json");
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let schema: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        let msg: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        for key in schema["required"].as_array().unwrap() {
            let key = key.as_str().unwrap();
            assert!(
                msg.get(key).is_some(),
                "{}: missing `{key}`",
                m.channel.topic
            );
        }
        if m.channel.topic == PASSIVITY_TOPIC {
            assert_eq!(schema["title"], "orbhls.Passivity");
            for k in [
                "observed",
                "kinetic_energy",
                "damping",
                "dissipated",
                "port_observed",
            ] {
                assert!(msg[k].as_f64().unwrap().is_finite(), "{k}");
            }
        }
        if m.channel.topic == "/contact/power" {
            for side in ["hls", "reference"] {
                for key in [
                    "power",
                    "energy_exchanged",
                    "kinetic_energy",
                    "actuation_work",
                    "energy_created",
                ] {
                    assert!(msg[side][key].is_number(), "/contact/power: {side}.{key}");
                }
            }
        }
        if m.channel.topic == "/tf" {
            assert_eq!(schema["title"], "foxglove.FrameTransforms");
            let tf = msg["transforms"].as_array().unwrap();
            assert!(tf.iter().any(|t| t["child_frame_id"] == "hls/spacecraft"));
            assert!(tf.iter().any(|t| t["child_frame_id"] == "reference/link_7"));
            let q = &tf[0]["rotation"];
            let n: f64 = ["x", "y", "z", "w"]
                .iter()
                .map(|k| q[k].as_f64().unwrap().powi(2))
                .sum();
            assert!((n - 1.0).abs() < 1e-12, "unit quaternion");
        }
        per_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push(m.log_time);
    }
    let topics: Vec<&str> = per_topic.keys().map(|s| s.as_str()).collect();
    // M1 and M3 log their passivity observer as well.
    let mut expected: Vec<&str> = TOPICS.to_vec();
    expected.push(PASSIVITY_TOPIC);
    expected.sort();
    assert_eq!(topics, expected);
    for (topic, times) in &per_topic {
        assert_eq!(times.len(), steps, "{topic}");
        let want: Vec<u64> = (0..steps as u64).map(|k| k * dt_ns).collect();
        assert_eq!(times, &want, "{topic}: one message per period at t = k dt");
    }
    let summary = mcap::read::Summary::read(bytes)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, (steps * (TOPICS.len() + 1)) as u64);
    assert_eq!(stats.channel_count as usize, TOPICS.len() + 1);
}

#[test]
fn fixed_base_log_reads_back() {
    check_log(
        &log_of("scenario1_lwr4.toml", Method::M1, 150),
        150,
        1_000_000,
    );
}

#[test]
fn vehicle_log_reads_back_with_vehicle_fields() {
    let bytes = log_of("scenario1_vehicle.toml", Method::M3, 120);
    check_log(&bytes, 120, 1_000_000);
    let m = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .find(|m| m.channel.topic == "/measurement")
        .unwrap();
    let msg: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    assert!(msg["vehicle"]["pose"]["position"].is_array());
}
