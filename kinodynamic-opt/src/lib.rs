//! Kino-dynamic motion optimization for legged robots (Viereck & Righetti, ICRA 2021, §II-A;
//! the optimizer of Ponton et al. and Herzog et al. it builds on): the centroidal problem of
//! eq. (2a)–(2f) as a sequence of second-order-cone programs solved by Clarabel, iterated with
//! a whole-body kinematics solver until the two agree.
//!
//! # The problem
//! Over the grid `t_i = t_0 + iΔ`, `i = 0..=N`, from the given state at `t_0`, find the CoM
//! `x_i`, the linear and angular momentum `l_i`, `k_i` and, for each effector `e` in contact at
//! `t_i`, the force `F_e,i`, the centre of pressure `z_e,i` and the yaw torque `τ_e,i`:
//!
//! ```text
//! min  Σ_i φ_i                                              (2a, see CostWeights)
//! s.t. l_i = l_{i−1} + m g Δ + Σ_e F_e,i Δ                  (2b)
//!      x_i = x_{i−1} + (Δ/m) l_i
//!      k_i = k_{i−1} + Σ_e κ_e,i Δ
//!      κ_e,i = (p_e − x_i) × F_e,i + γ_e,i                  (2c)
//!      γ_e,i = (R_e[:, x,y] z_e,i) × F_e,i + R_e[:, z] τ_e,i (2d)
//!      z_e,i ∈ [z_min, z_max],  |τ_e,i| <= τ_max            (2d bounds)
//!      ‖(R_eᵀ F_e,i)_xy‖ <= μ (R_eᵀ F_e,i)_z                (2e, an exact second-order cone)
//!      ‖p_e − (x_i + o_e)‖ <= L_e                           (2f, a second-order cone)
//! ```
//!
//! with `p_e`, `R_e`, `μ`, the CoP box the active phase's (or the description's overrides), `o_e`
//! the hip offset of momentumopt (zero gives the paper's `‖p_e − x‖ <= L_max`). Effectors not in
//! contact carry nothing; a point foot's CoP box and a zero torque limit create no variable. The
//! CoM velocity is not a variable: `l_i = m (x_i − x_{i−1})/Δ` defines it.
//!
//! # How it is solved
//! The only non-convex terms are the cross products `(p_e − x) × F` (and `(R z) × F`). They are
//! linearized around the last iterate with a proximal trust region on the CoM; the first
//! subproblem moves the CoM freely, the next hold it, which makes the cross products linear and
//! the angular dynamics exact ([`dynamics`] says why this and not the difference-of-squares
//! relaxation). The kino-dynamic loop ([`consensus`]) runs one subproblem per kinematics pass
//! and stops when the exact dynamics residual and the consensus residual are both within their
//! tolerances. Forces are scaled by `m g` and momenta by `m` inside the conic problem;
//! everything in and out is SI on world axes.
//!
//! To go on from there to a local optimum of the non-convex problem, set
//! [`SolverSettings::local_optimum`]: trust-region steps, each restored to the exact dynamics,
//! while the objective decreases ([`local_optimum`]). Every result reports its objective (the
//! cost (2a) at the plan, proximal term excluded) and its number of conic solves.
//!
//! # Sample 0
//! Sample 0 is the given initial state; no update of the dynamics uses its contact forces.
//! The plan carries there the forces that hold the initial momentum constant, the feed-forward
//! a controller needs at `t_0`: at rest, the weight with no horizontal force and no moment
//! about the CoM, closest to equal shares, within the friction cones and with the CoP at its
//! box centre (the static equilibrium of the start contacts, a small conic program solved
//! once at set-up).
//!
//! # Use
//! - [`MotionDescription`]: the input (contact plan and motion patterns, mass, grid, boundary
//!   conditions, via points, limits, [`CostWeights`], [`SolverSettings`]); TOML or JSON;
//!   [`MotionDescription::from_gait`] builds one from `centroidal_dynamics::gait`, with the
//!   reach limits of [`reach_limits`] (any robot's hip offsets and leg length) or of the
//!   Solo12 preset [`solo12::reach_limits`]. The weights are normalized by the mass and the
//!   description's [`length_scale`](MotionDescription::length_scale), so one set means the
//!   same for any robot ([`CostWeights`]).
//! - [`MotionDescription::check_initial_feet`] / [`KinodynamicOptimizer::check_initial_feet`]:
//!   the robot's feet at `q0` on the plan's first contacts
//!   ([`KinoError::InitialFeetOffContacts`] otherwise).
//! - [`DynamicsOptimizer`] / [`optimize_dynamics`]: the dynamics alone → [`DynamicsSolution`].
//! - [`KinodynamicOptimizer`] / [`optimize_kinodynamic`]: with any
//!   [`TrajectoryKinematics`](centroidal_dynamics::TrajectoryKinematics) → [`KinodynamicPlan`]
//!   (centroidal plan with contact forces and wrench sums, whole-body plan, statuses,
//!   residuals, timings; JSON).
//!
//! Bad input is a [`KinoError`], found before any solve; numerical outcomes (an infeasible
//! subproblem, no consensus) are a status on the result, which carries the best iterate.
//!
//! # Limits and infeasible descriptions
//! - Size ([`limits`]): at most [`MAX_STEPS`] steps, [`MAX_EFFECTOR_STEPS`] effector-samples
//!   and [`MAX_MATRIX_ENTRIES`] matrix entries, each checked before the memory it bounds is
//!   allocated ([`KinoError::ProblemTooLarge`]); every iteration count of the settings at most
//!   [`MAX_ITERATIONS`] ([`KinoError::OutOfRange`]).
//! - Writing: [`MotionDescription::to_json`] and [`MotionDescription::to_toml`] refuse a
//!   non-finite value ([`KinoError::NonFinite`] with its field path).
//! - Feasibility pre-checks at set-up, each naming the constraint that cannot hold:
//!   [`KinoError::FootholdOutOfReach`] (a start contact beyond the initial CoM's reach, two
//!   simultaneous contacts farther apart than their leg lengths),
//!   [`KinoError::TargetOutOfReach`] (the goal or a via point beyond a contact's reach),
//!   [`KinoError::UnsupportedStance`] (friction cones that cannot hold the weight long
//!   enough to stay within reach), [`KinoError::InitialMotionOutOfReach`] (an upward initial
//!   momentum no contact can stop within reach). They are necessary conditions: what they do
//!   not cover is left to the conic solver's infeasibility certificate, a
//!   [`DynamicsStatus::SubproblemFailed`] status.
//!
//! ```
//! use centroidal_dynamics::{CentroidalState, ContactPhase, ContactPlan, EffectorContacts, MotionPatterns};
//! use kinodynamic_opt::{DynamicsStatus, MotionDescription, optimize_dynamics};
//! use nalgebra::Vector3;
//!
//! // A 1 kg point mass on one foot for 0.2 s.
//! let foot = ContactPhase::flat(0.0, 1.0, Vector3::zeros(), 0.8)?;
//! let plan = ContactPlan::new(vec![EffectorContacts::new("FOOT", vec![foot])?])?;
//! let com = Vector3::new(0.0, 0.0, 0.3);
//! let d = MotionDescription::new(plan, MotionPatterns::new(vec![])?, 1.0, 0.2,
//!     CentroidalState::at_rest(com), com);
//! let solution = optimize_dynamics(&d)?;
//! assert_eq!(solution.status, DynamicsStatus::Converged);
//! let support = solution.trajectory.wrenches()[10].force.z;
//! assert!((support - 9.81).abs() < 1e-6); // standing still: the foot carries the weight
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// `KinoError` wraps the shared `CentroidalError` by value; errors are returned before or
// after a solve, never inside a hot loop, so their size does not matter.
#![allow(clippy::result_large_err)]

mod assemble;
mod conic;
pub mod consensus;
mod description;
pub mod dynamics;
mod error;
mod gait;
mod initial_feet;
mod iterate;
mod layout;
pub mod limits;
pub mod local_optimum;
mod problem;
mod settings;
pub mod solo12;
mod sparse;
mod start;
mod status;
mod support;
#[cfg(test)]
mod unit_tests;
mod weights;

pub use consensus::{
    ConsensusIteration, ConsensusResidual, KinodynamicOptimizer, KinodynamicPlan,
    optimize_kinodynamic,
};
pub use description::{DEFAULT_DT, MIN_LENGTH_SCALE, MotionDescription, ViaPoint};
pub use dynamics::{
    DynamicsOptimizer, DynamicsSolution, Subproblem, SubproblemRole, optimize_dynamics,
};
pub use error::KinoError;
pub use gait::{DEFAULT_VIA_WEIGHT, reach_limits};
pub use initial_feet::INITIAL_FOOT_TOLERANCE;
pub use limits::{MAX_EFFECTOR_STEPS, MAX_ITERATIONS, MAX_MATRIX_ENTRIES, MAX_STEPS};
pub use local_optimum::{LocalOptimumReport, LocalOptimumSettings, LocalOptimumStop};
pub use settings::{
    CONSENSUS_ANGULAR_RATE_TOLERANCE, CONSENSUS_VELOCITY_TOLERANCE, SolverSettings,
};
pub use status::{ConicStatus, ConsensusStatus, DynamicsStatus, Timings};
pub use weights::CostWeights;

/// The linear-algebra crate of this crate's public types.
pub use nalgebra;

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
