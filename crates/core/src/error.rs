//! Typed errors of the core: [`ModelError`] for building and editing a model (URDF loading,
//! the builder and the editor, name look-ups), [`Error`](enum@Error) for the algorithms and the
//! control steps.

use thiserror::Error;

use crate::model::JointStructureMismatch;

/// Errors of model construction: URDF loading, [`ModelBuilder`](crate::ModelBuilder),
/// [`ModelEditor`](crate::ModelEditor), [`OrbitalBuilder`](crate::model::OrbitalBuilder) and
/// the look-up of names in a model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The URDF file could not be read or parsed.
    #[error("cannot read URDF {path}: {reason}")]
    UrdfRead {
        /// The file.
        path: String,
        /// What the parser said.
        reason: String,
    },
    /// A movable joint with a `<mimic>` element: its coordinate would be tied to another
    /// joint's, which the model (one independent coordinate per joint) cannot represent.
    #[error("joint '{joint}': mimic joints are not supported (it mimics '{mimicked}', so its coordinate is not independent): make it fixed, or remove its <mimic> element to give it a coordinate of its own")]
    MimicJoint {
        /// The mimic joint's name.
        joint: String,
        /// The joint it mimics.
        mimicked: String,
    },
    /// A joint with several degrees of freedom (floating, planar, spherical) between two
    /// links of the tree.
    #[error("joint '{joint}': unsupported joint type '{kind}' inside the tree: {reason}")]
    MultiDofJoint {
        /// The joint's name.
        joint: String,
        /// The URDF type.
        kind: &'static str,
        /// Why it is refused.
        reason: &'static str,
    },
    /// A xacro file (URDF macros), which must be expanded into URDF before loading.
    #[error("{path} is a xacro file: expand it first with `{command}`")]
    XacroFile {
        /// The file (`<string>` for URDF text).
        path: String,
        /// The command that expands it.
        command: String,
    },
    /// A floating root body without mass, even with every link fixed to it merged in.
    #[error("link '{link}': the floating body has no mass after merging the links fixed to it (give it, or a link fixed to it, an <inertial>, or load the model with a fixed base)")]
    MasslessFloatingBody {
        /// The root link's name.
        link: String,
    },
    /// A joint that moves no mass: its body and every body after it are massless, so its
    /// acceleration is undetermined (the joint-space inertia is singular).
    #[error("joint '{joint}': moves no mass (link '{link}', the links fixed to it and every link after it are massless); give one of them an <inertial> or make the joint fixed")]
    MasslessSubtree {
        /// The joint's name.
        joint: String,
        /// The link it moves.
        link: String,
    },
    /// A joint whose subtree has mass but no inertia about (or along) its axis at `q = 0`:
    /// mass on a revolute joint's axis with no moment about it.
    #[error("joint '{joint}': moves no inertia about its axis at q = 0 (link '{link}' and the links after it have their mass on the axis and no moment about it); its acceleration is undetermined")]
    SingularJoint {
        /// The joint's name.
        joint: String,
        /// The link it moves.
        link: String,
    },
    /// The links and joints do not form a single tree.
    #[error("kinematic structure is not a tree: {0}")]
    NotATree(String),
    /// Missing or non-physical inertia.
    #[error("link '{link}': invalid inertia: {reason}")]
    InvalidInertia {
        /// The link's name.
        link: String,
        /// Which condition fails.
        reason: String,
    },
    /// A joint axis of zero (or non-finite) length.
    #[error("joint '{joint}': axis must be a finite non-zero vector")]
    InvalidAxis {
        /// The joint's name.
        joint: String,
    },
    /// A NaN or infinite number in a model description.
    #[error("{element} '{name}': non-finite number in {field}")]
    NonFiniteModel {
        /// "link", "joint" or "model".
        element: &'static str,
        /// Its name.
        name: String,
        /// Which field.
        field: &'static str,
    },
    /// Inconsistent joint limits.
    #[error("joint '{joint}': invalid limits: {reason}")]
    InvalidLimits {
        /// The joint's name.
        joint: String,
        /// Which condition fails.
        reason: String,
    },
    /// A name used twice.
    #[error("duplicate name '{0}'")]
    DuplicateName(String),
    /// A name that the model does not know.
    #[error("unknown {kind} '{name}'")]
    UnknownName {
        /// "frame", "joint" or "link".
        kind: &'static str,
        /// The name asked for.
        name: String,
    },
    /// A body or joint index that the model does not have (or, for a joint placement, the
    /// root, which has no joint).
    #[error("{kind} index {index} is out of range (the model has {count})")]
    IndexOutOfRange {
        /// "body", "joint" or "moving body".
        kind: &'static str,
        /// The index given.
        index: usize,
        /// How many the model has.
        count: usize,
    },
    /// A spacecraft mass property or the arm's mount pose of an
    /// [`OrbitalBuilder`](crate::model::OrbitalBuilder) that is not physical.
    #[error("spacecraft {field}: {reason}")]
    InvalidSpacecraft {
        /// "mass", "com", "inertia" or "mount".
        field: &'static str,
        /// Which condition fails.
        reason: String,
    },
}

/// Result with [`ModelError`].
pub type ModelResult<T> = std::result::Result<T, ModelError>;

/// Errors of the algorithms and the control steps (and, through [`Error::Model`], of the
/// models they are built on).
///
/// Errors on the control path carry only `&'static str` and numbers, so returning one never
/// allocates.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// The facility arm does not have the orbital arm's joint structure (same joints, tree,
    /// kinds and axes; see [`crate::model::joint_structure`]), which Theorem 1's joint-space
    /// map needs: found when an HLS is built.
    #[error("{what}: not the orbital arm's joint structure: {mismatch}")]
    JointStructure {
        /// The facility.
        what: &'static str,
        /// How the joints differ (boxed: it names joints, and it keeps the error small).
        mismatch: Box<JointStructureMismatch>,
    },
    /// Building or editing a model, or looking up one of its names, failed (an HLS or
    /// supervisor constructor looks up frames).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A frame index that the model does not have.
    #[error("frame index {0} is out of range")]
    FrameIndex(usize),
    /// A frame id of another model.
    #[error("frame id {0} belongs to another model")]
    ForeignFrame(usize),
    /// A workspace allocated for another model (`Data::new(&model)` makes one per model).
    #[error("the data was allocated for another model")]
    DataMismatch,
    /// An input of the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        /// The argument.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A NaN or infinite input.
    #[error("{what}: non-finite value at index {index}")]
    NonFinite {
        /// The argument.
        what: &'static str,
        /// The first offending index.
        index: usize,
    },
    /// A matrix that should be positive definite is not (numerically).
    #[error("{0} is not positive definite")]
    NotPositiveDefinite(&'static str),
    /// The operation needs a floating-base model.
    #[error("{0} needs a floating-base model")]
    NeedsFloatingBase(&'static str),
    /// The operation needs a fixed-base model.
    #[error("{0} needs a fixed-base model")]
    NeedsFixedBase(&'static str),
    /// A parameter out of its valid range.
    #[error("{what} = {value}: {reason}")]
    OutOfRange {
        /// The parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A measured joint position outside its limits by more than the tolerance.
    #[error("q[{index}] = {value}: outside the joint limits [{lower}, {upper}] by more than the tolerance")]
    JointLimit {
        /// The joint's index in `q`.
        index: usize,
        /// The measured value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// An input that this modality needs was not given.
    #[error("missing input: {0}")]
    Missing(&'static str),
    /// Two models that must match do not.
    #[error("models do not match: {0}")]
    ModelMismatch(&'static str),
    /// The safety supervisor refused to clear its fault: the condition still holds.
    #[error("cannot clear the safety fault: {quantity} [{index}] = {value} is still beyond its limit {limit}")]
    SafetyFaultPersists {
        /// The quantity (its description).
        quantity: &'static str,
        /// Its index (0 where none).
        index: usize,
        /// Its current value.
        value: f64,
        /// The limit it crosses (NaN where none).
        limit: f64,
    },
    /// The safety supervisor has latched a fault: only the safe command is given until it is
    /// cleared.
    #[error("the safety supervisor has latched a fault on the {0}")]
    SafetyLatched(&'static str),
}

/// Result with the core's [`Error`](enum@Error).
pub type Result<T> = std::result::Result<T, Error>;
