//! What the robot module reads from the SRDF and the URDF beyond the model: the SRDF's group
//! state names and end-effector links, and whether a URDF link is a leaf of the kinematic tree.

use std::collections::HashMap;

use quick_xml::events::Event;

use crate::error::ModelError;

/// The names of the SRDF's `<group_state>` elements and the `parent_link` of its
/// `<end_effector>` elements, in document order.
#[derive(Debug, Default)]
pub(crate) struct SrdfSemantics {
    pub(crate) group_states: Vec<String>,
    pub(crate) end_effector_links: Vec<String>,
}

fn srdf_error(e: impl std::fmt::Display) -> ModelError {
    ModelError::Srdf {
        message: e.to_string(),
    }
}

/// Scans the SRDF text for its group states and end effectors.
pub(crate) fn srdf_semantics(srdf: &str) -> Result<SrdfSemantics, ModelError> {
    let mut reader = quick_xml::Reader::from_str(srdf);
    let mut out = SrdfSemantics::default();
    loop {
        let tag = match reader.read_event().map_err(srdf_error)? {
            Event::Start(tag) | Event::Empty(tag) => tag,
            Event::Eof => return Ok(out),
            _ => continue,
        };
        let (target, attribute) = match tag.local_name().as_ref() {
            b"group_state" => (&mut out.group_states, "name"),
            b"end_effector" => (&mut out.end_effector_links, "parent_link"),
            _ => continue,
        };
        if let Some(a) = tag.try_get_attribute(attribute).map_err(srdf_error)? {
            target.push(a.unescape_value().map_err(srdf_error)?.into_owned());
        }
    }
}

/// The first moving joint below URDF link `link` (through any chain of joints), if any: `None`
/// means the link is a leaf of the kinematic tree (only fixed joints hang below it).
pub(crate) fn moving_descendant(robot: &urdf_rs::Robot, link: &str) -> Option<String> {
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for joint in &robot.joints {
        children
            .entry(joint.parent.link.as_str())
            .or_default()
            .push(joint);
    }
    let mut stack = vec![link];
    // The URDF loaded as a model, so its joints form a tree: the walk ends.
    while let Some(current) = stack.pop() {
        for joint in children.get(current).map(Vec::as_slice).unwrap_or(&[]) {
            if !matches!(joint.joint_type, urdf_rs::JointType::Fixed) {
                return Some(joint.name.clone());
            }
            stack.push(joint.child.link.as_str());
        }
    }
    None
}
