//! The contact model is passive: the normal force never pulls, and a body bouncing or sliding
//! on the client loses energy. A 2 kg point dropped at 0.5 m/s on the plane is integrated with
//! RK4 at 10 µs; its mechanical energy `½ m v² + ½ k δ²` may only decrease, to RK4 accuracy
//! (1e-9 relative per step).

use orbhls_core::spatial::Vec3;
use orbhls_core::{Motion, Se3};
use orbhls_sim::contact::{ContactModel, Structure};

const M: f64 = 2.0;

fn model(friction: f64) -> ContactModel {
    ContactModel {
        stiffness: 5000.0,
        damping: 40.0,
        friction,
        slip_velocity: 1e-3,
        point: Vec3::zeros(),
    }
}

fn plane() -> Structure {
    Structure::Plane {
        point: Vec3::zeros(),
        normal: Vec3::z(),
    }
}

/// Acceleration of the point mass at position `x`, velocity `v`.
fn accel(c: &ContactModel, x: &Vec3, v: &Vec3) -> (Vec3, f64) {
    let (w, s) = c.wrench(
        &plane(),
        &Se3::from_translation(*x),
        &Motion::new(*v, Vec3::zeros()),
    );
    (w.lin / M, s.normal_force)
}

/// RK4 step of the point mass; returns the smallest normal force seen in the stages.
fn step(c: &ContactModel, x: &mut Vec3, v: &mut Vec3, h: f64) -> f64 {
    let (a1, f1) = accel(c, x, v);
    let (a2, f2) = accel(c, &(*x + *v * (h / 2.0)), &(*v + a1 * (h / 2.0)));
    let v2 = *v + a1 * (h / 2.0);
    let (a3, f3) = accel(c, &(*x + v2 * (h / 2.0)), &(*v + a2 * (h / 2.0)));
    let v3 = *v + a2 * (h / 2.0);
    let (a4, f4) = accel(c, &(*x + v3 * h), &(*v + a3 * h));
    let v4 = *v + a3 * h;
    *x += (*v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
    *v += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
    f1.min(f2).min(f3).min(f4)
}

fn energy(c: &ContactModel, x: &Vec3, v: &Vec3) -> f64 {
    let depth = plane().penetration(x).map_or(0.0, |(d, _)| d);
    0.5 * M * v.norm_squared() + 0.5 * c.stiffness * depth * depth
}

#[test]
fn bounce_never_pulls_and_dissipates() {
    let c = model(0.0);
    let (mut x, mut v) = (Vec3::new(0.0, 0.0, 0.01), Vec3::new(0.0, 0.0, -0.5));
    let e0 = energy(&c, &x, &v);
    let mut e_prev = e0;
    let mut touched = false;
    for _ in 0..20_000 {
        let f_min = step(&c, &mut x, &mut v, 1e-5);
        assert!(f_min >= 0.0, "the normal force pulled: {f_min}");
        let e = energy(&c, &x, &v);
        assert!(e <= e_prev * (1.0 + 1e-9), "energy grew: {e_prev} -> {e}");
        e_prev = e;
        touched |= x.z < 0.0;
    }
    assert!(touched, "the point must hit the plane");
    assert!(x.z > 0.0 && v.z > 0.0, "it must bounce back");
    assert!(
        v.z < 0.5 && e_prev < 0.9 * e0,
        "the bounce loses energy: {} of {e0}",
        e_prev
    );
}

#[test]
fn sliding_contact_loses_energy_to_friction() {
    let (c, c0) = (model(0.4), model(0.0));
    let run = |c: &ContactModel| {
        // Resting 2 mm deep (pressed by an external 10 N the test does not model) and sliding.
        let (mut x, mut v) = (Vec3::new(0.0, 0.0, -0.002), Vec3::new(0.3, 0.0, 0.0));
        for _ in 0..2000 {
            step(c, &mut x, &mut v, 1e-5);
        }
        v.x
    };
    let (vf, v0) = (run(&c), run(&c0));
    assert!(
        (v0 - 0.3).abs() < 1e-9,
        "without friction the slide keeps its speed ({v0})"
    );
    assert!(vf < 0.3 - 0.01, "friction slows the slide ({vf})");
}
