//! The articulated-body algorithm (Featherstone 2008, §7.3, Table 7.1), in the joints' own frames.
//!
//! Forward dynamics `a = M(q)⁻¹ (τ − C(q, v) v − g(q))` in O(n), gravity entering as the world's
//! acceleration `(−g, 0)`. Every quantity of joint `i` is in its own frame:
//! 1. forward: `v_i = iXλ v_λ + S_i q̇_i`, `c_i = v_i ×m (S_i q̇_i)`, articulated inertia
//!    `I^A_i = I_i`, bias `p^A_i = v_i ×* (I_i v_i)`;
//! 2. backward: `U_i = I^A_i S_i`, `D_i = S_iᵀ U_i`, `u_i = τ_i − S_iᵀ p^A_i`;
//!    `I^a = I^A_i − U_i D_i⁻¹ U_iᵀ`, `p^a = p^A_i + I^a c_i + U_i D_i⁻¹ u_i`, and the parent
//!    accumulates `λX*i I^a iXλ` and `λX*i p^a`;
//! 3. forward: `a'_i = iXλ a_λ + c_i`, `q̈_i = D_i⁻¹ (u_i − U_iᵀ a'_i)`, `a_i = a'_i + S_i q̈_i`.
//!
//! For a coordinate-axis revolute joint `U_i` is a column of `I^A_i` and `D_i` one entry. The
//! free-flyer root (its `S` is the identity in the base frame) is solved directly:
//! `I^A_0 a_0 = τ_0 − p^A_0` (a 6×6 Cholesky solve), and its `ν̇ = a_0 − 0X_world (−g, 0)`.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{Error, check_vector};
use crate::inertia::{ArticulatedInertia, Columns};
use crate::joint::{JointMotion, LocalFrame};
use crate::kinematics::check_configuration;
use crate::local::{FrameOps, Subspace, dispatch_joint};
use crate::model::Model;
use crate::rnea::{gravity_acceleration, motion_at};
use crate::spatial::Motion;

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
    let zero = Motion::zero();
    for (i, joint) in model.joints.iter().enumerate() {
        let motion = &model.motions[i];
        let limi = LocalFrame::new(
            motion,
            &joint.placement,
            model.rotation_free[i],
            &joint.kind,
            &q[joint.idx_q..joint.idx_q + joint.kind.nq()],
        );
        let vp = match joint.parent {
            Some(p) => data.v_local[p],
            None => zero,
        };
        let k = joint.idx_v;
        let (vi, ci) = match (motion, &limi) {
            // S = 1 in the joint frame, and v ×m S ν = v × v = 0.
            (JointMotion::FreeFlyer, LocalFrame::General(x)) => {
                (x.motion_to_child(&vp) + motion_at(v, k), zero)
            }
            _ => dispatch_joint!(&limi, motion, |x, s| {
                let vi = s.add(&x.motion_to_child(&vp), v[k]);
                (vi, s.cross(&vi, v[k]))
            }),
        };
        data.local_frames[i] = limi;
        data.v_local[i] = vi;
        data.c_local[i] = ci;
        let inertia = &model.origin_inertias[i];
        data.ia[i] = ArticulatedInertia::from(inertia);
        data.pa[i] = vi.cross_force(&inertia.apply(&vi));
    }
    for i in (0..model.joints.len()).rev() {
        let joint = &model.joints[i];
        let k = joint.idx_v;
        let motion = &model.motions[i];
        let frame = &data.local_frames[i];
        if let (JointMotion::FreeFlyer, None) = (motion, joint.parent) {
            continue;
        }
        let ok = dispatch_joint!(frame, motion, |x, s| {
            let ia = data.ia[i];
            let u = s.column(&ia);
            let d = s.project(&u);
            if !(d.is_finite() && d > 0.0) {
                false
            } else {
                let dinv = 1.0 / d;
                let bias = tau[k] - s.project(&data.pa[i]);
                data.aba_u[i] = u;
                data.aba_dinv[i] = dinv;
                data.aba_bias[i] = bias;
                if let Some(p) = joint.parent {
                    let reduced = ia.downdate(&u, dinv);
                    let pa = data.pa[i] + reduced.apply(&data.c_local[i]) + u * (dinv * bias);
                    data.ia[p] += reduced.in_parent(&x);
                    data.pa[p] += x.force_to_parent(&pa);
                }
                true
            }
        });
        if !ok {
            return Err(singular(joint));
        }
    }
    let gravity = gravity_acceleration(model);
    for (i, joint) in model.joints.iter().enumerate() {
        let k = joint.idx_v;
        let ap = match joint.parent {
            Some(p) => data.a_local[p],
            None => gravity,
        };
        let motion = &model.motions[i];
        let ai = match (motion, &data.local_frames[i]) {
            (JointMotion::FreeFlyer, LocalFrame::General(x)) => {
                // I^A a + p^A = τ with a = iXλ a_λ + ν̇.
                let chol = data.ia[i]
                    .matrix()
                    .cholesky()
                    .ok_or_else(|| singular(joint))?;
                let rhs = motion_at(tau, k).to_vector() - data.pa[i].to_vector();
                let ai = Motion::from_vector(&chol.solve(&rhs));
                let a_prime = x.motion_to_child(&ap);
                data.ddq
                    .rows_mut(k, 6)
                    .copy_from(&(ai.to_vector() - a_prime.to_vector()));
                ai
            }
            (_, frame) => dispatch_joint!(frame, motion, |x, s| {
                let a_prime = x.motion_to_child(&ap) + data.c_local[i];
                let qdd = data.aba_dinv[i] * (data.aba_bias[i] - data.aba_u[i].dot(&a_prime));
                data.ddq[k] = qdd;
                s.add(&a_prime, qdd)
            }),
        };
        data.a_local[i] = ai;
    }
    Ok(&data.ddq)
}

fn singular(joint: &crate::model::Joint) -> Error {
    Error::SingularArticulatedInertia {
        joint: joint.name.clone(),
    }
}
