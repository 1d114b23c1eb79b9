//! Motion descriptions from the gait generators of `centroidal_dynamics::gait`, and reach
//! limits from a robot's hip offsets and leg length.

use centroidal_dynamics::validate::check_finite;
use centroidal_dynamics::{GaitPlan, ReachLimit};
use nalgebra::{Rotation3, Vector3};

use crate::{KinoError, MotionDescription, SolverSettings, ViaPoint};

/// Default weight of a gait's CoM via points (m⁻², per axis): the via points of a static walk
/// lean the CoM towards the next support triangle, those of a jump mark the flight apex.
pub const DEFAULT_VIA_WEIGHT: [f64; 3] = [100.0, 100.0, 10.0];

/// The reach limits (2f) `‖p_e − (x + R(yaw) o_e)‖ <= L` of a robot with heading `yaw` (rad):
/// one per `(effector, o_e)` of `feet`, where `o_e` is the hip offset of the effector, the
/// centre of its reach ball relative to the CoM in the robot's frame (x forward, z up; m),
/// rotated about the vertical by the heading onto world axes, and `L = max_leg_length` (m)
/// the ball's radius. [`crate::solo12::reach_limits`] is Solo12's.
///
/// ```
/// use kinodynamic_opt::reach_limits;
/// use nalgebra::Vector3;
///
/// let feet = [("LEFT", Vector3::new(0.0, 0.1, 0.0)), ("RIGHT", Vector3::new(0.0, -0.1, 0.0))];
/// let limits = reach_limits(&feet, 0.3, std::f64::consts::FRAC_PI_2)?;
/// // Facing +y, the left hip is on the −x side of the CoM.
/// assert!((limits[0].offset() - Vector3::new(-0.1, 0.0, 0.0)).norm() < 1e-12);
/// # Ok::<(), kinodynamic_opt::KinoError>(())
/// ```
///
/// # Errors
/// [`KinoError::NonFinite`] for a non-finite `yaw`; [`KinoError::Centroidal`] for a
/// non-finite offset or a leg length that is not positive (as [`ReachLimit::new`]).
pub fn reach_limits<S: AsRef<str>>(
    feet: &[(S, Vector3<f64>)],
    max_leg_length: f64,
    yaw: f64,
) -> Result<Vec<ReachLimit>, KinoError> {
    check_finite("heading", &[yaw])?;
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    feet.iter()
        .map(|(name, offset)| {
            ReachLimit::new(name.as_ref(), max_leg_length, r * offset).map_err(KinoError::from)
        })
        .collect()
}

impl MotionDescription {
    /// The description of a gait plan for a robot of total mass `mass` (kg, the robot
    /// model's, e.g. `solo12_model::Model::total_mass`): its contacts, patterns,
    /// grid, CoM start (at rest), goal, via points (weight [`DEFAULT_VIA_WEIGHT`]) and heading
    /// (its reach offsets turn with it; set [`yaw_inertia`](Self::yaw_inertia) for a plan that
    /// turns), with the
    /// reach limits `reach`, the default weights and the settings of
    /// [`SolverSettings::for_robot`] for `mass` and the description's
    /// [`length_scale`](Self::length_scale). `com_offset` (world, m) is added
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
        d.heading = gait.heading().cloned();
        d.settings = SolverSettings::for_robot(mass, d.length_scale());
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
