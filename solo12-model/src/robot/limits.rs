//! The robot file's `[limits]` applied to a model: torque limits and joint ranges.
//!
//! Per actuated joint: the torque limit is `torque_overrides[joint]`, else `torque`, else the
//! URDF's effort; the range is `ranges[joint]`, else the range of the longest key of
//! `ranges_by_suffix` that ends the joint's name, else the URDF's.

use super::file::LimitsSection;
use crate::error::ModelError;
use crate::model::Model;

/// Checks that every joint the section names exists, then replaces the limits.
///
/// # Errors
/// [`ModelError::UnknownName`] for a joint (or a suffix) that matches no actuated joint, the
/// kind naming the field.
pub(crate) fn apply(model: &mut Model, limits: &LimitsSection) -> Result<(), ModelError> {
    let names: Vec<String> = model
        .actuated_joint_names()
        .into_iter()
        .map(str::to_owned)
        .collect();
    let unknown = |field: &str, name: &str| ModelError::UnknownName {
        kind: format!("joint (limits.{field})"),
        name: name.to_owned(),
    };
    for joint in limits.torque_overrides.keys() {
        if !names.contains(joint) {
            return Err(unknown("torque_overrides", joint));
        }
    }
    for joint in limits.ranges.keys() {
        if !names.contains(joint) {
            return Err(unknown("ranges", joint));
        }
    }
    for suffix in limits.ranges_by_suffix.keys() {
        if !names.iter().any(|n| n.ends_with(suffix.as_str())) {
            return Err(ModelError::UnknownName {
                kind: "joint name suffix (limits.ranges_by_suffix)".to_owned(),
                name: suffix.clone(),
            });
        }
    }
    for name in &names {
        let joint = &model.joints[model.joint_index(name)?];
        let (iq, iv) = (joint.idx_q, joint.idx_v);
        let effort = limits
            .torque_overrides
            .get(name)
            .copied()
            .or(limits.torque)
            .unwrap_or(model.effort_limit[iv]);
        let [lower, upper] = range_of(limits, name).unwrap_or([
            model.lower_position_limit[iq],
            model.upper_position_limit[iq],
        ]);
        model.set_joint_limits(name, lower, upper, effort)?;
    }
    Ok(())
}

/// The range the section gives joint `name`, if any.
fn range_of(limits: &LimitsSection, name: &str) -> Option<[f64; 2]> {
    limits.ranges.get(name).copied().or_else(|| {
        limits
            .ranges_by_suffix
            .iter()
            .filter(|(suffix, _)| name.ends_with(suffix.as_str()))
            .max_by_key(|(suffix, _)| suffix.len())
            .map(|(_, range)| *range)
    })
}
