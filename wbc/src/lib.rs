//! Whole-body control of a legged robot on flat ground, the controller of Viereck & Righetti,
//! "Learning a Centroidal Motion Planner for Legged Locomotion" (ICRA 2021), §II-C (itself that
//! of Grimminger et al. 2020, `mim_control`): a centroidal PD controller (eq. 3) gives the
//! desired wrench at the CoM, a QP allocates it to the feet in contact (eq. 4), and an
//! impedance controller per leg turns forces and foot references into joint torques (eq. 5).
//!
//! # Equations (world axes, spatial vectors linear first)
//! ```text
//! (3)  W = W_ref + [ Kc∘(x_ref − x) + Dc∘(l_ref − l) ;  Kb∘log(R_ref Rᵀ) + Db∘(k_ref − k) ]
//! (4)  min Σ_i ‖F_i‖² + α‖η‖   s.t.  W = Σ_{i∈C} [F_i; r_i × F_i] + η,
//!      |F_i,x|, |F_i,y| <= (μ/√2) F_i,z  (i ∈ C),   F_i = 0  (i ∉ C)
//! (5)  τ_i = J_c,iᵀ(−F_i) + J_iᵀ( K∘(p_ref,i − p_i) + D∘(ṗ_ref,i − ṗ_i) ) + g_i(q)
//! ```
//! `x`, `l`, `k`: measured CoM and centroidal momentum (CCRBA, about the CoM); `R`: measured
//! base orientation; `r_i`: contact point of foot `i` relative to the CoM; `F_i`: force of the
//! ground on foot `i`; `J_i`, `J_c,i`: Jacobians of the foot frame and of its contact point;
//! `g(q)`: joint gravity torques (not in the paper, on by default). Eq. (4) is solved with the
//! slack penalty at its limit (`α → ∞`): exactly (`η = 0`) when the wrench is feasible, else
//! with the least weighted quadratic slack; see [`allocation`]. The controller uses the dense
//! QP solver ([`dense_qp`], Goldfarb–Idnani's dual active-set method): at 12 variables an
//! active-set method on a dense factorization solves the allocation in a fraction of a
//! microsecond, where an interior-point method's sparse linear algebra spends tens to hundreds
//! of microseconds (the README's table and `benches/tick.rs` compare them). Clarabel
//! (`ClarabelAllocation`, feature `clarabel`) solves the same problems as the cross-check of
//! the tests.
//!
//! # Use
//! - [`WholeBodyController`]: [`tick`](WholeBodyController::tick)`(q, v, reference)` →
//!   [`Command`] (torques within the limits, [`ControlStatus`], allocation status and slack,
//!   clamping, errors). Allocates nothing after construction.
//! - [`PlanSampler`]: a [`TrackingReference`](centroidal_dynamics::TrackingReference) at any
//!   time from a 100 Hz plan (centroidal + whole-body trajectories + contact plan), for either
//!   planner.
//! - [`SegmentSampler`]: the same reference on one segment `[t_a, t_a + dt]` of a plan made
//!   online, one planning step at a time (the learned planner inside the control loop).
//! - [`TrackingMetrics`] (the paper's Fig. 3: CoM and base-orientation errors, mean and max)
//!   and [`FallDetector`].
//! - `run_loop` and `PlanTracker` (feature `sim`, module `tracking_loop`): the closed loop
//!   state estimate → reference source → controller → simulator of the experiments, on any
//!   `legged_sim::Simulator`, with pushes on the base; the reference source is a plan
//!   (`PlanSampler`) or a planner that replans from the measured state. The loop is
//!   the controller's use of a simulator, so it lives here behind an optional dependency on
//!   `legged-sim` (which depends on `solo12-model` and `centroidal-dynamics` only: no cycle);
//!   without the feature the crate needs no simulator.
//!
//! # Features
//! - `clarabel`: `ClarabelAllocation`, eq. (4) on Clarabel (adds Clarabel to the build).
//! - `sim`: `tracking_loop` (`run_loop`, `PlanTracker`, `ReferenceSource`, `StateEstimate`,
//!   `Push`, `TickRecord`, `TrackingOutcome`, `DegradedTicks`, `FallReport`) and `WbcError::Simulator` (adds `legged-sim` to the build).
//! - `mujoco`: `sim`, and the tracking tests on legged-sim's MuJoCo backend.
//!
//! ```
//! use legged_wbc::WholeBodyController;
//! use solo12_model::Solo12;
//!
//! let solo = Solo12::new()?;
//! let mut wbc = WholeBodyController::solo12()?;
//! let q = solo.standing.as_slice();
//! let v = vec![0.0; 18];
//! let reference = wbc.hold_reference(q)?; // hold this pose, all feet in contact
//! let mass = wbc.mass();
//! let command = wbc.tick(q, &v, &reference)?;
//! let weight: f64 = command.forces.iter().map(|f| f.z).sum();
//! assert!((weight - mass * 9.81).abs() < 1e-6);
//! assert!(command.torques.iter().all(|t| t.abs() <= 2.7));
//! # Ok::<(), legged_wbc::WbcError>(())
//! ```

pub mod allocation;
#[cfg(feature = "clarabel")]
pub mod clarabel_allocation;
pub mod controller;
pub mod dense_qp;
mod error;
pub mod metrics;
pub mod sampler;
pub mod segment;
mod settings;
pub mod so3;
#[cfg(feature = "sim")]
pub mod tracking_loop;

pub use allocation::{AllocationStatus, ForceAllocation};
pub use centroidal_dynamics::TorqueClamp;
#[cfg(feature = "clarabel")]
pub use clarabel_allocation::ClarabelAllocation;
pub use controller::{Command, ControlStatus, MAX_FEET, WholeBodyController};
pub use dense_qp::{DenseQp, QpStatus};
pub use error::WbcError;
pub use metrics::{Fall, FallDetector, TrackingMetrics, TrackingSample, TrackingSummary};
pub use sampler::PlanSampler;
pub use segment::SegmentSampler;
pub use settings::{
    AllocationSettings, BaseStiffness, CentroidalGains, ImpedanceGains, WbcSettings,
};
pub use so3::{orientation_error, quaternion_log};
#[cfg(feature = "sim")]
pub use tracking_loop::{
    DegradedTicks, ExactState, FallReport, LoopRun, PlanTracker, Push, ReferenceSource,
    StateEstimate, TickRecord, TrackingOutcome, run_loop,
};

/// The linear-algebra crate of this crate's public types.
pub use nalgebra;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
