//! A self-contained 3D viewer of plans and tracking runs: `viewer.html` and the folder
//! `viewer/` beside it (three.js r147 with its licence, the page's script, the robot and the
//! motions as `<script>` files), opened from the file system with no server and no network.
//!
//! The viewer takes plain data and no planner type: a robot ([`RobotView`], from any URDF)
//! and motions ([`MotionView`]), each a set of tracks on one time grid — whole-body
//! configurations, CoM, contact forces, tracking errors, pushes — with the contact plan and
//! the motion's metrics. The page draws the robot from its URDF with the model's forward
//! kinematics (see [`robot`]), plans as ghosts and simulated runs solid.

mod encode;
pub mod experiment;
mod page;
mod robot;
pub mod sweep;

use std::path::{Path, PathBuf};

use serde::Serialize;
use solo12_model::Data;

pub use encode::{PackedChannels, pack_channels};
pub use robot::RobotView;

use crate::error::ExperimentError;

/// One motion: its tracks on the grid `t0 + i·dt`, the contact plan and the metrics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionView {
    /// Name in the menu.
    pub name: String,
    /// Group of the menu (the motion family).
    pub group: String,
    /// Time of sample 0 (s).
    pub t0: f64,
    /// Grid period (s).
    pub dt: f64,
    /// Link names of the contact effectors, in the column order of the foot forces.
    pub effectors: Vec<String>,
    /// Per effector, its contact phases.
    pub contacts: Vec<Vec<ContactView>>,
    /// Plans and runs.
    pub tracks: Vec<TrackView>,
    /// The motion's metrics, (label, value).
    pub metrics: Vec<(String, String)>,
}

/// A contact phase of the contact plan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ContactView {
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
    /// Contact point (m, world).
    pub position: [f64; 3],
}

/// How a track is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackKind {
    /// A plan: a translucent ghost.
    #[default]
    Plan,
    /// A simulated run: a solid robot casting shadows.
    Simulated,
}

/// One robot trajectory of a motion; per-sample series are end to end, sample `i` at
/// `t0 + i·dt`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackView {
    /// Label in the legend (unique within the motion).
    pub label: String,
    /// Ghost or solid.
    pub kind: TrackKind,
    /// CSS colour of the track's ghost, CoM line and arrows.
    pub color: String,
    /// Shown when the motion opens.
    pub visible: bool,
    /// Configurations, `nq` per sample.
    pub q: Vec<f64>,
    /// CoM (m, world), 3 per sample; `None`: the model's CoM of `q`.
    pub com: Option<Vec<f64>>,
    /// Total contact force (N, world), 3 per sample, drawn at the CoM.
    pub net_force: Option<Vec<f64>>,
    /// Force of the ground on each effector (N, world), 3 per effector per sample.
    pub foot_forces: Option<Vec<f64>>,
    /// CoM error (m) and orientation error (rad), 2 per sample.
    pub errors: Option<Vec<f64>>,
    /// Pushes on the base.
    pub pushes: Vec<PushView>,
    /// The track's metrics, (label, value).
    pub metrics: Vec<(String, String)>,
}

/// A force on the base for a while.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PushView {
    /// Start (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// Force (N, world).
    pub force: [f64; 3],
}

/// What [`write`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewerFiles {
    /// The page.
    pub html: PathBuf,
    /// Bytes of the page and of every file it loads.
    pub bytes: u64,
}

/// Writes `out/viewer.html` and `out/viewer/` for `motions` of `robot`.
///
/// # Errors
/// [`ExperimentError::InvalidOption`] for a track whose series do not fit the robot or each
/// other; [`ExperimentError::Io`] if a file cannot be written.
pub fn write(
    out: &Path,
    robot: &RobotView,
    motions: &[MotionView],
) -> Result<ViewerFiles, ExperimentError> {
    let mut data = Data::new(&robot.model);
    let pages = motions
        .iter()
        .map(|m| page::motion_page(robot, &mut data, m))
        .collect::<Result<Vec<_>, _>>()?;
    page::write_files(out, robot, &pages)
}
