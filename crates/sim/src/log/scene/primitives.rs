//! Foxglove primitives of the scene's shapes: URDF geometries, capsules (a cylinder and two
//! spheres: Foxglove has no capsule) and the box of a body's inertia.

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, ModelPrimitive, Pose, Quaternion, SceneEntity,
    SpherePrimitive, Vector3 as FoxVector3,
};
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, UnitQuaternion, Vector3};
use orbhls_core::Se3;

use super::links::{Geometry, Inertial, Shape};

/// A Foxglove pose of `g`.
pub(crate) fn pose(g: &Se3) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(g.rot));
    Pose {
        position: Some(vector(&g.trans)),
        orientation: Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }),
    }
}

fn vector(v: &Vector3<f64>) -> FoxVector3 {
    FoxVector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

/// A colour from `[r, g, b, a]`.
pub(crate) fn color(c: [f64; 4]) -> Color {
    Color {
        r: c[0],
        g: c[1],
        b: c[2],
        a: c[3],
    }
}

fn sphere(entity: &mut SceneEntity, at: &Se3, diameter: f64, c: [f64; 4]) {
    entity.spheres.push(SpherePrimitive {
        pose: Some(pose(at)),
        size: Some(vector(&Vector3::repeat(diameter))),
        color: Some(color(c)),
    });
}

fn cylinder(entity: &mut SceneEntity, at: &Se3, diameter: f64, length: f64, c: [f64; 4]) {
    entity.cylinders.push(CylinderPrimitive {
        pose: Some(pose(at)),
        size: Some(vector(&Vector3::new(diameter, diameter, length))),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(color(c)),
    });
}

/// A sphere of `radius` at the point `p`.
pub(crate) fn ball(entity: &mut SceneEntity, p: &Vector3<f64>, radius: f64, c: [f64; 4]) {
    sphere(entity, &Se3::from_translation(*p), 2.0 * radius, c);
}

/// The rotation taking `z` to the unit vector `d` (about `x` by π for `-z`).
pub(crate) fn z_to(d: &Vector3<f64>) -> Matrix3<f64> {
    Rotation3::rotation_between(&Vector3::z(), d)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
        .into_inner()
}

/// A capsule of `radius` from `a` to `b`: a cylinder between the two points and a sphere at
/// each end (the spheres alone where the points coincide).
pub(crate) fn capsule(
    entity: &mut SceneEntity,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    radius: f64,
    c: [f64; 4],
) {
    let d = b - a;
    let length = d.norm();
    if length > 1e-9 {
        let at = Se3::new(z_to(&(d / length)), (a + b) / 2.0);
        cylinder(entity, &at, 2.0 * radius, length, c);
    }
    ball(entity, a, radius, c);
    if length > 1e-9 {
        ball(entity, b, radius, c);
    }
}

/// The primitives of a URDF shape, coloured `c` (its own colour where it has one and
/// `own_color`); a mesh is a `ModelPrimitive` by URL, its colour overriding the file's
/// where `override_mesh`.
pub(crate) fn shape(
    entity: &mut SceneEntity,
    s: &Shape,
    c: [f64; 4],
    own_color: bool,
    override_mesh: bool,
) {
    let c = match (own_color, s.rgba) {
        (true, Some(own)) => own,
        _ => c,
    };
    let at = &s.origin;
    match &s.geometry {
        Geometry::Box(size) => entity.cubes.push(CubePrimitive {
            pose: Some(pose(at)),
            size: Some(vector(&Vector3::from(*size))),
            color: Some(color(c)),
        }),
        Geometry::Cylinder { radius, length } => cylinder(entity, at, 2.0 * radius, *length, c),
        Geometry::Sphere(radius) => sphere(entity, at, 2.0 * radius, c),
        Geometry::Capsule { radius, length } => {
            let half = at.rot * Vector3::new(0.0, 0.0, length / 2.0);
            capsule(entity, &(at.trans - half), &(at.trans + half), *radius, c);
        }
        Geometry::Mesh { url, scale } => entity.models.push(ModelPrimitive {
            pose: Some(pose(at)),
            scale: Some(vector(&Vector3::from(*scale))),
            color: Some(color(c)),
            override_color: override_mesh || s.rgba.is_some(),
            url: url.clone(),
            media_type: String::new(),
            data: Default::default(),
        }),
    }
}

/// The box of uniform density with the body's mass and principal inertias, centred on its
/// centre of mass along its principal axes: sides `a_i = sqrt(6 (I_j + I_k - I_i) / m)`
/// (zero where the inertias break the triangle inequality).
pub(crate) fn inertia_box(i: &Inertial) -> (Se3, [f64; 3]) {
    let eig = SymmetricEigen::new(i.inertia);
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.set_column(2, &(-axes.column(2)));
    }
    let p = eig.eigenvalues;
    let side = |k: usize| {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        (6.0 * (p[a] + p[b] - p[k]) / i.mass).max(0.0).sqrt()
    };
    let frame = i.frame.compose(&Se3::new(axes, Vector3::zeros()));
    (frame, [side(0), side(1), side(2)])
}

/// The box of [`inertia_box`] in `entity`.
pub(crate) fn body_box(entity: &mut SceneEntity, i: &Inertial, c: [f64; 4]) {
    let (frame, size) = inertia_box(i);
    entity.cubes.push(CubePrimitive {
        pose: Some(pose(&frame)),
        size: Some(vector(&Vector3::from(size))),
        color: Some(color(c)),
    });
}
