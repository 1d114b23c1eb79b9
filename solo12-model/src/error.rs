//! The crate's error type: bad input, reported before any computation.

use std::path::PathBuf;

use centroidal_dynamics::InputError;

/// Everything that can be wrong with a model description or with an algorithm's input.
///
/// The algorithms of this crate are direct (non-iterative): for valid input they produce a
/// result, and every result they return is finite. Finite input whose result overflows `f64`
/// (a velocity of 1e160, a prismatic joint at 1e308) is reported as
/// [`ModelError::NonFiniteResult`], never returned as NaN or infinity.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The URDF file could not be read.
    #[error("cannot read URDF file {path:?}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The text is not well-formed URDF XML (truncated, unbalanced tags, bad numbers, missing attributes).
    #[error("malformed URDF: {message}")]
    Xml {
        /// The parser's message.
        message: String,
    },
    /// A joint has a type that the URDF specification does not define.
    #[error("unknown joint type in URDF: {message}")]
    UnknownJointType {
        /// The parser's message, naming the type.
        message: String,
    },
    /// A joint type that the URDF defines but this crate does not model (floating, planar, spherical).
    #[error(
        "joint `{joint}` has unsupported type `{kind}` (supported: revolute, continuous, prismatic, fixed)"
    )]
    UnsupportedJointType {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// The robot has no links.
    #[error("the URDF has no links")]
    NoLinks,
    /// Two links share a name.
    #[error("duplicate link name `{name}`")]
    DuplicateLink {
        /// The name.
        name: String,
    },
    /// Two joints share a name.
    #[error("duplicate joint name `{name}`")]
    DuplicateJoint {
        /// The name.
        name: String,
    },
    /// A joint refers to a link that does not exist.
    #[error("joint `{joint}` refers to missing link `{link}`")]
    MissingLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of more than one joint.
    #[error("link `{link}` is the child of several joints (`{first}` and `{second}`)")]
    MultipleParents {
        /// The link.
        link: String,
        /// One parent joint.
        first: String,
        /// Another parent joint.
        second: String,
    },
    /// A joint is its own parent's child.
    #[error("joint `{joint}` connects link `{link}` to itself")]
    SelfLoop {
        /// The joint.
        joint: String,
        /// The link.
        link: String,
    },
    /// More than one link has no parent joint.
    #[error("the URDF has several root links: {roots:?}")]
    MultipleRoots {
        /// The parentless links.
        roots: Vec<String>,
    },
    /// Every link has a parent: the joints form a cycle.
    #[error("the joints form a cycle through link `{link}`")]
    JointCycle {
        /// A link on the cycle.
        link: String,
    },
    /// A number in the description is NaN or infinite.
    #[error("non-finite value in {element} `{name}` ({field})")]
    NonFiniteValue {
        /// "link" or "joint".
        element: &'static str,
        /// The element's name.
        name: String,
        /// The offending field.
        field: &'static str,
    },
    /// A moving body (the link a moving joint carries, merged with every link fixed to it) has
    /// negative mass.
    #[error("the body of link `{link}` (with the links fixed to it) has negative mass {mass}")]
    NegativeMass {
        /// The body's link.
        link: String,
        /// Its mass.
        mass: f64,
    },
    /// A moving body's rotational inertia (the link a moving joint carries, merged with every
    /// link fixed to it, about its centre of mass) is not positive semi-definite or violates
    /// the triangle inequality of principal moments beyond the loader's tolerance.
    #[error(
        "the body of link `{link}` (with the links fixed to it) has a physically invalid inertia tensor (principal moments {eigenvalues:?} kg·m²)"
    )]
    InvalidInertia {
        /// The body's link.
        link: String,
        /// Its principal moments about its centre of mass, ascending.
        eigenvalues: [f64; 3],
    },
    /// A moving joint's axis has zero length.
    #[error("joint `{joint}` has a zero axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A joint's lower position limit exceeds its upper limit.
    #[error("joint `{joint}` has lower limit {lower} above upper limit {upper}")]
    InvalidLimits {
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A quantity accumulated over the links overflows `f64` although every number of the
    /// description is finite: the robot's total mass, the inertia of a body that merges the
    /// links fixed to it, or a link's placement through the fixed joints above it.
    #[error("the {quantity} overflows at link `{link}`")]
    Overflow {
        /// The link at which the accumulated quantity stops being finite.
        link: String,
        /// "total mass", "body inertia" or "placement".
        quantity: &'static str,
    },
    /// A `revolute` or `prismatic` joint has no `<limit>` element, which the URDF specification
    /// requires for these types (a `continuous` joint needs none: it is unbounded).
    #[error("joint `{joint}` of type `{kind}` has no <limit> element (the URDF requires one)")]
    MissingLimit {
        /// The joint.
        joint: String,
        /// Its type.
        kind: &'static str,
    },
    /// A joint mimics another joint (`<mimic>`): this crate models every joint as independent
    /// and does not support the coupling, so it refuses the description rather than drop it.
    #[error(
        "joint `{joint}` mimics joint `{mimicked}`: mimic joints are not supported (remove the <mimic> element to model the joint as independent)"
    )]
    UnsupportedMimic {
        /// The mimicking joint.
        joint: String,
        /// The joint it mimics.
        mimicked: String,
    },
    /// A `<mimic>` element names a joint that the URDF does not have.
    #[error("joint `{joint}` mimics missing joint `{mimicked}`")]
    MissingMimickedJoint {
        /// The mimicking joint.
        joint: String,
        /// The missing joint.
        mimicked: String,
    },
    /// The text holds more than one `<robot>` element.
    #[error("the URDF text holds {count} <robot> elements, expected one")]
    MultipleRobots {
        /// How many it holds.
        count: usize,
    },
    /// A floating-base robot whose total mass is not positive.
    #[error("the robot's total mass is {mass}, which is not positive")]
    NonPositiveTotalMass {
        /// The total mass.
        mass: f64,
    },
    /// An input vector or matrix has the wrong size.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// What was passed.
        what: String,
        /// The required size.
        expected: usize,
        /// The size given.
        actual: usize,
    },
    /// An input contains NaN or infinity.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// What was passed.
        what: String,
        /// The first offending index (0 for a scalar).
        index: usize,
    },
    /// A value lies outside its valid range.
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// What was passed.
        what: String,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// A result (or an intermediate value) of an algorithm overflows `f64` for finite input, or a
    /// world position leaves the range the kinematic passes compute in
    /// ([`crate::limits::MAX_POSITION`]): the input is too large for the computation.
    #[error("{what} overflows at entry {index}: the input is finite but too large to compute with")]
    NonFiniteResult {
        /// The result, with the function that computes it.
        what: String,
        /// The first non-finite entry.
        index: usize,
    },
    /// A configuration's base quaternion has a (nearly) zero norm, or a norm that overflows
    /// `f64`, so it cannot be normalised.
    #[error("the base quaternion of the configuration has norm {norm}")]
    DegenerateQuaternion {
        /// Its norm.
        norm: f64,
    },
    /// The [`crate::Data`] was built for another model.
    #[error("the Data workspace was built for a different model")]
    DataModelMismatch,
    /// No frame or joint of that name.
    #[error("no {kind} named `{name}`")]
    UnknownName {
        /// What was looked up: "frame" or "joint".
        kind: String,
        /// The name.
        name: String,
    },
    /// The articulated inertia seen by a joint is singular (for instance a revolute joint that
    /// carries no mass and no rotational inertia), so forward dynamics has no unique answer.
    #[error("singular articulated inertia at joint `{joint}`")]
    SingularArticulatedInertia {
        /// The joint.
        joint: String,
    },
    /// A failed input check of a kind the variants above do not name.
    #[error("invalid input: {message}")]
    InvalidInput {
        /// The check's message.
        message: String,
    },
    /// A robot file that does not parse (a missing field, an unknown field, a wrong type), a
    /// file it names that cannot be read, or feet that its URDF cannot carry.
    #[error("robot file, {field}: {reason}")]
    RobotFile {
        /// The field (its path in the file, `feet.frames`) or the file concerned.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The SRDF could not be read or lacks what was asked for.
    #[error("SRDF: {message}")]
    Srdf {
        /// What went wrong.
        message: String,
    },
}

/// A failed shared input check, as the variant of the same name.
impl From<InputError> for ModelError {
    fn from(e: InputError) -> Self {
        match e {
            InputError::DimensionMismatch {
                what,
                expected,
                actual,
            } => ModelError::DimensionMismatch {
                what,
                expected,
                actual,
            },
            InputError::NonFinite { what, index } => ModelError::NonFinite { what, index },
            InputError::OutOfRange { what, value, valid } => {
                ModelError::OutOfRange { what, value, valid }
            }
            other => ModelError::InvalidInput {
                message: other.to_string(),
            },
        }
    }
}
