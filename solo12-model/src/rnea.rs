//! The recursive Newton–Euler algorithm (Featherstone 2008, §5.3), in the joints' own frames.
//!
//! `τ = M(q) a + C(q, v) v + g(q)`. Forward pass (root to leaves), every quantity in the frame of
//! joint `i`, with the world's acceleration `(−g, 0)` so that gravity acts as a base acceleration:
//! `v_i = iXλ v_λ + S_i q̇_i`, `a_i = iXλ a_λ + S_i q̈_i + v_i ×m (S_i q̇_i)`,
//! `f_i = I_i a_i + v_i ×* (I_i v_i)` with the body inertia `I_i` constant in its frame, evaluated
//! from the centre of mass: `f_lin = m (a_c + ω × v_c)`, `f_ang = I_c α + ω × (I_c ω) + c × f_lin`
//! with `v_c = v − c × ω`, `a_c = a − c × α`. Backward pass: `τ_i = S_iᵀ f_i`, `f_λ += λX*i f_i`.
//! The free-flyer's `τ` is the base wrench in the base frame. Working in local frames keeps
//! inertias and motion subspaces constant; congruent joints (the left and right legs) run in pairs
//! (the `pairs` module). `aba(rnea(a)) = a` and the CRBA's `M` cross-check it (`tests/integration/consistency.rs`).

use nalgebra::{DVector, Vector3};

use crate::data::Data;
use crate::error::{ModelError, check_vector};
use crate::joint::{Axis, AxisX, AxisY, AxisZ, CoordinateAxis, JointMotion, LocalFrame};
use crate::kinematics::check_configuration;
use crate::lanes::{F2, Mot2};
use crate::local::{FrameOps, Subspace, dispatch_joint};
use crate::model::Model;
use crate::pairs::{Item, Pair, PairParent, fill_pair_sin_cos};
use crate::spatial::Motion;

/// The six coordinates `x[k..k + 6]` as a motion (linear first).
#[inline(always)]
pub(crate) fn motion_at(x: &[f64], k: usize) -> Motion {
    Motion::new(
        Vector3::new(x[k], x[k + 1], x[k + 2]),
        Vector3::new(x[k + 3], x[k + 4], x[k + 5]),
    )
}

/// The forward step of a one-degree-of-freedom joint: `v_i = iXλ v_λ + S q̇`,
/// `a_i = iXλ a_λ + S q̈ + v_i ×m S q̇`.
#[inline(always)]
fn forward<F: FrameOps, S: Subspace>(
    x: &F,
    s: &S,
    vp: &Motion,
    ap: &Motion,
    rate: f64,
    acc: f64,
) -> (Motion, Motion) {
    let vi = s.add(&x.motion_to_child(vp), rate);
    let ai = s.add(&x.motion_to_child(ap), acc) + s.cross(&vi, rate);
    (vi, ai)
}

/// Core of RNEA with a configurable world acceleration (gravity or none) and optional velocity and
/// acceleration (treated as zero when absent). Fills the local joint placements (and `oMi` of the
/// roots), the local velocities, accelerations and forces, and `τ`; without `q`, the local
/// placements of the last pass at the same configuration are reused. Inputs must have been checked.
pub(crate) fn rnea_pass(
    model: &Model,
    data: &mut Data,
    q: Option<&[f64]>,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world_acceleration: Motion,
) {
    if let Some(q) = q {
        fill_pair_sin_cos(&model.schedule.pairs, q, &mut data.pair_sc);
    }
    for item in &model.schedule.items {
        match *item {
            Item::Single(i) => forward_single(model, data, i, q, v, a, &world_acceleration),
            Item::Pair(k) => {
                let pair = &model.schedule.pairs[k];
                match pair.axis {
                    Axis::X => forward_pair::<AxisX>(data, pair, k, v, a),
                    Axis::Y => forward_pair::<AxisY>(data, pair, k, v, a),
                    _ => forward_pair::<AxisZ>(data, pair, k, v, a),
                }
            }
        }
    }
    for item in model.schedule.items.iter().rev() {
        match *item {
            Item::Single(i) => backward_single(model, data, i),
            Item::Pair(k) => {
                let pair = &model.schedule.pairs[k];
                match pair.axis {
                    Axis::X => backward_pair::<AxisX>(data, pair, k),
                    Axis::Y => backward_pair::<AxisY>(data, pair, k),
                    _ => backward_pair::<AxisZ>(data, pair, k),
                }
            }
        }
    }
}

/// The forward step of joint `i` alone.
#[inline(always)]
fn forward_single(
    model: &Model,
    data: &mut Data,
    i: usize,
    q: Option<&[f64]>,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world_acceleration: &Motion,
) {
    let zero = Motion::zero();
    let joint = &model.joints[i];
    let motion = &model.motions[i];
    let limi = match q {
        Some(q) => LocalFrame::new(
            motion,
            &joint.placement,
            model.rotation_free[i],
            &joint.kind,
            &q[joint.idx_q..joint.idx_q + joint.kind.nq()],
        ),
        None => data.local_frames[i],
    };
    let (vp, ap) = match joint.parent {
        Some(p) => (data.v_local[p], data.a_local[p]),
        None => (zero, *world_acceleration),
    };
    let k = joint.idx_v;
    let (vi, ai) = match (motion, &limi) {
        (JointMotion::FreeFlyer, LocalFrame::General(x)) => {
            // S = 1 in the joint frame, and v ×m S ν = v × v = 0.
            let nu = v.map_or(zero, |v| motion_at(v, k));
            let mut ai = x.motion_to_child(&ap);
            if let Some(a) = a {
                ai = ai + motion_at(a, k);
            }
            match joint.parent {
                Some(_) => (x.motion_to_child(&vp) + nu, ai),
                None => (nu, ai),
            }
        }
        _ => {
            let rate = v.map_or(0.0, |v| v[k]);
            let acc = a.map_or(0.0, |a| a[k]);
            dispatch_joint!(&limi, motion, |x, s| forward(&x, &s, &vp, &ap, rate, acc))
        }
    };
    if joint.parent.is_none() {
        data.omi[i] = limi.placement();
    }
    data.local_frames[i] = limi;
    data.v_local[i] = vi;
    data.a_local[i] = ai;
    data.f_local[i] = model.centroidal_inertias[i].newton_euler(&vi, &ai);
}

/// The forward step of a pair of joints about the axis `A`, in two lanes.
#[inline(always)]
fn forward_pair<A: CoordinateAxis>(
    data: &mut Data,
    pair: &Pair,
    k: usize,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
) {
    let (s, c) = data.pair_sc[k];
    let (vp, ap) = match pair.parent {
        PairParent::Shared(p) => (Mot2::splat(&data.v_local[p]), Mot2::splat(&data.a_local[p])),
        PairParent::Pair(p) => (data.pair_v[p], data.pair_a[p]),
    };
    let [k0, k1] = pair.idx_v;
    let t = &pair.translation;
    let rate = v.map_or(F2::default(), |v| F2([v[k0], v[k1]]));
    let acc = a.map_or(F2::default(), |a| F2([a[k0], a[k1]]));
    let vi = vp.in_child::<A>(s, c, t).plus_axis::<A>(rate);
    let ai = ap.in_child::<A>(s, c, t).plus_axis::<A>(acc) + vi.cross_axis::<A>(rate);
    data.pair_v[k] = vi;
    data.pair_a[k] = ai;
    data.pair_f[k] = pair.centroidal.newton_euler(&vi, &ai);
}

/// The backward step of joint `i` alone: `τ_i = S_iᵀ f_i`, `f_λ += λX*i f_i`.
#[inline(always)]
fn backward_single(model: &Model, data: &mut Data, i: usize) {
    let joint = &model.joints[i];
    let f = data.f_local[i];
    let k = joint.idx_v;
    let motion = &model.motions[i];
    let moved = match (motion, &data.local_frames[i]) {
        (JointMotion::FreeFlyer, LocalFrame::General(x)) => {
            data.tau.rows_mut(k, 6).copy_from(&f.to_vector());
            joint.parent.map(|_| x.force_to_parent(&f))
        }
        (_, frame) => dispatch_joint!(frame, motion, |x, s| {
            data.tau[k] = s.project(&f);
            joint.parent.map(|_| x.force_to_parent(&f))
        }),
    };
    if let (Some(p), Some(moved)) = (joint.parent, moved) {
        data.f_local[p] += moved;
    }
}

/// The backward step of a pair.
#[inline(always)]
fn backward_pair<A: CoordinateAxis>(data: &mut Data, pair: &Pair, k: usize) {
    let f = data.pair_f[k];
    let a = A::INDEX;
    data.tau[pair.idx_v[0]] = f.angular.at(a).lane(0);
    data.tau[pair.idx_v[1]] = f.angular.at(a).lane(1);
    let (s, c) = data.pair_sc[k];
    let moved = f.in_parent::<A>(s, c, &pair.translation);
    match pair.parent {
        PairParent::Shared(p) => data.f_local[p] += moved.lane_sum(),
        PairParent::Pair(p) => data.pair_f[p] += moved,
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
) -> Result<&'a DVector<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    check_vector("a", a, model.nv)?;
    rnea_pass(
        model,
        data,
        Some(q),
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
) -> Result<&'a DVector<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    rnea_pass(
        model,
        data,
        Some(q),
        Some(v),
        None,
        gravity_acceleration(model),
    );
    Ok(&data.tau)
}

/// The generalized gravity `g(q)` (RNEA with zero velocity and acceleration).
pub fn generalized_gravity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    rnea_pass(
        model,
        data,
        Some(q),
        None,
        None,
        gravity_acceleration(model),
    );
    Ok(&data.tau)
}
