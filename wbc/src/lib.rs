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
//! QP solver ([`dense_qp`], Goldfarb–Idnani's dual active-set method), not
//! Clarabel: side by side in `benches/tick.rs` (2026-12-13, one core, idle), an allocation
//! takes 0.30 µs against Clarabel's 89.7 µs with four feet and a feasible wrench (300×), and
//! 16.9 µs against 319 µs for an infeasible one (19×). At 12 variables an active-set method
//! on a dense factorization has nothing to gain from an interior-point method's sparse
//! linear algebra. Clarabel
//! ([`ClarabelAllocation`]) stays as the cross-check of the tests. A whole tick (PD, QP and
//! impedance) takes 1.7 µs on four feet and 2.4 µs with a foot in swing (`wbc_tick/stance4`,
//! `wbc_tick/swing3`, same run; target 20 µs; the original controller measured 64 µs).
//!
//! # Use
//! - [`WholeBodyController`]: [`tick`](WholeBodyController::tick)`(q, v, reference)` →
//!   [`Command`] (torques within the limits, [`ControlStatus`], allocation status and slack,
//!   clamping, errors). Allocates nothing after construction.
//! - [`PlanSampler`]: a [`TrackingReference`](centroidal_dynamics::TrackingReference) at any
//!   time from a 100 Hz plan (centroidal + whole-body trajectories + contact plan), for either
//!   planner.
//! - [`TrackingMetrics`] (the paper's Fig. 3: CoM and base-orientation errors, mean and max)
//!   and [`FallDetector`].
//!
//! ```
//! use wbc::{WbcSettings, WholeBodyController};
//! use solo12_model::Solo12;
//!
//! let solo = Solo12::new()?;
//! let mut wbc = WholeBodyController::solo12(WbcSettings::default())?;
//! let q = solo.standing.as_slice();
//! let v = vec![0.0; 18];
//! let reference = wbc.hold_reference(q)?; // hold this pose, all feet in contact
//! let mass = wbc.mass();
//! let command = wbc.tick(q, &v, &reference)?;
//! let weight: f64 = command.forces.iter().map(|f| f.z).sum();
//! assert!((weight - mass * 9.81).abs() < 1e-6);
//! assert!(command.torques.iter().all(|t| t.abs() <= 2.7));
//! # Ok::<(), wbc::WbcError>(())
//! ```

pub mod allocation;
pub mod clarabel_allocation;
pub mod controller;
pub mod dense_qp;
mod error;
pub mod metrics;
pub mod sampler;
mod settings;
pub mod so3;

pub use allocation::{AllocationStatus, ForceAllocation};
pub use centroidal_dynamics::TorqueClamp;
pub use clarabel_allocation::ClarabelAllocation;
pub use controller::{Command, ControlStatus, MAX_FEET, WholeBodyController};
pub use dense_qp::{DenseQp, QpStatus};
pub use error::WbcError;
pub use metrics::{Fall, FallDetector, TrackingMetrics, TrackingSample, TrackingSummary};
pub use sampler::PlanSampler;
pub use settings::{AllocationSettings, CentroidalGains, ImpedanceGains, WbcSettings};
pub use so3::{orientation_error, quaternion_log};

/// The linear-algebra crate of this crate's public types.
pub use nalgebra;
