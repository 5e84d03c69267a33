//! Named frames and the ids that name them.

use crate::spatial::Se3;

/// The identity of a built [`Model`](crate::Model): every model that
/// [`ModelBuilder::build`](crate::ModelBuilder::build) or
/// [`ModelEditor::build`](crate::ModelEditor::build) returns gets a new one, and a clone keeps
/// it (a clone is the same model). A [`Data`](crate::Data) and a [`FrameId`] carry the id of
/// the model they were made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ModelId(u64);

impl ModelId {
    /// The id of a model still being built (never the id of a built model).
    pub(super) const UNBUILT: ModelId = ModelId(0);
    /// A new id, distinct from every id handed out before in this process.
    pub(super) fn fresh() -> Self {
        use std::sync::atomic::{AtomicU64, Ordering};
        static NEXT: AtomicU64 = AtomicU64::new(1);
        ModelId(NEXT.fetch_add(1, Ordering::Relaxed))
    }
}

/// A frame of one model: its index in [`Model::frames`](crate::Model::frames) and the id of
/// the model that names it.
///
/// Only the model gives them out ([`Model::frame_id`](crate::Model::frame_id),
/// [`Model::frame_ids`](crate::Model::frame_ids)); a function given the id of another model's
/// frame returns [`Error::ForeignFrame`](crate::Error::ForeignFrame).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId {
    index: usize,
    model: ModelId,
}

impl FrameId {
    pub(super) fn new(index: usize, model: ModelId) -> Self {
        Self { index, model }
    }
    /// The frame's index in [`Model::frames`](crate::Model::frames).
    #[inline]
    pub fn index(&self) -> usize {
        self.index
    }
    /// The id of the model that names the frame.
    #[inline]
    pub fn model_id(&self) -> ModelId {
        self.model
    }
}

/// A named frame rigidly attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The frame's name (a URDF link name, or a name given to the builder).
    pub name: String,
    /// The body it is attached to.
    pub body: usize,
    /// Its pose in the body frame.
    pub placement: Se3,
}
