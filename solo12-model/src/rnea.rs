//! The recursive Newton–Euler algorithm (Featherstone 2008, §5.3), in the joints' own frames.
//!
//! `τ = M(q) a + C(q, v) v + g(q)`. Forward pass (root to leaves), every quantity in the frame of
//! joint `i`, with the world's acceleration `(−g, 0)` so that gravity acts as a base acceleration:
//! `v_i = iXλ v_λ + S_i q̇_i`, `a_i = iXλ a_λ + S_i q̈_i + v_i ×m (S_i q̇_i)`,
//! `f_i = I_i a_i + v_i ×* (I_i v_i)` with the body inertia `I_i` constant in its frame.
//! Backward pass: `τ_i = S_iᵀ f_i`, `f_λ += λX*i f_i`. The free-flyer's `τ` is the base wrench in
//! the base frame. Working in local frames keeps inertias and motion subspaces constant, which
//! makes this the cheapest of the crate's passes (the other algorithms work in the world frame, so
//! `aba(rnea(a)) = a` cross-checks the two formulations).

use nalgebra::{DVector, Vector3};

use crate::data::Data;
use crate::error::{Error, check_vector};
use crate::joint::{JointMotion, LocalFrame};
use crate::kinematics::check_configuration;
use crate::model::Model;
use crate::spatial::Motion;

/// The joint-frame motion `S_i x` of joint `i` for its velocity coordinates `x`.
#[inline]
fn local_motion(motion: &JointMotion, x: &[f64]) -> Motion {
    match motion {
        JointMotion::FreeFlyer => Motion::new(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        ),
        _ => motion.scalar_motion(x[0]),
    }
}

/// Core of RNEA with a configurable world acceleration (gravity or none) and optional velocity and
/// acceleration (treated as zero when absent). Fills the local joint placements (and `oMi` of the roots), the local velocities,
/// accelerations and forces, and `τ`. Inputs must have been checked.
pub(crate) fn rnea_pass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world_acceleration: Motion,
) {
    for (i, joint) in model.joints.iter().enumerate() {
        let motion = &model.motions[i];
        let limi = LocalFrame::new(
            motion,
            &joint.placement,
            model.rotation_free[i],
            &joint.kind,
            &q[joint.idx_q..joint.idx_q + joint.kind.nq()],
        );
        data.local_frames[i] = limi;
        if joint.parent.is_none() {
            data.omi[i] = limi.placement();
        }
        let (vp, ap) = match joint.parent {
            Some(p) => (
                limi.act_inv_motion(&data.v_local[p]),
                limi.act_inv_motion(&data.a_local[p]),
            ),
            None => (Motion::zero(), limi.act_inv_motion(&world_acceleration)),
        };
        let k = joint.idx_v;
        let (vi, mut ai) = match v {
            Some(v) => {
                let vj = local_motion(motion, &v[k..]);
                let vi = vp + vj;
                (vi, ap + vi.cross_motion(&vj))
            }
            None => (vp, ap),
        };
        if let Some(a) = a {
            ai = ai + local_motion(motion, &a[k..]);
        }
        data.v_local[i] = vi;
        data.a_local[i] = ai;
        let inertia = &joint.inertia;
        data.f_local[i] = inertia.momentum(&ai) + vi.cross_force(&inertia.momentum(&vi));
    }
    for i in (0..model.joints.len()).rev() {
        let joint = &model.joints[i];
        let f = data.f_local[i];
        let k = joint.idx_v;
        match &model.motions[i] {
            JointMotion::FreeFlyer => {
                let fv = f.to_vector();
                data.tau.rows_mut(k, 6).copy_from(&fv);
            }
            JointMotion::Revolute(axis) => data.tau[k] = axis.vector().dot(&f.angular),
            JointMotion::Prismatic(axis) => data.tau[k] = axis.dot(&f.linear),
        }
        if let Some(p) = joint.parent {
            let moved = data.local_frames[i].act_force(&f);
            data.f_local[p] += moved;
        }
    }
}

pub(crate) fn gravity_acceleration(model: &Model) -> Motion {
    Motion::new(-model.gravity, Vector3::zeros())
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
