//! The links of a robot as the scene draws them, read from its URDF: each link's visual and
//! collision geometry with its colour, its inertial, and the origins of its child links'
//! frames (the joints' origins) in its own frame.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use orbhls_core::Se3;

/// A URDF geometry (m).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Geometry {
    /// A box of these sides, centred on its origin.
    Box([f64; 3]),
    /// A cylinder along the `z` of its origin, centred on it.
    Cylinder { radius: f64, length: f64 },
    /// A capsule: a cylinder of `length` along `z` capped by half-spheres.
    Capsule { radius: f64, length: f64 },
    /// A sphere.
    Sphere(f64),
    /// A mesh by reference: its URL (see [`mesh_url`]) and scale.
    Mesh { url: String, scale: [f64; 3] },
}

/// One `<visual>` or `<collision>`: its origin in the link frame, geometry and colour
/// (`rgba`, a visual's material where it has one).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Shape {
    pub origin: Se3,
    pub geometry: Geometry,
    pub rgba: Option<[f64; 4]>,
}

/// A link's mass, the frame of its centre of mass (in the link frame) and its inertia about
/// the centre of mass in the axes of that frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Inertial {
    pub mass: f64,
    pub frame: Se3,
    pub inertia: Matrix3<f64>,
}

/// A link of the robot.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Link {
    pub name: String,
    pub visuals: Vec<Shape>,
    pub collisions: Vec<Shape>,
    pub inertial: Option<Inertial>,
    /// The origins of its child links' frames in its frame.
    pub children: Vec<Vector3<f64>>,
}

fn pose(p: &urdf_rs::Pose) -> Se3 {
    Se3::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

/// The URL of a mesh file named in a URDF at `dir`: a URL (`package://`, `file://`,
/// `https://`) as it is, a path as a `file://` URL of the absolute path (relative to `dir`).
pub(crate) fn mesh_url(filename: &str, dir: &Path) -> String {
    if filename.contains("://") {
        return filename.to_string();
    }
    let path = dir.join(filename);
    let path = std::path::absolute(&path).unwrap_or(path);
    format!("file://{}", path.display())
}

fn geometry(g: &urdf_rs::Geometry, dir: &Path) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box(size.0),
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere(*radius),
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            url: mesh_url(filename, dir),
            scale: scale.map_or([1.0; 3], |s| s.0),
        },
    }
}

/// A visual's colour: its material's, or that of the robot's material of the same name.
fn rgba(m: Option<&urdf_rs::Material>, robot: &urdf_rs::Robot) -> Option<[f64; 4]> {
    let m = m?;
    let named = || robot.materials.iter().find(|r| r.name == m.name);
    m.color
        .as_ref()
        .or_else(|| named().and_then(|r| r.color.as_ref()))
        .map(|c| c.rgba.0)
}

fn inertial(i: &urdf_rs::Inertial) -> Option<Inertial> {
    let t = &i.inertia;
    (i.mass.value > 0.0).then(|| Inertial {
        mass: i.mass.value,
        frame: pose(&i.origin),
        inertia: Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        ),
    })
}

/// The links of a parsed URDF whose meshes are named relative to `dir`, in file order.
pub(crate) fn of_robot(robot: &urdf_rs::Robot, dir: &Path) -> Vec<Link> {
    robot
        .links
        .iter()
        .map(|l| Link {
            name: l.name.clone(),
            visuals: l
                .visual
                .iter()
                .map(|v| Shape {
                    origin: pose(&v.origin),
                    geometry: geometry(&v.geometry, dir),
                    rgba: rgba(v.material.as_ref(), robot),
                })
                .collect(),
            collisions: l
                .collision
                .iter()
                .map(|c| Shape {
                    origin: pose(&c.origin),
                    geometry: geometry(&c.geometry, dir),
                    rgba: None,
                })
                .collect(),
            inertial: inertial(&l.inertial),
            children: robot
                .joints
                .iter()
                .filter(|j| j.parent.link == l.name)
                .map(|j| Vector3::from(j.origin.xyz.0))
                .collect(),
        })
        .collect()
}

/// The links of the URDF at `path`.
pub(crate) fn read(path: &Path) -> Result<Vec<Link>, String> {
    let robot = urdf_rs::read_file(path).map_err(|e| e.to_string())?;
    Ok(of_robot(&robot, path.parent().unwrap_or(Path::new("."))))
}
