//! `foxglove.FrameTransforms` of the HLS's orbital robot, the reference and the facility.

use orbhls_core::algorithms::forward_kinematics;
use orbhls_core::{Data, Model, Se3};
use serde::Serialize;

use crate::error::{Result, SimError};
use crate::log::messages::{quat, Quat, StepRecord};

#[derive(Clone, Copy, Debug, Default, Serialize)]
struct Time {
    sec: u64,
    nsec: u64,
}

#[derive(Clone, Copy, Debug, Default, Serialize)]
struct Vector3 {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Clone, Debug, Serialize)]
struct Entry {
    timestamp: Time,
    parent_frame_id: String,
    child_frame_id: String,
    translation: Vector3,
    rotation: Quat,
}

impl Entry {
    fn new(parent: String, child: String) -> Self {
        Self {
            timestamp: Time::default(),
            parent_frame_id: parent,
            child_frame_id: child,
            translation: Vector3::default(),
            rotation: Quat::default(),
        }
    }
    fn set(&mut self, g: &Se3) {
        self.translation = Vector3 {
            x: g.trans.x,
            y: g.trans.y,
            z: g.trans.z,
        };
        self.rotation = quat(g);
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
    entries: Vec<Entry>,
}

/// The message: borrows the entries.
#[derive(Serialize)]
pub struct Message<'a> {
    transforms: &'a [Entry],
}

impl TransformTree {
    /// Trees for the HLS's orbital robot and the reference (both `orbital`) and the facility.
    pub fn new(orbital: &Model, facility: &Model) -> Self {
        let mut t = Self {
            trees: Vec::new(),
            entries: Vec::new(),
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
        let first = self.entries.len();
        let name = |i: usize| format!("{prefix}/{}", m.body_names()[i]);
        self.entries.push(Entry::new("world".into(), name(0)));
        for i in 1..m.nbodies() {
            self.entries.push(Entry::new(name(m.parents()[i]), name(i)));
        }
        self.trees.push(Tree {
            model: m.clone(),
            data: Data::new(m),
            first,
        });
    }

    /// Updates every entry from the record.
    pub fn update(&mut self, r: &StepRecord) -> Result<()> {
        let facility_base = r.plant_base.map(|b| b.pose).unwrap_or_else(Se3::identity);
        let inputs: [(&Se3, &[f64]); 3] = [
            (&r.hls.g_b, r.hls.q.as_slice()),
            (&r.reference.g_b, r.reference.q.as_slice()),
            (&facility_base, r.plant_q),
        ];
        for (tree, (base, q)) in self.trees.iter_mut().zip(inputs) {
            forward_kinematics(&tree.model, &mut tree.data, q)
                .map_err(|e| SimError::core(r.t, e))?;
            self.entries[tree.first].set(base);
            for i in 1..tree.model.nbodies() {
                self.entries[tree.first + i].set(&tree.data.li_m_i[i]);
            }
        }
        Ok(())
    }

    /// The message stamped `t_ns`.
    pub fn message(&mut self, t_ns: u64) -> Message<'_> {
        let ts = Time {
            sec: t_ns / 1_000_000_000,
            nsec: t_ns % 1_000_000_000,
        };
        for e in self.entries.iter_mut() {
            e.timestamp = ts;
        }
        Message {
            transforms: &self.entries,
        }
    }

    /// Number of transforms per message.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when there is no transform.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
