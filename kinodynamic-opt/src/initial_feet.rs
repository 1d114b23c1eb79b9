//! The check that a robot's feet in its initial configuration stand on the plan's first
//! contacts.

use centroidal_dynamics::ContactPlan;
use centroidal_dynamics::validate::check_finite;
use nalgebra::Vector3;

use crate::{KinoError, KinodynamicOptimizer, MotionDescription};

/// The largest distance (m) between the foot of an effector in contact at the start of a
/// plan, in the initial configuration, and its contact raised by the contact height offset:
/// 1 cm, well above the fraction of a millimetre by which a robot standing on its nominal
/// footholds misses them, well below a step. diff-ik's `PlanStepper` holds the same bound.
pub const INITIAL_FOOT_TOLERANCE: f64 = 0.01;

/// `Err(InitialFeetOffContacts)` for the first foot of `feet` on its effector's first contact
/// phase at `t0` in `plan` that is farther than [`INITIAL_FOOT_TOLERANCE`] from its contact position raised by
/// `contact_height_offset` (world z, m).
fn check<S: AsRef<str>>(
    plan: &ContactPlan,
    t0: f64,
    feet: &[(S, Vector3<f64>)],
    contact_height_offset: f64,
) -> Result<(), KinoError> {
    check_finite("contact height offset", &[contact_height_offset])?;
    let lift = Vector3::new(0.0, 0.0, contact_height_offset);
    for (name, position) in feet {
        let name = name.as_ref();
        check_finite(
            &format!("initial position of foot {name}"),
            position.as_slice(),
        )?;
        let e = plan.effector_index(name)?;
        let first = plan
            .effector(e)
            .filter(|c| c.active_phase_index(t0) == Some(0))
            .and_then(|c| c.phases().first());
        let Some(phase) = first else {
            continue;
        };
        let distance = (position - (phase.position() + lift)).norm();
        if distance > INITIAL_FOOT_TOLERANCE {
            return Err(KinoError::InitialFeetOffContacts {
                effector: name.to_owned(),
                distance,
            });
        }
    }
    Ok(())
}

impl MotionDescription {
    /// Checks that the robot's feet `feet` (per effector of the plan, its foot position in the
    /// initial configuration, world, m) stand on the plan's first contacts: each foot whose
    /// first contact phase is active at `start_time` within [`INITIAL_FOOT_TOLERANCE`] of its
    /// contact position raised by `contact_height_offset` (world z, m: the foot ball's radius
    /// for ground points, as diff-ik's `contact_height_offset`). Feet in the air at the start
    /// are not checked.
    ///
    /// A robot standing at the origin given a plan that starts elsewhere fails here by the
    /// distance between the two, where the description alone can only report the plan's
    /// contacts out of the initial CoM's reach.
    ///
    /// # Errors
    /// [`KinoError::InitialFeetOffContacts`] naming the first foot off its contact and its
    /// distance; [`KinoError::Centroidal`] for a foot the plan does not name;
    /// [`KinoError::NonFinite`].
    pub fn check_initial_feet<S: AsRef<str>>(
        &self,
        feet: &[(S, Vector3<f64>)],
        contact_height_offset: f64,
    ) -> Result<(), KinoError> {
        check(
            &self.contact_plan,
            self.start_time,
            feet,
            contact_height_offset,
        )
    }
}

impl KinodynamicOptimizer {
    /// [`MotionDescription::check_initial_feet`] against the optimizer's contact plan (the
    /// description's, with its overrides): call it with the feet of the `q0` given to
    /// [`KinodynamicOptimizer::optimize`].
    ///
    /// # Errors
    /// As [`MotionDescription::check_initial_feet`].
    pub fn check_initial_feet<S: AsRef<str>>(
        &self,
        feet: &[(S, Vector3<f64>)],
        contact_height_offset: f64,
    ) -> Result<(), KinoError> {
        let dynamics = self.dynamics();
        check(
            dynamics.contact_plan(),
            dynamics.grid().t0(),
            feet,
            contact_height_offset,
        )
    }
}
