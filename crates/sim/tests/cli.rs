//! The `orbhls` command line: every shipped scenario runs to the end (exit 0) and writes the
//! summary with its documented keys; configuration errors exit 2 naming the file and the key;
//! run failures exit 1; `compare` prints one column per method.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{asset, scenario_path, temp_path};

fn orbhls(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_orbhls"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A copy of a shipped scenario in the temporary directory (model paths made absolute), with
/// `edit` applied to its text.
fn scenario_copy(name: &str, tag: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(scenario_path(name)).unwrap();
    let assets = asset("").canonicalize().unwrap();
    let text = text.replace("\"../", &format!("\"{}/", assets.display()));
    let path = temp_path(&format!("{tag}.toml"));
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn keys(v: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

fn run_shipped(name: &str) {
    let summary = temp_path(&format!("{name}.json"));
    let o = orbhls(&[
        "run",
        scenario_path(name).to_str().unwrap(),
        "--summary",
        summary.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("momentum drift before contact"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    std::fs::remove_file(&summary).unwrap();
    for key in [
        "scenario",
        "method",
        "steps",
        "dt",
        "momentum_drift_free",
        "tracking_error",
        "contact",
        "timing",
    ] {
        assert!(v.get(key).is_some(), "{name}: summary lacks `{key}`");
    }
    assert_eq!(keys(&v["momentum_drift_free"]), ["angular", "linear"]);
    assert_eq!(
        keys(&v["tracking_error"]),
        [
            "base_position_max",
            "base_rotation_max",
            "base_twist_max",
            "q_max"
        ]
    );
    for key in ["first_s", "duration_s", "momentum_gain"] {
        assert!(
            v["contact"].get(key).is_some(),
            "{name}: contact lacks `{key}`"
        );
    }
    assert_eq!(keys(&v["contact"]["momentum_gain"]), ["angular", "linear"]);
    assert_eq!(keys(&v["timing"]), ["step_max_us", "step_median_us"]);
    let steps = v["steps"].as_u64().unwrap();
    assert!(steps >= 10_000, "{name}: {steps} steps");
    assert!(v["timing"]["step_median_us"].as_f64().unwrap() > 0.0);
}

#[test]
fn scenario1_lwr4_runs() {
    run_shipped("scenario1_lwr4.toml");
}

#[test]
fn scenario1_vehicle_runs() {
    run_shipped("scenario1_vehicle.toml");
}

#[test]
fn scenario2_vehicle_runs() {
    run_shipped("scenario2_vehicle.toml");
}

#[test]
fn scenario1_impedance_runs() {
    run_shipped("scenario1_impedance.toml");
}

fn assert_config_error(o: &Output, file: &Path, key: &str) {
    assert_eq!(o.status.code(), Some(2), "{}", stderr(o));
    let e = stderr(o);
    assert!(
        e.contains(&file.display().to_string()),
        "names the file: {e}"
    );
    assert!(e.contains(key), "names `{key}`: {e}");
}

/// A broken scenario: its tag, the key the error must name, and the edit that breaks it.
type Case = (&'static str, &'static str, fn(String) -> String);

#[test]
fn configuration_errors_exit_2_and_name_file_and_key() {
    let cases: [Case; 5] = [
        ("unknown", "stiffnes", |t| {
            t.replace("[obsw]", "[obsw]\nstiffnes = 3.0")
        }),
        ("range", "sensors.encoder_noise", |t| {
            t + "\n[sensors]\nencoder_noise = -1.0\n"
        }),
        ("urdf", "orbital.urdf", |t| {
            t.replace("orbital_lwr4.urdf", "missing.urdf")
        }),
        ("method", "methods", |t| {
            t.replace("methods = [\"m1\", \"p0\", \"p1\"]", "methods = [\"m3\"]")
        }),
        ("length", "orbital.q0", |t| {
            t.replace("q0 = [0.2, 0.5,", "q0 = [0.5,")
        }),
    ];
    for (tag, key, edit) in cases {
        let path = scenario_copy("scenario1_lwr4.toml", tag, edit);
        let o = orbhls(&["run", path.to_str().unwrap()]);
        assert_config_error(&o, &path, key);
        std::fs::remove_file(&path).unwrap();
    }
    let missing = temp_path("does-not-exist.toml");
    let o = orbhls(&["run", missing.to_str().unwrap()]);
    assert_config_error(&o, &missing, "cannot read");
    let s1 = scenario_path("scenario1_lwr4.toml");
    let o = orbhls(&["run", s1.to_str().unwrap(), "--method", "m3"]);
    assert_config_error(&o, &s1, "m3");
    let o = orbhls(&["run", s1.to_str().unwrap(), "--method", "m9"]);
    assert_eq!(o.status.code(), Some(2), "bad usage: {}", stderr(&o));
    let o = orbhls(&["frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_run_that_drives_the_arm_past_its_limits_faults_and_exits_3() {
    // A 200 N push with a moment about the flange drives the wrist beyond its limits: the
    // safety supervisor latches a fault, holds the arm and the run stops with exit code 3.
    let path = scenario_copy("scenario1_lwr4.toml", "failing", |t| {
        t.replace("duration = 14.0", "duration = 3.0")
            + "\n[[push]]\nstart = 0.1\nduration = 1.0\nforce = [0.0, 200.0, 0.0]\ntorque = [0.0, 0.0, 2.0]\n"
    });
    let o = orbhls(&["run", path.to_str().unwrap()]);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("joint velocity"), "{}", stderr(&o));
}

#[test]
fn a_run_that_cannot_write_its_log_exits_1() {
    let path = scenario_copy("scenario1_lwr4.toml", "unwritable", |t| {
        t.replace("duration = 14.0", "duration = 0.1")
    });
    let o = orbhls(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        "/nonexistent-directory/run.mcap",
    ]);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}

#[test]
fn compare_prints_one_column_per_method() {
    let path = scenario_copy("scenario1_lwr4.toml", "compare", |t| {
        t.replace("duration = 14.0", "duration = 1.0")
    });
    let out = temp_path("compare.json");
    let o = orbhls(&[
        "compare",
        path.to_str().unwrap(),
        "--methods",
        "p1,m1",
        "--summary",
        out.to_str().unwrap(),
    ]);
    std::fs::remove_file(&path).unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    let header = table.lines().nth(1).unwrap();
    assert!(header.contains("p1") && header.contains("m1"), "{table}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).unwrap();
    let methods: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["p1", "m1"]);
}
