//! `foxglove.FrameTransforms` of the HLS's orbital robot, the reference and the facility:
//! every body of each model under its prefix, and every other named frame of the model (the
//! links that fixed joints merge into their parent body, `link_0` on the spacecraft, the
//! `tool` on `link_7`) at its constant placement on its body, so that every URDF link has
//! its frame (the scene draws them, see [`super::scene`]).

use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3};
use orbhls_core::algorithms::forward_kinematics;
use orbhls_core::{Data, Model, Se3};

use crate::error::{Result, SimError};
use crate::log::messages::{quat, StepRecord};

fn entry(parent: String, child: String) -> FrameTransform {
    FrameTransform {
        timestamp: Some(Timestamp::MIN),
        parent_frame_id: parent,
        child_frame_id: child,
        translation: Some(Vector3::default()),
        rotation: Some(Quaternion::default()),
    }
}

fn set(e: &mut FrameTransform, g: &Se3) {
    e.translation = Some(Vector3 {
        x: g.trans.x,
        y: g.trans.y,
        z: g.trans.z,
    });
    let q = quat(g);
    e.rotation = Some(Quaternion {
        x: q.x,
        y: q.y,
        z: q.z,
        w: q.w,
    });
}

/// The inputs of the three trees for one period: each root's pose and joints.
pub(crate) struct Frames {
    t: f64,
    roots: [Se3; 3],
    q: [Vec<f64>; 3],
}

impl Frames {
    /// Those of the record: the HLS's and the reference's spacecraft and arm, the
    /// facility's vehicle (the identity on a fixed base) and joints.
    pub(crate) fn of(r: &StepRecord) -> Self {
        let facility_base = r.plant_base.map(|b| b.pose).unwrap_or_else(Se3::identity);
        Self {
            t: r.t,
            roots: [r.hls.g_b, r.reference.g_b, facility_base],
            q: [
                r.hls.q.as_slice().to_vec(),
                r.reference.q.as_slice().to_vec(),
                r.plant_q.to_vec(),
            ],
        }
    }
}

/// One kinematic tree under a prefix: its model, workspace and first entry index.
#[derive(Clone, Debug)]
struct Tree {
    model: Model,
    data: Data,
    first: usize,
}

/// The three trees and their entries, allocated once.
#[derive(Clone, Debug)]
pub struct TransformTree {
    trees: Vec<Tree>,
    message: FrameTransforms,
}

impl TransformTree {
    /// Trees for the HLS's orbital robot and the reference (both `orbital`) and the facility.
    pub fn new(orbital: &Model, facility: &Model) -> Self {
        let mut t = Self {
            trees: Vec::new(),
            message: FrameTransforms::default(),
        };
        for (prefix, m) in [
            ("hls", orbital),
            ("reference", orbital),
            ("facility", facility),
        ] {
            t.add(prefix, m);
        }
        t
    }

    fn add(&mut self, prefix: &str, m: &Model) {
        let entries = &mut self.message.transforms;
        let first = entries.len();
        let name = |i: usize| format!("{prefix}/{}", m.body_names()[i]);
        entries.push(entry("world".into(), name(0)));
        for i in 1..m.nbodies() {
            entries.push(entry(name(m.parents()[i]), name(i)));
        }
        // The other frames: constant, set once.
        for f in m.frames() {
            if f.name != m.body_names()[f.body] {
                let mut e = entry(name(f.body), format!("{prefix}/{}", f.name));
                set(&mut e, &f.placement);
                entries.push(e);
            }
        }
        self.trees.push(Tree {
            model: m.clone(),
            data: Data::new(m),
            first,
        });
    }

    /// Updates every entry from the period's roots and joints.
    pub(crate) fn update(&mut self, f: &Frames) -> Result<()> {
        for (i, tree) in self.trees.iter_mut().enumerate() {
            forward_kinematics(&tree.model, &mut tree.data, &f.q[i])
                .map_err(|e| SimError::core(f.t, e))?;
            let entries = &mut self.message.transforms;
            set(&mut entries[tree.first], &f.roots[i]);
            for b in 1..tree.model.nbodies() {
                set(&mut entries[tree.first + b], &tree.data.li_m_i[b]);
            }
        }
        Ok(())
    }

    /// The message stamped `t_ns` (its time stamps saturate past the year 2106).
    pub(crate) fn message(&mut self, t_ns: u64) -> &FrameTransforms {
        let ts = u32::try_from(t_ns / 1_000_000_000)
            .ok()
            .and_then(|sec| Timestamp::new_checked(sec, (t_ns % 1_000_000_000) as u32))
            .unwrap_or(Timestamp::MAX);
        for e in self.message.transforms.iter_mut() {
            e.timestamp = Some(ts);
        }
        &self.message
    }

    /// Number of transforms per message.
    pub fn len(&self) -> usize {
        self.message.transforms.len()
    }

    /// True when there is no transform.
    pub fn is_empty(&self) -> bool {
        self.message.transforms.is_empty()
    }
}
