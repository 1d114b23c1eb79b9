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
use crate::joint::{
    Axis, AxisPlacement, AxisX, AxisY, AxisZ, CoordinateAxis, JointMotion, LocalFrame,
};
use crate::kinematics::check_configuration;
use crate::model::Model;
use crate::spatial::{Force, Motion};

/// The joint-frame motion `S_i x` of joint `i` for its velocity coordinates `x`.
#[inline(always)]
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
        let zero = Motion::zero();
        let (vp, ap) = match joint.parent {
            Some(p) => (&data.v_local[p], &data.a_local[p]),
            None => (&zero, &world_acceleration),
        };
        let k = joint.idx_v;
        let (vi, ai) = match limi {
            LocalFrame::Axis(frame) => {
                let rate = v.map_or(0.0, |v| v[k]);
                let acc = a.map_or(0.0, |a| a[k]);
                match frame.axis {
                    Axis::X => revolute_forward::<AxisX>(&frame, vp, ap, rate, acc),
                    Axis::Y => revolute_forward::<AxisY>(&frame, vp, ap, rate, acc),
                    _ => revolute_forward::<AxisZ>(&frame, vp, ap, rate, acc),
                }
            }
            LocalFrame::General(placement) => {
                let (mut vi, mut ai) = (placement.act_inv_motion(vp), placement.act_inv_motion(ap));
                if let Some(v) = v {
                    let vj = local_motion(motion, &v[k..]);
                    vi = vi + vj;
                    ai = ai + vi.cross_motion(&vj);
                }
                if let Some(a) = a {
                    ai = ai + local_motion(motion, &a[k..]);
                }
                (vi, ai)
            }
        };
        if joint.parent.is_none() {
            data.omi[i] = limi.placement();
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
        let moved = match data.local_frames[i] {
            LocalFrame::Axis(frame) => {
                let (tau, moved) = match frame.axis {
                    Axis::X => revolute_backward::<AxisX>(&frame, &f),
                    Axis::Y => revolute_backward::<AxisY>(&frame, &f),
                    _ => revolute_backward::<AxisZ>(&frame, &f),
                };
                data.tau[k] = tau;
                moved
            }
            LocalFrame::General(placement) => {
                match &model.motions[i] {
                    JointMotion::FreeFlyer => data.tau.rows_mut(k, 6).copy_from(&f.to_vector()),
                    JointMotion::Revolute(axis) => data.tau[k] = axis.component(&f.angular),
                    JointMotion::Prismatic(axis) => data.tau[k] = axis.dot(&f.linear),
                }
                placement.act_force(&f)
            }
        };
        if let Some(p) = joint.parent {
            data.f_local[p] += moved;
        }
    }
}

/// The forward step of a revolute joint about a coordinate axis whose placement in its parent has
/// no rotation: `v_i = iXλ v_λ + S q̇`, `a_i = iXλ a_λ + S q̈ + v_i ×m S q̇`.
#[inline(always)]
fn revolute_forward<A: CoordinateAxis>(
    frame: &AxisPlacement,
    vp: &Motion,
    ap: &Motion,
    rate: f64,
    acc: f64,
) -> (Motion, Motion) {
    let (s, c, t) = (-frame.sin, frame.cos, &frame.translation);
    let back = |m: &Motion| Motion {
        linear: A::rotate(s, c, &(m.linear - t.cross(&m.angular))),
        angular: A::rotate(s, c, &m.angular),
    };
    let mut vi = back(vp);
    let mut ai = back(ap);
    A::add_to(&mut vi.angular, rate);
    A::add_to(&mut ai.angular, acc);
    ai.linear += A::cross_with(&vi.linear, rate);
    ai.angular += A::cross_with(&vi.angular, rate);
    (vi, ai)
}

/// The backward step of the same joint: `τ_i = Sᵀ f_i` and `λX*i f_i`.
#[inline(always)]
fn revolute_backward<A: CoordinateAxis>(frame: &AxisPlacement, f: &Force) -> (f64, Force) {
    let (s, c) = (frame.sin, frame.cos);
    let linear = A::rotate(s, c, &f.linear);
    let moved = Force {
        linear,
        angular: A::rotate(s, c, &f.angular) + frame.translation.cross(&linear),
    };
    (A::component(&f.angular), moved)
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
