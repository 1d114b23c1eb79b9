//! Building a [`Model`] from URDF.
//!
//! A streaming scan of the text comes first: it enforces the limits of [`crate::limits`] (text
//! size, XML nesting depth, numbers of links and joints) before anything recursive runs, and
//! rejects a text with several `<robot>` elements; it also finds the `<visual>`, `<collision>`
//! and `<material>` elements, which are left out of the text the parser reads (dynamics does not
//! need them, and a texture without a file name would not parse). Parsing is then done by
//! `urdf-rs`; this module checks the description (tree structure, finite numbers, a finite total
//! mass, non-zero axes, the `<limit>` that revolute and prismatic joints require) and builds the
//! kinematic tree:
//! - every `revolute`, `continuous` and `prismatic` joint becomes a moving joint (a continuous
//!   joint is a revolute joint with one coordinate and no limits; Pinocchio instead uses two
//!   coordinates `(cos, sin)` for it);
//! - every `fixed` joint is merged: the child link's inertia is added to its parent body, and the
//!   child link keeps its own frame;
//! - inertias are checked on the merged moving bodies (below): a body that is not physical is
//!   [`ModelError::InvalidInertia`] or [`ModelError::NegativeMass`] naming it; what is
//!   questionable but accepted is a [`crate::ModelWarning`] of [`Model::warnings`];
//! - with [`BaseKind::Floating`] a free-flyer joint named `root_joint` carries the root link;
//! - a joint with a `<mimic>` element is refused ([`ModelError::UnsupportedMimic`], or
//!   [`ModelError::MissingMimickedJoint`] when the mimicked joint does not exist): every joint
//!   of a [`Model`] is independent, and a coupling is never dropped silently.
//!
//! The inertia rule: a body's principal moments about its centre of mass `λ₁ ≤ λ₂ ≤ λ₃` are
//! non-negative and obey the triangle inequality `λ₁ + λ₂ ≥ λ₃` for a real body. With the
//! violation `v = max(−λ₁, λ₃ − λ₁ − λ₂, 0)` in kg·m², a body is physical when
//! `v ≤ 1e-9 λ₃ + 1e-12` (the rounding of the description's numbers and of the merge), within
//! tolerance (a warning) when `v ≤ 1e-3 λ₃ + 1e-9`, and not physical beyond (an error). A link's
//! own inertia is classified the same way: a link beyond the tolerance, or of negative mass, is a
//! warning when its body is physical (dummy inertias of sensor frames and bases). Pinocchio
//! checks none of this when it loads a URDF; the rule refuses only what no rigid body can be.
//!
//! Joints are numbered depth first from the root, the children of a link taken in the
//! alphabetical order of their joint names. This is the order Pinocchio's URDF parser produces,
//! so configuration vectors are interchangeable with Pinocchio's.

use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

use nalgebra::{DVector, Matrix3, Unit, Vector3};

use crate::body_inertia::Bodies;
use crate::error::ModelError;
use crate::limits::{MAX_URDF_BYTES, check_count};
use crate::model::{BaseKind, Frame, Joint, JointKind, Model};
use crate::spatial::{Inertia, Placement};
use crate::xml_scan::{Scan, scan};

/// Loads a model from URDF text.
pub fn model_from_str(urdf: &str, base: BaseKind) -> Result<Model, ModelError> {
    let scan = scan(urdf)?;
    let robot = parse(&scan.dynamics_text(urdf))?;
    build(&robot, &scan, base)
}

/// Loads a model from a URDF file (at most [`MAX_URDF_BYTES`] of it are read).
pub fn model_from_file(path: impl AsRef<Path>, base: BaseKind) -> Result<Model, ModelError> {
    let path = path.as_ref();
    let io = |source| ModelError::Io {
        path: path.to_owned(),
        source,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_URDF_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    check_count(
        "URDF file size in bytes (counted up to the limit + 1)",
        bytes.len(),
        MAX_URDF_BYTES,
    )?;
    let text = String::from_utf8(bytes)
        .map_err(|e| io(std::io::Error::new(std::io::ErrorKind::InvalidData, e)))?;
    model_from_str(&text, base)
}

fn parse(urdf: &str) -> Result<urdf_rs::Robot, ModelError> {
    // urdf-rs reports an unknown joint type as a deserialisation error naming the variant;
    // it is a distinct mistake from malformed XML, so it gets its own error.
    urdf_rs::read_from_string(urdf).map_err(|e| {
        let message = e.to_string();
        if message.contains("unknown variant") {
            ModelError::UnknownJointType { message }
        } else {
            ModelError::Xml { message }
        }
    })
}

fn all_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// A link's inertia in its own frame; every number must be finite (its physical validity is
/// checked on the body it is merged into, [`check_bodies`]).
fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia, ModelError> {
    let inertial = &link.inertial;
    let i = &inertial.inertia;
    let nonfinite = |field| ModelError::NonFiniteValue {
        element: "link",
        name: link.name.clone(),
        field,
    };
    if !inertial.mass.value.is_finite() {
        return Err(nonfinite("mass"));
    }
    if !all_finite(&[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz]) {
        return Err(nonfinite("inertia"));
    }
    if !all_finite(&inertial.origin.xyz[..]) || !all_finite(&inertial.origin.rpy[..]) {
        return Err(nonfinite("inertial origin"));
    }
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let origin = Placement::from_xyz_rpy(*inertial.origin.xyz, *inertial.origin.rpy);
    Ok(Inertia::new(
        inertial.mass.value,
        origin.translation,
        origin.rotation * tensor * origin.rotation.transpose(),
    ))
}

fn placement_is_finite(p: &Placement) -> bool {
    all_finite(p.rotation.as_slice()) && all_finite(p.translation.as_slice())
}

fn joint_origin(joint: &urdf_rs::Joint) -> Result<Placement, ModelError> {
    if !all_finite(&joint.origin.xyz[..]) || !all_finite(&joint.origin.rpy[..]) {
        return Err(ModelError::NonFiniteValue {
            element: "joint",
            name: joint.name.clone(),
            field: "origin",
        });
    }
    Ok(Placement::from_xyz_rpy(
        *joint.origin.xyz,
        *joint.origin.rpy,
    ))
}

fn joint_axis(joint: &urdf_rs::Joint) -> Result<Unit<Vector3<f64>>, ModelError> {
    let axis = Vector3::from(*joint.axis.xyz);
    if !all_finite(axis.as_slice()) {
        return Err(ModelError::NonFiniteValue {
            element: "joint",
            name: joint.name.clone(),
            field: "axis",
        });
    }
    Unit::try_new(axis, 1e-9).ok_or_else(|| ModelError::ZeroAxis {
        joint: joint.name.clone(),
    })
}

/// Where a link's frame lives: on which moving joint, and where in that joint's frame.
#[derive(Clone, Copy)]
struct Attachment {
    joint: Option<usize>,
    placement: Placement,
}

struct Limits {
    lower: Vec<f64>,
    upper: Vec<f64>,
    effort: Vec<f64>,
    velocity: Vec<f64>,
}

/// The links of a URDF as a tree: each link's index by name, the joints below each link (sorted
/// by name), and the root link.
struct LinkGraph<'a> {
    link_index: HashMap<&'a str, usize>,
    children: Vec<Vec<usize>>,
    root: usize,
}

/// Checks the URDF's structure (unique names, existing links, one parent per link, one root)
/// and builds its tree.
fn link_graph(robot: &urdf_rs::Robot) -> Result<LinkGraph<'_>, ModelError> {
    if robot.links.is_empty() {
        return Err(ModelError::NoLinks);
    }
    let mut link_index = HashMap::new();
    for (i, link) in robot.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(ModelError::DuplicateLink {
                name: link.name.clone(),
            });
        }
    }
    let mut joint_names = HashMap::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        if joint_names.insert(joint.name.as_str(), j).is_some() {
            return Err(ModelError::DuplicateJoint {
                name: joint.name.clone(),
            });
        }
        let missing = |link: &str| ModelError::MissingLink {
            joint: joint.name.clone(),
            link: link.to_owned(),
        };
        let parent = *link_index
            .get(joint.parent.link.as_str())
            .ok_or_else(|| missing(&joint.parent.link))?;
        let child = *link_index
            .get(joint.child.link.as_str())
            .ok_or_else(|| missing(&joint.child.link))?;
        if parent == child {
            return Err(ModelError::SelfLoop {
                joint: joint.name.clone(),
                link: joint.child.link.clone(),
            });
        }
        if let Some(first) = parent_joint[child] {
            return Err(ModelError::MultipleParents {
                link: joint.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_joint[child] = Some(j);
        children[parent].push(j);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => {
            return Err(ModelError::JointCycle {
                link: robot.links[0].name.clone(),
            });
        }
        _ => {
            return Err(ModelError::MultipleRoots {
                roots: roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
            });
        }
    };
    for list in &mut children {
        list.sort_by(|&a, &b| robot.joints[a].name.cmp(&robot.joints[b].name));
    }
    Ok(LinkGraph {
        link_index,
        children,
        root,
    })
}

/// The joint that carries the root link: a free-flyer for a floating base, none for a fixed one.
fn root_attachment(base: BaseKind, joints: &mut Vec<Joint>, limits: &mut Limits) -> Attachment {
    match base {
        BaseKind::Floating => {
            joints.push(Joint {
                name: "root_joint".to_owned(),
                kind: JointKind::FreeFlyer,
                parent: None,
                placement: Placement::identity(),
                idx_q: 0,
                idx_v: 0,
                inertia: Inertia::zero(),
            });
            limits.lower.extend([f64::NEG_INFINITY; 7]);
            limits.upper.extend([f64::INFINITY; 7]);
            limits.effort.extend([f64::INFINITY; 6]);
            limits.velocity.extend([f64::INFINITY; 6]);
            Attachment {
                joint: Some(0),
                placement: Placement::identity(),
            }
        }
        BaseKind::Fixed => Attachment {
            joint: None,
            placement: Placement::identity(),
        },
    }
}

/// Merges a link into the body of the moving joint it is attached to (if any, else into the
/// world) and adds it to the robot's total mass; every accumulated quantity must stay finite.
fn merge_link(
    link: &urdf_rs::Link,
    at: &Attachment,
    joints: &[Joint],
    bodies: &mut Bodies,
) -> Result<(), ModelError> {
    let inertia = link_inertia(link)?;
    if !placement_is_finite(&at.placement) {
        return Err(ModelError::Overflow {
            link: link.name.clone(),
            quantity: "placement",
        });
    }
    let joint = at.joint.map(|j| (j, joints[j].name.as_str()));
    bodies.merge(&link.name, &inertia, joint, &at.placement)
}

/// Walks the tree from the root: numbers the moving joints, merges the links fixed to them and
/// records every link's frame.
fn walk_tree(
    robot: &urdf_rs::Robot,
    graph: &LinkGraph<'_>,
    root_at: Attachment,
    joints: &mut Vec<Joint>,
    limits: &mut Limits,
) -> Result<(Vec<Frame>, Bodies), ModelError> {
    let mut frames: Vec<Frame> = Vec::new();
    // Depth-first traversal with an explicit stack. A joint is numbered when its child link is
    // visited, so every parent precedes its children and each subtree is contiguous. Every link
    // is reached once because the structure has a single root and one parent per link; links on
    // a cycle are never reached.
    let mut visited = vec![false; robot.links.len()];
    let mut bodies = Bodies::default();
    let mut stack: Vec<(usize, Attachment, Option<usize>)> = vec![(graph.root, root_at, None)];
    while let Some((link, parent_at, via)) = stack.pop() {
        visited[link] = true;
        let at = match via {
            None => parent_at,
            Some(cj) => attach_child(&robot.joints[cj], parent_at, joints, limits)?,
        };
        merge_link(&robot.links[link], &at, joints, &mut bodies)?;
        frames.push(Frame {
            name: robot.links[link].name.clone(),
            joint: at.joint,
            placement: at.placement,
        });
        // Pushed in reverse so that they are visited in sorted order.
        for &cj in graph.children[link].iter().rev() {
            let child = graph.link_index[robot.joints[cj].child.link.as_str()];
            stack.push((child, at, Some(cj)));
        }
    }
    if let Some(unreached) = visited.iter().position(|v| !v) {
        return Err(ModelError::JointCycle {
            link: robot.links[unreached].name.clone(),
        });
    }
    Ok((frames, bodies))
}

/// Checks what the tree walk does not: every revolute and prismatic joint has a `<limit>`
/// element (the URDF requires it; the parser would fill a missing one with `[0, 0]`), and no
/// joint mimics another (the coupling is not modelled).
fn check_joint_elements(robot: &urdf_rs::Robot, scan: &Scan) -> Result<(), ModelError> {
    for joint in &robot.joints {
        let kind = match joint.joint_type {
            urdf_rs::JointType::Revolute => Some("revolute"),
            urdf_rs::JointType::Prismatic => Some("prismatic"),
            _ => None,
        };
        if let Some(kind) = kind
            && !scan.joints_with_limit.contains(&joint.name)
        {
            return Err(ModelError::MissingLimit {
                joint: joint.name.clone(),
                kind,
            });
        }
        if let Some(mimic) = &joint.mimic {
            let mimicked = mimic.joint.clone();
            let joint = joint.name.clone();
            return Err(if robot.joints.iter().any(|j| j.name == mimicked) {
                ModelError::UnsupportedMimic { joint, mimicked }
            } else {
                ModelError::MissingMimickedJoint { joint, mimicked }
            });
        }
    }
    Ok(())
}

fn build(robot: &urdf_rs::Robot, scan: &Scan, base: BaseKind) -> Result<Model, ModelError> {
    let graph = link_graph(robot)?;
    check_joint_elements(robot, scan)?;
    let mut joints: Vec<Joint> = Vec::new();
    let mut limits = Limits {
        lower: Vec::new(),
        upper: Vec::new(),
        effort: Vec::new(),
        velocity: Vec::new(),
    };
    let root_at = root_attachment(base, &mut joints, &mut limits);
    let (frames, bodies) = walk_tree(robot, &graph, root_at, &mut joints, &mut limits)?;
    let warnings = bodies.check_into(&mut joints)?;
    let model = Model {
        name: robot.name.clone(),
        base,
        joints,
        frames,
        nq: 0,
        nv: 0,
        gravity: Vector3::new(0.0, 0.0, -9.81),
        lower_position_limit: DVector::from_vec(limits.lower),
        upper_position_limit: DVector::from_vec(limits.upper),
        effort_limit: DVector::from_vec(limits.effort),
        velocity_limit: DVector::from_vec(limits.velocity),
        total_mass: 0.0,
        column_parent: Vec::new(),
        warnings,
    };
    model.finish()
}

/// Attaches the child link of `joint` below `parent`: merges it for a fixed joint, or creates a
/// moving joint (with its limits) and returns the new joint's frame.
fn attach_child(
    joint: &urdf_rs::Joint,
    parent: Attachment,
    joints: &mut Vec<Joint>,
    limits: &mut Limits,
) -> Result<Attachment, ModelError> {
    let origin = parent.placement.compose(&joint_origin(joint)?);
    let kind = match joint.joint_type {
        urdf_rs::JointType::Fixed => {
            return Ok(Attachment {
                joint: parent.joint,
                placement: origin,
            });
        }
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute {
            axis: joint_axis(joint)?,
        },
        urdf_rs::JointType::Prismatic => JointKind::Prismatic {
            axis: joint_axis(joint)?,
        },
        ref other => {
            return Err(ModelError::UnsupportedJointType {
                joint: joint.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            });
        }
    };
    let (lower, upper) = match joint.joint_type {
        urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (joint.limit.lower, joint.limit.upper),
    };
    if lower.is_nan() || upper.is_nan() || lower > upper {
        return Err(ModelError::InvalidLimits {
            joint: joint.name.clone(),
            lower,
            upper,
        });
    }
    // A missing or meaningless effort or velocity limit means no limit.
    let limit_or_infinite = |x: f64| {
        if x.is_nan() || x <= 0.0 {
            f64::INFINITY
        } else {
            x
        }
    };
    limits.lower.push(lower);
    limits.upper.push(upper);
    limits.effort.push(limit_or_infinite(joint.limit.effort));
    limits
        .velocity
        .push(limit_or_infinite(joint.limit.velocity));
    joints.push(Joint {
        name: joint.name.clone(),
        kind,
        parent: parent.joint,
        placement: origin,
        idx_q: 0,
        idx_v: 0,
        inertia: Inertia::zero(),
    });
    Ok(Attachment {
        joint: Some(joints.len() - 1),
        placement: Placement::identity(),
    })
}
