//! A streaming pass over the URDF text before it is parsed: it enforces the limits of
//! [`crate::limits`] without building a tree (so without recursion), and records what the parsed
//! description loses: whether a joint has a `<limit>` element (the parser fills a missing one with
//! `[0, 0]`) and how many `<robot>` elements the text holds (the parser reads the first).

use std::collections::HashSet;

use quick_xml::events::{BytesStart, Event};

use crate::error::ModelError;
use crate::limits::{MAX_JOINTS, MAX_LINKS, MAX_URDF_BYTES, MAX_XML_DEPTH, check_count};

/// What the scan learns about a URDF text that passes it.
#[derive(Debug, Default)]
pub(crate) struct Scan {
    /// Names of the `<joint>` elements of the robot that hold a `<limit>` element.
    pub(crate) joints_with_limit: HashSet<String>,
}

fn xml_error(e: impl std::fmt::Display) -> ModelError {
    ModelError::Xml {
        message: e.to_string(),
    }
}

/// The unescaped value of attribute `name` of a start tag.
fn attribute(tag: &BytesStart<'_>, name: &str) -> Result<Option<String>, ModelError> {
    match tag.try_get_attribute(name).map_err(xml_error)? {
        Some(a) => Ok(Some(a.unescape_value().map_err(xml_error)?.into_owned())),
        None => Ok(None),
    }
}

/// Counts of the scan so far.
#[derive(Default)]
struct Counts {
    robots: usize,
    links: usize,
    joint_elements: usize,
    moving_joints: usize,
}

/// Scans `urdf`: its size, its nesting depth, one `<robot>`, the number of links and joints, and
/// the joints that have a `<limit>`.
pub(crate) fn scan(urdf: &str) -> Result<Scan, ModelError> {
    check_count("URDF text size (bytes)", urdf.len(), MAX_URDF_BYTES)?;
    let mut reader = quick_xml::Reader::from_str(urdf);
    let mut scan = Scan::default();
    let mut counts = Counts::default();
    let mut depth = 0_usize;
    // The name of the `<joint>` child of `<robot>` being read, if any.
    let mut joint: Option<String> = None;
    loop {
        let position = reader.buffer_position();
        let (tag, opens) = match reader.read_event().map_err(xml_error)? {
            Event::Start(tag) => (tag, true),
            Event::Empty(tag) => (tag, false),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                if depth == 1 {
                    joint = None;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let element_depth = depth + 1;
        check_count(
            &format!("XML nesting depth (element at byte {position})"),
            element_depth,
            MAX_XML_DEPTH,
        )?;
        visit(&tag, element_depth, &mut counts, &mut joint, &mut scan)?;
        if opens {
            depth = element_depth;
        } else if element_depth == 2 {
            joint = None;
        }
    }
    if counts.robots > 1 {
        return Err(ModelError::MultipleRobots {
            count: counts.robots,
        });
    }
    Ok(scan)
}

/// Records one element at `depth` (1 for `<robot>`).
fn visit(
    tag: &BytesStart<'_>,
    depth: usize,
    counts: &mut Counts,
    joint: &mut Option<String>,
    scan: &mut Scan,
) -> Result<(), ModelError> {
    match (depth, tag.name().as_ref()) {
        (_, b"robot") => counts.robots += 1,
        (2, b"link") => {
            counts.links += 1;
            check_count("number of URDF links", counts.links, MAX_LINKS)?;
        }
        (2, b"joint") => {
            counts.joint_elements += 1;
            check_count(
                "number of URDF joint elements",
                counts.joint_elements,
                MAX_LINKS,
            )?;
            if attribute(tag, "type")?.as_deref() != Some("fixed") {
                counts.moving_joints += 1;
                check_count(
                    "number of moving URDF joints",
                    counts.moving_joints,
                    MAX_JOINTS,
                )?;
            }
            *joint = Some(attribute(tag, "name")?.unwrap_or_default());
        }
        (3, b"limit") => {
            if let Some(name) = joint {
                scan.joints_with_limit.insert(name.clone());
            }
        }
        _ => {}
    }
    Ok(())
}
