//! The motion description: everything the optimizer needs, readable from TOML or JSON.

use centroidal_dynamics::{
    CentroidalError, CentroidalState, ContactPlan, CopBox, HeadingProfile, MotionPatterns,
    ReachLimit,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{CostWeights, KinoError, SolverSettings};

/// The default planning time step (s): the workspace's 100 Hz grid.
pub const DEFAULT_DT: f64 = 0.01;

/// The smallest length scale (m) of [`MotionDescription::length_scale`]: a description
/// whose CoM starts at (or below) its contacts still normalizes by a positive length.
pub const MIN_LENGTH_SCALE: f64 = 0.01;

fn default_dt() -> f64 {
    DEFAULT_DT
}

/// A CoM via point: a soft target `w ⊙ (x_t − com)²` at the grid step nearest to `time`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViaPoint {
    /// Time (s), within the horizon; the cost applies at the nearest grid step.
    pub time: f64,
    /// CoM target (world, m).
    pub com: Vector3<f64>,
    /// Weight per world axis (m⁻², non-negative).
    pub weight: Vector3<f64>,
}

/// A motion description: the contacts, the robot, the horizon, the boundary conditions, the
/// limits, the cost weights and the solver settings.
///
/// The grid is `t_i = start_time + i·dt`, `i = 0..=N` with `N = horizon / dt` (which must be a
/// whole number within 1e-6 of a step: no silent rounding). Sample 0 is `initial_state`; the
/// contact state of step `i` is the plan's at `t_i` (half-open phases, see
/// [`centroidal_dynamics::contact`]).
///
/// Fields are public plain data; [`DynamicsOptimizer::new`](crate::DynamicsOptimizer::new)
/// validates the whole description before anything is solved.
///
/// ```
/// use kinodynamic_opt::MotionDescription;
/// let text = r#"
/// mass = 2.5
/// horizon = 0.5
/// com_goal = [0.0, 0.0, 0.2]
/// motion_patterns = { patterns = [] }
/// [initial_state]
/// com = [0.0, 0.0, 0.2]
/// linear_momentum = [0.0, 0.0, 0.0]
/// angular_momentum = [0.0, 0.0, 0.0]
/// [[contact_plan.effectors]]
/// name = "FOOT"
/// [[contact_plan.effectors.phases]]
/// start = 0.0
/// end = 1.0
/// position = [0.0, 0.0, 0.0]
/// orientation = [0.0, 0.0, 0.0, 1.0]
/// friction = 0.8
/// cop = { min = [0.0, 0.0], max = [0.0, 0.0] }
/// "#;
/// let d = MotionDescription::from_toml(text)?;
/// assert_eq!(d.dt, 0.01); // the default
/// assert_eq!(MotionDescription::from_json(&d.to_json()?)?, d);
/// # Ok::<(), kinodynamic_opt::KinoError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionDescription {
    /// The contact plan (effector order is the order of every per-effector output).
    pub contact_plan: ContactPlan,
    /// The motion patterns (passed through to the plan, for the learned planner).
    pub motion_patterns: MotionPatterns,
    /// Total mass `m` (kg, positive): the robot model's, for instance
    /// `solo12_model::Model::total_mass` (the crate knows no robot's mass but the one its
    /// defaults are tuned at, [`crate::solo12::MASS`]; the kinematics of the consensus must
    /// describe a robot of this mass, or the linear momenta cannot agree). It normalizes the
    /// weights ([`CostWeights`]).
    /// A file may leave it out, so that it describes the motion and the robot model supplies
    /// the mass: it then reads as 0, which validation rejects until it is set.
    #[serde(default)]
    pub mass: f64,
    /// Time step `Δ` (s, positive). Default [`DEFAULT_DT`].
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Time of sample 0 (s). Default 0.
    #[serde(default)]
    pub start_time: f64,
    /// Horizon `N·Δ` (s): a positive whole number of steps.
    pub horizon: f64,
    /// The centroidal state at `start_time` (world axes, SI).
    pub initial_state: CentroidalState,
    /// Final CoM target `x_goal` (world, m).
    pub com_goal: Vector3<f64>,
    /// CoM via points. Default none.
    #[serde(default)]
    pub via_points: Vec<ViaPoint>,
    /// Friction coefficient `μ` for every contact, replacing the phases' own. Default `None`
    /// (each phase's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// CoP box for every contact, replacing the phases' own. Default `None` (each phase's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cop_box: Option<CopBox>,
    /// Bound on the yaw torque `|τ| <= yaw_torque_limit` (N·m, non-negative) of every contact.
    /// Default 0 (point feet: no torque variable is created).
    #[serde(default)]
    pub yaw_torque_limit: f64,
    /// Reach limits `‖p_e − (x + o_e)‖ <= L_e` (at most one per effector; effectors without
    /// one are not limited). Default none.
    #[serde(default)]
    pub reach: Vec<ReachLimit>,
    /// The heading of a motion that turns (rad about world z over time, e.g. a turning gait
    /// plan's [`GaitPlan::heading`](centroidal_dynamics::GaitPlan::heading)): the reach
    /// limits' hip offsets, given at the heading's start, turn by `R_z(ψ(t) − ψ(t_0))` at each
    /// step, and the kinematics' base orientation follows it
    /// ([`TrajectoryKinematics::track_turning`](centroidal_dynamics::TrajectoryKinematics::track_turning)).
    /// Default `None`: the offsets stay as given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<HeadingProfile>,
    /// The robot's composite yaw inertia about its CoM (kg·m², non-negative): with a
    /// [`heading`](Self::heading), the first dynamics pass pulls the angular momentum's z
    /// towards `I_z ψ̇(t)` rather than 0, so that the first kinematics pass is asked for a
    /// base that turns. Default 0.
    #[serde(default)]
    pub yaw_inertia: f64,
    /// Cost weights, normalized by the mass and by [`Self::length_scale`]. Default
    /// [`CostWeights::default`] (tuned on Solo12).
    #[serde(default)]
    pub weights: CostWeights,
    /// Solver settings. Default [`SolverSettings::default`], whose consensus momentum
    /// tolerances are Solo12's; [`Self::from_gait`] takes those of
    /// [`SolverSettings::for_robot`] for its mass and length.
    #[serde(default)]
    pub settings: SolverSettings,
}

impl MotionDescription {
    /// A description with the default time step, no via points, the phases' own friction and
    /// CoP boxes, no yaw torque, no reach limit, and the default weights and settings.
    #[must_use]
    pub fn new(
        contact_plan: ContactPlan,
        motion_patterns: MotionPatterns,
        mass: f64,
        horizon: f64,
        initial_state: CentroidalState,
        com_goal: Vector3<f64>,
    ) -> Self {
        Self {
            contact_plan,
            motion_patterns,
            mass,
            dt: DEFAULT_DT,
            start_time: 0.0,
            horizon,
            initial_state,
            com_goal,
            via_points: Vec::new(),
            friction: None,
            cop_box: None,
            yaw_torque_limit: 0.0,
            reach: Vec::new(),
            heading: None,
            yaw_inertia: 0.0,
            weights: CostWeights::default(),
            settings: SolverSettings::default(),
        }
    }

    /// The robot's length `L` (m) that normalizes the weights ([`CostWeights`]) and the
    /// consensus tolerances ([`SolverSettings`]): the mean maximum leg length `L_e` of the
    /// reach limits, the length legged gaits are compared by (as in the Froude number
    /// `v² / (g L)`), 0.26 m for [`crate::solo12::reach_limits`]. A description without reach
    /// limits uses the initial CoM's height above its lowest contact position instead, at
    /// least [`MIN_LENGTH_SCALE`].
    #[must_use]
    pub fn length_scale(&self) -> f64 {
        if !self.reach.is_empty() {
            let total: f64 = self.reach.iter().map(ReachLimit::max_length).sum();
            return total / self.reach.len() as f64;
        }
        let lowest = self
            .contact_plan
            .effectors()
            .iter()
            .flat_map(|e| e.phases())
            .map(|p| p.position().z)
            .fold(f64::INFINITY, f64::min);
        let height = self.initial_state.com.z - lowest;
        if height.is_finite() {
            height.max(MIN_LENGTH_SCALE)
        } else {
            MIN_LENGTH_SCALE
        }
    }

    /// Reads a description from TOML. The contact plan and the motion patterns are validated
    /// as by their constructors, with their typed errors (an overlapping phase is
    /// [`KinoError::Centroidal`] with
    /// [`CentroidalError::OverlappingPhases`](centroidal_dynamics::CentroidalError)); the rest
    /// is validated by [`DynamicsOptimizer::new`](crate::DynamicsOptimizer::new).
    ///
    /// # Errors
    /// [`KinoError::Parse`] for malformed text or any other invalid field, with the TOML
    /// parser's message, which names the line and column; [`KinoError::Centroidal`] for an
    /// invalid contact plan or motion patterns.
    pub fn from_toml(text: &str) -> Result<Self, KinoError> {
        toml::from_str(text).map_err(|e| {
            let shared = toml::from_str::<SharedParts>(text).ok();
            shared
                .and_then(SharedParts::validation_error)
                .unwrap_or_else(|| parse_error("TOML", e))
        })
    }

    /// Reads a description from JSON (see [`Self::from_toml`]; the parser's message names
    /// the line and column of the JSON text).
    ///
    /// # Errors
    /// As [`Self::from_toml`].
    pub fn from_json(text: &str) -> Result<Self, KinoError> {
        serde_json::from_str(text).map_err(|e| {
            let shared = serde_json::from_str::<SharedParts>(text).ok();
            shared
                .and_then(SharedParts::validation_error)
                .unwrap_or_else(|| parse_error("JSON", e))
        })
    }

    /// Writes the description as TOML.
    ///
    /// # Errors
    /// [`KinoError::NonFinite`] naming the first non-finite value (its field path, such as
    /// `contact_plan.effectors[0].phases[1].position`, and its index in that array, 0 for a
    /// scalar): a description that holds one could not be read back (TOML writes `nan`, which
    /// validation rejects). [`KinoError::Parse`] if serialization fails otherwise.
    pub fn to_toml(&self) -> Result<String, KinoError> {
        self.check_writable()?;
        toml::to_string(self).map_err(|e| parse_error("TOML", e))
    }

    /// Writes the description as compact JSON.
    ///
    /// # Errors
    /// [`KinoError::NonFinite`] naming the first non-finite value, as [`Self::to_toml`] (JSON
    /// has no form for it: it would be written as `null`, which the reader rejects).
    /// [`KinoError::Parse`] if serialization fails otherwise.
    pub fn to_json(&self) -> Result<String, KinoError> {
        self.check_writable()?;
        serde_json::to_string(self).map_err(|e| parse_error("JSON", e))
    }

    /// `Err(NonFinite)` naming the first non-finite number of the serialized description.
    fn check_writable(&self) -> Result<(), KinoError> {
        let table = toml::Table::try_from(self).map_err(|e| parse_error("TOML", e))?;
        let mut path = String::new();
        for (key, value) in &table {
            path.clear();
            path.push_str(key);
            if let Some(index) = first_non_finite(value, &mut path) {
                return Err(KinoError::NonFinite { what: path, index });
            }
        }
        Ok(())
    }
}

/// The index of the first non-finite number in `value` (0 for a scalar, its index for an array
/// of numbers), with `path` extended to the field or array that holds it.
fn first_non_finite(value: &toml::Value, path: &mut String) -> Option<usize> {
    match value {
        toml::Value::Float(x) if !x.is_finite() => Some(0),
        toml::Value::Array(items) => {
            let len = path.len();
            for (i, item) in items.iter().enumerate() {
                if let toml::Value::Float(x) = item {
                    if !x.is_finite() {
                        return Some(i);
                    }
                    continue;
                }
                path.push_str(&format!("[{i}]"));
                if let Some(index) = first_non_finite(item, path) {
                    return Some(index);
                }
                path.truncate(len);
            }
            None
        }
        toml::Value::Table(table) => {
            let len = path.len();
            for (key, item) in table {
                path.push('.');
                path.push_str(key);
                if let Some(index) = first_non_finite(item, path) {
                    return Some(index);
                }
                path.truncate(len);
            }
            None
        }
        _ => None,
    }
}

fn parse_error(format: &'static str, e: impl std::fmt::Display) -> KinoError {
    KinoError::Parse {
        format,
        message: e.to_string(),
    }
}

/// The contact plan and the motion patterns of a description that did not parse, as plain
/// values, so that a validation error of theirs keeps its type (a serde deserializer carries
/// only a message).
#[derive(Deserialize)]
struct SharedParts {
    contact_plan: serde_json::Value,
    motion_patterns: serde_json::Value,
}

impl SharedParts {
    /// The typed error of the contact plan or of the motion patterns, if one of them has a
    /// well-formed shape and an invalid value (`None` for a shape error: the parser's own
    /// message names where it is).
    fn validation_error(self) -> Option<KinoError> {
        let typed = |e: CentroidalError| match e {
            CentroidalError::Json { .. } => None,
            e => Some(KinoError::Centroidal(e)),
        };
        if let Err(e) = ContactPlan::from_json(&self.contact_plan.to_string()) {
            return typed(e);
        }
        MotionPatterns::from_json(&self.motion_patterns.to_string())
            .err()
            .and_then(typed)
    }
}
