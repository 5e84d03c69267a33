//! What a model carries in its types: a workspace and a frame id belong to one model, and
//! every function refuses those of another with a typed error (never a panic, never another
//! frame); a clone is the same model, an edit or a second load makes a new one; each algorithm
//! writes its own output.

mod common;

use common::{assert_close, lwr4, orbital_lwr4, random_model};
use orbhls_core::algorithms::{
    aba, bias_forces, crba, forward_kinematics, forward_kinematics_acceleration,
    forward_kinematics_velocity, frame_acceleration, frame_jacobian,
    frame_jacobian_time_derivative, frame_jacobian_transpose_mul, frame_pose, frame_twist,
    generalized_gravity, kinetic_energy, locked_inertia, locked_inertia_derivative, momentum,
    potential_energy, rnea, spatial_frame_jacobian, update_frames,
};
use orbhls_core::lp::{decouple, LpData};
use orbhls_core::maps::{general_vehicle_map, theorem1_fixed, vehicle_gravity};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Error, Force, FrameId, Model, Se3};

type Outcome = (&'static str, Result<(), Error>);

fn unit<T>(r: Result<T, Error>) -> Result<(), Error> {
    r.map(|_| ())
}

/// Every public function that takes a frame id, on `model` with `data` and `frame`.
fn frame_functions(model: &Model, data: &mut Data, frame: FrameId) -> Vec<Outcome> {
    let (nq, nv) = (model.nq(), model.nv());
    let (q, v) = (vec![0.3; nq], vec![0.2; nv]);
    let (f, mut tau) = (Force::new(Vec3::x(), Vec3::y()), vec![0.0; nq]);
    let mut out: Vec<Outcome> = vec![
        ("Model::frame", unit(model.frame(frame))),
        ("frame_pose", unit(frame_pose(model, data, frame))),
        ("frame_twist", unit(frame_twist(model, data, frame))),
        (
            "frame_acceleration",
            unit(frame_acceleration(model, data, frame)),
        ),
        ("frame_jacobian", frame_jacobian(model, data, &q, frame)),
        (
            "spatial_frame_jacobian",
            spatial_frame_jacobian(model, data, &q, frame),
        ),
        (
            "frame_jacobian_time_derivative",
            frame_jacobian_time_derivative(model, data, &q, &v, frame),
        ),
        (
            "frame_jacobian_transpose_mul",
            unit(frame_jacobian_transpose_mul(
                model, data, frame, &f, &mut tau,
            )),
        ),
    ];
    if model.is_floating() {
        let mut lp = LpData::new(model).unwrap();
        let (base, mut wrench) = (Se3::identity(), Force::zero());
        out.push(("decouple", decouple(model, data, &mut lp, &q, None, frame)));
        out.push((
            "general_vehicle_map",
            general_vehicle_map(
                model,
                data,
                &base,
                &q,
                &v,
                &v,
                &f,
                frame,
                &mut wrench,
                &mut tau,
            ),
        ));
    } else {
        out.push((
            "theorem1_fixed",
            theorem1_fixed(model, data, &q, &q, &q, &f, frame, &mut tau),
        ));
    }
    out
}

/// Every public algorithm on `model` with `data` (the frame functions with `frame`).
fn every_algorithm(model: &Model, data: &mut Data, frame: FrameId) -> Vec<Outcome> {
    let (nq, nv) = (model.nq(), model.nv());
    let (q, v, a) = (vec![0.3; nq], vec![0.2; nv], vec![-0.1; nv]);
    let base = Se3::identity();
    let mut out: Vec<Outcome> = vec![
        ("forward_kinematics", forward_kinematics(model, data, &q)),
        (
            "forward_kinematics_velocity",
            forward_kinematics_velocity(model, data, &q, &v),
        ),
        (
            "forward_kinematics_acceleration",
            forward_kinematics_acceleration(model, data, &q, &v, &a),
        ),
        ("update_frames", update_frames(model, data)),
        ("rnea", rnea(model, data, &base, &q, &v, &a)),
        ("bias_forces", bias_forces(model, data, &q, &v)),
        (
            "generalized_gravity",
            generalized_gravity(model, data, &base, &q),
        ),
        ("crba", crba(model, data, &q)),
        ("aba", aba(model, data, &base, &q, &v, &a)),
        ("kinetic_energy", unit(kinetic_energy(model, data, &q, &v))),
        (
            "potential_energy",
            unit(potential_energy(model, data, &base, &q)),
        ),
        ("momentum", unit(momentum(model, data, &q, &v))),
        ("locked_inertia", unit(locked_inertia(model, data, &q))),
        (
            "locked_inertia_derivative",
            unit(locked_inertia_derivative(model, data, &q, &q)),
        ),
        ("vehicle_gravity", vehicle_gravity(model, data, &base, &q)),
    ];
    out.extend(frame_functions(model, data, frame));
    out
}

fn assert_all(outcomes: &[Outcome], want: impl Fn(&Result<(), Error>) -> bool, what: &str) {
    assert!(outcomes.len() >= 20, "{} functions", outcomes.len());
    for (name, r) in outcomes {
        assert!(want(r), "{name}: {r:?}, expected {what}");
    }
}

#[test]
fn data_of_another_model_is_refused_by_every_algorithm() {
    // The same URDF loaded twice gives two models: the check is on identity, not on sizes.
    let pairs = [
        (lwr4(), lwr4()),
        (orbital_lwr4(), orbital_lwr4()),
        (lwr4(), orbital_lwr4()),
        (orbital_lwr4(), lwr4()),
    ];
    for (a, b) in pairs {
        assert_ne!(a.id(), b.id());
        let tool = a.frame_id("tool").unwrap();
        let mut own = Data::new(&a);
        assert_all(&every_algorithm(&a, &mut own, tool), Result::is_ok, "Ok");
        let mut other = Data::new(&b);
        let mismatch = |r: &Result<(), Error>| *r == Err(Error::DataMismatch);
        let outcomes = every_algorithm(&a, &mut other, tool);
        // Model::frame takes no workspace: it alone succeeds.
        let (frame, rest): (Vec<_>, Vec<_>) = outcomes
            .into_iter()
            .partition(|(n, _)| *n == "Model::frame");
        assert!(frame[0].1.is_ok());
        assert_all(&rest, mismatch, "DataMismatch");
        assert_eq!(a.check(&other), Err(Error::DataMismatch));
        assert_eq!(a.check(&own), Ok(()));
    }
}

#[test]
fn a_frame_of_another_model_is_refused_by_every_function_taking_one() {
    for a in [lwr4(), orbital_lwr4()] {
        let twin = if a.is_floating() {
            orbital_lwr4()
        } else {
            lwr4()
        };
        // A bigger model: some of its frame indices are past the end of `a`'s frames.
        let big = random_model(3, 16, a.is_floating());
        let n = a.frames().len();
        assert!(big.frames().len() > n);
        let foreign = [
            twin.frame_id("tool").unwrap(),
            big.frame_ids().last().unwrap(),
            big.frame_ids().nth(1).unwrap(),
        ];
        assert!(foreign[1].index() >= n && foreign[2].index() < n);
        for frame in foreign {
            let mut data = Data::new(&a);
            let outcomes = frame_functions(&a, &mut data, frame);
            let refused = |r: &Result<(), Error>| *r == Err(Error::ForeignFrame(frame.index()));
            assert!(outcomes.len() >= 9);
            for (name, r) in &outcomes {
                assert!(refused(r), "{name}: {r:?} for {frame:?}");
            }
        }
        // Its own frames are all accepted.
        for frame in a.frame_ids() {
            let mut data = Data::new(&a);
            for (name, r) in frame_functions(&a, &mut data, frame) {
                assert!(r.is_ok(), "{name}: {r:?} for {frame:?}");
            }
        }
    }
}

#[test]
fn a_clone_is_the_same_model_an_edit_is_another() {
    let a = orbital_lwr4();
    let tool = a.frame_id("tool").unwrap();
    let (same, mut data) = (a.clone(), Data::new(&a));
    assert_eq!(same.id(), a.id());
    assert_eq!(tool.model_id(), a.id());
    assert!(every_algorithm(&same, &mut data, tool)
        .iter()
        .all(|(_, r)| r.is_ok()));
    let edited = a.clone().with_gravity(Vec3::zeros()).unwrap();
    assert_ne!(edited.id(), a.id());
    assert_eq!(edited.check(&data), Err(Error::DataMismatch));
    assert_eq!(
        edited.frame(tool).unwrap_err(),
        Error::ForeignFrame(tool.index())
    );
    let own = edited.frame_id("tool").unwrap();
    assert_eq!(own.index(), tool.index());
    assert_ne!(own, tool);
}

#[test]
fn each_algorithm_writes_its_own_output() {
    for model in [lwr4(), orbital_lwr4()] {
        let (nq, nv) = (model.nq(), model.nv());
        let q: Vec<f64> = (0..nq).map(|i| 0.3 - 0.1 * i as f64).collect();
        let v: Vec<f64> = (0..nv).map(|i| 0.2 + 0.05 * i as f64).collect();
        let a: Vec<f64> = (0..nv).map(|i| -0.1 + 0.03 * i as f64).collect();
        let base = Se3::new(
            orbhls_core::spatial::exp_so3(&Vec3::new(0.2, -0.1, 0.3)),
            Vec3::zeros(),
        );
        let alone = |run: &dyn Fn(&mut Data)| {
            let mut d = Data::new(&model);
            run(&mut d);
            d
        };
        let tau = alone(&|d| rnea(&model, d, &base, &q, &v, &a).unwrap()).tau;
        let nle = alone(&|d| bias_forces(&model, d, &q, &v).unwrap()).nle;
        let g = alone(&|d| generalized_gravity(&model, d, &base, &q).unwrap()).g;
        // One workspace for all: no output overwrites another.
        let mut d = Data::new(&model);
        rnea(&model, &mut d, &base, &q, &v, &a).unwrap();
        bias_forces(&model, &mut d, &q, &v).unwrap();
        generalized_gravity(&model, &mut d, &base, &q).unwrap();
        aba(&model, &mut d, &base, &q, &v, tau.as_slice()).unwrap();
        crba(&model, &mut d, &q).unwrap();
        assert_eq!(d.tau, tau);
        assert_eq!(d.nle, nle);
        assert_eq!(d.g, g);
        assert_close("aba(rnea(a))", d.ddq.as_slice(), &a, 1e-9);
        // τ = M a + c + g.
        let m_a = &d.m * nalgebra::DVector::from_column_slice(&a);
        let sum: Vec<f64> = (0..nv).map(|i| m_a[i] + d.nle[i] + d.g[i]).collect();
        assert_close("tau = M a + nle + g", &sum, d.tau.as_slice(), 1e-10);
    }
}

#[test]
fn decoupled_quantities_of_another_model_are_refused() {
    let orbital = orbital_lwr4();
    let other = orbital_lwr4();
    let mut data = Data::new(&orbital);
    let mut lp_other = LpData::new(&other).unwrap();
    let tool = orbital.frame_id("tool").unwrap();
    let q = [0.1; 7];
    assert_eq!(
        decouple(&orbital, &mut data, &mut lp_other, &q, None, tool),
        Err(Error::DataMismatch)
    );
    assert_eq!(
        orbhls_core::lp::reduced_inertia(&orbital, &data, &mut lp_other),
        Err(Error::DataMismatch)
    );
    let mut lp = LpData::new(&orbital).unwrap();
    assert_eq!(lp.model_id(), orbital.id());
    decouple(&orbital, &mut data, &mut lp, &q, None, tool).unwrap();
}
