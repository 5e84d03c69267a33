//! The safety supervisor in scenario runs: `[[fault]]` injections, one for each class of fault
//! the supervisor detects, end the run in the period they are detected with the fault in the
//! summary (time, quantity, value, limit) and on the `/safety/fault` channel of a complete,
//! readable MCAP log, and the command sent to the facility in that period is the safe one for
//! the facility type; the command line exits 3 with a clear message; `[safety]` and
//! `[[fault]]` keys are checked; and the same scenario and seed give a byte-identical MCAP log
//! and summary.

mod common;
#[path = "common/log.rs"]
mod log_reader;

use std::collections::BTreeMap;
use std::process::Command;

use common::{asset, scenario_path, temp_path};
use log_reader::{decode_log, field, nums, text};
use orbhls_core::algorithms::{crba, generalized_gravity};
use orbhls_core::hls::{Compensation, Method};
use orbhls_core::safety::DEFAULT_DAMPING;
use orbhls_core::spatial::log_so3;
use orbhls_core::{Data, Force, Motion, Se3};
use orbhls_sim::log::{FAULT_TOPIC, LOG_TOPIC, SAFETY_STATE_TOPIC, TOPICS};
use orbhls_sim::metrics::{FaultRecord, Summary};
use orbhls_sim::run::{run, RunOptions, Runner};
use orbhls_sim::scenario::config::{FaultInjection, FaultKind};
use orbhls_sim::scenario::{self, FacilityKind, Scenario, ScenarioConfig};
use orbhls_sim::sensors::Reading;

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
        axis: 0,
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

/// Messages per topic (log times), and the faults, of a finished log: each
/// `orbhls.SafetyFault` decoded with its schema, and checked against the `foxglove.Log` that
/// says it in a sentence.
fn read_log(bytes: &[u8]) -> (BTreeMap<String, Vec<u64>>, Vec<FaultRecord>) {
    let mut per_topic: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut faults = Vec::new();
    let mut lines = Vec::new();
    for d in decode_log(bytes) {
        if d.topic == FAULT_TOPIC {
            assert_eq!(d.schema, "orbhls.SafetyFault");
            let m = &d.msg;
            // `index` is absent where the fault has none.
            let index = match m.has_field_by_name("index") {
                true => field(m, "index")
                    .and_then(|v| v.as_u64())
                    .map(|i| i as usize),
                false => None,
            };
            faults.push(FaultRecord {
                t: log_reader::num(m, "t"),
                quantity: text(m, "quantity"),
                index,
                value: log_reader::num(m, "value"),
                limit: log_reader::num(m, "limit"),
                message: text(m, "message"),
            });
        }
        if d.topic == LOG_TOPIC {
            assert_eq!(d.schema, "foxglove.Log");
            let level = d.msg.get_field_by_name("level").unwrap().as_enum_number();
            assert_eq!(level, Some(4), "ERROR");
            assert_eq!(text(&d.msg, "name"), "safety");
            lines.push((d.log_time, text(&d.msg, "message")));
        }
        per_topic
            .entry(d.topic.clone())
            .or_default()
            .push(d.log_time);
    }
    let said: Vec<(u64, String)> = faults
        .iter()
        .map(|f| ((f.t * 1e9).round() as u64, f.message.clone()))
        .collect();
    assert_eq!(lines, said, "every fault in a sentence on /log");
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
fn check_faulted_log(bytes: &[u8], k: usize, quantity: &str) -> FaultRecord {
    let (per_topic, faults) = read_log(bytes);
    for topic in TOPICS {
        // `/tf` every 10 ms (every tenth period at 1 kHz).
        let every = if topic == "/tf" { 10 } else { 1 };
        let want: Vec<u64> = (0..=k as u64)
            .step_by(every)
            .map(|i| i * 1_000_000)
            .collect();
        assert_eq!(
            per_topic[topic], want,
            "{topic}: every period up to the fault"
        );
    }
    assert_eq!(faults.len(), 1);
    assert_eq!(per_topic[FAULT_TOPIC], vec![k as u64 * 1_000_000]);
    assert_eq!(per_topic[LOG_TOPIC], vec![k as u64 * 1_000_000]);
    assert_eq!(faults[0].quantity, quantity);
    // `/safety/state`: running every 10 ms up to the fault, then stopped at it.
    let states: Vec<(u64, Option<u32>)> = decode_log(bytes)
        .into_iter()
        .filter(|d| d.topic == SAFETY_STATE_TOPIC)
        .map(|d| (d.log_time, field(&d.msg, "state").and_then(|v| v.as_u32())))
        .collect();
    let mut want: Vec<(u64, Option<u32>)> = (0..=k as u64)
        .step_by(10)
        .map(|i| (i * 1_000_000, Some(0)))
        .collect();
    want.push((k as u64 * 1_000_000, Some(2)));
    assert_eq!(states, want, "/safety/state");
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
    assert_eq!(msg.index, Some(2));
    assert!(msg.value.is_nan(), "the offending NaN itself");
    // The facility command logged in the faulted period is the safe one: zero torque (brake).
    let cmd = decode_log(&bytes)
        .into_iter()
        .filter(|d| d.topic == "/facility_command")
        .last()
        .unwrap();
    let tau = nums(&cmd.msg, "tau");
    assert!(!tau.is_empty() && tau.iter().all(|&t| t == 0.0), "{tau:?}");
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

/// The `[hls]` and `[safety]` tables are the core's configuration types: one set of defaults
/// (an omitted table is `Default::default()`), unknown keys refused, and a watchdog shorter
/// than the control period refused.
#[test]
fn hls_and_safety_tables_are_the_core_configuration_types() {
    let text = std::fs::read_to_string(scenario_path("scenario1_lwr4.toml")).unwrap();
    let c: ScenarioConfig = toml::from_str(&text).unwrap();
    assert_eq!(c.safety, orbhls_core::safety::SafetyConfig::default());
    assert_eq!(c.hls, orbhls_core::hls::HlsConfig::default());
    let paper: ScenarioConfig =
        toml::from_str(&format!("{text}\n[hls]\nvehicle_map = \"paper\"\n")).unwrap();
    assert_eq!(paper.hls.vehicle_map, orbhls_core::hls::VehicleMap::Paper);
    let err = config_error("[hls]\nvehicle_mapp = \"paper\"\n", "hls-unknown");
    assert!(err.contains("vehicle_mapp"), "{err}");
    let err = config_error("[safety]\nmax_period = 0.0005\n", "watchdog");
    assert!(err.contains("safety.max_period"), "{err}");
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
    let err = config_error(
        "[safety]\nvehicle_setpoint_angular_rate_limit = 0.0\n",
        "angular-rate",
    );
    assert!(err.contains("vehicle_setpoint_angular_rate_limit"), "{err}");
    let err = config_error(
        "[[fault]]\nkind = \"vehicle_twist_offset\"\nt = 0.1\nvalue = 1.0\n",
        "vehicle-only",
    );
    assert!(
        err.contains("fault[0].kind") && err.contains("vehicle facility"),
        "{err}"
    );
    let err = config_error(
        "[[fault]]\nkind = \"wrench_spike\"\nt = 0.1\naxis = 6\nvalue = 1.0\n",
        "axis",
    );
    assert!(err.contains("fault[0].axis"), "{err}");
    let err = config_error(
        "[[fault]]\nkind = \"late_period\"\nt = 0.1\nvalue = 0.0\n",
        "late",
    );
    assert!(err.contains("fault[0].value"), "{err}");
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

// ---------------------------------------------------------------------------------------------
// Every fault class injected into a running scenario.
// ---------------------------------------------------------------------------------------------

/// What one period gave the supervisor and what it sent to the facility.
#[derive(Clone, Debug)]
struct Period {
    t: f64,
    given: Reading,
    tau: Vec<f64>,
    vehicle_pose: Se3,
    vehicle_twist: Motion,
    vehicle_wrench: Force,
    momentum: Force,
}

/// A logged run: the summary, the MCAP log and every period's record.
struct Logged {
    summary: Summary,
    bytes: Vec<u8>,
    periods: Vec<Period>,
}

fn run_recorded(s: &Scenario, method: Method, tag: &str) -> Logged {
    let out = temp_path(&format!("safety-class-{tag}.mcap"));
    let opts = RunOptions {
        method: Some(method),
        mcap: Some(out.clone()),
        deterministic: true,
        ..RunOptions::default()
    };
    let mut periods = Vec::new();
    let summary = Runner::new(s, &opts)
        .unwrap()
        .run_with(
            |_| {},
            |r| {
                periods.push(Period {
                    t: r.t,
                    given: r.measurement.clone(),
                    tau: r.facility.tau.clone(),
                    vehicle_pose: r.facility.vehicle_pose,
                    vehicle_twist: r.facility.vehicle_twist,
                    vehicle_wrench: r.facility.vehicle_wrench,
                    momentum: r.hls.momentum_map,
                });
            },
        )
        .unwrap();
    let bytes = std::fs::read(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    Logged {
        summary,
        bytes,
        periods,
    }
}

/// A shipped scenario, shortened, with `tweak` applied to its configuration and `f` injected.
fn class_scenario(
    name: &str,
    duration: f64,
    tweak: impl FnOnce(&mut ScenarioConfig),
    f: FaultInjection,
) -> Scenario {
    let path = scenario_path(name);
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = duration;
    tweak(&mut config);
    config.faults = vec![f];
    scenario::from_config(&path, config).unwrap()
}

/// The safe command for the measurement `m` given in the faulted period: the gravity hold with
/// the default damping (at most `M_ii / (2 dt)`), clamped to the effort limits (zero torque for a non-finite `q`); a
/// position-controlled vehicle holds `hold` (the last valid measured pose) with zero twist; a
/// wrench-controlled vehicle gets the gravity wrench minus the damping wrench.
fn assert_safe_command(s: &Scenario, p: &Period, hold: Se3) {
    let c = &s.config;
    let facility = &s.facility;
    let m = &p.given;
    let vehicle = c.facility.kind != FacilityKind::FixedBase;
    assert_eq!(p.vehicle_twist, Motion::zero(), "zero twist set-point");
    if vehicle {
        assert_eq!(p.vehicle_pose, hold, "the last valid measured vehicle pose");
    }
    if !m.q.iter().all(|q| q.is_finite()) {
        assert!(p.tau.iter().all(|t| *t == 0.0), "brake: {:?}", p.tau);
        return;
    }
    let base = match m.vehicle {
        Some(v) if vehicle && v.pose.is_finite() => v.pose,
        _ if vehicle => hold,
        _ => Se3::identity(),
    };
    let mut data = Data::new(facility);
    generalized_gravity(facility, &mut data, &base, &m.q).unwrap();
    crba(facility, &mut data, &m.q).unwrap();
    let off = facility.base_dofs();
    for i in 0..m.q.len() {
        let qd = if m.qd[i].is_finite() { m.qd[i] } else { 0.0 };
        let e = facility.limits()[i].effort * c.safety.torque_scale;
        // The damping, at most M_ii / (2 dt): stable over a period on the light wrist joints.
        let d = DEFAULT_DAMPING.min(data.m[(off + i, off + i)] / (2.0 * c.dt));
        let want = (data.g[off + i] - d * qd).clamp(-e, e);
        assert!(
            (p.tau[i] - want).abs() <= 1e-12,
            "tau[{i}] = {}, the gravity hold {want}",
            p.tau[i]
        );
    }
    if c.facility.kind == FacilityKind::ImpedanceVehicle {
        let v = m.vehicle.unwrap().twist;
        let [dl, da] = c.safety.vehicle_damping;
        let w = Force::from_slice(&data.g.as_slice()[..6]) - Force::new(v.lin * dl, v.ang * da);
        assert!((p.vehicle_wrench.to_vec6() - w.to_vec6()).norm() <= 1e-9);
    } else {
        assert_eq!(p.vehicle_wrench, Force::zero());
    }
}

/// Runs `s` with its one injection and checks what every class shares: the run stops in the
/// injected period `k` with one fault of `quantity`; the summary's fault is the log's, on
/// `/safety/fault` at `t`; every channel holds every period up to it; the command sent in
/// that period (in the records and in the log) is the safe one. Returns the fault and the
/// periods run.
fn faulted_run(
    s: &Scenario,
    method: Method,
    tag: &str,
    quantity: &str,
) -> (FaultRecord, Vec<Period>) {
    let k = s.config.faults[0].period(s.config.dt);
    faulted_run_at(s, method, tag, quantity, k)
}

/// As [`faulted_run`], for a fault detected in period `k`.
fn faulted_run_at(
    s: &Scenario,
    method: Method,
    tag: &str,
    quantity: &str,
    k: usize,
) -> (FaultRecord, Vec<Period>) {
    let t = k as f64 * s.config.dt;
    let run = run_recorded(s, method, tag);
    assert_eq!(run.summary.faults.len(), 1, "{:?}", run.summary.faults);
    let f = run.summary.faults[0].clone();
    assert_eq!(f.quantity, quantity, "{}", f.message);
    assert_eq!(f.t, t);
    assert_eq!(
        run.summary.steps,
        k + 1,
        "the run stops after the faulted period"
    );
    assert_eq!(run.periods.len(), k + 1);
    let msg = check_faulted_log(&run.bytes, k, quantity);
    assert_eq!(
        serde_json::to_value(&msg).unwrap(),
        serde_json::to_value(&f).unwrap(),
        "the log's fault is the summary's"
    );
    assert!(f.message.contains(f.quantity.as_str()), "{}", f.message);
    let p = &run.periods[k];
    assert_eq!(p.t, t);
    let hold = match run.periods[k - 1].given.vehicle {
        Some(v) => v.pose,
        None => Se3::identity(),
    };
    assert_safe_command(s, p, hold);
    // The log's facility command of the faulted period is the safe one too.
    let cmd = decode_log(&run.bytes)
        .into_iter()
        .filter(|d| d.topic == "/facility_command")
        .last()
        .unwrap();
    assert_eq!(nums(&cmd.msg, "tau"), p.tau, "exactly the command applied");
    (f, run.periods)
}

fn inject(kind: FaultKind, t: f64, joint: usize, axis: usize, value: f64) -> FaultInjection {
    FaultInjection {
        kind,
        t,
        joint,
        axis,
        value,
    }
}

const LWR4: &str = "scenario1_lwr4.toml";
const VEHICLE: &str = "scenario1_vehicle.toml";
const IMPEDANCE: &str = "scenario1_impedance.toml";

#[test]
fn class_joint_position_beyond_its_limit() {
    let f = inject(FaultKind::PositionOffset, 0.1, 1, 0, 2.5);
    let s = class_scenario(LWR4, 0.15, |_| {}, f);
    let (got, periods) = faulted_run(&s, Method::M1, "position", "q");
    let q = periods[100].given.q[1];
    assert!(
        q > 2.9,
        "the encoder glitch is in what the HLS was given: {q}"
    );
    let margin = s.config.safety.position_margin;
    assert_eq!(got.index, Some(1));
    assert_eq!(got.value, q);
    assert_eq!(got.limit, s.facility.limits()[1].upper - margin);
}

#[test]
fn class_joint_velocity_beyond_its_limit() {
    let f = inject(FaultKind::VelocityOffset, 0.1, 2, 0, -2.5);
    let s = class_scenario(LWR4, 0.15, |_| {}, f);
    let (got, periods) = faulted_run(&s, Method::P1, "velocity", "qd");
    let qd = periods[100].given.qd[2];
    assert_eq!(got.index, Some(2));
    assert_eq!(got.value, qd);
    assert_eq!(got.limit, -s.facility.limits()[2].velocity);
    assert!(qd < got.limit);
}

#[test]
fn class_torque_beyond_the_effort_limit() {
    let f = inject(FaultKind::TorqueSpike, 0.1, 1, 0, 5000.0);
    let s = class_scenario(LWR4, 0.15, |_| {}, f);
    let (got, _) = faulted_run(&s, Method::M1, "effort", "tau");
    assert_eq!(got.index, Some(1));
    assert_eq!(got.limit, s.facility.limits()[1].effort * 1.5);
    assert!(got.value > got.limit);
}

#[test]
fn class_torque_rate_beyond_its_limit() {
    // A 30 N m offset on joint 0 from t on: within the effort limit, faster than 1e4 N m/s.
    // The per-joint gains: their stiff coupled directions brake the arm before any other
    // limit than the rate's is reached (the full gains let joint 2 pass its velocity limit
    // 9 ms after the step).
    let f = inject(FaultKind::TorqueStep, 0.1, 0, 0, 30.0);
    let diagonal = |c: &mut ScenarioConfig| {
        if let orbhls_sim::scenario::config::ObswConfig::JointPd(j) = &mut c.obsw {
            j.gains = orbhls_sim::scenario::config::GainShaping::Diagonal;
        }
    };
    let tight = |c: &mut ScenarioConfig| {
        diagonal(c);
        c.safety.torque_rate_limit = 1.0e4;
    };
    let s = class_scenario(LWR4, 0.15, tight, f);
    let (got, _) = faulted_run(&s, Method::M1, "rate", "tau_rate");
    assert_eq!((got.index, got.limit), (Some(0), 1.0e4));
    // The value is the rate the HLS commanded: the same run without the rate limit.
    let loose_limit = |c: &mut ScenarioConfig| {
        diagonal(c);
        c.safety.torque_rate_limit = 1.0e9;
    };
    let loose = class_scenario(LWR4, 0.15, loose_limit, f);
    let free = run_recorded(&loose, Method::M1, "rate-free");
    assert!(free.summary.faults.is_empty(), "{:?}", free.summary.faults);
    let (a, b) = (&free.periods[99].tau, &free.periods[100].tau);
    assert_eq!(got.value, (b[0] - a[0]) / s.config.dt);
    assert!(b[0].abs() < s.facility.limits()[0].effort);
}

#[test]
fn class_nan_in_the_obsw_command() {
    let f = inject(FaultKind::NanCommand, 0.1, 3, 0, 0.0);
    let s = class_scenario(LWR4, 0.15, |_| {}, f);
    let (got, periods) = faulted_run(&s, Method::P0, "nan-command", "tau_hat");
    assert_eq!(got.index, Some(3));
    assert!(got.value.is_nan() && got.limit.is_nan());
    assert!(got.message.contains("not finite"), "{}", got.message);
    // The measurement is finite: the safe command is the gravity hold, not the brake.
    assert!(periods[100].tau.iter().any(|t| *t != 0.0));
}

#[test]
fn class_nan_in_the_measurement_on_a_vehicle() {
    let f = inject(FaultKind::NanMeasurement, 0.1, 5, 0, 0.0);
    let s = class_scenario(VEHICLE, 0.15, |_| {}, f);
    let (got, periods) = faulted_run(&s, Method::M3, "nan-vehicle", "q");
    assert_eq!(got.index, Some(5));
    assert!(got.value.is_nan());
    assert!(periods[100].tau.iter().all(|t| *t == 0.0), "brake");
}

#[test]
fn class_stale_timestamp() {
    let f = inject(FaultKind::StaleTimestamp, 0.1, 0, 0, 0.0);
    let s = class_scenario(LWR4, 0.15, |_| {}, f);
    let (got, _) = faulted_run(&s, Method::M1, "stale", "timestamp");
    assert!(got.message.contains("stale"), "{}", got.message);
    // The measurement of period 100 (one period of delay) would have been stamped 0.099 s.
    assert_eq!((got.value, got.limit), (0.1 - 0.002, 0.1 - 0.002));
}

#[test]
fn class_out_of_order_timestamp() {
    let f = inject(FaultKind::OutOfOrderTimestamp, 0.1, 0, 0, 0.0);
    let s = class_scenario(VEHICLE, 0.15, |_| {}, f);
    let (got, _) = faulted_run(&s, Method::P1, "order", "timestamp");
    assert!(got.message.contains("out-of-order"), "{}", got.message);
    assert_eq!(got.limit, 0.1 - 0.002, "the previous timestamp");
    assert_eq!(got.value, got.limit - s.config.dt);
}

#[test]
fn class_watchdog_on_a_late_period() {
    let f = inject(FaultKind::LatePeriod, 0.1, 0, 0, 0.01);
    let s = class_scenario(LWR4, 0.15, |_| {}, f);
    let (got, _) = faulted_run(&s, Method::M1, "late", "period");
    assert_eq!(got.limit, 5.0 * s.config.dt, "the default watchdog");
    assert!(
        (got.value - (s.config.dt + 0.01)).abs() < 1e-12,
        "{}",
        got.value
    );
}

#[test]
fn class_vehicle_outside_its_workspace() {
    let f = inject(FaultKind::VehiclePositionOffset, 0.1, 0, 2, 1.5);
    let workspace = |c: &mut ScenarioConfig| {
        c.safety.workspace_min = c.facility.vehicle.workspace_min;
        c.safety.workspace_max = c.facility.vehicle.workspace_max;
    };
    let s = class_scenario(VEHICLE, 0.15, workspace, f);
    let (got, periods) = faulted_run(&s, Method::M3, "workspace", "vehicle_position");
    let z = periods[100].given.vehicle.unwrap().pose.trans.z;
    assert!((z - 2.7).abs() < 1e-3, "{z}");
    assert_eq!((got.index, got.value, got.limit), (Some(2), z, 2.5));
}

#[test]
fn class_vehicle_speed_beyond_its_limit() {
    let f = inject(FaultKind::VehicleTwistOffset, 0.1, 0, 0, 3.0);
    let s = class_scenario(VEHICLE, 0.15, |_| {}, f);
    let (got, periods) = faulted_run(&s, Method::M3, "speed", "vehicle_speed");
    let v = periods[100].given.vehicle.unwrap().twist.lin.norm();
    assert_eq!((got.index, got.value, got.limit), (Some(0), v, 2.0));
}

#[test]
fn class_momentum_map_jump_on_the_wrench_vehicle() {
    // A 0.2 m/s glitch of the measured twist, well within the speed limit: M2's momentum map
    // (from the measured twist) jumps with no wrench to explain it.
    let f = inject(FaultKind::VehicleTwistOffset, 0.1, 0, 0, 0.2);
    let s = class_scenario(IMPEDANCE, 0.15, |_| {}, f);
    let (got, periods) = faulted_run(&s, Method::M2, "momentum", "momentum_jump");
    assert_eq!((got.index, got.limit), (Some(0), 5.0));
    // Free floating and no contact yet: the jump is the change of the momentum map.
    let jump = (periods[100].momentum.to_vec6() - periods[99].momentum.to_vec6()).norm();
    assert!(got.value > 5.0);
    assert!(
        (got.value - jump).abs() < 1e-2 * jump,
        "{} vs {jump}",
        got.value
    );
}

/// A spacecraft wrench spike in period 100 moves (or turns) the simulated spacecraft and with
/// it M3's pose set-point, from the next period on (the pose advances with the twist of the
/// period before); the rate limits are set below what the spike gives, the speed limits stay.
/// The fault's value is the rate M3 commands: the same run with the default rate limits.
fn setpoint_rate(axis: usize, value: f64, quantity: &str) {
    let f = inject(FaultKind::WrenchSpike, 0.1, 0, axis, value);
    // Without the set-point lead of the prediction, whose `½ d² V̇_b` would move the spike's
    // set-point one period earlier: the spike reaches the set-points through the integration.
    let tight = |c: &mut ScenarioConfig| {
        c.safety.vehicle_setpoint_rate_limit = 0.002;
        c.safety.vehicle_setpoint_angular_rate_limit = 0.002;
        c.hls.compensation = Compensation::None;
    };
    let s = class_scenario(VEHICLE, 0.15, tight, f);
    let (got, _) = faulted_run_at(&s, Method::M3, &format!("setpoint-{axis}"), quantity, 101);
    let uncompensated = |c: &mut ScenarioConfig| c.hls.compensation = Compensation::None;
    let loose = class_scenario(VEHICLE, 0.15, uncompensated, f);
    let free = run_recorded(&loose, Method::M3, &format!("setpoint-free-{axis}"));
    assert!(free.summary.faults.is_empty(), "{:?}", free.summary.faults);
    let (a, b) = (&free.periods[100], &free.periods[101]);
    let dt = s.config.dt;
    let rate = if axis < 3 {
        (b.vehicle_pose.trans - a.vehicle_pose.trans).norm() / dt
    } else {
        log_so3(&(a.vehicle_pose.rot.transpose() * b.vehicle_pose.rot)).norm() / dt
    };
    // Within the speed limits: the rate check is the one that caught it.
    assert!(b.vehicle_twist.lin.norm() < 2.0 && b.vehicle_twist.ang.norm() < 2.0);
    assert_eq!((got.index, got.limit), (Some(0), 0.002));
    assert_eq!(got.value, rate);
}

#[test]
fn class_vehicle_setpoint_rate() {
    setpoint_rate(1, 3000.0, "vehicle_setpoint_rate");
}

#[test]
fn class_vehicle_setpoint_angular_rate() {
    setpoint_rate(5, 3000.0, "vehicle_setpoint_angular_rate");
}

/// Every kind has its documented TOML name and its keys.
#[test]
fn every_fault_kind_parses_from_toml() {
    let kinds = [
        ("nan_measurement", FaultKind::NanMeasurement),
        ("position_offset", FaultKind::PositionOffset),
        ("velocity_offset", FaultKind::VelocityOffset),
        ("torque_spike", FaultKind::TorqueSpike),
        ("torque_step", FaultKind::TorqueStep),
        ("nan_command", FaultKind::NanCommand),
        ("wrench_spike", FaultKind::WrenchSpike),
        ("stale_timestamp", FaultKind::StaleTimestamp),
        ("out_of_order_timestamp", FaultKind::OutOfOrderTimestamp),
        ("late_period", FaultKind::LatePeriod),
        ("vehicle_position_offset", FaultKind::VehiclePositionOffset),
        ("vehicle_twist_offset", FaultKind::VehicleTwistOffset),
    ];
    for (name, kind) in kinds {
        let text = format!("kind = \"{name}\"\nt = 0.25\njoint = 3\naxis = 2\nvalue = -1.5\n");
        let f: FaultInjection = toml::from_str(&text).unwrap();
        assert_eq!(f, inject(kind, 0.25, 3, 2, -1.5));
        assert_eq!(f.period(1e-3), 250);
    }
}
