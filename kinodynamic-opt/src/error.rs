//! The crate's error type: bad input, reported before any solve.

use centroidal_dynamics::{CentroidalError, InputError};

/// Bad input to the optimizer: a motion description, settings or an initial configuration that
/// cannot describe a well-posed problem.
///
/// Every check runs before the first conic solve. Numerical outcomes (an infeasible
/// subproblem, no consensus within the iteration limit) are not errors: they are the status of
/// the returned solution, which still carries the best iterate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinoError {
    /// A shared type rejected its input (overlapping phases, a non-unit quaternion, …), or a
    /// trajectory constructor did.
    #[error("centroidal data: {0}")]
    Centroidal(#[from] CentroidalError),
    /// Two sizes that must agree do not (the initial configuration against the kinematics'
    /// `nq`, `nv`; the states or samples a kinematics solver returns against the grid).
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: String,
        /// The size required.
        expected: usize,
        /// The size given.
        actual: usize,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// Where the value is.
        what: String,
        /// The first non-finite entry (0 for a scalar).
        index: usize,
    },
    /// A value of the description or of the settings is outside its valid range: the mass or
    /// the time step not positive, a negative cost weight, a friction override that is not
    /// positive, a negative yaw-torque limit, a via point outside the horizon, a setting out
    /// of its range.
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// Which value: a setting by its field, a cost weight by its field and axis
        /// (for instance ``cost weight `angular_momentum.y` ``).
        what: String,
        /// Its value.
        value: f64,
        /// The valid range, in words (`"> 0"`, `">= 0"`, `"[0, 1.5]"`).
        valid: String,
    },
    /// The horizon is not a positive whole number of time steps (within 1e-6 of a step).
    #[error("horizon {horizon} s is not a positive whole number of {dt} s steps")]
    HorizonNotWholeSteps {
        /// The horizon (s).
        horizon: f64,
        /// The time step (s).
        dt: f64,
    },
    /// The problem is larger than a limit of [`crate::limits`] (steps, effector-steps or
    /// matrix entries), found before the memory it bounds is allocated.
    #[error("the problem's {what} is {size}, above the limit {limit}")]
    ProblemTooLarge {
        /// Which size (`"number of steps (horizon / dt)"`, …).
        what: String,
        /// Its value (for the number of steps, rounded down to `usize::MAX`).
        size: usize,
        /// The limit (the constant of [`crate::limits`]).
        limit: usize,
    },
    /// A reach limit names an effector the contact plan does not have.
    #[error("unknown {kind} {name}")]
    UnknownName {
        /// What the name names (`"reach-limit effector"`).
        kind: String,
        /// The name.
        name: String,
    },
    /// A name given twice where names must be unique (two reach limits of one effector).
    #[error("{kind} {name} is listed twice")]
    DuplicateName {
        /// What the name names (`"reach-limit effector"`).
        kind: String,
        /// The name.
        name: String,
    },
    /// The contact plan has no effector.
    #[error("the contact plan has no effector")]
    NoEffector,
    /// A contact cannot be reached: the initial CoM is farther than the effector's maximum
    /// length from a contact active at the start, or two contacts active at the same time are
    /// farther apart than the sum of their maximum lengths (no CoM reaches both).
    #[error("effector {effector} cannot reach its contact at {time} s: {reason}")]
    FootholdOutOfReach {
        /// The effector's name.
        effector: String,
        /// The time of the first step where it happens (s).
        time: f64,
        /// Which check failed, with the distances.
        reason: String,
    },
    /// A CoM target (the goal or a via point) is beyond the reach limit of an effector in
    /// contact at its step, on the axes its weight pulls: no CoM that meets the limits (2f)
    /// reaches it, so the plan could only miss it.
    #[error(
        "the {target} at {time} s is {excess:.4} m beyond the reach of {effector}, in contact then"
    )]
    TargetOutOfReach {
        /// `"CoM goal"` or `"via point <index>"` (its index in the description).
        target: String,
        /// The effector whose reach limit it exceeds.
        effector: String,
        /// The time of the target's step (s).
        time: f64,
        /// `‖p_e − (x_target + o_e)‖ − L_e` (m), over the weighted axes.
        excess: f64,
    },
    /// The friction cones of a stance cannot hold the robot's weight (ground tilted beyond
    /// its friction angle), and the stance lasts long enough that the CoM, pushed off rest at
    /// no less than `acceleration`, must leave the reach of its contacts.
    #[error(
        "the contacts {effectors} cannot hold the weight over [{start}, {end}] s: the CoM accelerates at least {acceleration:.3} m/s² and leaves their reach"
    )]
    UnsupportedStance {
        /// The effectors of the stance, comma-separated.
        effectors: String,
        /// Time of its first step (s).
        start: f64,
        /// Time of its last step (s).
        end: f64,
        /// The least CoM acceleration the contact forces allow (m/s²).
        acceleration: f64,
    },
    /// The initial upward momentum carries the CoM beyond the reach of a contact even when
    /// gravity alone brakes it (contacts push; they cannot pull the CoM down).
    #[error(
        "the initial momentum carries the CoM {excess:.4} m above the reach of {effector} at {time} s, even braked by gravity alone"
    )]
    InitialMotionOutOfReach {
        /// The effector whose reach limit the CoM must exceed.
        effector: String,
        /// The time of the first step where it must (s).
        time: f64,
        /// The least height above that limit (m).
        excess: f64,
    },
    /// A foot in contact at the start of the plan is not on its contact in the initial
    /// configuration: farther than [`INITIAL_FOOT_TOLERANCE`](crate::INITIAL_FOOT_TOLERANCE)
    /// from the contact position raised by the contact height offset (for instance a robot
    /// standing at the origin given a plan that starts elsewhere; stand it where the plan
    /// starts, as diff-ik's `DiffIk::at_rest_on_ground_at` does).
    #[error(
        "foot `{effector}` is {distance} m from its first contact in the initial configuration \
         (at most {tolerance} m)",
        tolerance = crate::INITIAL_FOOT_TOLERANCE
    )]
    InitialFeetOffContacts {
        /// The effector.
        effector: String,
        /// Its foot's distance from the contact position raised by the contact height offset
        /// (m).
        distance: f64,
    },
    /// The initial configuration's centroidal state differs from the description's initial
    /// state by more than the consensus tolerances (the consensus could never hold at the
    /// first sample).
    #[error(
        "the initial configuration's centroidal state differs from the description's by \
         {com} m (CoM), {linear_momentum} kg·m/s and {angular_momentum} kg·m²/s"
    )]
    InitialStateMismatch {
        /// `‖x_0 − com(q_0)‖` (m).
        com: f64,
        /// `‖l_0 − (A_g(q_0) v_0)_lin‖` (kg·m/s).
        linear_momentum: f64,
        /// `‖k_0 − (A_g(q_0) v_0)_ang‖` (kg·m²/s).
        angular_momentum: f64,
    },
    /// The kinematics solver returned an error. (A result that breaks the
    /// [`TrajectoryKinematics`](centroidal_dynamics::TrajectoryKinematics) contract is a
    /// [`KinoError::DimensionMismatch`] or a [`KinoError::NonFinite`] naming what it returned.)
    #[error("kinematics: {message}")]
    Kinematics {
        /// The solver's message.
        message: String,
    },
    /// The conic solver rejected the problem data (a dimension or format error; not a
    /// numerical outcome).
    #[error("conic solver setup: {message}")]
    Solver {
        /// The solver's message.
        message: String,
    },
    /// The description could not be parsed.
    #[error("{format}: {message}")]
    Parse {
        /// `"TOML"` or `"JSON"`.
        format: &'static str,
        /// The parser's message (with the location).
        message: String,
    },
}

impl From<InputError> for KinoError {
    fn from(e: InputError) -> Self {
        match e {
            InputError::DimensionMismatch {
                what,
                expected,
                actual,
            } => Self::DimensionMismatch {
                what,
                expected,
                actual,
            },
            InputError::NonFinite { what, index } => Self::NonFinite { what, index },
            InputError::OutOfRange { what, value, valid } => {
                Self::OutOfRange { what, value, valid }
            }
            // `InputError` is non-exhaustive: a check added later still converts.
            other => Self::Centroidal(CentroidalError::from(other)),
        }
    }
}
