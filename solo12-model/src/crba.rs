//! The composite rigid-body algorithm (Featherstone 2008, §6.2), in the world frame.
//!
//! The joint-space inertia `M(q)` with `½ vᵀ M v` the kinetic energy. Backward pass: the composite
//! inertia of each subtree `oY_i = oI_i + Σ_children oY_c` (world frame, 6×6); then for joint `i`
//! and every joint `j` supporting it, `M_ji = oS_jᵀ (oY_i oS_i)`. The full symmetric matrix is
//! written (Pinocchio fills only the upper triangle).

use nalgebra::{DMatrix, Matrix6};

use crate::data::Data;
use crate::error::Error;
use crate::kinematics::{check_configuration, inertia_pass, jacobian_pass, placement_pass};
use crate::model::Model;

/// Fills the composite inertias `oY_i` of every subtree (world frame). Needs the placement pass.
pub(crate) fn composite_pass(model: &Model, data: &mut Data) {
    for i in 0..model.joints.len() {
        data.oy[i] = data.oinertia[i].to_matrix();
    }
    for i in (0..model.joints.len()).rev() {
        if let Some(p) = model.joints[i].parent {
            let yi: Matrix6<f64> = data.oy[i];
            data.oy[p] += yi;
        }
    }
}

/// The joint-space mass matrix `M(q)` (CRBA). Read it with [`Data::mass_matrix`].
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    placement_pass(model, data, q);
    jacobian_pass(model, data);
    inertia_pass(model, data);
    composite_pass(model, data);
    let nv = model.nv;
    let (columns, _) = data.j.as_slice().as_chunks::<6>();
    let m = data.m.as_mut_slice();
    for (i, joint) in model.joints.iter().enumerate() {
        let y = &data.oy[i];
        for ci in joint.idx_v..joint.idx_v + joint.kind.nv() {
            let f = y * nalgebra::Vector6::from(columns[ci]);
            for &cj in &model.support_columns[i] {
                let s = &columns[cj];
                let mij = s[0] * f[0]
                    + s[1] * f[1]
                    + s[2] * f[2]
                    + s[3] * f[3]
                    + s[4] * f[4]
                    + s[5] * f[5];
                m[ci * nv + cj] = mij;
                m[cj * nv + ci] = mij;
            }
        }
    }
    Ok(&data.m)
}
