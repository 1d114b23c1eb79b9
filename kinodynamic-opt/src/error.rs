//! The crate's error type: bad input, reported before any solve.

use centroidal_dynamics::CentroidalError;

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
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Where the value is.
        what: String,
    },
    /// The time step is zero or negative.
    #[error("time step {dt} s is not positive")]
    NonPositiveTimeStep {
        /// The time step (s).
        dt: f64,
    },
    /// The horizon is not a positive whole number of time steps (within 1e-6 of a step).
    #[error("horizon {horizon} s is not a positive whole number of {dt} s steps")]
    HorizonNotWholeSteps {
        /// The horizon (s).
        horizon: f64,
        /// The time step (s).
        dt: f64,
    },
    /// A cost weight is negative.
    #[error("cost weight `{name}` = {value} is negative")]
    NegativeWeight {
        /// The field of [`CostWeights`](crate::CostWeights) (with the axis for vector weights).
        name: String,
        /// Its value.
        value: f64,
    },
    /// A setting is outside its valid range.
    #[error("setting `{name}` = {value} is invalid: must be {requirement}")]
    InvalidSetting {
        /// The setting's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A scalar of the description is outside its valid range (mass, friction, torque limit).
    #[error("{what} = {value} is invalid: must be {requirement}")]
    InvalidValue {
        /// Which value.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A reach limit names an effector the contact plan does not have, or names one twice.
    #[error("reach limit for effector {name}: {problem}")]
    BadReachLimit {
        /// The effector's name.
        name: String,
        /// What is wrong.
        problem: &'static str,
    },
    /// The contact plan has no effector.
    #[error("the contact plan has no effector")]
    NoEffector,
    /// A CoM via point lies outside the horizon.
    #[error("via point {index} at {time} s lies outside the horizon [{start}, {end}] s")]
    ViaPointOutsideHorizon {
        /// Index of the via point.
        index: usize,
        /// Its time (s).
        time: f64,
        /// Start of the horizon (s).
        start: f64,
        /// End of the horizon (s).
        end: f64,
    },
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
    /// The kinematics solver returned an error, or a result that breaks the
    /// [`TrajectoryKinematics`](centroidal_dynamics::TrajectoryKinematics) contract.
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
