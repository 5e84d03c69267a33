//! URDF → [`Model`], with checks that name the offending link or joint.
//!
//! Revolute, continuous, prismatic and fixed joints are supported, about any axis. Fixed
//! joints are merged into their parent body and their child link kept as a named frame.
//! Bodies are ordered depth-first from the root, children in the order of the file.

use std::collections::HashMap;
use std::path::Path;

use crate::error::{ModelError, ModelResult};
use crate::model::{JointKind, JointLimits, Model, ModelBuilder, Root};
use crate::spatial::{Inertia, Mat3, Se3, Vec3};

/// Loads a URDF file. `root` chooses a fixed base or a floating (SE(3)) root link.
pub fn model_from_urdf_file(path: impl AsRef<Path>, root: Root) -> ModelResult<Model> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::UrdfRead {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    model_from_urdf_str(&text, root).map_err(|e| match e {
        ModelError::UrdfRead { reason, .. } => ModelError::UrdfRead {
            path: path.display().to_string(),
            reason,
        },
        other => other,
    })
}

/// Loads a URDF from its XML text.
pub fn model_from_urdf_str(xml: &str, root: Root) -> ModelResult<Model> {
    let robot = urdf_rs::read_from_string(xml).map_err(|e| ModelError::UrdfRead {
        path: "<string>".into(),
        reason: e.to_string(),
    })?;
    build(&robot, root)
}

fn build(robot: &urdf_rs::Robot, root: Root) -> ModelResult<Model> {
    let links: HashMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    if links.len() != robot.links.len() {
        let dup = robot
            .links
            .iter()
            .find(|l| robot.links.iter().filter(|m| m.name == l.name).count() > 1);
        return Err(ModelError::DuplicateName(
            dup.map(|l| l.name.clone()).unwrap_or_default(),
        ));
    }
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        for end in [&j.parent.link, &j.child.link] {
            if !links.contains_key(end.as_str()) {
                return Err(ModelError::NotATree(format!(
                    "joint '{}' names unknown link '{}'",
                    j.name, end
                )));
            }
        }
        if let Some(p) = parent_of.insert(&j.child.link, &j.parent.link) {
            return Err(ModelError::NotATree(format!(
                "link '{}' has two parents ('{}' and '{}')",
                j.child.link, p, j.parent.link
            )));
        }
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !parent_of.contains_key(n))
        .collect();
    let root_link = match roots.as_slice() {
        [one] => *one,
        [] => {
            return Err(ModelError::NotATree(
                "no root link (the joints form a cycle)".into(),
            ))
        }
        many => {
            return Err(ModelError::NotATree(format!(
                "several root links: {}",
                many.join(", ")
            )))
        }
    };
    let mut b = ModelBuilder::new(
        &robot.name,
        root_link,
        root,
        link_inertia(links[root_link])?,
    )?;
    // Depth-first from the root, children in file order.
    let mut stack = vec![root_link];
    let mut visited = 1usize;
    while let Some(parent) = stack.pop() {
        let children: Vec<&urdf_rs::Joint> = robot
            .joints
            .iter()
            .filter(|j| j.parent.link == parent)
            .collect();
        for j in children.iter().rev() {
            stack.push(&j.child.link);
        }
        for j in children {
            add_joint(&mut b, j, links[j.child.link.as_str()])?;
            visited += 1;
        }
    }
    if visited != robot.links.len() {
        return Err(ModelError::NotATree(
            "some links are not reachable from the root (a cycle)".into(),
        ));
    }
    b.build()
}

fn add_joint(b: &mut ModelBuilder, j: &urdf_rs::Joint, child: &urdf_rs::Link) -> ModelResult<()> {
    let origin = pose(&j.origin);
    let inertia = link_inertia(child)?;
    let axis = Vec3::from(j.axis.xyz.0);
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            JointKind::Revolute { axis }
        }
        urdf_rs::JointType::Prismatic => JointKind::Prismatic { axis },
        urdf_rs::JointType::Fixed => {
            b.add_fixed(&j.parent.link, &j.name, origin, &child.name, inertia)?;
            return Ok(());
        }
        ref other => {
            return Err(ModelError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            })
        }
    };
    let limits = limits(j);
    b.add_joint(
        &j.parent.link,
        &j.name,
        kind,
        origin,
        &child.name,
        inertia,
        limits,
    )?;
    Ok(())
}

fn limits(j: &urdf_rs::Joint) -> JointLimits {
    let l = &j.limit;
    let positive_or_inf = |x: f64| if x > 0.0 { x } else { f64::INFINITY };
    let unbounded =
        j.joint_type == urdf_rs::JointType::Continuous || (l.lower == 0.0 && l.upper == 0.0);
    JointLimits {
        lower: if unbounded {
            f64::NEG_INFINITY
        } else {
            l.lower
        },
        upper: if unbounded { f64::INFINITY } else { l.upper },
        velocity: positive_or_inf(l.velocity),
        effort: positive_or_inf(l.effort),
    }
}

fn pose(p: &urdf_rs::Pose) -> Se3 {
    Se3::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

/// The link's inertia in the link frame (URDF gives it about the centre of mass, in the
/// `<inertial><origin>` frame).
fn link_inertia(l: &urdf_rs::Link) -> ModelResult<Inertia> {
    let i = &l.inertial;
    let t = &i.inertia;
    let ic = Mat3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let m = i.mass.value;
    if !(m.is_finite() && ic.iter().all(|x| x.is_finite())) {
        return Err(ModelError::NonFiniteModel {
            element: "link",
            name: l.name.clone(),
            field: "inertial",
        });
    }
    let frame = pose(&i.origin);
    if !frame.is_finite() {
        return Err(ModelError::NonFiniteModel {
            element: "link",
            name: l.name.clone(),
            field: "inertial origin",
        });
    }
    if m < 0.0 {
        return Err(ModelError::InvalidInertia {
            link: l.name.clone(),
            reason: "negative mass".into(),
        });
    }
    if m == 0.0 {
        if ic.norm() > 0.0 {
            return Err(ModelError::InvalidInertia {
                link: l.name.clone(),
                reason: "zero mass with a non-zero inertia tensor".into(),
            });
        }
        return Ok(Inertia::zero());
    }
    let at_com = Inertia::from_com(m, Vec3::zeros(), ic);
    crate::model::check_inertia(&l.name, &at_com, true)?;
    Ok(at_com.transformed(&frame))
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>"#;

    fn two_links(joint_type: &str, extra: &str) -> String {
        format!(
            r#"<robot name="r"><link name="a">{LINK}</link><link name="b">{LINK}</link>
            <joint name="j" type="{joint_type}"><parent link="a"/><child link="b"/>{extra}
            <limit lower="-1" upper="1" effort="10" velocity="2"/></joint></robot>"#
        )
    }

    #[test]
    fn errors_name_the_offender() {
        let e = model_from_urdf_str(&two_links("planar", ""), Root::Fixed).unwrap_err();
        assert_eq!(
            e,
            ModelError::UnsupportedJoint {
                joint: "j".into(),
                kind: "planar".into()
            }
        );
        let e = model_from_urdf_str(
            &two_links("revolute", r#"<axis xyz="0 0 0"/>"#),
            Root::Fixed,
        )
        .unwrap_err();
        assert_eq!(e, ModelError::InvalidAxis { joint: "j".into() });
        let nan = two_links("revolute", r#"<origin xyz="0 NaN 0"/>"#);
        assert!(matches!(
            model_from_urdf_str(&nan, Root::Fixed).unwrap_err(),
            ModelError::NonFiniteModel { .. }
        ));
        let neg =
            two_links("revolute", "").replacen(r#"<mass value="1"/>"#, r#"<mass value="-1"/>"#, 2);
        assert!(matches!(
            model_from_urdf_str(&neg, Root::Fixed).unwrap_err(),
            ModelError::InvalidInertia { .. }
        ));
        let e = model_from_urdf_file("/nonexistent/robot.urdf", Root::Fixed).unwrap_err();
        assert!(matches!(e, ModelError::UrdfRead { .. }));
        assert!(matches!(
            model_from_urdf_str("<robot", Root::Fixed).unwrap_err(),
            ModelError::UrdfRead { .. }
        ));
    }

    #[test]
    fn cycles_and_several_roots_are_rejected() {
        let cyc = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
            <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
        assert!(matches!(
            model_from_urdf_str(cyc, Root::Fixed).unwrap_err(),
            ModelError::NotATree(_)
        ));
        let two = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
        assert!(
            matches!(model_from_urdf_str(two, Root::Fixed).unwrap_err(), ModelError::NotATree(m) if m.contains("several"))
        );
    }

    #[test]
    fn limits_are_kept() {
        let m = model_from_urdf_str(
            &two_links("revolute", r#"<axis xyz="0 1 0"/>"#),
            Root::Fixed,
        )
        .unwrap();
        assert_eq!(
            m.limits()[0],
            JointLimits {
                lower: -1.0,
                upper: 1.0,
                velocity: 2.0,
                effort: 10.0
            }
        );
        let c = model_from_urdf_str(&two_links("continuous", ""), Root::Floating).unwrap();
        assert_eq!(c.limits()[0].upper, f64::INFINITY);
        assert_eq!(c.nv(), 7);
    }
}
