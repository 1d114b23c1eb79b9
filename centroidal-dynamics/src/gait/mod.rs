//! Gait generators: the motion descriptions of the paper's experiments (section IV) — static
//! walks and jumps in any direction, in sequences of any length — and the two-beat gaits
//! quadrupeds run (trot, pace, bound; [`TwoBeatGait`]), alone or chained into one motion
//! ([`plan_sequence`]), as a contact plan, motion patterns and CoM hints on the planning grid.
//!
//! # Frames
//! - The *robot's ground frame* at a [`GroundPose`]: origin on the ground under the CoM of the
//!   nominal stance, x axis along the heading (`yaw` about world z), z up.
//! - [`Footholds`] are nominal contact positions in that frame (Solo12's:
//!   [`solo12::footholds`]).
//! - **Contact positions are ground points** (the point of the foot ball that touches the
//!   ground, `z` = ground height), the point where contact forces act and CoPs are measured.
//!   The foot frame (the ball centre) sits one foot radius above it: a kinematics solver
//!   that targets foot frames adds that offset (diff-ik's `contact_height_offset`).
//! - A travel *direction* is an angle (rad) in the heading frame: 0 forward, `π/2` left, `π`
//!   backward, `-π/2` right. A cycle or jump that turns measures it from its chord's heading,
//!   the heading at its start plus half its turn (see [Turning](#turning)).
//! - Each motion pattern's [`PatternFrame`](crate::PatternFrame) is placed at the start of its
//!   cycle or jump, when every foot is on the ground: origin at the **centroid of the
//!   footholds** of that instant (world, on the ground), yaw = the heading of the cycle's chord
//!   (the heading at its start plus half its turn; see [Turning](#turning)). Consecutive
//!   cycles with the same direction and turn have frames that differ by a rigid motion of the
//!   ground, so the local motion is the same; in its frame a cycle travels along its direction
//!   whatever its turn, and the base turns from `−Δψ/2` to `Δψ/2`.
//!
//! # Turning
//! Without turns (`plan`) the heading stays the start pose's over the whole motion. With
//! turns (`plan_turning`, [`GaitSegment::turns`]) cycle or jump `k` turns the robot's ground
//! pose `(o_k, ψ_k)` by `Δψ_k` (rad, counter-clockwise about world z, at most
//! [`MAX_TURN`]): `ψ_{k+1} = ψ_k + Δψ_k`, and `o_{k+1} = o_k + c_k` with the chord
//! `c_k = L (cos(ψ_k + Δψ_k/2 + d_k), sin(ψ_k + Δψ_k/2 + d_k), 0)` of length `L` (the step,
//! stride or jump distance) in direction `d_k`. Every foot lands on its foothold at the new
//! pose, `o_{k+1} + R_z(ψ_{k+1}) f_e`; a plan without turns is exactly the plan of `plan`.
//! The plan records the heading ([`GaitPlan::heading`]) as a continuous piecewise-linear
//! [`HeadingProfile`](crate::HeadingProfile): `ψ_k` at the start of cycle `k` and
//! `ψ_{k+1}` at its end, so the base turns at a constant rate over each cycle.
//!
//! # Timing (all on the planning grid)
//! Every duration of the settings must be a whole multiple of the grid step `dt` (default
//! 0.01 s); every time of the output is `i·dt` for an integer `i`, computed as in
//! [`TimeGrid::time`](crate::TimeGrid::time).
//!
//! A static-walk cycle ([`StaticWalk`]) is one step per foot, in the swing order of the
//! footholds (Solo12's: front left, hind right, front right, hind left); each step is an
//! all-feet stance followed by one foot's swing. With the settings of the paper's experiments
//! ([`solo12::walk_settings`], the defaults: stance 0.1 s, swing 0.25 s, final stance 0.1 s)
//! a four-legged cycle lasts `4 × (0.1 + 0.25) = 1.4` s and `n` cycles last `1.4 n + 0.1` s:
//! 14.1 s for the paper's 10-cycle test walks, 70.1 s for its 50-cycle marathon. (The paper quotes 2.9 s for its 3-walk training motions, which is what two cycles
//! give, `2 × 1.4 + 0.1`; three cycles give 4.3 s.)
//!
//! A jump ([`Jump`]) is a ground phase of every foot (landing, then push-off) followed by
//! a flight phase of every foot. With the settings of the paper's experiments
//! ([`solo12::jump_settings`], the defaults: ground 0.8 s, flight 0.2 s, final landing
//! stance 1.0 s) `n` jumps last `n + 1` s: 11.0 s for the paper's 10-jump tests.
//!
//! A two-beat cycle ([`TwoBeatGait`]) is two beats, each a four-feet stance followed by one
//! pair's swing; with Solo12's trot ([`solo12::trot_settings`]: stance 0.1 s, swing 0.1 s,
//! strides of 0.2 m) a cycle lasts 0.4 s, 0.5 m/s. A gait sequence ([`plan_sequence`]) starts
//! each gait at the last touchdown of the one before.
//!
//! Motion pattern `k` covers cycle or jump `k`, `[T_k, T_{k+1})`; the last one also covers the
//! final stance and ends at the plan's duration, and only it has the last-pattern flag set.
//!
//! The final stance phases end at `duration + dt`, one grid step after the plan's end, so that
//! the last grid sample `t_N = duration` is in contact under the half-open rule `[start, end)`.
//!
//! ```
//! use centroidal_dynamics::gait::{GroundPose, StaticWalk, solo12};
//!
//! let walk = StaticWalk::new(solo12::walk_settings(), solo12::footholds())?;
//! let plan = walk.plan(&GroundPose::origin(), &[0.0; 10])?; // 10 cycles forward
//! assert!((plan.duration() - 14.1).abs() < 1e-9);
//! assert_eq!(plan.patterns().len(), 10);
//! assert!(plan.patterns().patterns()[9].is_last());
//! # Ok::<(), centroidal_dynamics::CentroidalError>(())
//! ```

mod build;
mod footholds;
mod jump;
mod plan;
mod sequence;
pub mod solo12;
mod two_beat;
mod walk;

pub use build::MAX_TURN;
pub use footholds::Footholds;
pub use jump::{Jump, JumpSettings, MAX_JUMP_DISTANCE};
pub use plan::{ComViaPoint, GaitKind, GaitPlan, GroundPose};
pub use sequence::{Gait, GaitSegment, plan_sequence};
pub use two_beat::{FootPairing, MAX_STRIDE_LENGTH, TwoBeatGait, TwoBeatSettings};
pub use walk::{MAX_STEP_LENGTH, StaticWalk, WalkSettings};

/// The planning grid step of the workspace (s): the default `dt` of every gait.
pub const PLAN_DT: f64 = 0.01;

/// The most grid steps a single duration of the settings may span (keeps the integer time
/// arithmetic far from overflow).
pub const MAX_DURATION_STEPS: usize = 1_000_000;
