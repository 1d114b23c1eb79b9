//! The output of a gait generator: a motion description on the planning grid.

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{
    CentroidalError, CentroidalState, ContactPlan, HeadingProfile, MotionPatterns, TIME_TOLERANCE,
    TimeGrid, check,
};

/// The pose of the robot's ground frame in the world: origin on the ground under the CoM of
/// the nominal stance (world, m) and heading `yaw` (rad, about world z).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundPose {
    /// Origin of the ground frame (world, m); its z is the ground height.
    pub position: Vector3<f64>,
    /// Heading: the yaw of the frame's x axis about world z (rad).
    pub yaw: f64,
}

impl Default for GroundPose {
    fn default() -> Self {
        Self::origin()
    }
}

impl GroundPose {
    /// The pose at ground point `(x, y, 0)` with heading `yaw`.
    #[must_use]
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self {
            position: Vector3::new(x, y, 0.0),
            yaw,
        }
    }

    /// The world origin, heading along world x.
    #[must_use]
    pub fn origin() -> Self {
        Self {
            position: Vector3::zeros(),
            yaw: 0.0,
        }
    }

    /// A point of the ground frame in world coordinates: `R_z(yaw) p + position`.
    #[must_use]
    pub fn to_world(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation() * p + self.position
    }

    /// World from ground-frame rotation `R_z(yaw)`.
    #[must_use]
    pub fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), self.yaw)
    }

    /// The horizontal unit vector (world) of travel direction `direction` (rad, in the
    /// heading frame): `(cos(yaw + direction), sin(yaw + direction), 0)`.
    #[must_use]
    pub fn travel(&self, direction: f64) -> Vector3<f64> {
        let a = self.yaw + direction;
        Vector3::new(a.cos(), a.sin(), 0.0)
    }

    pub(crate) fn check(&self) -> Result<(), CentroidalError> {
        check::finite3(&self.position, || "start pose, position".to_owned())?;
        check::finite(self.yaw, || "start pose, yaw".to_owned())
    }
}

/// Which generator built a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GaitKind {
    /// A sequence of static-walk cycles ([`StaticWalk`](super::StaticWalk)).
    StaticWalk,
    /// A sequence of jumps ([`Jump`](super::Jump)).
    Jump,
    /// A trot ([`TwoBeatGait`](super::TwoBeatGait) with diagonal pairs).
    Trot,
    /// A pace ([`TwoBeatGait`](super::TwoBeatGait) with lateral pairs).
    Pace,
    /// A bound ([`TwoBeatGait`](super::TwoBeatGait) with fore and aft pairs).
    Bound,
    /// Consecutive gaits in one motion ([`plan_sequence`](super::plan_sequence)).
    Sequence,
}

/// A CoM via point: a hint of where the CoM should be at `time` (world, m), for an optimizer
/// that wants one (the paper's motion description has them; its network does not use them).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComViaPoint {
    /// Time (s), on the planning grid.
    pub time: f64,
    /// CoM position (world, m).
    pub position: Vector3<f64>,
}

/// A motion description on the planning grid: the contact plan, one motion pattern per cycle
/// or jump, the CoM's start, goal and via points, the swing apex height, the grid.
///
/// Every time in it is `i·dt` for an integer `i` (see [`crate::gait`]); the motion spans
/// `[0, duration]`, samples `t_i = i·dt`, `i = 0..=steps`. Contact positions are ground points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GaitPlanData")]
pub struct GaitPlan {
    kind: GaitKind,
    contacts: ContactPlan,
    patterns: MotionPatterns,
    grid: TimeGrid,
    duration: f64,
    start: GroundPose,
    com_start: Vector3<f64>,
    com_goal: Vector3<f64>,
    com_via: Vec<ComViaPoint>,
    swing_height: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    heading: Option<HeadingProfile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GaitPlanData {
    kind: GaitKind,
    contacts: ContactPlan,
    patterns: MotionPatterns,
    grid: TimeGrid,
    duration: f64,
    start: GroundPose,
    com_start: Vector3<f64>,
    com_goal: Vector3<f64>,
    com_via: Vec<ComViaPoint>,
    swing_height: f64,
    #[serde(default)]
    heading: Option<HeadingProfile>,
}

impl TryFrom<GaitPlanData> for GaitPlan {
    type Error = CentroidalError;
    fn try_from(d: GaitPlanData) -> Result<Self, Self::Error> {
        d.start.check()?;
        check::finite3(&d.com_start, || "gait plan, CoM start".to_owned())?;
        check::finite3(&d.com_goal, || "gait plan, CoM goal".to_owned())?;
        check::finite(d.swing_height, || "gait plan, swing height".to_owned())?;
        check::interval(d.grid.t0(), d.duration, || "gait plan, duration".to_owned())?;
        if d.grid.index_at(d.duration).is_none() {
            return Err(CentroidalError::OutOfRange {
                what: "gait plan, duration".to_owned(),
                value: d.duration,
                valid: "a time of the plan's grid".to_owned(),
            });
        }
        if let Some(h) = d
            .heading
            .as_ref()
            .filter(|h| h.initial_yaw() != d.start.yaw)
        {
            return Err(CentroidalError::OutOfRange {
                what: "gait plan, initial heading".to_owned(),
                value: h.initial_yaw(),
                valid: format!("the start pose's yaw, {}", d.start.yaw),
            });
        }
        if d.patterns.is_empty() {
            return Err(CentroidalError::Empty {
                what: "gait plan, motion patterns".to_owned(),
            });
        }
        for (k, v) in d.com_via.iter().enumerate() {
            check::finite3(&v.position, || format!("gait plan, CoM via point {k}"))?;
            check::finite(v.time, || format!("gait plan, CoM via point {k}, time"))?;
            if v.time < d.grid.t0() - TIME_TOLERANCE || v.time > d.duration + TIME_TOLERANCE {
                return Err(CentroidalError::OutOfRange {
                    what: format!("gait plan, CoM via point {k}, time"),
                    value: v.time,
                    valid: format!("[{}, {}]", d.grid.t0(), d.duration),
                });
            }
        }
        Ok(Self {
            kind: d.kind,
            contacts: d.contacts,
            patterns: d.patterns,
            grid: d.grid,
            duration: d.duration,
            start: d.start,
            com_start: d.com_start,
            com_goal: d.com_goal,
            com_via: d.com_via,
            swing_height: d.swing_height,
            heading: d.heading,
        })
    }
}

crate::json::json_io!(GaitPlan, GaitPlanData);

/// The parts of a plan, as the generators assemble them (already consistent).
pub(crate) struct GaitPlanParts {
    pub kind: GaitKind,
    pub contacts: ContactPlan,
    pub patterns: MotionPatterns,
    pub grid: TimeGrid,
    pub duration: f64,
    pub start: GroundPose,
    pub com_start: Vector3<f64>,
    pub com_goal: Vector3<f64>,
    pub com_via: Vec<ComViaPoint>,
    pub swing_height: f64,
    pub heading: Option<HeadingProfile>,
}

impl GaitPlan {
    pub(crate) fn from_parts(p: GaitPlanParts) -> Self {
        Self {
            kind: p.kind,
            contacts: p.contacts,
            patterns: p.patterns,
            grid: p.grid,
            duration: p.duration,
            start: p.start,
            com_start: p.com_start,
            com_goal: p.com_goal,
            com_via: p.com_via,
            swing_height: p.swing_height,
            heading: p.heading,
        }
    }

    /// Which generator built the plan.
    #[must_use]
    pub fn kind(&self) -> GaitKind {
        self.kind
    }

    /// The contact plan (effectors in the footholds' order; positions are ground points).
    #[must_use]
    pub fn contacts(&self) -> &ContactPlan {
        &self.contacts
    }

    /// The motion patterns: one per cycle or jump, the last flagged.
    #[must_use]
    pub fn patterns(&self) -> &MotionPatterns {
        &self.patterns
    }

    /// The planning grid: `t0 = 0`, step [`GaitPlan::dt`].
    #[must_use]
    pub fn grid(&self) -> TimeGrid {
        self.grid
    }

    /// The grid step (s).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.grid.dt()
    }

    /// The motion's duration (s): `steps · dt`.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The number of grid intervals `N = duration / dt` (the grid has `N + 1` samples).
    #[must_use]
    pub fn steps(&self) -> usize {
        self.grid.steps_in(self.duration).unwrap_or(0)
    }

    /// The robot's heading over the plan when it turns (see [Turning](crate::gait#turning));
    /// `None`: the start pose's heading throughout.
    #[must_use]
    pub fn heading(&self) -> Option<&HeadingProfile> {
        self.heading.as_ref()
    }

    /// The robot's ground-frame pose at the start.
    #[must_use]
    pub fn start_pose(&self) -> GroundPose {
        self.start
    }

    /// The CoM at the start (world, m): the start pose's origin raised by the CoM height.
    #[must_use]
    pub fn com_start(&self) -> Vector3<f64> {
        self.com_start
    }

    /// The state at rest at [`GaitPlan::com_start`]: zero linear and angular momentum.
    #[must_use]
    pub fn initial_state(&self) -> CentroidalState {
        CentroidalState::at_rest(self.com_start)
    }

    /// The CoM goal at the end (world, m): the start CoM moved by the sum of the cycles' or
    /// jumps' displacements.
    #[must_use]
    pub fn com_goal(&self) -> Vector3<f64> {
        self.com_goal
    }

    /// CoM via points, sorted by time (hints; see [`ComViaPoint`]).
    #[must_use]
    pub fn com_via(&self) -> &[ComViaPoint] {
        &self.com_via
    }

    /// The swing apex height for a kinematics solver (m): how far the foot rises at mid-swing
    /// above the higher of its lift-off and touchdown points (diff-ik's `swing_apex_height`).
    #[must_use]
    pub fn swing_height(&self) -> f64 {
        self.swing_height
    }

    /// The first contact position of every effector (world, ground points), in plan order.
    #[must_use]
    pub fn start_footholds(&self) -> Vec<Vector3<f64>> {
        self.contacts
            .effectors()
            .iter()
            .filter_map(|e| e.phases().first().map(|p| p.position()))
            .collect()
    }

    /// The last contact position of every effector (world, ground points), in plan order.
    #[must_use]
    pub fn final_footholds(&self) -> Vec<Vector3<f64>> {
        self.contacts
            .effectors()
            .iter()
            .filter_map(|e| e.phases().last().map(|p| p.position()))
            .collect()
    }
}
