//! The log's 3D scene on the vehicle facilities, read back with the mcap crate: on the
//! impedance vehicle the vehicle is the box of `facility.vehicle_body`'s inertia on the
//! facility's root frame; a box client is its box in `world`; every entity of `/scene` and
//! `/scene/wrenches` lies on a frame of `/tf`, and `/tf` has a frame for every URDF link.

mod common;
#[path = "common/log.rs"]
mod log_reader;

use std::collections::BTreeSet;

use common::{scenario_path, temp_path};
use log_reader::{decode_log, flag, list, num, text, Decoded};
use orbhls_core::hls::Method;
use orbhls_sim::log::{SCENE_TOPIC, WRENCHES_TOPIC};
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario;

/// The decoded log of `steps` periods of scenario `name` with `method`.
fn log_of(name: &str, method: Method, steps: usize) -> Vec<Decoded> {
    let path = scenario_path(name);
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = steps as f64 * config.dt;
    let s = scenario::from_config(&path, config).unwrap();
    let out = temp_path(&format!("scene-{name}.mcap"));
    let opts = RunOptions {
        method: Some(method),
        mcap: Some(out.clone()),
        ..RunOptions::default()
    };
    Runner::new(&s, &opts).unwrap().run(|_| {}).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    decode_log(&bytes)
}

/// The frames of the first `/tf`, `world` included.
fn frames(log: &[Decoded]) -> BTreeSet<String> {
    let tf = log.iter().find(|d| d.topic == "/tf").expect("a /tf");
    let mut out: BTreeSet<String> = list(&tf.msg, "transforms")
        .iter()
        .map(|e| text(e, "child_frame_id"))
        .collect();
    out.insert("world".into());
    out
}

/// The entity `id` of the first message on `topic`.
fn entity(log: &[Decoded], topic: &str, id: &str) -> prost_reflect::DynamicMessage {
    let m = log.iter().find(|d| d.topic == topic).expect("the topic");
    list(&m.msg, "entities")
        .into_iter()
        .find(|e| text(e, "id") == id)
        .unwrap_or_else(|| panic!("no entity {id}"))
}

fn check_frames(log: &[Decoded]) {
    let in_tf = frames(log);
    for d in log
        .iter()
        .filter(|d| d.topic == SCENE_TOPIC || d.topic == WRENCHES_TOPIC)
    {
        for e in list(&d.msg, "entities") {
            assert!(flag(&e, "frame_locked"), "{}", text(&e, "id"));
            assert!(in_tf.contains(&text(&e, "frame_id")), "{}", text(&e, "id"));
        }
    }
    // Every URDF link has its frame: the arm's fixed `tool`, the orbital robot's `link_0`.
    for f in ["hls/link_0", "hls/tool", "reference/tool", "facility/tool"] {
        assert!(in_tf.contains(f), "{f}");
    }
}

#[test]
fn the_impedance_vehicle_is_the_box_of_its_body() {
    let log = log_of("scenario1_impedance.toml", Method::M2, 30);
    check_frames(&log);
    let v = entity(&log, SCENE_TOPIC, "vehicle");
    assert_eq!(text(&v, "frame_id"), "facility/link_0");
    let cubes = list(&v, "cubes");
    assert_eq!(cubes.len(), 1);
    let size = ["x", "y", "z"].map(|k| num(&cubes[0], &format!("size.{k}")));
    // mass 20 kg, principal inertias (0.4, 0.5, 0.3) kg m^2: the uniform box of those.
    let (m, i): (f64, [f64; 3]) = (20.0, [0.4, 0.5, 0.3]);
    let mut sorted = size;
    sorted.sort_by(f64::total_cmp);
    let mut want = [0, 1, 2].map(|k| {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        (6.0 * (i[a] + i[b] - i[k]) / m).sqrt()
    });
    want.sort_by(f64::total_cmp);
    for (g, w) in sorted.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{size:?} {want:?}");
    }
    let z = num(&cubes[0], "pose.position.z");
    assert!((z + 0.15).abs() < 1e-12, "centred on the centre of mass");
}

#[test]
fn a_box_client_is_its_box() {
    let log = log_of("scenario2_vehicle.toml", Method::M3, 30);
    check_frames(&log);
    let c = entity(&log, SCENE_TOPIC, "client");
    assert_eq!(text(&c, "frame_id"), "world");
    let cubes = list(&c, "cubes");
    assert_eq!(cubes.len(), 1);
    let size = ["x", "y", "z"].map(|k| num(&cubes[0], &format!("size.{k}")));
    assert_eq!(size, [0.5, 0.8, 0.8]);
    let at = ["x", "y", "z"].map(|k| num(&cubes[0], &format!("pose.position.{k}")));
    assert_eq!(at, [0.896, 0.0, 1.422]);
    // The admittance vehicle: a flange disc.
    let v = entity(&log, SCENE_TOPIC, "vehicle");
    assert_eq!(list(&v, "cylinders").len(), 1);
}
