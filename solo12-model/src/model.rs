//! The immutable kinematic tree: joints in depth-first order with flat parent indices, the body
//! inertia carried by each joint, and named frames.

use nalgebra::{DVector, Unit, Vector3};

use centroidal_dynamics::validate::check_finite;

use crate::error::ModelError;
use crate::limits::{MAX_JOINTS, MAX_LINKS, MAX_NV, check_count};
use crate::spatial::{Inertia, Placement, axis_rotation, quaternion_rotation};
use crate::warning::ModelWarning;

/// How the tree is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseKind {
    /// The root link is fixed to the world.
    Fixed,
    /// The root link moves freely: a free-flyer joint (nq = 7, nv = 6) carries it.
    Floating,
}

/// The motion a joint allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Six degrees of freedom: `q = [x, y, z, qx, qy, qz, qw]` (the base placement in the world),
    /// `v = [linear; angular]` velocity of the base in the base frame.
    FreeFlyer,
    /// Rotation about a unit axis of the joint frame (URDF `revolute` and `continuous`).
    Revolute {
        /// The axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// Translation along a unit axis of the joint frame.
    Prismatic {
        /// The axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
}

impl JointKind {
    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        match self {
            JointKind::FreeFlyer => 7,
            _ => 1,
        }
    }

    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        match self {
            JointKind::FreeFlyer => 6,
            _ => 1,
        }
    }

    /// The joint's own placement `jMi(q)` for its configuration coordinates.
    #[inline]
    pub(crate) fn transform(&self, q: &[f64]) -> Placement {
        match self {
            JointKind::FreeFlyer => Placement::new(
                quaternion_rotation(&q[3..7]),
                Vector3::new(q[0], q[1], q[2]),
            ),
            JointKind::Revolute { axis } => {
                Placement::new(axis_rotation(axis, q[0]), Vector3::zeros())
            }
            JointKind::Prismatic { axis } => {
                Placement::new(nalgebra::Matrix3::identity(), axis.into_inner() * q[0])
            }
        }
    }
}

/// A moving joint and the rigid body it carries (the child link with every link fixed to it).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name (`root_joint` for the free-flyer).
    pub name: String,
    /// Its kind.
    pub kind: JointKind,
    /// The parent joint, `None` for a joint attached to the world.
    pub parent: Option<usize>,
    /// Placement of the joint frame in the parent joint's frame (at zero joint position).
    pub placement: Placement,
    /// Index of its first coordinate in `q`.
    pub idx_q: usize,
    /// Index of its first coordinate in `v`.
    pub idx_v: usize,
    /// Inertia of the carried body in the joint frame.
    pub inertia: Inertia,
}

/// Index of a frame in [`Model::frames`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

/// A named frame rigidly attached to a joint (or to the world).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The frame's name (the URDF link name).
    pub name: String,
    /// The joint it moves with, `None` when fixed to the world.
    pub joint: Option<usize>,
    /// Its placement in the joint frame (or the world).
    pub placement: Placement,
}

/// An immutable rigid-body model. Build it with [`crate::urdf`] or [`crate::solo12`]; compute with
/// a [`crate::Data`] made from it. Every model is within the sizes of [`crate::limits`], which the
/// loader enforces.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) base: BaseKind,
    pub(crate) joints: Vec<Joint>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) lower_position_limit: DVector<f64>,
    pub(crate) upper_position_limit: DVector<f64>,
    pub(crate) effort_limit: DVector<f64>,
    pub(crate) velocity_limit: DVector<f64>,
    pub(crate) total_mass: f64,
    /// Per velocity coordinate `k`, the previous coordinate on the path from the root to the
    /// joint of `k` (Pinocchio's `parents_fromRow`): `k − 1` within a joint, the last coordinate
    /// of the parent joint at a joint's first, `None` at a root. Following it from a joint's last
    /// coordinate visits the joint's support in O(depth), from linear storage.
    pub(crate) column_parent: Vec<Option<usize>>,
    /// What the loader accepted but reports, in the order it met them.
    pub(crate) warnings: Vec<ModelWarning>,
}

impl Model {
    /// The robot's name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What the loader accepted but reports about the description (questionable inertias,
    /// massless moving bodies), in tree order; empty for a clean description.
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// Whether the base is fixed or floating.
    pub fn base(&self) -> BaseKind {
        self.base
    }

    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The moving joints in depth-first order (a parent before its children).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Every frame (one per URDF link).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Gravity in the world frame (default `(0, 0, −9.81)` m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Sets gravity (world frame, m/s²); a non-finite component is refused.
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) -> Result<(), ModelError> {
        check_finite("gravity", gravity.as_slice())?;
        self.gravity = gravity;
        Ok(())
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// Lower position limits per configuration coordinate (−∞ for the free-flyer).
    pub fn lower_position_limit(&self) -> &DVector<f64> {
        &self.lower_position_limit
    }

    /// Upper position limits per configuration coordinate (+∞ for the free-flyer).
    pub fn upper_position_limit(&self) -> &DVector<f64> {
        &self.upper_position_limit
    }

    /// Effort limits per velocity coordinate (∞ for the free-flyer).
    pub fn effort_limit(&self) -> &DVector<f64> {
        &self.effort_limit
    }

    /// Velocity limits per velocity coordinate (∞ for the free-flyer).
    pub fn velocity_limit(&self) -> &DVector<f64> {
        &self.velocity_limit
    }

    /// Replaces the limits of the named joints: `(name, lower, upper, effort)`.
    pub fn set_joint_limits(
        &mut self,
        name: &str,
        lower: f64,
        upper: f64,
        effort: f64,
    ) -> Result<(), ModelError> {
        let joint = self.joint_index(name)?;
        let j = &self.joints[joint];
        if lower.is_nan()
            || upper.is_nan()
            || lower > upper
            || !effort.is_finite()
            || effort < 0.0
            || j.kind.nq() != 1
        {
            return Err(ModelError::InvalidLimits {
                joint: name.to_owned(),
                lower,
                upper,
            });
        }
        self.lower_position_limit[j.idx_q] = lower;
        self.upper_position_limit[j.idx_q] = upper;
        self.effort_limit[j.idx_v] = effort;
        Ok(())
    }

    /// Index in [`Model::joints`] of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Result<usize, ModelError> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| ModelError::UnknownName {
                kind: "joint".to_owned(),
                name: name.to_owned(),
            })
    }

    /// The frame with this name.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, ModelError> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .map(FrameId)
            .ok_or_else(|| ModelError::UnknownName {
                kind: "frame".to_owned(),
                name: name.to_owned(),
            })
    }

    /// The frame of an id, if it belongs to this model.
    pub fn frame(&self, id: FrameId) -> Result<&Frame, ModelError> {
        self.frames
            .get(id.0)
            .ok_or_else(|| ModelError::UnknownName {
                kind: "frame".to_owned(),
                name: format!("#{}", id.0),
            })
    }

    /// Names of the one-degree-of-freedom joints in `v` order (the actuated joints of a legged robot).
    pub fn actuated_joint_names(&self) -> Vec<&str> {
        self.joints
            .iter()
            .filter(|j| j.kind != JointKind::FreeFlyer)
            .map(|j| j.name.as_str())
            .collect()
    }

    /// Numbers the coordinates, enforces the size limits of [`crate::limits`] and computes the
    /// total mass.
    pub(crate) fn finish(mut self) -> Result<Model, ModelError> {
        let mut nq = 0;
        let mut nv = 0;
        for j in &mut self.joints {
            j.idx_q = nq;
            j.idx_v = nv;
            nq += j.kind.nq();
            nv += j.kind.nv();
        }
        self.nq = nq;
        self.nv = nv;
        self.column_parent = self
            .joints
            .iter()
            .flat_map(|j| {
                let parent_last = j.parent.map(|p| {
                    let parent = &self.joints[p];
                    parent.idx_v + parent.kind.nv() - 1
                });
                (0..j.kind.nv()).map(move |t| {
                    if t == 0 {
                        parent_last
                    } else {
                        Some(j.idx_v + t - 1)
                    }
                })
            })
            .collect();
        check_count("number of moving joints", self.joints.len(), MAX_JOINTS)?;
        check_count("velocity dimension nv", nv, MAX_NV)?;
        check_count("number of frames", self.frames.len(), MAX_LINKS)?;
        self.total_mass = self.joints.iter().map(|j| j.inertia.mass).sum();
        if self.base == BaseKind::Floating
            && !(self.total_mass.is_finite() && self.total_mass > 0.0)
        {
            return Err(ModelError::NonPositiveTotalMass {
                mass: self.total_mass,
            });
        }
        Ok(self)
    }
}
