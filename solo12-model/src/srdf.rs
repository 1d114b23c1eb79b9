//! Reading named configurations (`group_state`) from an SRDF.
//!
//! Only what a model needs is read: the joint values of a group state, mapped onto the model by
//! joint name (SRDFs list joints in any order). The free-flyer `root_joint` takes seven values
//! `x y z qx qy qz qw`. Joints the state does not mention keep their neutral value.

use crate::configuration::neutral;
use crate::error::ModelError;
use crate::model::Model;

/// The attributes `name="…"` of one XML start tag.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let mut rest = tag;
    while let Some(pos) = rest.find(name) {
        let before_ok = pos == 0 || rest[..pos].ends_with(|c: char| c.is_whitespace());
        let after = rest[pos + name.len()..].trim_start();
        if before_ok && let Some(after_eq) = after.strip_prefix('=') {
            let after_eq = after_eq.trim_start();
            let quote = after_eq.chars().next()?;
            if quote == '"' || quote == '\'' {
                let body = &after_eq[1..];
                let end = body.find(quote)?;
                return Some(&body[..end]);
            }
        }
        rest = &rest[pos + name.len()..];
    }
    None
}

fn srdf_error(message: impl Into<String>) -> ModelError {
    ModelError::Srdf {
        message: message.into(),
    }
}

/// The configuration of the SRDF group state `state` for `model`.
pub fn group_state_configuration(
    model: &Model,
    srdf: &str,
    state: &str,
) -> Result<Vec<f64>, ModelError> {
    let mut search = srdf;
    let body = loop {
        let start = search
            .find("<group_state")
            .ok_or_else(|| srdf_error(format!("no group_state named `{state}`")))?;
        let after = &search[start..];
        let tag_end = after
            .find('>')
            .ok_or_else(|| srdf_error("unterminated group_state tag"))?;
        let tag = &after[..tag_end];
        let end = after
            .find("</group_state>")
            .ok_or_else(|| srdf_error("group_state without its closing tag"))?;
        if attribute(tag, "name") == Some(state) {
            break &after[tag_end..end];
        }
        search = &after[end..];
    };
    let mut q = neutral(model);
    let mut rest = body;
    while let Some(start) = rest.find("<joint") {
        let after = &rest[start..];
        let tag_end = after
            .find('>')
            .ok_or_else(|| srdf_error("unterminated joint tag"))?;
        let tag = &after[..tag_end];
        let name = attribute(tag, "name").ok_or_else(|| srdf_error("joint without a name"))?;
        let value = attribute(tag, "value")
            .ok_or_else(|| srdf_error(format!("joint `{name}` without a value")))?;
        let values: Vec<f64> = value
            .split_whitespace()
            .map(|s| s.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| srdf_error(format!("joint `{name}` has a non-numeric value `{value}`")))?;
        let index = model.joint_index(name)?;
        let joint = &model.joints[index];
        if values.len() != joint.kind.nq() || values.iter().any(|v| !v.is_finite()) {
            return Err(srdf_error(format!(
                "joint `{name}` needs {} finite values, got `{value}`",
                joint.kind.nq()
            )));
        }
        q[joint.idx_q..joint.idx_q + values.len()].copy_from_slice(&values);
        rest = &after[tag_end..];
    }
    Ok(q)
}
