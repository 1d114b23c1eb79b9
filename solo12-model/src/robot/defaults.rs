//! The robot-dependent defaults of a robot file, filled in from the derived quantities.
//!
//! | field | default |
//! |---|---|
//! | `walk.com_height`, `jump.com_height` | [`crate::Robot::standing_com_height`] |
//! | other `[walk]`, `[jump]` fields | `WalkSettings::default()`, `JumpSettings::default()` |
//! | `reach.hip_offset`, `reach.max_leg_length` | derived (see [`super::ReachSection`]); `hip_offset` stays unset when derived per leg |
//! | `controller.com_frequency` ω | 20 rad/s |
//! | `controller.com_damping` | `2 ω` (critically damped) |
//! | `controller.base_stiffness` | `I ω²`, per base axis |
//! | `controller.base_damping` | `1.5 ω` (damping ratio 0.75) |
//! | `controller.swing_stiffness`, `swing_damping`, `stance_damping` | `120 m`, `2.4 m`, `0.4 m` |
//! | `controller.safe_damping` | `0.19 m L²` (`L` the shortest stretched hip-to-foot length) |
//! | `ik.max_joint_rate` | the smallest URDF velocity limit of the actuated joints |
//! | `body.link_radius` | the foot radius |

use centroidal_dynamics::gait::FootPairing;

use super::derive::Derived;
use super::file::{ControllerSection, RobotFile};
use crate::model::Model;

/// Default natural frequency of the CoM loop (rad/s).
pub const DEFAULT_COM_FREQUENCY: f64 = 20.0;

/// Per kilogram of robot: swing stiffness (N/m), swing damping (N·s/m), stance damping
/// (N·s/m). The feet's effective masses grow with the robot's, so these keep the impedance's
/// frequencies and damping ratios across sizes.
const PER_KG: [f64; 3] = [120.0, 2.4, 0.4];

/// Safe joint damping per kg·m² of `m L²` (N·m·s/rad per kg·m²): a leg's inertia about its hip
/// grows as its mass times its length squared.
const SAFE_DAMPING_PER_INERTIA: f64 = 0.19;

/// The gains of `[controller]` as plain numbers, every default filled in (units as in
/// [`ControllerSection`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)]
pub struct ControllerGains {
    pub com_frequency: f64,
    pub com_damping: f64,
    pub base_stiffness: [f64; 3],
    pub base_damping: f64,
    pub swing_stiffness: f64,
    pub swing_damping: f64,
    pub stance_damping: f64,
    pub safe_damping: f64,
}

impl ControllerGains {
    /// The section's values; a field left unset (a section not filled by
    /// [`crate::Robot`]) reads as 0, except `com_frequency` ([`DEFAULT_COM_FREQUENCY`]).
    pub fn from_section(c: &ControllerSection) -> Self {
        Self {
            com_frequency: c.com_frequency.unwrap_or(DEFAULT_COM_FREQUENCY),
            com_damping: c.com_damping.unwrap_or(0.0),
            base_stiffness: c.base_stiffness.unwrap_or([0.0; 3]),
            base_damping: c.base_damping.unwrap_or(0.0),
            swing_stiffness: c.swing_stiffness.unwrap_or(0.0),
            swing_damping: c.swing_damping.unwrap_or(0.0),
            stance_damping: c.stance_damping.unwrap_or(0.0),
            safe_damping: c.safe_damping.unwrap_or(0.0),
        }
    }
}

impl Derived {
    /// Fills every robot-dependent default of `file` that the file leaves out.
    pub(crate) fn fill_defaults(&self, model: &Model, file: &mut RobotFile) {
        file.walk = file.walk.filled(self.com_height);
        file.jump = file.jump.filled(self.com_height);
        let walk_com_height = file.walk.settings(self.com_height).com_height;
        file.trot = file.trot.filled(FootPairing::Trot, walk_com_height);
        file.pace = file.pace.filled(FootPairing::Pace, walk_com_height);
        file.bound = file.bound.filled(FootPairing::Bound, walk_com_height);
        file.reach.max_leg_length = Some(self.max_leg_length);
        file.controller = controller(&file.controller, model.total_mass(), self);
        let slowest = model
            .velocity_limit()
            .iter()
            .copied()
            .filter(|v| v.is_finite() && *v > 0.0)
            .fold(f64::INFINITY, f64::min);
        if file.ik.max_joint_rate.is_none() && slowest.is_finite() {
            file.ik.max_joint_rate = Some(slowest);
        }
        file.body.link_radius = file.body.link_radius.or(Some(file.feet.radius));
    }
}

fn controller(c: &ControllerSection, mass: f64, derived: &Derived) -> ControllerSection {
    let w = c.com_frequency.unwrap_or(DEFAULT_COM_FREQUENCY);
    let i = derived.inertia;
    let [swing_k, swing_d, stance_d] = PER_KG.map(|per_kg| per_kg * mass);
    let safe_d = SAFE_DAMPING_PER_INERTIA * mass * derived.stretched_leg.powi(2);
    ControllerSection {
        com_frequency: Some(w),
        com_damping: c.com_damping.or(Some(2.0 * w)),
        base_stiffness: c
            .base_stiffness
            .or(Some([i.x * w * w, i.y * w * w, i.z * w * w])),
        base_damping: c.base_damping.or(Some(1.5 * w)),
        swing_stiffness: c.swing_stiffness.or(Some(swing_k)),
        swing_damping: c.swing_damping.or(Some(swing_d)),
        stance_damping: c.stance_damping.or(Some(stance_d)),
        safe_damping: c.safe_damping.or(Some(safe_d)),
    }
}
