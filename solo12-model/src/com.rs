//! Centre of mass and its Jacobian.
//!
//! `c = Σ_i m_i c_i / m` over the bodies, `c_i` each body's centre of mass in the world frame.
//! The Jacobian `J_c` (3×nv, world axes) satisfies `ċ = J_c v`: the column of velocity coordinate
//! `k` of joint `j` is `(m_j^sub / m) (v_O,k + ω_k × c_j^sub)`, where `m_j^sub` and `c_j^sub` are the
//! mass and centre of mass of the subtree that joint `j` moves.

use nalgebra::Vector3;

use crate::data::Data;
use crate::error::ModelError;
use crate::input::{check_configuration, check_result};
use crate::kinematics::placement_pass;
use crate::model::Model;

/// Fills the subtree masses and mass-weighted centres, and the robot's centre of mass.
pub(crate) fn subtree_pass(model: &Model, data: &mut Data) {
    for (i, joint) in model.joints.iter().enumerate() {
        let mass = joint.inertia.mass;
        data.subtree_mass[i] = mass;
        data.subtree_mc[i] = data.omi[i].act_point(&joint.inertia.lever) * mass;
    }
    let mut total_mc = Vector3::zeros();
    let mut total_m = 0.0;
    for i in (0..model.joints.len()).rev() {
        match model.joints[i].parent {
            Some(p) => {
                data.subtree_mass[p] += data.subtree_mass[i];
                let mc = data.subtree_mc[i];
                data.subtree_mc[p] += mc;
            }
            None => {
                total_m += data.subtree_mass[i];
                total_mc += data.subtree_mc[i];
            }
        }
    }
    data.com = if total_m > 0.0 {
        total_mc / total_m
    } else {
        Vector3::zeros()
    };
}

/// The centre of mass of the robot in the world frame at configuration `q`.
pub fn center_of_mass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<Vector3<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    placement_pass(model, data, q, false);
    subtree_pass(model, data);
    check_result("center_of_mass", data.com.as_slice())?;
    Ok(data.com)
}

/// The centre-of-mass Jacobian (3×nv, world axes) at `q`; also updates the centre of mass.
/// Read it with [`Data::com_jacobian`].
pub fn jacobian_center_of_mass<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a nalgebra::Matrix3xX<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    placement_pass(model, data, q, true);
    subtree_pass(model, data);
    let total = model.total_mass;
    for (i, joint) in model.joints.iter().enumerate() {
        let m_sub = data.subtree_mass[i];
        let c_sub = if m_sub > 0.0 {
            data.subtree_mc[i] / m_sub
        } else {
            Vector3::zeros()
        };
        let scale = if total > 0.0 { m_sub / total } else { 0.0 };
        for k in joint.idx_v..joint.idx_v + joint.kind.nv() {
            let col = data.j.column(k);
            let v = Vector3::new(col[0], col[1], col[2]);
            let w = Vector3::new(col[3], col[4], col[5]);
            let lin = (v + w.cross(&c_sub)) * scale;
            data.jcom.set_column(k, &lin);
        }
    }
    check_result(
        "jacobian_center_of_mass: centre of mass",
        data.com.as_slice(),
    )?;
    check_result("jacobian_center_of_mass", data.jcom.as_slice())?;
    Ok(&data.jcom)
}
