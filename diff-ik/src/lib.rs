//! Differential inverse kinematics: from centroidal targets and foot motions to whole-body
//! motion of a floating-base robot (Viereck & Righetti, ICRA 2021, §II-B and the last paragraph
//! of §III-B: "we compute the inverse kinematics for the current time step, we integrate the
//! velocity forward to obtain the new robot posture").
//!
//! # The problem of one step
//! From the state `(q_i, v_i)` at `t_i` to targets at `t_{i+1} = t_i + dt`, find the velocity
//! ```text
//! v* = argmin_v  Σ_tasks w ‖J(q_i) v − ẋ_des‖² + λ ‖v‖²
//!    = (Σ w JᵀJ + λ I)⁻¹ Σ w Jᵀ ẋ_des                (normal equations, nv×nv Cholesky)
//! q_{i+1} = integrate(q_i, v* dt),   v_{i+1} = v*
//! ```
//! `v` is Pinocchio's free-flyer velocity (base linear and angular velocity in the base frame,
//! then joint rates). With [`IkSettings::end_point_iterations`] `n > 0` the step is implicit:
//! `n` fixed-point iterations `v ← argmin_v Σ w ‖J(q_i ⊕ v dt) v − ẋ_des‖² + λ ‖v‖²` (the
//! same desired velocities, the Jacobians where the step ends), so that the momentum the step
//! achieves at `q_{i+1}`, `A_g(q_{i+1}) v_{i+1}`, is the target even when legs swing fast.
//! Each desired velocity is a feedforward term plus proportional feedback on
//! the error at `t_i` (the reference at `t_i` is recovered from the `t_{i+1}` target and its
//! feedforward), so a consistent reference is reproduced without lag. The tasks:
//!
//! | task | Jacobian (rows × nv) | desired velocity | frame |
//! |---|---|---|---|
//! | linear momentum | `A_g[0..3]` | `l_ref + m K_com (x_ref − dt l_ref/m − c(q))` | world |
//! | angular momentum | `A_g[3..6]` | `k_ref` | world, about the CoM |
//! | base orientation | `[0₃ R(q) 0]` | `ω_ref + K_R log(exp(−ω_ref dt) R_ref R(q)ᵀ)` | world |
//! | foot `f` | `J_f,lin` (`LocalWorldAligned`) | `v_f + K_foot (p_f,ref − dt v_f − p_f(q))` | world |
//! | posture | `[0 I]` on the joints | `K_q (q_default − q)` | joint space |
//!
//! - **Centroidal task.** `A_g` is the centroidal momentum matrix (CCRBA, `h = A_g v`, linear
//!   first, about the CoM). The CoM feedback fuses the predicted CoM with the linear-momentum
//!   target, as the paper does to stop the CoM drifting: with the semi-implicit dynamics of
//!   eq. (2c), `x_{i+1} = x_i + dt l_{i+1}/m`, the CoM reference at `t_i` is
//!   `x_ref − dt l_ref/m`, and its error drives `m K_com e` into the momentum (momentumopt
//!   writes `l_ref + p_com (x_ref − com(q))`; the difference is only which instant the error is
//!   measured at).
//! - **Base orientation.** A stabilizer towards a reference orientation (the plan stepper uses
//!   the initial yaw with zero roll and pitch; [`StepTargets`] take any). momentumopt folds it
//!   into `k_ref` (`k_ref += reg·log(R_goal Rᵀ)`); here it is a separate, weaker task so that
//!   it never fights the angular-momentum target on the same rows.
//! - **Feet.** In stance, `v_f = 0` and `p_f,ref` the planned contact: zero velocity with
//!   position feedback, so planted feet do not drift. In swing, a [`SwingTrajectory`] from
//!   lift-off to touchdown (quintic minimum-jerk in x, y, a 6th-order polynomial in z with an
//!   apex; zero velocity and acceleration at both ends; local normalized time `s ∈ [0, 1]`).
//!   Stance feet carry a much higher weight than swing feet.
//! - **Posture.** Regularization of the joints towards a default posture (the standing pose),
//!   with a small weight: it resolves redundancy and keeps singular legs well-posed.
//!
//! # Unreachable and singular targets
//! Feedback terms and foot velocities are clamped in norm; if `v*` leaves the velocity bounds
//! (base speed and rate, joint rates), the damping `λ` grows ×10 up to `max_damping` and the
//! solution is finally scaled into the bounds. Any of these, or a stance/CoM error above
//! `tracking_tolerance`, reports [`KinematicsStatus::Damped`](centroidal_dynamics::KinematicsStatus).
//! `q` and `v` are always finite; non-finite or mis-sized input is an [`IkError`] and leaves
//! them untouched.
//!
//! `Damped` is a per-step flag, not a failure: a single bounded feedback term (a touchdown
//! seen a step late, a CoM reference that jumps) makes a step `Damped`, and a whole-plan
//! [`TrackedMotion`](centroidal_dynamics::TrackedMotion) is `Damped` if any one of its steps
//! was. A kino-dynamic consensus can therefore report `Converged` while the kinematics status
//! of its last pass is `Damped`: convergence measures how far the centroidal and the
//! whole-body plans disagree over the whole plan, and a few bounded steps leave that within
//! the consensus tolerances. [`StepReport`] gives the damping, whether a term was clamped,
//! and the errors of each step.
//!
//! # Use
//! - [`DiffIk`]: the solver and its workspace, for any floating-base model;
//!   [`DiffIk::step`] with explicit [`StepTargets`]; [`DiffIk::at_rest_on_ground_at`] stands
//!   the robot at rest at any ground pose. The momentum task's weights are normalized by the
//!   robot's mass and [`length_scale`](DiffIk::length_scale) ([`IkSettings`]); [`solo12`]
//!   holds the Solo12 numbers the defaults are tuned at.
//! - [`PlanStepper`]: a [`DiffIk`] with a contact plan's foot references ([`FootPlan`]);
//!   implements [`KinematicsStep`](centroidal_dynamics::KinematicsStep) for the learned planner.
//!   It starts only from a configuration whose feet stand on the plan's first contacts
//!   ([`IkError::InitialFeetOffContacts`] otherwise); [`PlanStepper::move_contact`] moves a
//!   foothold online, and the swing toward it retargets.
//! - [`track_plan`] and `impl TrajectoryKinematics for DiffIk`: a whole centroidal plan into a
//!   whole-body plan, for the optimizer's consensus loop.
//! - The learned planner's flow: [`IkSettings::learned_planner`] for its kinematics step (a
//!   low CoM gain and ballistic flight), and [`DiffIk::realized_centroidal`] (or a
//!   [`RecordingStepper`]) for the reference a whole-body controller tracks the plan against:
//!   the centroidal motion the whole-body plan realizes, with the wrenches that move it.
//!
//! Neither step allocates after construction (tested with a counting allocator).
//!
//! ```
//! use diff_ik::{DiffIk, FootTarget, IkSettings, StepTargets};
//! use centroidal_dynamics::CentroidalTarget;
//! use diff_ik::nalgebra::{UnitQuaternion, Vector3};
//!
//! let mut ik = DiffIk::solo12(IkSettings::default())?;
//! let mut q = ik.default_posture().to_vec();
//! let mut v = vec![0.0; ik.nv()];
//! let mut feet = [Vector3::zeros(); 4];
//! ik.foot_positions(&q, &mut feet)?;
//! let com = ik.centroidal_state(&q, &v)?.com;
//! let targets: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
//! let report = ik.step(
//!     &StepTargets {
//!         centroidal: CentroidalTarget {
//!             time: 0.01,
//!             com: com + Vector3::new(0.0, 0.0, -0.001),
//!             linear_momentum: Vector3::new(0.0, 0.0, -0.25),
//!             angular_momentum: Vector3::zeros(),
//!         },
//!         base_orientation: UnitQuaternion::identity(),
//!         base_angular_velocity: Vector3::zeros(),
//!         feet: &targets,
//!     },
//!     &mut q,
//!     &mut v,
//! )?;
//! assert!(v.iter().all(|x| x.is_finite()));
//! # let _ = report;
//! # Ok::<(), diff_ik::IkError>(())
//! ```

mod checks;
mod cholesky;
mod error;
mod layout;
mod linearization;
mod plan;
mod realized;
mod settings;
pub mod solo12;
mod solver;
mod swing;
mod targets;

pub use error::IkError;
pub use linearization::Linearization;
pub use plan::{FootPlan, INITIAL_FOOT_TOLERANCE, PlanStepper, track_plan};
pub use realized::RecordingStepper;
pub use settings::IkSettings;
pub use solver::{DiffIk, MIN_LENGTH_SCALE};
pub use swing::{SwingSample, SwingTrajectory};
pub use targets::{FootTarget, StepReport, StepTargets};

/// The linear-algebra crate of this crate's public types.
pub use nalgebra;

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
