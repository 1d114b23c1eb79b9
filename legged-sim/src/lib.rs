//! Simulation of a floating-base legged robot (any URDF model; Solo12 is the preset) with sphere
//! feet on the flat ground `z = 0`, for evaluating how well controllers track their plans.
//!
//! One interface, [`Simulator`]: set the state, set joint torques (clamped to the model's effort
//! limits, clamping reported), apply a wrench on the base for a while, [`Simulator::step`] by the
//! control period (1 ms), read `q`, `v`, per-foot contact flags and forces (world frame), and
//! the first body other than a foot that touches the ground ([`Simulator::body_contact`],
//! detection only: see [`body_contact`]). Bad input is a [`SimError`] and changes nothing;
//! numerical outcomes are a [`StepStatus`] (a step that diverges is undone: no NaN ever enters
//! the state).
//!
//! # The default backend, [`RustSim`]
//!
//! **Dynamics.** `M(q) v̇ + C(q, v) v + g(q) = τ + J_cᵀ f`, from `solo12-model`: without an
//! active contact the free acceleration is ABA's; with contacts the mass matrix is needed anyway,
//! so CRBA's `M` is factored once as `M = Lᵀ L` (Featherstone's tree-sparse factorisation, no
//! fill-in) and serves both `M⁻¹ (τ − C v − g)` (RNEA's nonlinear effects) and the contact solve.
//! Near the ground `M`, `C v + g` and the foot kinematics come from one pass of
//! `solo12_model::compute_all_terms` at the end of the previous step. The factor keeps each row
//! over the coordinate's ancestors only, and for a floating base the six base entries every leg
//! row ends with are updated as fixed-size arrays; a foot's contact rows live on its support (its
//! leg and the base), so `Z = L⁻ᵀ J_cᵀ` is solved on that support and two feet's Delassus block
//! `J_a M⁻¹ J_bᵀ = Z_aᵀ Z_b` sums over the coordinates that move both (the base).
//!
//! **Contact: a velocity-level impulse solver (time-stepping, Stewart–Trinkle / Anitescu).**
//! Each foot is a sphere of radius `r` (the robot's foot radius) centred on its foot frame; its
//! gap is `φ = z_centre − r`. Per sub-step `h`, every foot with `φ < contact_margin` is a contact with
//! Jacobian `J_c` (the velocity of the sphere's lowest material point, world axes). With
//! `v_free = v + h M⁻¹ (τ − C v − g)`, the impulses `λ` (3 per contact) solve
//!
//! ```text
//! v⁺ = v_free + M⁻¹ J_cᵀ λ,   w = J_c v⁺ = J_c v_free + G λ,   G = J_c M⁻¹ J_cᵀ (Delassus)
//! 0 ≤ λ_n ⟂ w_n + b ≥ 0,  b = φ/h if φ ≥ 0 (speculative: never cross the plane in one step),
//!                          b = β φ/h if φ < 0 (Baumgarte: remove a fraction β of a penetration)
//! ‖λ_t‖ ≤ μ λ_n, and λ_t opposes w_t when sliding (maximal dissipation), w_t = 0 when sticking
//! ```
//!
//! by block projected Gauss-Seidel, warm-started with the previous sub-step's impulses.
//! Why this and not a spring-damper: planted feet must creep less than 1 mm/s, and the feet of
//! Solo12 are light. A penalty normal force stiff enough for sub-millimetre penetration
//! and a regularised Coulomb friction whose slip velocity is below 1 mm/s would need sub-steps of
//! tens of microseconds (the friction regularisation acts like a damper `μ N / v_ε` on a link of
//! a few tens of grams); the impulse solver is exact in static friction (creep at rounding level),
//! keeps penetration at rounding level at rest and is stable at the 1 ms control period
//! without sub-steps, at the price of assembling `J_c` and factoring `M` each sub-step. Contacts
//! are inelastic (no restitution); there is no rolling friction, so a sphere foot may roll.
//!
//! **Integrator.** Semi-implicit (symplectic) Euler on the manifold: `v⁺` from the impulse
//! solve, then `q⁺ = q ⊕ h v⁺` (`solo12_model::integrate`). First order: in free flight the drift
//! of energy and momenta over a fixed time is proportional to `h` (`tests/integration/free_flight.rs`; at
//! h = 1 ms over 0.5 s, |ΔE| ≈ ½ m g² h t = 0.06 J). Deterministic: no threads, no randomness, a
//! fixed order of operations — the same inputs give bit-identical states.
//!
//! **Parameters** ([`RustSettings`], each documented with its default and trade-off): period 1 ms,
//! sub-steps 1 (at most [`MAX_SUBSTEPS`], 1000, in either backend), μ 0.8, β 0.2, contact margin 0.01 m, 200 solver sweeps, tolerance 1e-9 of the
//! weight impulse, divergence bound 1e3 on every velocity coordinate. Joint position limits are
//! not simulated (the real robot's ranges are far from the poses used).
//!
//! **Allocation.** Every buffer is allocated at construction; `step` allocates nothing
//! (`tests/no_allocation.rs`).
//!
//! # The MuJoCo backend, `MujocoSim` (cargo feature `mujoco`)
//!
//! The same [`Simulator`] on MuJoCo 3.17.0, through `mujoco-rs` 7.0.0+mj-3.17.0 linked against the
//! `libmujoco.so.3.17.0` of the `mujoco==3.17.0` wheel (`tools/mujoco/fetch_mujoco.sh` fetches it;
//! `tools/mujoco/test_mujoco.sh` fetches, sets the environment and runs the tests). The default
//! build needs none of it.
//!
//! **Model.** MJCF generated from the parsed [`solo12_model::Model`] by [`mjcf::mjcf`] (no
//! meshes): one body per joint with the merged inertia, hinge joints, a free joint on the base,
//! foot spheres at the foot frames, detection geoms for the non-foot bodies (their ground
//! contacts inactive: no force), a ground plane, one motor per joint with `ctrlrange` = ± the
//! effort limit. Its mass matrix equals `solo12_model::crba` to 1e-15 (`tests/integration/mujoco_model.rs`).
//!
//! **Conventions.** The interface speaks the workspace's convention; MuJoCo's free joint stores
//! the quaternion as (w x y z) and the base's linear velocity in the world frame (angular in the
//! body frame). The module `mujoco_backend` documents and implements the conversion both ways.
//!
//! **Contact and integrator** ([`MujocoSettings`]): MuJoCo's soft contact, `condim` 3 (normal +
//! 2-D Coulomb friction) with the exact elliptic cone, μ 0.8, `solref` (0.002 s, 1) — the
//! stiffest MuJoCo allows at a 1 ms step —, `solimp` (0.99, 0.999, 0.001, 0.5, 2) and
//! `impratio` 100, which make MuJoCo's regularised contact nearly rigid (resting penetration and
//! planted-foot creep of micrometres, the settled height of [`RustSim`]); semi-implicit
//! Euler (MuJoCo's `Euler`) at 1 ms, like [`RustSim`]; Newton solver, tolerance 1e-10. With
//! MuJoCo's defaults (`solref` 0.02 s, `solimp` (0.9, 0.95, …), `impratio` 1) Solo12 sinks 1.6 mm
//! and its feet creep 6 mm/s under the standing PD.
//!
//! **Agreement with [`RustSim`]** (`tests/integration/mujoco_*.rs`; the values are in the
//! README's measurements): free-flight trajectories agree to first order in the step (both
//! integrators are first order, on different coordinates of the base), and so do the settled
//! base heights standing and after a drop, and the per-foot forces at rest.
//!
//! ```
//! use legged_sim::{RustSettings, RustSim, Simulator};
//!
//! let mut sim = RustSim::solo12(RustSettings::default())?; // standing pose, feet 3 mm up
//! let q_ref = sim.q().to_vec();
//! for _ in 0..500 {
//!     let (q, v) = (sim.q(), sim.v());
//!     let tau: Vec<f64> = (0..12).map(|j| 5.0 * (q_ref[7 + j] - q[7 + j]) - 0.1 * v[6 + j]).collect();
//!     sim.set_joint_torques(&tau)?;
//!     sim.step();
//! }
//! let weight: f64 = sim.contacts().iter().map(|c| c.force.z).sum();
//! let mass = solo12_model::Solo12::new()?.model.total_mass();
//! assert!((weight - mass * 9.81).abs() < 0.5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod body_contact;
mod error;
pub mod mjcf;
#[cfg(feature = "mujoco")]
pub mod mujoco_backend;
pub mod rust_backend;
pub mod simulator;
mod tree_factor;

pub use body_contact::{BodyCollider, BodyContact, BodyGeometry, BodyShape, body_colliders};
pub use error::SimError;
pub use mjcf::{Cone, Integrator, MujocoSettings};
#[cfg(feature = "mujoco")]
pub use mujoco_backend::MujocoSim;
pub use rust_backend::{RustSettings, RustSim};
pub use simulator::{BaseWrench, FootContact, MAX_SUBSTEPS, Simulator, StepStatus, TorqueClamp};

/// The MuJoCo bindings of the MuJoCo backend ([`MujocoSim::mj_data`] is one of their types).
#[cfg(feature = "mujoco")]
pub use mujoco_rs;
/// The rigid-body library of this crate's models.
pub use solo12_model;
/// The linear-algebra crate of this crate's public types.
pub use solo12_model::nalgebra;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
