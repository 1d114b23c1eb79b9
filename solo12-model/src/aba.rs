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
//! Congruent joints (the left and right legs) run in pairs (the `pairs` module).

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{ModelError, check_vector};
use crate::inertia::{ArticulatedInertia, Columns};
use crate::joint::{
    Axis, AxisPlacement, AxisX, AxisY, AxisZ, CoordinateAxis, JointMotion, LocalFrame,
};
use crate::kinematics::check_configuration;
use crate::lanes::{F2, Mot2};
use crate::local::{AxisFrame, AxisSubspace, FrameOps, Subspace, dispatch_joint};
use crate::model::{Joint, Model};
use crate::pairs::{Item, PairParent, fill_pair_sin_cos};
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
) -> Result<&'a DVector<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    check_vector("tau", tau, model.nv)?;
    let schedule = &model.schedule;
    fill_pair_sin_cos(&schedule.pairs, q, &mut data.pair_sc);
    for item in &schedule.items {
        match *item {
            Item::Single(i) => velocity_single(model, data, i, q, v),
            Item::Pair(k) => match schedule.pairs[k].axis {
                Axis::X => velocity_pair::<AxisX>(model, data, k, v),
                Axis::Y => velocity_pair::<AxisY>(model, data, k, v),
                _ => velocity_pair::<AxisZ>(model, data, k, v),
            },
        }
    }
    for item in schedule.items.iter().rev() {
        let ok = match *item {
            Item::Single(i) => inertia_single(model, data, i, tau),
            Item::Pair(k) => match schedule.pairs[k].axis {
                Axis::X => inertia_pair::<AxisX>(model, data, k, tau),
                Axis::Y => inertia_pair::<AxisY>(model, data, k, tau),
                _ => inertia_pair::<AxisZ>(model, data, k, tau),
            },
        };
        if let Err(joint) = ok {
            return Err(singular(&model.joints[joint]));
        }
    }
    for item in &schedule.items {
        match *item {
            Item::Single(i) => acceleration_single(model, data, i, tau)?,
            Item::Pair(k) => match schedule.pairs[k].axis {
                Axis::X => acceleration_pair::<AxisX>(model, data, k),
                Axis::Y => acceleration_pair::<AxisY>(model, data, k),
                _ => acceleration_pair::<AxisZ>(model, data, k),
            },
        }
    }
    Ok(&data.ddq)
}

/// Pass 1 for joint `i` alone: its local placement, velocity, velocity product, and the body's
/// articulated inertia and bias force.
#[inline(always)]
fn velocity_single(model: &Model, data: &mut Data, i: usize, q: &[f64], v: &[f64]) {
    let zero = Motion::zero();
    let joint = &model.joints[i];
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
        (JointMotion::FreeFlyer, LocalFrame::General(x)) => match joint.parent {
            Some(_) => (x.motion_to_child(&vp) + motion_at(v, k), zero),
            None => (motion_at(v, k), zero),
        },
        _ => dispatch_joint!(&limi, motion, |x, s| {
            let vi = s.add(&x.motion_to_child(&vp), v[k]);
            (vi, s.cross(&vi, v[k]))
        }),
    };
    data.local_frames[i] = limi;
    data.v_local[i] = vi;
    data.c_local[i] = ci;
    data.ia[i] = ArticulatedInertia::from(&model.origin_inertias[i]);
    data.pa[i] = model.centroidal_inertias[i].bias(&vi);
}

/// Pass 1 for pair `k`.
#[inline(always)]
fn velocity_pair<A: CoordinateAxis>(model: &Model, data: &mut Data, k: usize, v: &[f64]) {
    let pair = &model.schedule.pairs[k];
    let (s, c) = data.pair_sc[k];
    let vp = match pair.parent {
        PairParent::Shared(p) => Mot2::splat(&data.v_local[p]),
        PairParent::Pair(p) => data.pair_v[p],
    };
    let rate = F2([v[pair.idx_v[0]], v[pair.idx_v[1]]]);
    let vi = vp
        .in_child::<A>(s, c, &pair.translation)
        .plus_axis::<A>(rate);
    data.pair_v[k] = vi;
    data.pair_c[k] = vi.cross_axis::<A>(rate);
    data.pair_ia[k] = pair.articulated;
    data.pair_pa[k] = pair.centroidal.bias(&vi);
}

/// Pass 2 for joint `i` alone; `Err(i)` if its `D_i` is not positive.
#[inline(always)]
fn inertia_single(model: &Model, data: &mut Data, i: usize, tau: &[f64]) -> Result<(), usize> {
    let joint = &model.joints[i];
    let k = joint.idx_v;
    let motion = &model.motions[i];
    if let (JointMotion::FreeFlyer, None) = (motion, joint.parent) {
        return Ok(());
    }
    let ok = match &data.local_frames[i] {
        LocalFrame::Axis(f) => {
            let f = *f;
            match f.axis {
                Axis::X => backward_axis::<AxisX>(data, joint, i, &f, tau[k]),
                Axis::Y => backward_axis::<AxisY>(data, joint, i, &f, tau[k]),
                _ => backward_axis::<AxisZ>(data, joint, i, &f, tau[k]),
            }
        }
        frame => dispatch_joint!(frame, motion, |x, s| {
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
        }),
    };
    if ok { Ok(()) } else { Err(i) }
}

/// The backward step of a revolute joint about the coordinate axis `A` whose placement has no
/// rotation: `U` is column `A` of the angular block, `D` its diagonal entry, and the projected
/// inertia keeps a vanishing row and column through the rotation about the same axis. Returns
/// false if `D` is not positive.
#[inline(always)]
fn backward_axis<A: CoordinateAxis>(
    data: &mut Data,
    joint: &Joint,
    i: usize,
    frame: &AxisPlacement,
    tau: f64,
) -> bool {
    let x = AxisFrame::<A>::new(frame);
    let s = AxisSubspace::<A>::new();
    let ia = &data.ia[i];
    let u = s.column(ia);
    let d = s.project(&u);
    if !(d.is_finite() && d > 0.0) {
        return false;
    }
    let dinv = 1.0 / d;
    let bias = tau - s.project(&data.pa[i]);
    data.aba_u[i] = u;
    data.aba_dinv[i] = dinv;
    data.aba_bias[i] = bias;
    if let Some(p) = joint.parent {
        let reduced = ia.project_out_axis::<A>(dinv);
        let pa = data.pa[i] + reduced.apply_projected::<A>(&data.c_local[i]) + u * (dinv * bias);
        let moved = reduced.projected_in_parent(&x);
        data.ia[p] += moved;
        data.pa[p] += x.force_to_parent(&pa);
    }
    true
}

/// Pass 2 for pair `k`; `Err(joint)` if a `D` is not positive.
#[inline(always)]
fn inertia_pair<A: CoordinateAxis>(
    model: &Model,
    data: &mut Data,
    k: usize,
    tau: &[f64],
) -> Result<(), usize> {
    let pair = &model.schedule.pairs[k];
    let a = A::INDEX;
    let ia = &data.pair_ia[k];
    let u = ia.angular_column::<A>();
    let d = u.angular.at(a);
    for lane in 0..2 {
        let dl = d.lane(lane);
        if !(dl.is_finite() && dl > 0.0) {
            return Err(pair.joints[lane]);
        }
    }
    let dinv = d.recip();
    let bias = F2([tau[pair.idx_v[0]], tau[pair.idx_v[1]]]) - data.pair_pa[k].angular.at(a);
    data.pair_u[k] = u;
    data.pair_dinv[k] = dinv;
    data.pair_bias[k] = bias;
    let (s, c) = data.pair_sc[k];
    let t = &pair.translation;
    let reduced = ia.project_out_axis::<A>(dinv);
    let pa = data.pair_pa[k] + reduced.apply_projected::<A>(&data.pair_c[k]) + u * (dinv * bias);
    let moved = reduced.projected_in_parent::<A>(s, c, t);
    let pa = pa.in_parent::<A>(s, c, t);
    match pair.parent {
        PairParent::Shared(p) => {
            data.ia[p] += moved.lane_sum();
            data.pa[p] += pa.lane_sum();
        }
        PairParent::Pair(p) => {
            data.pair_ia[p] += moved;
            data.pair_pa[p] += pa;
        }
    }
    Ok(())
}

/// Pass 3 for joint `i` alone.
#[inline(always)]
fn acceleration_single(
    model: &Model,
    data: &mut Data,
    i: usize,
    tau: &[f64],
) -> Result<(), ModelError> {
    let joint = &model.joints[i];
    let k = joint.idx_v;
    let ap = match joint.parent {
        Some(p) => data.a_local[p],
        None => gravity_acceleration(model),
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
    Ok(())
}

/// Pass 3 for pair `k`.
#[inline(always)]
fn acceleration_pair<A: CoordinateAxis>(model: &Model, data: &mut Data, k: usize) {
    let pair = &model.schedule.pairs[k];
    let ap = match pair.parent {
        PairParent::Shared(p) => Mot2::splat(&data.a_local[p]),
        PairParent::Pair(p) => data.pair_a[p],
    };
    let (s, c) = data.pair_sc[k];
    let a_prime = ap.in_child::<A>(s, c, &pair.translation) + data.pair_c[k];
    let qdd = data.pair_dinv[k] * (data.pair_bias[k] - data.pair_u[k].dot(&a_prime));
    data.ddq[pair.idx_v[0]] = qdd.lane(0);
    data.ddq[pair.idx_v[1]] = qdd.lane(1);
    data.pair_a[k] = a_prime.plus_axis::<A>(qdd);
}

fn singular(joint: &Joint) -> ModelError {
    ModelError::SingularArticulatedInertia {
        joint: joint.name.clone(),
    }
}
