//! The entities of one robot: one per URDF link, with the link's id and attached to its frame
//! `PREFIX/LINK` of `/tf` (`frame_locked`). A link is drawn by its visual geometry; one
//! without by its collision geometry (translucent); one with neither by capsules from its
//! frame's origin to those of its child links (a sphere at its origin where it has none).
//! The spacecraft (`box_link`, the orbital robot's root) without geometry is also drawn as
//! the box of its inertia ([`primitives::inertia_box`]).

use foxglove::messages::SceneEntity;
use nalgebra::Vector3;

use super::links::Link;
use super::primitives;

/// How one robot is drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Style {
    /// The colour of the links (and of the meshes where `override_mesh`).
    pub color: [f64; 4],
    /// The colour of the spacecraft's box.
    pub body: [f64; 4],
    /// The radius of the capsules between link frames (m).
    pub radius: f64,
    /// Whether the URDF's materials colour its visuals (else `color` does).
    pub own_colors: bool,
    /// Whether `color` overrides the meshes' own colours.
    pub override_mesh: bool,
}

/// An entity attached to `frame`, with no primitives yet.
pub(crate) fn entity(id: String, frame: String) -> SceneEntity {
    SceneEntity {
        frame_id: frame,
        id,
        frame_locked: true,
        ..Default::default()
    }
}

/// Appends the entities of `links` under `prefix` to `out`.
pub(crate) fn entities(
    prefix: &str,
    links: &[Link],
    box_link: Option<&str>,
    style: &Style,
    out: &mut Vec<SceneEntity>,
) {
    for l in links {
        let name = format!("{prefix}/{}", l.name);
        let mut e = entity(name.clone(), name);
        if !l.visuals.is_empty() {
            for s in &l.visuals {
                primitives::shape(
                    &mut e,
                    s,
                    style.color,
                    style.own_colors,
                    style.override_mesh,
                );
            }
        } else if !l.collisions.is_empty() {
            let mut c = style.color;
            c[3] *= 0.5;
            for s in &l.collisions {
                primitives::shape(&mut e, s, c, false, true);
            }
        } else {
            let origin = Vector3::zeros();
            for child in &l.children {
                primitives::capsule(&mut e, &origin, child, style.radius, style.color);
            }
            if l.children.is_empty() {
                primitives::ball(&mut e, &origin, style.radius, style.color);
            }
            if let (Some(i), true) = (&l.inertial, box_link == Some(l.name.as_str())) {
                primitives::body_box(&mut e, i, style.body);
            }
        }
        out.push(e);
    }
}
