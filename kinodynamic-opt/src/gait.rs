//! Motion descriptions from the gait generators of `centroidal_dynamics::gait`, and Solo12's
//! reach limits.

use centroidal_dynamics::validate::check_finite;
use centroidal_dynamics::{GaitPlan, ReachLimit};
use nalgebra::{Rotation3, Vector3};

use crate::{KinoError, MotionDescription, ViaPoint};

/// Solo12's maximum distance between a hip point and its foot's contact (m). Tighter than
/// momentumopt's 0.3: with the hip points at the CoM's height, 0.3 lets a jump's push-off
/// stretch the legs straight (the hip joints sit about 2 cm above the CoM and the legs are
/// 0.32 m long), where differential inverse kinematics is singular; 0.26 keeps the knees bent.
pub const SOLO12_MAX_LEG_LENGTH: f64 = 0.26;

/// `|x|`, `|y|` of Solo12's hip points relative to the CoM in the robot's frame (m),
/// momentumopt's `eff_offset`.
pub const SOLO12_HIP_OFFSET: [f64; 2] = [0.2, 0.142];

/// Default weight of a gait's CoM via points (m⁻², per axis): the via points of a static walk
/// lean the CoM towards the next support triangle, those of a jump mark the flight apex.
pub const DEFAULT_VIA_WEIGHT: [f64; 3] = [100.0, 100.0, 10.0];

/// Solo12's reach limits for the feet `FL_FOOT FR_FOOT HL_FOOT HR_FOOT` of a robot with heading
/// `yaw` (rad): hip offsets [`SOLO12_HIP_OFFSET`] rotated onto world axes, maximum length
/// [`SOLO12_MAX_LEG_LENGTH`].
///
/// # Errors
/// [`KinoError::NonFinite`] for a non-finite `yaw`.
pub fn solo12_reach_limits(yaw: f64) -> Result<Vec<ReachLimit>, KinoError> {
    check_finite("heading", &[yaw])?;
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let [x, y] = SOLO12_HIP_OFFSET;
    let feet = [
        ("FL_FOOT", x, y),
        ("FR_FOOT", x, -y),
        ("HL_FOOT", -x, y),
        ("HR_FOOT", -x, -y),
    ];
    feet.iter()
        .map(|(name, ox, oy)| {
            ReachLimit::new(
                *name,
                SOLO12_MAX_LEG_LENGTH,
                r * Vector3::new(*ox, *oy, 0.0),
            )
            .map_err(KinoError::from)
        })
        .collect()
}

impl MotionDescription {
    /// The description of a gait plan for a robot of total mass `mass` (kg, the robot
    /// model's, e.g. `solo12_model::Model::total_mass`): its contacts, patterns,
    /// grid, CoM start (at rest), goal and via points (weight [`DEFAULT_VIA_WEIGHT`]), with the
    /// reach limits `reach` and default weights and settings. `com_offset` (world, m) is added
    /// to every CoM of the plan: the difference between the robot's actual initial CoM and the
    /// plan's nominal one (e.g. 3 mm for Solo12 standing on its feet).
    #[must_use]
    pub fn from_gait(
        gait: &GaitPlan,
        mass: f64,
        reach: Vec<ReachLimit>,
        com_offset: Vector3<f64>,
    ) -> Self {
        let mut initial = gait.initial_state();
        initial.com += com_offset;
        let mut d = Self::new(
            gait.contacts().clone(),
            gait.patterns().clone(),
            mass,
            gait.duration(),
            initial,
            gait.com_goal() + com_offset,
        );
        d.dt = gait.dt();
        d.start_time = gait.grid().t0();
        d.reach = reach;
        d.via_points = gait
            .com_via()
            .iter()
            .map(|v| ViaPoint {
                time: v.time,
                com: v.position + com_offset,
                weight: Vector3::from(DEFAULT_VIA_WEIGHT),
            })
            .collect();
        d
    }
}
