//! Helpers shared by the integration tests of the simulator.
#![allow(dead_code)]

use std::path::PathBuf;

use orbhls_core::{model_from_urdf_file, Model, Root};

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
