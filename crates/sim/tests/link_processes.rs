//! Scenario 1 over the links, as separate processes on loopback: the facility (the clock
//! master, in real time at 1 kHz), the HLS, and the OBSW.
//!
//! Agreement with the in-process run: the links carry every f64 bit for bit and the HLS
//! runs the same arithmetic in the same order, so when every cycle is answered in time
//! (no missed, late, duplicated or reordered packet) the HLS's tracking errors are *equal* to
//! those of the in-process run (tolerance zero; `link_remote.rs` shows the same without a
//! clock, bit for bit). A loaded machine may disturb a cycle (the HLS then answers it with the
//! safe command, or the facility holds the last command); each such period moves the
//! facility off the orbital robot's path and nothing brings it back, so the in-process figures
//! cannot be expected: the test then reports the count and checks that every cycle was
//! answered and that no fault stopped the run.
//!
//! Bounded: every process is killed when its test ends, each wait has a time limit, ports
//! are chosen free by the system (bind to port 0, the process prints its address).

mod common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario;
use serde_json::Value;

/// The tests of this file run one at a time: each is a real-time session.
static SERIAL: Mutex<()> = Mutex::new(());

const BIN: &str = env!("CARGO_BIN_EXE_orbhls");

/// Scenario 1 cut to `duration` s, with the URDF paths absolute, in `dir`.
fn scenario_file(dir: &Path, duration: f64) -> PathBuf {
    let assets = common::asset("").canonicalize().unwrap();
    let text = std::fs::read_to_string(common::scenario_path("scenario1_lwr4.toml")).unwrap();
    // The supervisor's longest period is raised from 5 to 50 ms (a check only: a nominal run
    // is the same) so that a stall of the test machine is answered with safe commands, not
    // a stop; so is the HLS's watchdog (below).
    let text = text
        .replace("duration = 14.0", &format!("duration = {duration}"))
        .replace("\"../", &format!("\"{}/", assets.display()))
        + "\n[safety]\nmax_period = 0.05\n";
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("scenario1_short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A child process killed when dropped.
struct Proc(Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

impl Proc {
    /// Starts `orbhls ARGS` and reads its `listening on ADDR` line (within 20 s).
    fn serving(args: &[&str]) -> (Self, String) {
        let mut child = Command::new(BIN)
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let out = child.stdout.take().unwrap();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(|l| l.ok()) {
                let _ = tx.send(line);
            }
        });
        let line = rx
            .recv_timeout(Duration::from_secs(20))
            .expect("the process prints its address");
        let addr = line
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
            .to_string();
        (Self(child), addr)
    }

    /// Starts `orbhls ARGS`.
    fn start(args: &[&str]) -> Self {
        Self(
            Command::new(BIN)
                .args(args)
                .stdout(Stdio::null())
                .stderr(Stdio::inherit())
                .spawn()
                .unwrap(),
        )
    }

    /// Waits for the exit (at most `limit`); returns the exit code.
    fn wait(&mut self, limit: Duration) -> i32 {
        let until = Instant::now() + limit;
        loop {
            if let Some(status) = self.0.try_wait().unwrap() {
                return status.code().unwrap_or(-1);
            }
            assert!(
                Instant::now() < until,
                "the process did not end within {limit:?}"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn link<'a>(summary: &'a Value, name: &str) -> &'a Value {
    summary["links"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["link"] == name)
        .unwrap_or_else(|| panic!("no {name} link in the summary"))
}

/// Cycles not answered in time, on either end.
fn disturbed(hls: &Value, facility: &Value) -> u64 {
    let p = &link(hls, "arm")["packets"];
    let f = &facility["link"]["packets"];
    ["missed", "late", "out_of_order", "duplicate"]
        .iter()
        .map(|k| p[k].as_u64().unwrap() + f[k].as_u64().unwrap())
        .sum()
}

/// The tracking errors of the HLS's summary against the in-process run's: equal when no
/// cycle was disturbed; otherwise finite (see the file's documentation).
fn assert_agrees(hls: &Value, inproc: &Value, exact: bool) {
    for key in ["q_max", "base_position_max", "base_rotation_max", "base_twist_max"] {
        let (a, b) = (
            hls["tracking_error"][key].as_f64().unwrap(),
            inproc["tracking_error"][key].as_f64().unwrap(),
        );
        if exact {
            assert_eq!(a, b, "tracking_error.{key}");
        } else {
            assert!(a.is_finite(), "tracking_error.{key}: {a} against {b}");
        }
    }
    assert_eq!(hls["steps"], inproc["steps"]);
    assert!(hls.get("faults").is_none(), "faults: {}", hls["faults"]);
}

fn in_process(path: &Path) -> Value {
    let s = scenario::load(path).unwrap();
    let summary = run(&s, &RunOptions::default()).unwrap();
    serde_json::to_value(summary).unwrap()
}

/// Runs the facility and the HLS (with `hls_args` added); returns both summaries.
fn session(
    dir: &Path,
    scenario: &Path,
    facility_args: &[&str],
    hls_args: &[&str],
) -> (Value, Value) {
    let sc = scenario.to_str().unwrap();
    let fac_json = dir.join("facility.json");
    let hls_json = dir.join("hls.json");
    let mut fa = vec![
        "facility",
        "serve",
        sc,
        "--bind",
        "127.0.0.1:0",
        "--wait-s",
        "20",
    ];
    fa.extend_from_slice(&["--summary", fac_json.to_str().unwrap()]);
    fa.extend_from_slice(facility_args);
    let (mut facility, addr) = Proc::serving(&fa);
    let mut ha = vec![
        "hls",
        "connect",
        sc,
        "--facility",
        addr.as_str(),
        "--method",
        "m1",
    ];
    ha.extend_from_slice(&["--summary", hls_json.to_str().unwrap()]);
    ha.extend_from_slice(&["--watchdog", "50", "--slack", "2"]);
    ha.extend_from_slice(hls_args);
    let mut hls = Proc::start(&ha);
    let limit = Duration::from_secs(60);
    let code = hls.wait(limit);
    assert_eq!(facility.wait(limit), 0, "the facility's exit code");
    assert_eq!(code, 0, "the HLS's exit code");
    (read_json(&hls_json), read_json(&fac_json))
}

#[test]
fn two_processes_follow_the_in_process_run() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let dir = common::temp_path("link-two");
    let path = scenario_file(&dir, 5.0);
    let (hls, facility) = session(&dir, &path, &[], &[]);
    let arm = link(&hls, "arm");
    assert_eq!(facility["cycles"], 5000);
    assert_eq!(facility["end"], "complete");
    assert_eq!(arm["cycles"], 5000);
    let missed = disturbed(&hls, &facility);
    if missed > 0 {
        eprintln!("note: {missed} cycles disturbed on this machine: not compared");
    }
    assert_agrees(&hls, &in_process(&path), missed == 0);
}

#[test]
fn three_processes_with_the_obsw_apart() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let dir = common::temp_path("link-three");
    let path = scenario_file(&dir, 5.0);
    let sc = path.to_str().unwrap();
    let (_obsw, obsw_addr) = Proc::serving(&["obsw", "serve", sc, "--bind", "127.0.0.1:0"]);
    let (hls, facility) = session(&dir, &path, &[], &["--obsw", obsw_addr.as_str()]);
    let obsw = link(&hls, "obsw");
    assert_eq!(obsw["cycles"], 5000);
    let obsw_missed = obsw["packets"]["missed"].as_u64().unwrap();
    let missed = disturbed(&hls, &facility) + obsw_missed;
    if missed > 0 {
        eprintln!("note: {missed} cycles disturbed on this machine: not compared");
    }
    assert_agrees(&hls, &in_process(&path), missed == 0);
}

#[test]
fn network_faults_are_counted_and_answered_with_a_complete_log() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let dir = common::temp_path("link-faults");
    let path = scenario_file(&dir, 3.0);
    let log = dir.join("hls.mcap");
    let faults = [
        "--loss",
        "0.03",
        "--duplicate",
        "0.05",
        "--reorder",
        "0.05",
        "--jitter-us",
        "300",
        "--fault-seed",
        "7",
    ];
    let (hls, facility) = session(&dir, &path, &faults, &["--out", log.to_str().unwrap()]);
    let injected = &facility["injected"];
    let p = &link(&hls, "arm")["packets"];
    let n = |v: &Value| v.as_u64().unwrap();
    // Each class was injected, and the HLS end saw it.
    assert!(
        n(&injected["dropped"]) > 0 && n(&p["missed"]) > 0,
        "{injected} {p}"
    );
    assert!(
        n(&injected["duplicated"]) > 0 && n(&p["duplicate"]) > 0,
        "{injected} {p}"
    );
    assert!(
        n(&injected["reordered"]) > 0 && n(&p["out_of_order"]) > 0,
        "{injected} {p}"
    );
    // Every cycle was answered: with the HLS's command, or the safe command when missed.
    assert_eq!(n(&p["answered"]), 3000);
    assert_eq!(n(&p["accepted"]) + n(&p["missed"]), 3000);
    // The log holds every period.
    let bytes = std::fs::read(&log).unwrap();
    let mut per_topic = std::collections::BTreeMap::<String, usize>::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        *per_topic
            .entry(m.unwrap().channel.topic.clone())
            .or_default() += 1;
    }
    assert!(per_topic.values().any(|c| *c == 3000), "{per_topic:?}");
}
