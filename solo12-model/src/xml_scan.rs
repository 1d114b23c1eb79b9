//! A streaming pass over the URDF text before it is parsed: it enforces the limits of
//! [`crate::limits`] without building a tree (so without recursion), and records what the parsed
//! description loses: whether a joint has a `<limit>` element (the parser fills a missing one with
//! `[0, 0]`) and how many `<robot>` elements the text holds (the parser reads the first). It also
//! finds the elements that dynamics does not need, `<visual>` and `<collision>` of a link and the
//! robot's `<material>`s, so that the parser never reads them ([`Scan::dynamics_text`]): a
//! texture without a file name or a mesh the parser does not know does not block loading.

use std::borrow::Cow;
use std::collections::HashSet;
use std::ops::Range;

use quick_xml::events::{BytesStart, Event};

use crate::error::ModelError;
use crate::limits::{MAX_JOINTS, MAX_LINKS, MAX_URDF_BYTES, MAX_XML_DEPTH, check_count};

/// What the scan learns about a URDF text that passes it.
#[derive(Debug, Default)]
pub(crate) struct Scan {
    /// Names of the `<joint>` elements of the robot that hold a `<limit>` element.
    pub(crate) joints_with_limit: HashSet<String>,
    /// Byte ranges of the `<visual>` and `<collision>` elements of links and of the `<material>`
    /// elements of the robot, in text order.
    pub(crate) skipped: Vec<Range<usize>>,
}

impl Scan {
    /// The text without the [`Scan::skipped`] elements (borrowed when there are none).
    pub(crate) fn dynamics_text<'a>(&self, urdf: &'a str) -> Cow<'a, str> {
        if self.skipped.is_empty() {
            return Cow::Borrowed(urdf);
        }
        let mut text = String::with_capacity(urdf.len());
        let mut from = 0;
        for range in &self.skipped {
            text.push_str(&urdf[from..range.start]);
            from = range.end;
        }
        text.push_str(&urdf[from..]);
        Cow::Owned(text)
    }
}

/// Whether an element at `depth` (1 for `<robot>`) inside `parent` is skipped for dynamics.
fn is_skipped(name: &[u8], depth: usize, parent_is_link: bool) -> bool {
    match (depth, name) {
        (2, b"material") => true,
        (3, b"visual" | b"collision") => parent_is_link,
        _ => false,
    }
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
    let mut in_link = false;
    // The start and depth of the skipped element being read, if any.
    let mut skipping: Option<(usize, usize)> = None;
    loop {
        let position = reader.buffer_position() as usize;
        let (tag, opens) = match reader.read_event().map_err(xml_error)? {
            Event::Start(tag) => (tag, true),
            Event::Empty(tag) => (tag, false),
            Event::End(_) => {
                if let Some((start, at)) = skipping
                    && at == depth
                {
                    scan.skipped.push(start..reader.buffer_position() as usize);
                    skipping = None;
                }
                depth = depth.saturating_sub(1);
                if depth == 1 {
                    joint = None;
                    in_link = false;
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
        if skipping.is_none() && is_skipped(tag.name().as_ref(), element_depth, in_link) {
            if opens {
                skipping = Some((position, element_depth));
            } else {
                scan.skipped
                    .push(position..reader.buffer_position() as usize);
            }
        }
        if opens {
            depth = element_depth;
            if depth == 2 {
                in_link = tag.name().as_ref() == b"link";
            }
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
