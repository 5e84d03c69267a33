//! Named frames and their indices.

use crate::spatial::Se3;

/// Index of a named frame in [`Model::frames`](crate::Model::frames).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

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
