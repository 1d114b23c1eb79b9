//! The recursive Newton–Euler algorithm (Featherstone 2008, §5.3), in the world frame.
//!
//! `τ = M(q) a + C(q, v) v + g(q)`. Forward pass (root to leaves), with `oa_0 = (−g, 0)` so that
//! gravity acts as a base acceleration:
//! `ov_i = ov_λ(i) + oS_i q̇_i`, `oa_i = oa_λ(i) + oS_i q̈_i + ov_i ×m (oS_i q̇_i)`,
//! `of_i = oI_i oa_i + ov_i ×* (oI_i ov_i)`.
//! Backward pass: `τ_i = oS_iᵀ of_i`, `of_λ(i) += of_i`. All spatial quantities are at the world
//! origin on world axes; `τ` of the free-flyer is the base wrench in the base frame.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{Error, check_vector};
use crate::kinematics::{check_configuration, placement_pass, subspace_times};
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Motion};

/// Core of RNEA with a configurable base acceleration (gravity or none) and optional velocity and
/// acceleration (treated as zero when absent). Inputs must have been checked.
pub(crate) fn rnea_pass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    base_acceleration: Motion,
) {
    placement_pass(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let (ov_p, oa_p) = match joint.parent {
            Some(p) => (data.ov[p], data.oa[p]),
            None => (Motion::zero(), base_acceleration),
        };
        let mut ov = ov_p;
        let mut oa = oa_p;
        if let Some(v) = v {
            let vj = subspace_times(data, &joint.kind, joint.idx_v, &v[joint.idx_v..]);
            ov = ov_p + vj;
            oa = oa + ov.cross_motion(&vj);
        }
        if let Some(a) = a {
            oa = oa + subspace_times(data, &joint.kind, joint.idx_v, &a[joint.idx_v..]);
        }
        data.ov[i] = ov;
        data.oa[i] = oa;
        let inertia = &data.oinertia[i];
        data.of[i] = inertia.momentum(&oa) + ov.cross_force(&inertia.momentum(&ov));
    }
    for i in (0..model.joints.len()).rev() {
        let joint = &model.joints[i];
        let f = data.of[i];
        project_force(data, &joint.kind, joint.idx_v, &f);
        if let Some(p) = joint.parent {
            data.of[p] += f;
        }
    }
}

/// `τ_i = oS_iᵀ f`, written into `data.tau`.
#[inline]
fn project_force(data: &mut Data, kind: &JointKind, idx_v: usize, f: &Force) {
    let fv = f.to_vector();
    for k in idx_v..idx_v + kind.nv() {
        data.tau[k] = data.j.column(k).dot(&fv);
    }
}

pub(crate) fn gravity_acceleration(model: &Model) -> Motion {
    Motion::new(-model.gravity, nalgebra::Vector3::zeros())
}

/// Inverse dynamics `τ = M(q) a + C(q, v) v + g(q)` (RNEA). Read the result with [`Data::tau`].
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    check_vector("a", a, model.nv)?;
    rnea_pass(
        model,
        data,
        q,
        Some(v),
        Some(a),
        gravity_acceleration(model),
    );
    Ok(&data.tau)
}

/// The nonlinear effects `b(q, v) = C(q, v) v + g(q)` (RNEA with zero acceleration).
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    rnea_pass(model, data, q, Some(v), None, gravity_acceleration(model));
    Ok(&data.tau)
}

/// The generalized gravity `g(q)` (RNEA with zero velocity and acceleration).
pub fn generalized_gravity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    rnea_pass(model, data, q, None, None, gravity_acceleration(model));
    Ok(&data.tau)
}
