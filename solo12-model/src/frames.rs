//! Frame placements and frame Jacobians of a configuration, read after forward kinematics.
//!
//! A frame `f` rigidly attached to joint `i` at `iMf` has world placement `oMf = oMi · iMf`. Its
//! Jacobian maps `v` to the frame's spatial velocity in one of three [`ReferenceFrame`]s. From the
//! world joint Jacobian columns `(v_O, ω)` (velocity of the world origin point and angular velocity,
//! world axes) of the joints supporting `i`:
//! - [`ReferenceFrame::World`]: `(v_O, ω)` as is;
//! - [`ReferenceFrame::LocalWorldAligned`]: `(v_O + ω × p_f, ω)`, the velocity of the frame's
//!   origin and the angular velocity on world axes;
//! - [`ReferenceFrame::Local`]: `(Rᵀ(v_O + ω × p_f), Rᵀ ω)`, the same on the frame's own axes.

use centroidal_dynamics::validate::check_dimension;
use nalgebra::{Matrix6xX, Vector3};

use crate::data::Data;
use crate::error::ModelError;
use crate::input::{check_placements, position_in_range};
use crate::model::{FrameId, Model};
use crate::spatial::Placement;

/// In which frame a Jacobian expresses velocities (Pinocchio's `ReferenceFrame`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Spatial velocity at the world origin, world axes.
    World,
    /// Velocity of the frame origin and angular velocity, frame axes.
    Local,
    /// Velocity of the frame origin and angular velocity, world axes.
    LocalWorldAligned,
}

/// The kinematics of one configuration: produced by [`crate::forward_kinematics`], it reads frame
/// placements and Jacobians without recomputing the joints.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<'a> {
    model: &'a Model,
    data: &'a Data,
}

impl<'a> Kinematics<'a> {
    pub(crate) fn new(model: &'a Model, data: &'a Data) -> Self {
        Self { model, data }
    }

    /// World placement `oMi` of joint `joint`.
    pub fn joint_placement(&self, joint: usize) -> Option<&Placement> {
        self.data.omi.get(joint)
    }

    /// World placement `oMf` of a frame ([`ModelError::NonFiniteResult`] if its position is
    /// beyond 2¹⁰¹⁹ m, the range the crate computes in).
    pub fn frame_placement(&self, frame: FrameId) -> Result<Placement, ModelError> {
        let f = self.model.frame(frame)?;
        let placement = match f.joint {
            Some(i) => self.data.omi[i].compose(&f.placement),
            None => f.placement,
        };
        check_placements("frame placement", std::slice::from_ref(&placement))?;
        Ok(placement)
    }

    /// Writes the 6×nv Jacobian of a frame, expressed in `reference`, into `out` (rows: linear
    /// then angular). Columns of joints that do not move the frame are zero. A frame whose world
    /// position is beyond the range the crate computes in (2¹⁰¹⁹ m, where its Jacobian could
    /// overflow `f64`) is [`ModelError::NonFiniteResult`].
    pub fn frame_jacobian(
        &self,
        frame: FrameId,
        reference: ReferenceFrame,
        out: &mut Matrix6xX<f64>,
    ) -> Result<(), ModelError> {
        let f = self.model.frame(frame)?;
        check_dimension("frame Jacobian columns", self.model.nv, out.ncols())?;
        out.as_mut_slice().fill(0.0);
        let Some(joint) = f.joint else {
            return Ok(());
        };
        let omi = &self.data.omi[joint];
        let p = omi.rotation * f.placement.translation + omi.translation;
        let (columns, _) = self.data.j.as_slice().as_chunks::<6>();
        let (out, _) = out.as_mut_slice().as_chunks_mut::<6>();
        if !position_in_range(&p) {
            return Err(ModelError::NonFiniteResult {
                what: "frame Jacobian: frame position".to_owned(),
                index: frame.0,
            });
        }
        // Within the position limit every entry below is bounded by a few times the largest
        // position ([`crate::limits::MAX_POSITION`]), so none overflows.
        let model = self.model;
        match reference {
            // The joint Jacobian's columns themselves.
            ReferenceFrame::World => write_support(model, joint, columns, out, |c| *c),
            // v + ω × p.
            ReferenceFrame::LocalWorldAligned => write_support(model, joint, columns, out, |c| {
                [
                    c[0] + c[4] * p.z - c[5] * p.y,
                    c[1] + c[5] * p.x - c[3] * p.z,
                    c[2] + c[3] * p.y - c[4] * p.x,
                    c[3],
                    c[4],
                    c[5],
                ]
            }),
            ReferenceFrame::Local => {
                let rt = (omi.rotation * f.placement.rotation).transpose();
                write_support(model, joint, columns, out, |c| {
                    let v = Vector3::new(c[0], c[1], c[2]);
                    let w = Vector3::new(c[3], c[4], c[5]);
                    let lin = rt * (v + w.cross(&p));
                    let ang = rt * w;
                    [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]
                })
            }
        }
        Ok(())
    }
}

/// Writes `column(J_k)` into `out[k]` for every velocity coordinate `k` of the joints that move
/// `joint` (itself included), following [`Model::column_parent`] from the joint's last
/// coordinate to the root: O(depth), from storage linear in nv.
#[inline(always)]
fn write_support(
    model: &Model,
    joint: usize,
    columns: &[[f64; 6]],
    out: &mut [[f64; 6]],
    column: impl Fn(&[f64; 6]) -> [f64; 6],
) {
    let j = &model.joints[joint];
    let mut current = (j.idx_v + j.kind.nv()).checked_sub(1);
    while let Some(k) = current {
        out[k] = column(&columns[k]);
        current = model.column_parent[k];
    }
}
