//! Helpers shared by the integration tests of the simulator.
#![allow(dead_code)]

use std::path::PathBuf;

use orbhls_core::{model_from_urdf_file, Model, Root};
use orbhls_sim::scenario::Scenario;

/// A file in the workspace's `assets/`.
pub fn asset(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets")
        .join(name)
}

/// A shipped scenario.
pub fn scenario_path(name: &str) -> PathBuf {
    asset("scenarios").join(name)
}

/// The LWR-4 with a fixed or floating root.
pub fn lwr4(root: Root) -> Model {
    model_from_urdf_file(asset("lwr4.urdf"), root).expect("lwr4.urdf loads")
}

/// A unique path in the temporary directory.
pub fn temp_path(name: &str) -> PathBuf {
    let pid = std::process::id();
    std::env::temp_dir().join(format!("orbhls-sim-test-{pid}-{name}"))
}

/// `count` seeded goals within the joint limits less `margin`, each joint at most `reach`
/// from `q0`.
pub fn random_goals(
    s: &Scenario,
    count: usize,
    reach: f64,
    margin: f64,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut state = seed;
    let mut uniform = || {
        // SplitMix64.
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let limits = s.facility.limits().to_vec();
    let q0 = s.config.orbital.q0.clone();
    (0..count)
        .map(|_| {
            q0.iter()
                .zip(&limits)
                .map(|(q, l)| {
                    let x = q + reach * (2.0 * uniform() - 1.0);
                    x.clamp(l.lower + margin, l.upper - margin)
                })
                .collect()
        })
        .collect()
}
