//! Checks of a robot file's numbers before the model is built: each error names the field by
//! its path in the file (`feet.radius`, `limits.torque_overrides.FL_calf_joint`).

use centroidal_dynamics::gait::FootPairing;
use centroidal_dynamics::validate::{check_dimension, check_finite, check_positive, check_range};

use super::file::{ControllerSection, LimitsSection, ReachSection, RobotFile};
use crate::error::ModelError;

/// Number of feet of a quadruped.
pub(crate) const FEET: usize = 4;

impl RobotFile {
    /// Checks every number of the file (finite, within its documented range) and the number of
    /// foot frames it names.
    ///
    /// # Errors
    /// [`ModelError::NonFinite`], [`ModelError::OutOfRange`] or
    /// [`ModelError::DimensionMismatch`], `what` naming the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        check_positive("feet.radius", self.feet.radius)?;
        if let Some(frames) = &self.feet.frames {
            check_dimension("feet.frames", FEET, frames.len())?;
        }
        check_limits(&self.limits)?;
        check_positive("contact.friction", self.contact.friction)?;
        check_reach(&self.reach)?;
        for (name, value) in self.walk.fields() {
            check_optional(&format!("walk.{name}"), value)?;
        }
        for (name, value) in self.jump.fields() {
            check_optional(&format!("jump.{name}"), value)?;
        }
        for pairing in FootPairing::ALL {
            for (name, value) in self.two_beat(pairing).fields() {
                check_optional(&format!("{}.{name}", pairing.name()), value)?;
            }
        }
        check_controller(&self.controller)?;
        if let Some(rate) = self.ik.max_joint_rate {
            check_positive("ik.max_joint_rate", rate)?;
        }
        if let Some(radius) = self.body.link_radius {
            check_positive("body.link_radius", radius)?;
        }
        Ok(())
    }
}

/// A given optional number is finite.
fn check_optional(what: &str, value: Option<f64>) -> Result<(), ModelError> {
    match value {
        Some(v) => Ok(check_finite(what, &[v])?),
        None => Ok(()),
    }
}

fn check_limits(limits: &LimitsSection) -> Result<(), ModelError> {
    if let Some(torque) = limits.torque {
        check_positive("limits.torque", torque)?;
    }
    for (joint, &torque) in &limits.torque_overrides {
        check_positive(&format!("limits.torque_overrides.{joint}"), torque)?;
    }
    for (key, range) in &limits.ranges_by_suffix {
        check_interval(&format!("limits.ranges_by_suffix.{key}"), *range)?;
    }
    for (joint, range) in &limits.ranges {
        check_interval(&format!("limits.ranges.{joint}"), *range)?;
    }
    Ok(())
}

/// `[lower, upper]`: both finite, `lower <= upper`.
fn check_interval(what: &str, [lower, upper]: [f64; 2]) -> Result<(), ModelError> {
    check_finite(what, &[lower, upper])?;
    if lower > upper {
        return Err(ModelError::OutOfRange {
            what: format!("{what} (lower bound)"),
            value: lower,
            valid: format!("<= the upper bound {upper}"),
        });
    }
    Ok(())
}

fn check_reach(reach: &ReachSection) -> Result<(), ModelError> {
    if let Some(offset) = reach.hip_offset {
        check_finite("reach.hip_offset", &offset)?;
        for v in offset {
            check_range("reach.hip_offset", v, 0.0, f64::INFINITY)?;
        }
    }
    if let Some(length) = reach.max_leg_length {
        check_positive("reach.max_leg_length", length)?;
    }
    let e = reach.leg_extension;
    check_finite("reach.leg_extension", &[e])?;
    if !(e > 0.0 && e <= 1.0) {
        return Err(ModelError::OutOfRange {
            what: "reach.leg_extension".to_owned(),
            value: e,
            valid: "(0, 1]".to_owned(),
        });
    }
    let m = reach.standing_margin;
    check_finite("reach.standing_margin", &[m])?;
    check_range("reach.standing_margin", m, 1.0, f64::INFINITY)?;
    Ok(())
}

fn check_controller(c: &ControllerSection) -> Result<(), ModelError> {
    if let Some(w) = c.com_frequency {
        check_positive("controller.com_frequency", w)?;
    }
    if let Some(kb) = c.base_stiffness {
        check_finite("controller.base_stiffness", &kb)?;
        for k in kb {
            check_range("controller.base_stiffness", k, 0.0, f64::INFINITY)?;
        }
    }
    for (name, value) in [
        ("com_damping", c.com_damping),
        ("base_damping", c.base_damping),
        ("swing_stiffness", c.swing_stiffness),
        ("swing_damping", c.swing_damping),
        ("stance_damping", c.stance_damping),
        ("safe_damping", c.safe_damping),
    ] {
        if let Some(v) = value {
            check_range(&format!("controller.{name}"), v, 0.0, f64::INFINITY)?;
        }
    }
    Ok(())
}
