//! Plain-data types of centroidal motion planning, shared by every crate of the workspace, and
//! the discrete centroidal dynamics of Viereck & Righetti, "Learning a Centroidal Motion
//! Planner for Legged Locomotion" (ICRA 2021), section II-A.
//!
//! # What is here
//! - [`CentroidalState`] (CoM `x`, linear momentum `l`, angular momentum `k` about the CoM)
//!   and [`Wrench`] (force, moment: linear first).
//! - Contact plans: [`ContactPlan`] → per named effector [`EffectorContacts`] → time-ordered
//!   [`ContactPhase`]s (interval, position, orientation, friction, [`CopBox`]); queries of the
//!   contact state, the active phase and the [`NextContact`] at any time; footholds moved
//!   online with [`ContactPlan::move_contact`] (position only, timing kept).
//! - Motion patterns: [`MotionPatterns`] → [`MotionPattern`] (interval, local [`PatternFrame`],
//!   last-pattern flag), with world ↔ local transforms of points, vectors, states and wrenches.
//! - Trajectories: [`CentroidalTrajectory`] (states, wrenches and optional [`ContactForces`]
//!   on a uniform [`TimeGrid`]), [`WholeBodyTrajectory`] (`q`, `v` rows), and the
//!   [`TrackingReference`] of a whole-body controller at one instant.
//! - The dynamics of eq. (2b)–(2d): [`CentroidalModel::step`], [`CentroidalModel::rollout`],
//!   [`contact_wrench`]; and the checker [`CentroidalModel::residual`] of the dynamics and the
//!   constraints (friction cone, unilaterality, CoP box, swing forces, reach) →
//!   [`DynamicsResidual`].
//! - The seams to kinematics solvers: [`KinematicsStep`] and [`TrajectoryKinematics`].
//! - Gait generators ([`gait`]): [`StaticWalk`] and [`Jump`] sequences in any direction from
//!   nominal [`Footholds`] → a [`GaitPlan`] (contact plan, one motion pattern per cycle or
//!   jump, CoM start, goal and via points) on the planning grid.
//!
//! # Conventions
//! - SI units; world axes with gravity `g = (0, 0, -9.81)` m/s² ([`GRAVITY`]).
//! - Momenta are about the CoM on world axes: `h = [l; k]`, linear first, as every spatial
//!   vector of the workspace.
//! - A contact force is the force of the environment on the robot, on world axes. A contact's
//!   orientation `R_e` maps the contact frame to the world; its z axis is the surface normal.
//!   CoPs are in the contact frame's x, y, relative to the contact position.
//! - Time intervals are half-open, `[start, end)`, with boundaries snapped by
//!   [`TIME_TOLERANCE`] (1e-9 s); the planning grid is `t_i = t0 + i·dt`, and the contact
//!   state of step `i` is the one at `t_i` (see [`time`]).
//! - Unit quaternions serialize as `[qx, qy, qz, qw]`; on input their norm must be 1 within
//!   1e-6 (they are then renormalized).
//! - The *centroidal wrench* is the total contact wrench about the CoM, gravity excluded:
//!   `W = Σ_e [F_e; κ_e]`, so `l̇ = m g + W_f` and `k̇ = W_τ`.
//!
//! # The dynamics (paper eq. 2b–2d)
//! ```text
//! l_t = l_{t-1} + m g Δ + Σ_e F_{e,t} Δ
//! x_t = x_{t-1} + (Δ / m) l_t
//! k_t = k_{t-1} + Σ_e κ_{e,t} Δ
//! κ_{e,t} = (p_e - x_t) × F_{e,t} + (R_e[:, x,y] z_{e,t}) × F_{e,t} + R_e[:, z] τ_{e,t}
//! ```
//! semi-implicit (the new momentum moves the CoM, the new CoM gives the moment arms), over the
//! effectors in contact. The constraints checked are the CoP box, the friction cone
//! `‖F_xy‖ <= μ F_z` and `F_z >= 0` in each contact's frame (2e), and the reach
//! `‖p_e - (x_t + o_e)‖ <= L_e` (2f, with momentumopt's hip offset `o_e`). See [`dynamics`] and
//! [`residual`].
//!
//! # Validation
//! Every type with an invariant has private fields, a constructor that checks it and returns a
//! [`CentroidalError`], and a `Deserialize` that goes through the same checks (serde
//! `try_from` a private mirror struct), so a plan read from a file cannot bypass them. The
//! `from_json` loaders return the typed error. No public function panics on bad input.
//!
//! ```
//! use centroidal_dynamics::{ContactPhase, ContactPlan, EffectorContacts};
//! use nalgebra::Vector3;
//!
//! let stance = ContactPhase::flat(0.0, 1.0, Vector3::new(0.2, 0.14, 0.0), 0.8)?;
//! let swing_then_stance = ContactPhase::flat(1.3, 2.0, Vector3::new(0.3, 0.14, 0.0), 0.8)?;
//! let plan = ContactPlan::new(vec![EffectorContacts::new(
//!     "FL_FOOT",
//!     vec![stance, swing_then_stance],
//! )?])?;
//! let e = plan.effector_index("FL_FOOT")?;
//! assert!(plan.is_in_contact(e, 0.5));
//! assert!(!plan.is_in_contact(e, 1.0)); // [start, end): lift-off at 1.0
//! let next = plan.next_contact(e, 1.1).expect("a later phase exists");
//! assert!((next.time_until - 0.2).abs() < 1e-12);
//! let reread = ContactPlan::from_json(&plan.to_json()?)?;
//! assert_eq!(reread, plan);
//! # Ok::<(), centroidal_dynamics::CentroidalError>(())
//! ```

mod check;
pub mod contact;
pub mod dynamics;
mod error;
pub mod forces;
pub mod gait;
pub mod heading;
mod json;
pub mod kinematics;
pub mod pattern;
pub mod residual;
pub mod state;
pub mod time;
mod torque;
pub mod tracking;
pub mod trajectory;
pub mod validate;
pub mod whole_body;

pub use contact::{ContactPhase, ContactPlan, CopBox, EffectorContacts, NextContact, PhasesAround};
pub use dynamics::{AppliedForce, CentroidalModel, contact_wrench};
pub use error::CentroidalError;
pub use forces::{ContactForce, ContactForces};
pub use gait::{
    ComViaPoint, FootPairing, Footholds, Gait, GaitKind, GaitPlan, GaitSegment, GroundPose, Jump,
    JumpSettings, StaticWalk, TwoBeatGait, TwoBeatSettings, WalkSettings, plan_sequence,
};
pub use heading::{HeadingKnot, HeadingProfile};
pub use kinematics::{
    CentroidalTarget, InitialFeet, KinematicsStatus, KinematicsStep, TrackedMotion,
    TrajectoryKinematics,
};
pub use nalgebra;
pub use pattern::{MotionPattern, MotionPatterns, PatternFrame};
pub use residual::{DynamicsResidual, ReachLimit, Worst};
pub use state::{CentroidalState, GRAVITY, Wrench};
pub use time::{GRID_TOLERANCE, TIME_TOLERANCE, TimeGrid, interval_contains};
pub use torque::TorqueClamp;
pub use tracking::{FootReference, TrackingReference};
pub use trajectory::CentroidalTrajectory;
pub use validate::InputError;
pub use whole_body::WholeBodyTrajectory;

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
