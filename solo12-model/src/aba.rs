//! The articulated-body algorithm (Featherstone 2008, §7.3, Table 7.1), in the world frame.
//!
//! Forward dynamics `a = M(q)⁻¹ (τ − C(q, v) v − g(q))` in O(n). Working in the world frame makes
//! every spatial quantity share one frame, so no transforms appear between passes:
//! 1. forward: `ov_i`, `oc_i = ov_i ×m (oS_i q̇_i)`, articulated inertia `I^A_i = oI_i`, bias
//!    `p^A_i = ov_i ×* (oI_i ov_i)`;
//! 2. backward: `U_i = I^A_i oS_i`, `D_i = oS_iᵀ U_i`, `u_i = τ_i − oS_iᵀ p^A_i`;
//!    `I^a = I^A_i − U_i D_i⁻¹ U_iᵀ`, `p^a = p^A_i + I^a oc_i + U_i D_i⁻¹ u_i` added to the parent;
//! 3. forward: `a'_i = oa_λ(i) + oc_i` (with `oa_0 = (−g, 0)`), `q̈_i = D_i⁻¹ (u_i − U_iᵀ a'_i)`,
//!    `oa_i = a'_i + oS_i q̈_i`.

use nalgebra::{DVector, Vector3};

use crate::data::Data;
use crate::error::{Error, check_vector};
use crate::kinematics::{
    check_configuration, inertia_pass, jacobian_pass, placement_pass, subspace_times, velocity_pass,
};
use crate::model::{JointKind, Model};
use crate::rnea::gravity_acceleration;
use crate::spatial::{Force, Motion};

/// Forward dynamics (ABA): the generalized acceleration produced by the generalized forces `tau`
/// (the free-flyer's entries are a wrench on the base, in the base frame). Read it again with
/// [`Data::ddq`].
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    check_vector("tau", tau, model.nv)?;
    placement_pass(model, data, q);
    jacobian_pass(model, data);
    inertia_pass(model, data);
    velocity_pass(model, data, v);
    for i in 0..model.joints.len() {
        let inertia = data.oinertia[i];
        data.oy[i] = inertia.to_matrix();
        let ov = data.ov[i];
        data.of[i] = ov.cross_force(&inertia.momentum(&ov));
    }
    for i in (0..model.joints.len()).rev() {
        let joint = &model.joints[i];
        let k = joint.idx_v;
        let ia = data.oy[i];
        let pa = data.of[i].to_vector();
        let reduced = match joint.kind {
            // The free-flyer is always the root (the URDF loader puts it nowhere else) and its
            // motion subspace is invertible, so its articulated inertia is solved directly in the
            // forward pass: no projection to joint space is needed.
            JointKind::FreeFlyer => continue,
            _ => {
                let s = data.j.fixed_view::<6, 1>(0, k).into_owned();
                let u = ia * s;
                let d = s.dot(&u);
                if !d.is_finite() || d <= 0.0 {
                    return Err(singular(joint));
                }
                let dinv = 1.0 / d;
                let uu = tau[k] - s.dot(&pa);
                data.ua.set_column(k, &u);
                data.u[k] = uu;
                data.dinv[i][(0, 0)] = dinv;
                (ia - u * u.transpose() * dinv, u * (dinv * uu))
            }
        };
        if let Some(p) = joint.parent {
            let (ia_reduced, u_dinv_u) = reduced;
            let pa_reduced = pa + ia_reduced * data.oc[i].to_vector() + u_dinv_u;
            data.oy[p] += ia_reduced;
            let f = Force::new(
                pa_reduced.fixed_rows::<3>(0).into(),
                pa_reduced.fixed_rows::<3>(3).into(),
            );
            data.of[p] += f;
        }
    }
    let gravity = gravity_acceleration(model);
    for (i, joint) in model.joints.iter().enumerate() {
        let k = joint.idx_v;
        let a_parent = match joint.parent {
            Some(p) => data.oa[p],
            None => gravity,
        };
        let a_prime = (a_parent + data.oc[i]).to_vector();
        match joint.kind {
            JointKind::FreeFlyer => {
                // I^A a + p^A = oX*b τ_b, and a = a' + oS ν̇ with oS = oXb.
                let base = data.omi[i];
                let wrench = base.act_force(&Force::new(
                    Vector3::new(tau[k], tau[k + 1], tau[k + 2]),
                    Vector3::new(tau[k + 3], tau[k + 4], tau[k + 5]),
                ));
                let chol = data.oy[i].cholesky().ok_or_else(|| singular(joint))?;
                let a = Motion::from_vector(&chol.solve(&(wrench - data.of[i]).to_vector()));
                let nu = base.act_inv_motion(&Motion::new(
                    a.linear - a_prime.fixed_rows::<3>(0),
                    a.angular - a_prime.fixed_rows::<3>(3),
                ));
                data.ddq.fixed_rows_mut::<6>(k).copy_from(&nu.to_vector());
                data.oa[i] = a;
                continue;
            }
            _ => {
                let qdd = data.dinv[i][(0, 0)] * (data.u[k] - data.ua.column(k).dot(&a_prime));
                data.ddq[k] = qdd;
            }
        }
        let sa = subspace_times(data, &joint.kind, k, &data.ddq.as_slice()[k..]);
        data.oa[i] = Motion::from_vector(&a_prime) + sa;
    }
    Ok(&data.ddq)
}

fn singular(joint: &crate::model::Joint) -> Error {
    Error::SingularArticulatedInertia {
        joint: joint.name.clone(),
    }
}
