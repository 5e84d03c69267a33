//! Cross-check against Pinocchio 4 on the LWR-4, fixed and floating (random states stored by
//! `crates/core/tests/reference/pinocchio_fixtures.py` in `crates/core/tests/fixtures/pinocchio_lwr4.json`).
//! Tolerance: 1e-9 relative to max(1, |reference|).

mod common;

use common::{assert_close, lwr4, orbital_lwr4, rows};
use nalgebra::{DMatrix, Matrix4};
use orbhls_core::algorithms::*;
use orbhls_core::lp::{decouple, set_base_twist, LpData};
use orbhls_core::{Data, Model, Motion, Se3};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn fixtures() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/pinocchio_lwr4.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture file"))
        .expect("fixture JSON")
}

fn vec(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn flat(v: &Value) -> Vec<f64> {
    v.as_array().expect("rows").iter().flat_map(vec).collect()
}

fn pose(v: &Value) -> Se3 {
    let f = flat(v);
    Se3::from_homogeneous(&Matrix4::from_row_slice(&f))
}

fn check_case(model: &Model, case: &Value, base: &Se3, floating: bool) {
    let mut data = Data::new(model);
    let q = vec(&case["q"]);
    let v = vec(&case["v"]);
    let a = vec(&case["a"]);
    let tau = vec(&case["tau"]);
    crba(model, &mut data, &q).unwrap();
    assert_close("M", &rows(&data.m), &flat(&case["M"]), TOL);
    rnea(model, &mut data, base, &q, &v, &a).unwrap();
    assert_close("rnea", data.tau.as_slice(), &vec(&case["rnea"]), TOL);
    generalized_gravity(model, &mut data, base, &q).unwrap();
    assert_close("gravity", data.g.as_slice(), &vec(&case["gravity"]), TOL);
    // Each output has its own field: the bias does not overwrite the gravity.
    bias_forces(model, &mut data, &q, &v).unwrap();
    let nle: Vec<f64> = data
        .nle
        .iter()
        .zip(data.g.iter())
        .map(|(c, g)| c + g)
        .collect();
    assert_close("nle = bias + gravity", &nle, &vec(&case["nle"]), TOL);
    aba(model, &mut data, base, &q, &v, &tau).unwrap();
    assert_close("aba", data.ddq.as_slice(), &vec(&case["aba"]), TOL);
    let tool = model.frame_id("tool").unwrap();
    frame_jacobian(model, &mut data, &q, tool).unwrap();
    assert_close(
        "tool_jacobian",
        &rows(&data.j),
        &flat(&case["tool_jacobian"]),
        TOL,
    );
    forward_kinematics_velocity(model, &mut data, &q, &v).unwrap();
    let world = base.compose(&frame_pose(model, &data, tool).unwrap());
    let want = pose(&case["tool_pose"]);
    assert_close(
        "tool_pose",
        &rows(&DMatrix::from_column_slice(
            4,
            4,
            world.to_homogeneous().as_slice(),
        )),
        &rows(&DMatrix::from_column_slice(
            4,
            4,
            want.to_homogeneous().as_slice(),
        )),
        TOL,
    );
    assert_close(
        "tool_twist",
        frame_twist(model, &data, tool)
            .unwrap()
            .to_vec6()
            .as_slice(),
        &vec(&case["tool_twist"]),
        TOL,
    );
    let t = kinetic_energy(model, &mut data, &q, &v).unwrap();
    assert_close("kinetic", &[t], &[case["kinetic"].as_f64().unwrap()], TOL);
    let u = potential_energy(model, &mut data, base, &q).unwrap();
    assert_close(
        "potential",
        &[u],
        &[case["potential"].as_f64().unwrap()],
        TOL,
    );
    if floating {
        let p = momentum(model, &mut data, &q, &v).unwrap();
        assert_close(
            "momentum",
            p.to_vec6().as_slice(),
            &vec(&case["momentum"]),
            TOL,
        );
        let mb = locked_inertia(model, &mut data, &q).unwrap();
        assert_close(
            "M_b",
            &rows(&DMatrix::from_column_slice(6, 6, mb.as_slice())),
            &flat(&case["M_b"]),
            TOL,
        );
        let mut lp = LpData::new(model).unwrap();
        decouple(model, &mut data, &mut lp, &q, None, tool).unwrap();
        assert_close("A_l", &rows(lp.a_l()), &flat(&case["A_l"]), TOL);
        assert_close(
            "Lambda_q",
            &rows(lp.lambda_q()),
            &flat(&case["Lambda_q"]),
            TOL,
        );
        set_base_twist(&mut lp, base, &Motion::from_slice(&v[..6]), &v[6..]);
        assert_close(
            "p from LP",
            lp.p().to_vec6().as_slice(),
            &vec(&case["momentum"]),
            TOL,
        );
    }
}

#[test]
fn fixed_base_lwr4_matches_pinocchio() {
    let fx = fixtures();
    let model = lwr4();
    let names: Vec<String> = fx["joint_names"]["fixed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    assert_eq!(model.joint_names(), names);
    let cases = fx["cases"]["fixed"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for case in cases {
        check_case(&model, case, &Se3::identity(), false);
    }
}

#[test]
fn floating_base_lwr4_matches_pinocchio() {
    let fx = fixtures();
    let model = orbital_lwr4();
    assert_eq!(model.nv(), 13);
    let cases = fx["cases"]["floating"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for case in cases {
        check_case(&model, case, &pose(&case["base_pose"]), true);
    }
}
