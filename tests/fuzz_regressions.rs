//! Replays the committed fuzz inputs under `cargo test`, on the stable toolchain and without
//! libFuzzer: every file of `fuzz/corpus/<target>/` and of the crash reproducers in
//! `fuzz/artifacts/<target>/` goes through the same function the fuzz target runs
//! (`fuzz/src/lib.rs`, compiled here as a module). Nothing may panic, and the corpus must
//! reach the success paths (a model that loads, a run that builds, an `Ok` step), so that
//! these tests cover more than the input checks.

#[path = "../fuzz/src/lib.rs"]
mod targets;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// The committed inputs of `target`: its corpus, then its reproducers, sorted by path.
fn inputs(target: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut files = Vec::new();
    for dir in ["corpus", "artifacts"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir).join(target)) else {
            continue;
        };
        let mut found: Vec<PathBuf> = entries
            .map(|e| e.expect("a readable folder entry").path())
            .filter(|p| p.is_file())
            .collect();
        found.sort();
        files.extend(found);
    }
    files
}

/// Runs every committed input of `target` through `body`; returns the number of inputs and
/// the sum of what `body` counted. Fails naming each input that panicked.
fn replay(target: &str, body: fn(&[u8]) -> usize) -> (usize, usize) {
    let files = inputs(target);
    let mut total = 0;
    let mut failed = Vec::new();
    for path in &files {
        let data = std::fs::read(path).expect("a readable input");
        match catch_unwind(AssertUnwindSafe(|| body(&data))) {
            Ok(n) => total += n,
            Err(_) => failed.push(path.display().to_string()),
        }
    }
    assert!(
        failed.is_empty(),
        "{target}: these inputs panicked: {failed:#?}"
    );
    println!("{target}: {} inputs, count {total}", files.len());
    (files.len(), total)
}

#[test]
fn urdf_corpus_replays_and_loads_models() {
    let (files, loaded) = replay("urdf", targets::urdf);
    assert!(files >= 3, "the shipped URDFs are seeds ({files} inputs)");
    assert!(loaded >= 3, "only {loaded} models loaded from the corpus");
}

#[test]
fn scenario_corpus_replays_and_builds_runs() {
    let (files, built) = replay("scenario", targets::scenario);
    assert!(
        files >= 4,
        "the shipped scenarios are seeds ({files} inputs)"
    );
    assert!(built >= 4, "only {built} runs were built from the corpus");
}

#[test]
fn hls_step_corpus_replays_and_reaches_ok_steps() {
    let (files, ok) = replay("hls_step", targets::hls_step);
    assert!(files > 0, "no hls_step corpus");
    assert!(ok > 0, "no input of the corpus reached an Ok step");
}

#[test]
fn supervisor_corpus_replays_and_reaches_nominal_periods() {
    let (files, nominal) = replay("supervisor", targets::supervisor);
    assert!(files > 0, "no supervisor corpus");
    assert!(
        nominal > 0,
        "no input of the corpus passed the supervisor's checks"
    );
}

#[test]
fn link_corpus_replays_and_decodes_packets() {
    let (files, ok) = replay("link", targets::link);
    assert!(files >= 10, "the link seeds ({files} inputs)");
    assert!(ok >= 10, "only {ok} packets of the corpus decoded");
}

/// The bodies do fail: a property violation inside a body is a panic that `replay` reports.
#[test]
fn replay_reports_a_panicking_input() {
    fn panics(data: &[u8]) -> usize {
        assert!(data.is_empty(), "a property failed");
        0
    }
    let r = catch_unwind(|| replay("urdf", panics));
    assert!(r.is_err());
}
