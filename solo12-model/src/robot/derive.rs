//! The feet and the quantities derived from the model at the standing pose.

use nalgebra::{DVector, Matrix3, Vector3};

use super::checks::FEET;
use super::file::{FeetSection, RobotFile};
use super::semantics::{SrdfSemantics, moving_descendant};
use crate::centroidal::ccrba;
use crate::com::center_of_mass;
use crate::data::Data;
use crate::error::ModelError;
use crate::kinematics::forward_kinematics;
use crate::model::{FrameId, JointKind, Model};

/// The foot frames: `[feet] frames` in the file's order, else the SRDF's end-effector links
/// ordered front-left, front-right, hind-left, hind-right by the signs of their standing
/// positions in the base frame. Each must be a leaf of the URDF's kinematic tree.
pub(crate) fn feet(
    model: &Model,
    urdf: &str,
    standing: &DVector<f64>,
    section: &FeetSection,
    srdf: &SrdfSemantics,
) -> Result<Vec<FrameId>, ModelError> {
    let (names, field) = match &section.frames {
        Some(frames) => (frames.clone(), "feet.frames"),
        None => (srdf.end_effector_links.clone(), "SRDF end_effector"),
    };
    centroidal_dynamics::validate::check_dimension(field, FEET, names.len())?;
    let tree = urdf_rs::read_from_string(urdf).map_err(|e| ModelError::Xml {
        message: e.to_string(),
    })?;
    let mut feet = Vec::with_capacity(FEET);
    for name in &names {
        let id = model.frame_id(name).map_err(|_| ModelError::UnknownName {
            kind: format!("frame ({field})"),
            name: name.clone(),
        })?;
        if let Some(joint) = moving_descendant(&tree, name) {
            return Err(ModelError::RobotFile {
                field: field.to_owned(),
                reason: format!(
                    "foot frame `{name}` is not a leaf of the kinematic tree: moving joint `{joint}` hangs below it"
                ),
            });
        }
        if feet.contains(&id) {
            return Err(ModelError::RobotFile {
                field: field.to_owned(),
                reason: format!("foot frame `{name}` is named twice"),
            });
        }
        feet.push(id);
    }
    if section.frames.is_none() {
        feet = order_by_quadrant(model, standing, &feet)?;
    }
    Ok(feet)
}

/// The feet sorted front-left, front-right, hind-left, hind-right: by the signs of (x, y) of
/// their standing positions in the base frame, one foot per quadrant.
fn order_by_quadrant(
    model: &Model,
    standing: &DVector<f64>,
    feet: &[FrameId],
) -> Result<Vec<FrameId>, ModelError> {
    let mut data = Data::new(model);
    let kin = forward_kinematics(model, &mut data, standing.as_slice())?;
    let base = kin
        .joint_placement(0)
        .copied()
        .unwrap_or_else(crate::spatial::Placement::identity);
    let mut slots: [Option<FrameId>; FEET] = [None; FEET];
    for &foot in feet {
        let p = base
            .inverse()
            .act_point(&kin.frame_placement(foot)?.translation);
        let slot = match (p.x > 0.0, p.y > 0.0) {
            (true, true) => 0,
            (true, false) => 1,
            (false, true) => 2,
            (false, false) => 3,
        };
        if slots[slot].replace(foot).is_some() {
            return Err(ModelError::RobotFile {
                field: "SRDF end_effector".to_owned(),
                reason: format!(
                    "two feet stand in the same quadrant of the base frame (slot {slot} of FL, FR, HL, HR): give [feet] frames"
                ),
            });
        }
    }
    Ok(slots.iter().flatten().copied().collect())
}

/// Quantities derived once from the model at the standing pose.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Derived {
    pub(crate) com_height: f64,
    pub(crate) footholds: Vec<Vector3<f64>>,
    pub(crate) hip_offsets: Vec<Vector3<f64>>,
    pub(crate) max_leg_length: f64,
    /// The shortest stretched hip-to-foot length (m).
    pub(crate) stretched_leg: f64,
    pub(crate) inertia: Vector3<f64>,
}

/// The standing pose seen from the robot ground frame.
struct Stance {
    /// World → robot ground frame rotation (the base's heading).
    heading: Matrix3<f64>,
    /// The CoM (world).
    com: Vector3<f64>,
    /// The ground height (world z of the lowest foot ball's bottom).
    ground: f64,
}

impl Stance {
    /// A world point relative to the CoM, in the robot frame.
    fn relative_to_com(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.heading * (p - self.com)
    }
}

impl Derived {
    pub(crate) fn new(
        model: &Model,
        standing: &DVector<f64>,
        feet: &[FrameId],
        file: &RobotFile,
    ) -> Result<Self, ModelError> {
        let q = standing.as_slice();
        let radius = file.feet.radius;
        let mut data = Data::new(model);
        let com = center_of_mass(model, &mut data, q)?;
        let kin = forward_kinematics(model, &mut data, q)?;
        let base = kin.joint_placement(0).map(|p| p.rotation);
        let base = base.unwrap_or_else(Matrix3::identity);
        let feet_world: Vec<Vector3<f64>> = feet
            .iter()
            .map(|&f| kin.frame_placement(f).map(|p| p.translation))
            .collect::<Result<_, _>>()?;
        let lowest = feet_world.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        let stance = Stance {
            heading: heading(&base),
            com,
            ground: lowest - radius,
        };
        let footholds: Vec<Vector3<f64>> = feet_world
            .iter()
            .map(|p| {
                let mut g = stance.relative_to_com(p);
                g.z = p.z - radius - stance.ground;
                g
            })
            .collect();
        let (hip_offsets, stretched_leg) = reach(model, &kin, feet, &stance)?;
        let hip_offsets = match file.reach.hip_offset {
            Some([x, y]) => signed_offsets(&footholds, x, y),
            None => hip_offsets,
        };
        let inertia = composite_inertia(model, &mut data, q, &base)?;
        let com_height = com.z - stance.ground;
        let standing = standing_reach(&footholds, &hip_offsets, com_height);
        let derived = Self {
            com_height,
            footholds,
            hip_offsets,
            max_leg_length: file.reach.max_leg_length.unwrap_or_else(|| {
                (file.reach.standing_margin * standing)
                    .min(file.reach.leg_extension * stretched_leg + radius)
            }),
            stretched_leg,
            inertia,
        };
        derived.check_standing_reach(model, feet)?;
        Ok(derived)
    }

    /// Each standing foothold lies within its reach ball (centre `hip_offsets[k]` relative to
    /// the CoM, radius `max_leg_length`): the planners start from the standing pose.
    ///
    /// # Errors
    /// [`ModelError::OutOfRange`] for `reach.max_leg_length`, naming the foot.
    fn check_standing_reach(&self, model: &Model, feet: &[FrameId]) -> Result<(), ModelError> {
        let com = Vector3::new(0.0, 0.0, self.com_height);
        for ((foothold, hip), &foot) in self.footholds.iter().zip(&self.hip_offsets).zip(feet) {
            let distance = (foothold - (com + hip)).norm();
            if distance >= self.max_leg_length {
                let name = &model.frames[foot.0].name;
                return Err(ModelError::OutOfRange {
                    what: "reach.max_leg_length".to_owned(),
                    value: self.max_leg_length,
                    valid: format!(
                        "> {distance:.4}, the distance of the standing foothold of `{name}` from its reach-ball centre (give a larger reach.max_leg_length)"
                    ),
                });
            }
        }
        Ok(())
    }
}

/// The largest distance of a standing foothold (robot ground frame) from its reach-ball centre
/// (`hip_offsets`, relative to the CoM at `com_height` above the ground).
fn standing_reach(
    footholds: &[Vector3<f64>],
    hip_offsets: &[Vector3<f64>],
    com_height: f64,
) -> f64 {
    let com = Vector3::new(0.0, 0.0, com_height);
    footholds
        .iter()
        .zip(hip_offsets)
        .map(|(f, hip)| (f - (com + hip)).norm())
        .fold(0.0, f64::max)
}

/// The rotation from the world to the robot ground frame: about z by minus the base's heading.
fn heading(base: &Matrix3<f64>) -> Matrix3<f64> {
    let yaw = base[(1, 0)].atan2(base[(0, 0)]);
    *nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), -yaw).matrix()
}

/// `(±x, ±y, 0)` with the signs of each foothold's x and y.
fn signed_offsets(footholds: &[Vector3<f64>], x: f64, y: f64) -> Vec<Vector3<f64>> {
    footholds
        .iter()
        .map(|f| Vector3::new(x.copysign(f.x), y.copysign(f.y), 0.0))
        .collect()
}

/// The derived reach: per leg the hip flexion joint's origin relative to the CoM (robot
/// frame), and the shortest stretched hip-to-foot length.
fn reach(
    model: &Model,
    kin: &crate::frames::Kinematics<'_>,
    feet: &[FrameId],
    stance: &Stance,
) -> Result<(Vec<Vector3<f64>>, f64), ModelError> {
    let mut hips = Vec::with_capacity(feet.len());
    let mut shortest = f64::INFINITY;
    for &foot in feet {
        let chain = leg_chain(model, foot)?;
        let hip = chain[1];
        let origin = kin
            .joint_placement(hip)
            .map(|p| p.translation)
            .unwrap_or_else(Vector3::zeros);
        hips.push(stance.relative_to_com(&origin));
        shortest = shortest.min(stretched_length(model, &chain, foot)?);
    }
    Ok((hips, shortest))
}

/// The largest distance from the hip flexion joint's origin to the foot frame over the knee
/// angle (the third moving joint from the base; joints below it held at zero).
///
/// With `t` the knee's origin in the hip frame, `R₀` the knee frame's rotation there, `b` the
/// foot in the knee frame and `u` the knee axis: `|p(θ)|² = |t|² + |b|² + 2 t'ᵀ R_u(θ) b` with
/// `t' = R₀ᵀ t`, largest when the parts of `t'` and `b` normal to `u` align:
/// `|t|² + |b|² + 2 (t'·u)(b·u) + 2 |t'⊥| |b⊥|`. A leg without a knee has the constant
/// hip-to-foot distance; a prismatic knee, `|t| + |b|`.
fn stretched_length(model: &Model, chain: &[usize], foot: FrameId) -> Result<f64, ModelError> {
    let frame = model.frame(foot)?;
    let below = |from: usize| {
        chain[from..].iter().rev().fold(frame.placement, |p, &j| {
            model.joints[j].placement.compose(&p)
        })
    };
    let Some(&knee) = chain.get(2) else {
        return Ok(frame.placement.translation.norm());
    };
    let t = model.joints[knee].placement.translation;
    let b = below(3).translation;
    let JointKind::Revolute { axis } = model.joints[knee].kind else {
        return Ok(t.norm() + b.norm());
    };
    let t_knee = model.joints[knee].placement.rotation.transpose() * t;
    let (t_axial, b_axial) = (t_knee.dot(&axis), b.dot(&axis));
    let t_normal = (t_knee - axis.into_inner() * t_axial).norm();
    let b_normal = (b - axis.into_inner() * b_axial).norm();
    let squared =
        t.norm_squared() + b.norm_squared() + 2.0 * (t_axial * b_axial + t_normal * b_normal);
    Ok(squared.max(0.0).sqrt())
}

/// The moving joints from the base (excluded) to the foot's joint, base first; at least two.
fn leg_chain(model: &Model, foot: FrameId) -> Result<Vec<usize>, ModelError> {
    let frame = model.frame(foot)?;
    let mut chain = Vec::new();
    let mut joint = frame.joint;
    while let Some(j) = joint {
        if model.joints[j].kind == JointKind::FreeFlyer {
            break;
        }
        chain.push(j);
        joint = model.joints[j].parent;
    }
    chain.reverse();
    if chain.len() < 2 {
        return Err(ModelError::RobotFile {
            field: "reach".to_owned(),
            reason: format!(
                "the leg of foot `{}` has {} moving joint(s): the derived reach needs a hip flexion joint (the second from the base); give [reach] hip_offset and max_leg_length",
                frame.name,
                chain.len()
            ),
        });
    }
    Ok(chain)
}

/// The diagonal of the composite rotational inertia about the CoM in base axes: the angular
/// block of `A_g` maps the base angular velocity (base axes) to `k` (world axes), so it is
/// `I_world R` and `Rᵀ (I_world R)` is the inertia in base axes.
fn composite_inertia(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    base: &Matrix3<f64>,
) -> Result<Vector3<f64>, ModelError> {
    let v = vec![0.0; model.nv()];
    let ag = ccrba(model, data, q, &v)?;
    let block: Matrix3<f64> = ag.fixed_view::<3, 3>(3, 3).into_owned();
    Ok((base.transpose() * block).diagonal())
}
