//! Ground contact of the bodies other than the feet: detection only, for telling a fall (a knee,
//! a hip or the base on the ground) from normal locomotion. The checked geometry adds no contact
//! force: the dynamics of both backends stay those of the foot spheres alone.
//!
//! # The checked geometry, from any floating-base model
//!
//! A URDF's `<collision>` elements are often meshes (Solo12's are), and the parsed
//! [`solo12_model::Model`] keeps only links (frames), joints and inertias; so the geometry is
//! derived from what every model has ([`body_colliders`]):
//!
//! - **a sphere of [`BodyGeometry::link_radius`] at the origin of each link frame** other than
//!   the feet: the origin of a URDF link is the joint that moves it, so these are the hips and
//!   knees of a leg (Solo12: `*_SHOULDER` at the HAA joint, `*_UPPER_LEG` at HFE, `*_LOWER_LEG`
//!   at the knee). Not checked: the foot frames; a link whose origin lies within
//!   `foot_radius + link_radius` of a foot centre on the same joint (its sphere overlaps the foot
//!   ball: that geometry is the foot); a second link at the same point of the same joint; links
//!   fixed to the world;
//! - **the root link as the box of its inertia** ([`BodyGeometry::base_box`]): the uniform box
//!   with the root body's mass and principal moments, centred at its centre of mass on its
//!   principal axes, half extents `h_k = √(3 (I_a + I_b − I_k) / (2 m))` (`a`, `b` the two other
//!   axes). Solo12: 0.22 × 0.12 × 0.023 m, about the size of its body shell. A mass concentrated
//!   near the centre gives a smaller box than the shell, spread-out masses a larger one.
//!
//! A body touches the ground when the lowest point of its primitive is at or below `z = 0`:
//! `gap = c_z − r` for a sphere of centre `c`, `gap = c_z − Σ_k |R_zk| h_k` for a box of centre
//! `c` and world rotation `R` (both world frame, metres).

use centroidal_dynamics::validate::check_positive;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};
use solo12_model::{FrameId, Kinematics, Model, Placement};

use crate::error::SimError;

/// How the bodies other than the feet are checked against the ground (see the [module
/// docs](self)). Plain data; checked by [`BodyGeometry::validate`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyGeometry {
    /// Radius (m) of the sphere checked at the origin of every non-foot link frame (hips,
    /// knees). Default 0.02 m, a default for small robots (the half-width of Solo12's knee
    /// and hip housings); a robot file sets its own (`[body] link_radius`). A larger radius
    /// reports a contact earlier, a smaller one lets a joint sink into the ground first.
    pub link_radius: f64,
    /// Whether the root link is checked as the box of its inertia (true) or as a sphere at its
    /// origin like the other links (false). Default true.
    pub base_box: bool,
}

impl Default for BodyGeometry {
    fn default() -> Self {
        Self {
            link_radius: 0.02,
            base_box: true,
        }
    }
}

impl BodyGeometry {
    /// Checks that the radius is finite and positive.
    pub fn validate(&self) -> Result<(), SimError> {
        check_positive("body_geometry.link_radius", self.link_radius)?;
        Ok(())
    }
}

/// A primitive of a [`BodyCollider`], in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyShape {
    /// A sphere of this radius (m) centred on the collider's frame.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box centred on the collider's frame, along its axes.
    Box {
        /// Half extents along the frame's x, y, z axes (m).
        half_extents: Vector3<f64>,
    },
}

/// A primitive attached to a link, checked against the ground plane `z = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyCollider {
    /// The link it belongs to: its index in [`Model::frames`] (the URDF link).
    pub link: usize,
    /// The joint it moves with.
    pub joint: usize,
    /// The primitive's frame in the joint's frame.
    pub placement: Placement,
    /// The primitive.
    pub shape: BodyShape,
}

impl BodyCollider {
    /// Height of the primitive's lowest point above the ground (m, negative below), given its
    /// joint's world placement `oMi`.
    #[must_use]
    pub fn gap(&self, joint_placement: &Placement) -> f64 {
        let centre = joint_placement.act_point(&self.placement.translation);
        match self.shape {
            BodyShape::Sphere { radius } => centre.z - radius,
            BodyShape::Box { half_extents } => {
                let r = joint_placement.rotation * self.placement.rotation;
                let reach: f64 = (0..3).map(|k| r[(2, k)].abs() * half_extents[k]).sum();
                centre.z - reach
            }
        }
    }
}

/// A body other than a foot that touches the ground.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyContact {
    /// The link: its index in the model's frames (the URDF link), named by
    /// [`crate::Simulator::link_name`].
    pub link: usize,
    /// Signed distance between its primitive and the ground (m, world frame): ≤ 0.
    pub gap: f64,
}

/// The checked primitives of `model` with sphere feet of `foot_radius` on the frames `feet` (see
/// the [module docs](self)), in the order of the model's links.
///
/// Errors: an unknown foot frame, invalid `geometry`.
pub fn body_colliders(
    model: &Model,
    feet: &[FrameId],
    foot_radius: f64,
    geometry: &BodyGeometry,
) -> Result<Vec<BodyCollider>, SimError> {
    geometry.validate()?;
    let mut foot_centres = Vec::with_capacity(feet.len());
    for &f in feet {
        let frame = model.frame(f)?;
        foot_centres.push((frame.joint, frame.placement.translation));
    }
    let radius = geometry.link_radius;
    let mut colliders: Vec<BodyCollider> = Vec::new();
    for (link, frame) in model.frames().iter().enumerate() {
        let Some(joint) = frame.joint else { continue };
        if feet.contains(&FrameId(link)) {
            continue;
        }
        let root_box = (joint == 0 && is_root_link(&frame.placement) && geometry.base_box)
            .then(|| inertia_box(model, link))
            .flatten();
        if let Some(collider) = root_box {
            colliders.push(collider);
            continue;
        }
        let p = frame.placement.translation;
        let part_of_foot = foot_centres
            .iter()
            .any(|(j, c)| *j == Some(joint) && (c - p).norm() < foot_radius + radius);
        let duplicate = colliders
            .iter()
            .any(|c| c.joint == joint && (c.placement.translation - p).norm() < 1e-9);
        if part_of_foot || duplicate {
            continue;
        }
        colliders.push(BodyCollider {
            link,
            joint,
            placement: Placement::new(Matrix3::identity(), p),
            shape: BodyShape::Sphere { radius },
        });
    }
    Ok(colliders)
}

/// The first collider (lowest link index) that touches the ground at the kinematics `kin`.
pub(crate) fn first_touching(
    colliders: &[BodyCollider],
    kin: &Kinematics<'_>,
) -> Option<BodyContact> {
    colliders.iter().find_map(|c| {
        let gap = c.gap(kin.joint_placement(c.joint)?);
        (gap <= 0.0).then_some(BodyContact { link: c.link, gap })
    })
}

/// Whether a frame on the root joint is the root link (at the joint's origin, on its axes).
fn is_root_link(placement: &Placement) -> bool {
    placement.translation == Vector3::zeros() && placement.rotation == Matrix3::identity()
}

/// The uniform box with the root body's mass and principal moments, centred at its centre of
/// mass on its principal axes; `None` for a massless root.
fn inertia_box(model: &Model, link: usize) -> Option<BodyCollider> {
    let inertia = &model.joints().first()?.inertia;
    let m = inertia.mass;
    if m.is_nan() || m <= 0.0 {
        return None;
    }
    let eigen = SymmetricEigen::new(inertia.rotational);
    let i = eigen.eigenvalues;
    let half = |k: usize| {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        (1.5 * (i[a] + i[b] - i[k]).max(0.0) / m).sqrt()
    };
    let half_extents = Vector3::new(half(0), half(1), half(2));
    let mut axes = eigen.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    Some(BodyCollider {
        link,
        joint: 0,
        placement: Placement::new(axes, inertia.lever),
        shape: BodyShape::Box { half_extents },
    })
}
