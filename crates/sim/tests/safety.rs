//! The safety supervisor in scenario runs: `[[fault]]` injections (NaN in the measurement, a
//! torque spike, a stale timestamp) end the run in the period they are detected with the fault
//! in the summary (time, quantity, value, limit) and on the `/safety/fault` channel of a
//! complete, readable MCAP log; the command line exits 3 with a clear message; `[safety]`
//! keys are checked; and the same scenario and seed give a byte-identical MCAP log and summary.

mod common;

use std::collections::BTreeMap;
use std::process::Command;

use common::{asset, scenario_path, temp_path};
use orbhls_core::hls::Method;
use orbhls_sim::log::{FAULT_TOPIC, TOPICS};
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario::config::{FaultInjection, FaultKind};
use orbhls_sim::scenario::{self, Scenario};

fn scenario_with(name: &str, duration: f64, faults: Vec<FaultInjection>) -> Scenario {
    let path = scenario_path(name);
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = duration;
    config.faults = faults;
    scenario::from_config(&path, config).unwrap()
}

fn fault(kind: FaultKind, t: f64, joint: usize, value: f64) -> FaultInjection {
    FaultInjection {
        kind,
        t,
        joint,
        value,
    }
}

/// Runs with an MCAP log; returns the summary and the log's bytes.
fn run_logged(s: &Scenario, method: Method, tag: &str) -> (Summary, Vec<u8>) {
    let out = temp_path(&format!("safety-{tag}.mcap"));
    let opts = RunOptions {
        method: Some(method),
        mcap: Some(out.clone()),
        deterministic: true,
        ..RunOptions::default()
    };
    let summary = run(s, &opts).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    (summary, bytes)
}

/// Messages per topic (log times), and the fault messages, of a finished log.
fn read_log(bytes: &[u8]) -> (BTreeMap<String, Vec<u64>>, Vec<serde_json::Value>) {
    let mut per_topic: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut faults = Vec::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == FAULT_TOPIC {
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(schema.name, "orbhls.SafetyFault");
            assert_eq!(schema.encoding, "jsonschema");
            let schema: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
            let msg: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            for key in schema["required"].as_array().unwrap() {
                assert!(msg.get(key.as_str().unwrap()).is_some(), "missing {key}");
            }
            faults.push(msg);
        }
        per_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push(m.log_time);
    }
    // Finished: the summary section is there, with the counts.
    let summary = mcap::read::Summary::read(bytes)
        .unwrap()
        .expect("a finished log has a summary section");
    let stats = summary.stats.unwrap();
    let total: usize = per_topic.values().map(|v| v.len()).sum();
    assert_eq!(stats.message_count as usize, total);
    (per_topic, faults)
}

/// The run stopped in period `k`; the log holds every period up to it and the one fault.
fn check_faulted_log(bytes: &[u8], k: usize, quantity: &str) -> serde_json::Value {
    let (per_topic, faults) = read_log(bytes);
    for topic in TOPICS {
        let want: Vec<u64> = (0..=k as u64).map(|i| i * 1_000_000).collect();
        assert_eq!(
            per_topic[topic], want,
            "{topic}: every period up to the fault"
        );
    }
    assert_eq!(faults.len(), 1);
    assert_eq!(per_topic[FAULT_TOPIC], vec![k as u64 * 1_000_000]);
    assert_eq!(faults[0]["quantity"], quantity);
    faults[0].clone()
}

#[test]
fn nan_in_the_measurement_stops_the_run_and_is_logged() {
    let s = scenario_with(
        "scenario1_lwr4.toml",
        0.3,
        vec![fault(FaultKind::NanMeasurement, 0.1, 2, 0.0)],
    );
    let (summary, bytes) = run_logged(&s, Method::M1, "nan");
    assert_eq!(summary.steps, 101, "the run stops after the faulted period");
    assert_eq!(summary.faults.len(), 1);
    let f = &summary.faults[0];
    assert_eq!((f.t, f.quantity.as_str(), f.index), (0.1, "q", Some(2)));
    assert!(f.value.is_nan());
    assert!(f.message.contains("not finite"), "{}", f.message);
    let msg = check_faulted_log(&bytes, 100, "q");
    assert_eq!(msg["index"], 2);
    assert!(msg["value"].is_null(), "NaN is null in JSON");
    // The facility command logged in the faulted period is the safe one: zero torque (brake).
    let cmd = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/facility_command")
        .last()
        .unwrap();
    let cmd: serde_json::Value = serde_json::from_slice(&cmd.data).unwrap();
    let tau = cmd["tau"].as_array().unwrap();
    assert!(tau.iter().all(|t| t.as_f64() == Some(0.0)), "{tau:?}");
}

#[test]
fn torque_spike_stops_the_run() {
    let s = scenario_with(
        "scenario1_lwr4.toml",
        0.3,
        vec![fault(FaultKind::TorqueSpike, 0.05, 1, 5000.0)],
    );
    let (summary, bytes) = run_logged(&s, Method::M1, "spike");
    assert_eq!(summary.faults.len(), 1);
    let f = &summary.faults[0];
    assert!(f.quantity == "tau" || f.quantity == "tau_rate", "{f:?}");
    assert!(f.value.abs() > f.limit.abs());
    assert_eq!(f.t, 0.05);
    check_faulted_log(&bytes, 50, &f.quantity);
}

#[test]
fn stale_timestamp_stops_the_run_on_a_vehicle() {
    let s = scenario_with(
        "scenario1_vehicle.toml",
        0.2,
        vec![fault(FaultKind::StaleTimestamp, 0.08, 0, 0.0)],
    );
    let (summary, bytes) = run_logged(&s, Method::M3, "stale");
    assert_eq!(summary.faults.len(), 1);
    let f = &summary.faults[0];
    assert_eq!(f.quantity, "timestamp");
    assert_eq!(f.t, 0.08);
    assert_eq!(f.value, f.limit, "the timestamp repeats the previous one");
    assert!(f.message.contains("stale"));
    check_faulted_log(&bytes, 80, "timestamp");
}

#[test]
fn nominal_runs_have_no_faults_and_no_fault_channel() {
    for (name, method) in [
        ("scenario1_lwr4.toml", Method::M1),
        ("scenario1_lwr4.toml", Method::P1),
        ("scenario1_vehicle.toml", Method::M3),
        ("scenario1_impedance.toml", Method::M2),
    ] {
        let s = scenario_with(name, 0.2, Vec::new());
        let (summary, bytes) = run_logged(&s, method, &format!("nominal-{}", method.name()));
        assert!(summary.faults.is_empty(), "{name}: {:?}", summary.faults);
        assert_eq!(summary.steps, 200);
        let (per_topic, faults) = read_log(&bytes);
        assert!(faults.is_empty() && !per_topic.contains_key(FAULT_TOPIC));
    }
}

/// Same scenario, same seed: byte-identical MCAP logs, and summaries identical once the
/// wall-clock fields are zeroed (`RunOptions::deterministic`, the CLI's `--deterministic`).
#[test]
fn same_seed_gives_byte_identical_log_and_summary() {
    for (name, method) in [
        ("scenario1_lwr4.toml", Method::M1),
        ("scenario1_impedance.toml", Method::M2),
    ] {
        let s = scenario_with(name, 0.25, Vec::new());
        let (a, log_a) = run_logged(&s, method, "det-a");
        let (b, log_b) = run_logged(&s, method, "det-b");
        assert!(log_a == log_b, "{name}: the MCAP logs differ");
        let (ja, jb) = (
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap(),
        );
        assert_eq!(ja, jb);
        assert_eq!(a.wall_time_s, 0.0);
        assert_eq!(a.timing.step_median_us, 0.0);
    }
    // A faulted run is just as reproducible.
    let s = scenario_with(
        "scenario1_lwr4.toml",
        0.2,
        vec![fault(FaultKind::NanMeasurement, 0.1, 0, 0.0)],
    );
    let (a, log_a) = run_logged(&s, Method::M1, "det-fault-a");
    let (b, log_b) = run_logged(&s, Method::M1, "det-fault-b");
    assert!(log_a == log_b);
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

/// A copy of a shipped scenario (model paths absolute) with `extra` appended.
fn scenario_file(name: &str, tag: &str, extra: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(scenario_path(name)).unwrap();
    let assets = asset("").canonicalize().unwrap();
    let text = text
        .replace("\"../", &format!("\"{}/", assets.display()))
        .replace("duration = ", "duration = 0.2 # was ");
    let path = temp_path(&format!("safety-{tag}.toml"));
    std::fs::write(&path, format!("{text}\n{extra}\n")).unwrap();
    path
}

fn orbhls(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_orbhls"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn cli_exits_3_on_a_fault_with_a_clear_message_and_the_summary() {
    let toml = scenario_file(
        "scenario1_lwr4.toml",
        "cli-fault",
        "[[fault]]\nkind = \"nan_measurement\"\nt = 0.05\njoint = 4\n",
    );
    let summary = temp_path("safety-cli-fault.json");
    let mcap = temp_path("safety-cli-fault.mcap");
    let o = orbhls(&[
        "run",
        toml.to_str().unwrap(),
        "--summary",
        summary.to_str().unwrap(),
        "--out",
        mcap.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("safety fault"), "{err}");
    assert!(err.contains("t = 0.0500 s"), "{err}");
    assert!(err.contains("measured joint position [4]"), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let f = &v["faults"][0];
    assert_eq!(f["quantity"], "q");
    assert_eq!(f["t"], 0.05);
    assert!(f.get("value").is_some() && f.get("limit").is_some());
    check_faulted_log(&std::fs::read(&mcap).unwrap(), 50, "q");
    for p in [&toml, &summary, &mcap] {
        std::fs::remove_file(p).unwrap();
    }
    let help = orbhls(&["--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("3 safety fault"));
}

#[test]
fn cli_deterministic_summaries_are_byte_identical() {
    let toml = scenario_file("scenario1_lwr4.toml", "cli-det", "");
    let mut texts = Vec::new();
    for tag in ["a", "b"] {
        let summary = temp_path(&format!("safety-cli-det-{tag}.json"));
        let o = orbhls(&[
            "run",
            toml.to_str().unwrap(),
            "--deterministic",
            "--summary",
            summary.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        texts.push(std::fs::read(&summary).unwrap());
        std::fs::remove_file(&summary).unwrap();
    }
    assert!(texts[0] == texts[1]);
    std::fs::remove_file(&toml).unwrap();
}

fn config_error(extra: &str, tag: &str) -> String {
    let toml = scenario_file("scenario1_lwr4.toml", tag, extra);
    let o = orbhls(&["run", toml.to_str().unwrap()]);
    std::fs::remove_file(&toml).unwrap();
    assert_eq!(o.status.code(), Some(2));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn safety_keys_are_checked() {
    let err = config_error("[safety]\ntorque_limit = 3.0\n", "unknown");
    assert!(err.contains("torque_limit"), "{err}");
    let err = config_error("[safety]\nmax_period = -1.0\n", "negative");
    assert!(
        err.contains("safety") && err.contains("max_period"),
        "{err}"
    );
    let err = config_error("[safety]\ndamping = [1.0, 2.0]\n", "damping");
    assert!(err.contains("safety.damping"), "{err}");
    let err = config_error(
        "[[fault]]\nkind = \"nan_measurement\"\nt = 0.1\njoint = 9\n",
        "joint",
    );
    assert!(err.contains("fault[0].joint"), "{err}");
    let err = config_error("[[fault]]\nkind = \"bit_flip\"\nt = 0.1\n", "kind");
    assert!(err.contains("bit_flip"), "{err}");
    // A valid table runs.
    let toml = scenario_file(
        "scenario1_lwr4.toml",
        "valid",
        "[safety]\ntorque_scale = 1.0\nposition_margin = 0.0\ndamping = [5.0, 5.0, 3.0, 3.0, 1.0, 0.2, 0.02]\n",
    );
    let o = orbhls(&["run", toml.to_str().unwrap()]);
    std::fs::remove_file(&toml).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
