//! The control-rate budget: the report's keys and ordering, the step count, the policy, and
//! the CLI's JSON. No test depends on timing values.

mod common;

use std::process::Command;

use common::{scenario_path, temp_path};
use orbhls_core::hls::Method;
use orbhls_sim::budget::{budget, BudgetOptions};
use orbhls_sim::realtime::RealtimeConfig;
use orbhls_sim::scenario;

/// The keys every budget report has.
const KEYS: [&str; 15] = [
    "p50_us",
    "p99_us",
    "p999_us",
    "max_us",
    "deadline_misses",
    "page_faults",
    "rate_hz",
    "method",
    "policy",
    "steps",
    "priority",
    "memory_locked",
    "cpu",
    "machine",
    "kernel",
];

fn check_report(v: &serde_json::Value, rate: f64, steps: u64) {
    for k in KEYS.iter().chain(&["warnings"]) {
        assert!(v.get(k).is_some(), "key `{k}` missing in {v}");
    }
    let f = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("`{k}` is not a number"))
    };
    let (p50, p99, p999, max) = (f("p50_us"), f("p99_us"), f("p999_us"), f("max_us"));
    assert!(p50 > 0.0, "p50 {p50}");
    assert!(
        p50 <= p99 && p99 <= p999 && p999 <= max,
        "{p50} {p99} {p999} {max}"
    );
    assert_eq!(v["steps"].as_u64(), Some(steps));
    assert_eq!(f("rate_hz"), rate);
    assert_eq!(v["method"], "m1");
    let policy = v["policy"].as_str().unwrap();
    assert!(
        policy == "SCHED_FIFO" || policy == "SCHED_OTHER",
        "{policy}"
    );
    assert!(v["deadline_misses"].as_u64().unwrap() <= steps);
    assert!(v["machine"]["logical_cores"].as_u64().unwrap() >= 1);
    assert!(v["kernel"]["release"].is_string());
    assert!(v["warnings"].is_array());
    let (w99, wmax) = (f("wakeup_p99_us"), f("wakeup_max_us"));
    assert!(0.0 <= w99 && w99 <= wmax, "{w99} {wmax}");
}

#[test]
fn budget_of_m1_at_1_and_4_khz() {
    let s = scenario::load(scenario_path("scenario1_lwr4.toml")).unwrap();
    for (rate, seconds, steps) in [(1000.0, 0.2, 200), (4000.0, 0.1, 400)] {
        let opts = BudgetOptions {
            method: Some(Method::M1),
            rate_hz: rate,
            seconds,
            realtime: RealtimeConfig::default(),
            stretch_seconds: None,
        };
        let r = budget(&s, &opts).unwrap();
        assert_eq!(r.steps, steps);
        // The stretch: min(seconds, duration) at the scenario's dt of 1 ms.
        assert_eq!(r.recorded_steps, (seconds * 1000.0_f64).round() as usize);
        assert_eq!(
            r.safety_faults, 0,
            "the recorded states pass the supervisor"
        );
        assert_eq!(r.policy, "SCHED_OTHER", "no priority asked");
        assert_eq!((r.priority, r.cpu, r.memory_locked), (None, None, false));
        check_report(&serde_json::to_value(&r).unwrap(), rate, steps);
    }
}

#[test]
fn a_stretch_shorter_than_the_budget_is_reused() {
    let s = scenario::load(scenario_path("scenario1_lwr4.toml")).unwrap();
    let opts = BudgetOptions {
        method: Some(Method::M1),
        rate_hz: 2000.0,
        seconds: 0.1,
        realtime: RealtimeConfig::default(),
        stretch_seconds: Some(0.03),
    };
    let r = budget(&s, &opts).unwrap();
    assert_eq!((r.steps, r.recorded_steps), (200, 30));
    assert_eq!(r.safety_faults, 0, "each reuse starts from a reset");
}

#[test]
fn bad_rates_are_configuration_errors() {
    let s = scenario::load(scenario_path("scenario1_lwr4.toml")).unwrap();
    for (rate, seconds, key) in [
        (0.0, 1.0, "--rate"),
        (f64::NAN, 1.0, "--rate"),
        (1000.0, -1.0, "--seconds"),
        (10.0, 0.01, "steps"),
    ] {
        let opts = BudgetOptions {
            rate_hz: rate,
            seconds,
            ..BudgetOptions::default()
        };
        let e = budget(&s, &opts).unwrap_err();
        assert!(e.is_config(), "{e}");
        assert!(e.to_string().contains(key), "{e}");
    }
}

/// `orbhls budget` of M1 on scenario 1 at 1 kHz for 50 ms with `extra` arguments: what it
/// printed and its JSON report (checked by [`check_report`]).
fn budget_cli(name: &str, extra: &[&str]) -> (String, serde_json::Value) {
    let json = temp_path(name);
    let out = Command::new(env!("CARGO_BIN_EXE_orbhls"))
        .arg("budget")
        .arg(scenario_path("scenario1_lwr4.toml"))
        .args(["--method", "m1", "--rate", "1000", "--seconds", "0.05"])
        .args(extra)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    std::fs::remove_file(&json).unwrap();
    check_report(&v, 1000.0, 50);
    (String::from_utf8(out.stdout).unwrap(), v)
}

#[test]
fn cli_prints_the_table_and_writes_the_json() {
    let (stdout, v) = budget_cli("budget.json", &[]);
    for row in ["p50", "p99.9", "deadline misses", "page faults", "policy"] {
        assert!(stdout.contains(row), "row `{row}` missing in\n{stdout}");
    }
    // Memory locking is asked by default: either it is in force or a warning says why not.
    let warnings = v["warnings"].as_array().unwrap();
    assert!(
        v["memory_locked"] == true
            || warnings
                .iter()
                .any(|w| w.as_str().unwrap().contains("mlockall")),
        "{v}"
    );
}

#[test]
fn cli_asks_for_sched_fifo_and_reports_what_it_got() {
    // SCHED_FIFO at priority 10 on CPU 0 for 50 ms: granted where the process may (root with
    // CAP_SYS_NICE, or an RLIMIT_RTPRIO), otherwise ordinary scheduling and a warning naming
    // it; the report says which.
    let (_, v) = budget_cli("budget_fifo.json", &["--priority", "10", "--cpu", "0"]);
    let warned = |what: &str| {
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains(what))
    };
    println!(
        "policy {} priority {} cpu {}",
        v["policy"], v["priority"], v["cpu"]
    );
    if v["policy"] == "SCHED_FIFO" {
        assert_eq!(v["priority"], 10, "{v}");
        assert!(!warned("SCHED_OTHER"), "{v}");
    } else {
        assert_eq!(v["policy"], "SCHED_OTHER", "{v}");
        assert!(v["priority"].is_null() && warned("SCHED_OTHER"), "{v}");
    }
    assert!(v["cpu"] == 0 || warned("not pinned"), "{v}");
}
