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
//! (the plan of [`crate::Data`]). `aba(rnea(a)) = a` and the CRBA's `M` cross-check it (`tests/integration/consistency.rs`).

use nalgebra::{DVector, Vector3};

use crate::data::Data;
use crate::error::ModelError;
use crate::frame::FrameOps;
use crate::inertia::CentroidalInertia;
use crate::input::{check_configuration, check_result, check_vector};
use crate::joint::OneDof;
use crate::kinematics::local_frame_pass;
use crate::lane::Lane;
use crate::model::Model;
use crate::plan::{Item, Plan, dispatch_item};
use crate::spatial::Motion;
use crate::vector::{Frc, Mot, Packed, Pose, V3, accumulate};

/// The six coordinates `x[k..k + 6]` as a motion (linear first).
#[inline(always)]
pub(crate) fn motion_at(x: &[f64], k: usize) -> Mot<f64> {
    Mot {
        linear: V3([x[k], x[k + 1], x[k + 2]]),
        angular: V3([x[k + 3], x[k + 4], x[k + 5]]),
    }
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
        local_frame_pass(model, data, q, true);
    }
    let world = Mot::from(&world_acceleration);
    data.with_plan(|plan, data| {
        for k in 0..plan.items.len() {
            forward_item(plan, data, k, v, a, &world);
        }
        for k in (0..plan.items.len()).rev() {
            backward_item(plan, data, k);
        }
    });
}

/// The forward step of item `k`.
#[inline(always)]
fn forward_item(
    plan: &Plan,
    data: &mut Data,
    k: usize,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world: &Mot<f64>,
) {
    let item = &plan.items[k];
    dispatch_item!(
        item,
        data.sin_cos[k],
        data.local[k],
        |joint| forward(data, item, k, &joint, v, a, world),
        free_flyer => forward_free_flyer(data, item, k, v, a, world)
    );
}

/// The forward step of a one-degree-of-freedom item: `v_i = iXλ v_λ + S q̇`,
/// `a_i = iXλ a_λ + S q̈ + v_i ×m S q̇`, `f_i = I_i a_i + v_i ×* (I_i v_i)`.
#[inline(always)]
fn forward<L: Lane, J: OneDof<L>>(
    data: &mut Data,
    item: &Item,
    k: usize,
    joint: &J,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world: &Mot<f64>,
) {
    let (vp, ap) = match item.parent {
        Some(p) => (Mot::<L>::load(&data.v[p]), Mot::<L>::load(&data.a[p])),
        None => {
            let omi = joint.after(&Pose::splat(&crate::spatial::Placement::identity()));
            data.omi[item.joints[0]] = omi.lane(0);
            (Mot::default(), world.map(L::splat))
        }
    };
    let rate = v.map_or(L::default(), |v| L::gather(v, item.idx_v));
    let acc = a.map_or(L::default(), |a| L::gather(a, item.idx_v));
    let vi = joint.add_rate(&joint.motion_to_child(&vp), rate);
    let ai = joint.add_rate(&joint.motion_to_child(&ap), acc) + joint.cross_rate(&vi, rate);
    let body = CentroidalInertia::<L>::load(&item.centroidal);
    data.v[k] = vi.store();
    data.a[k] = ai.store();
    data.f[k] = body.newton_euler(&vi, &ai).store();
}

/// The forward step of a free-flyer: `S = 1` in the joint frame, `v_i = iXλ v_λ + ν`,
/// `a_i = iXλ a_λ + ν̇ + v_i ×m ν` (the last term vanishes at a root, where `v_i = ν`).
fn forward_free_flyer(
    data: &mut Data,
    item: &Item,
    k: usize,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world: &Mot<f64>,
) {
    let x = data.local[k];
    let col = item.idx_v[0];
    let nu = v.map_or(Mot::default(), |v| motion_at(v, col));
    let mut ai = a.map_or(Mot::default(), |a| motion_at(a, col));
    let vi = match item.parent {
        Some(p) => {
            let vi = x.motion_to_child(&Mot::<f64>::load(&data.v[p])) + nu;
            ai += x.motion_to_child(&Mot::<f64>::load(&data.a[p])) + vi.cross_motion(&nu);
            vi
        }
        None => {
            data.omi[item.joints[0]] = x.lane(0);
            ai += x.motion_to_child(world);
            nu
        }
    };
    let body = CentroidalInertia::<f64>::load(&item.centroidal);
    data.v[k] = vi.store();
    data.a[k] = ai.store();
    data.f[k] = body.newton_euler(&vi, &ai).store();
}

/// The backward step of item `k`: `τ_i = S_iᵀ f_i`, `f_λ += λX*i f_i`.
#[inline(always)]
fn backward_item(plan: &Plan, data: &mut Data, k: usize) {
    let item = &plan.items[k];
    dispatch_item!(
        item,
        data.sin_cos[k],
        data.local[k],
        |joint| backward(data, item, k, &joint),
        free_flyer => {
            let f = Frc::<f64>::load(&data.f[k]);
            let col = item.idx_v[0];
            data.tau.as_mut_slice()[col..col + 3].copy_from_slice(&f.linear.0);
            data.tau.as_mut_slice()[col + 3..col + 6].copy_from_slice(&f.angular.0);
            if let Some(p) = item.parent {
                let moved = data.local[k].force_to_parent(&f);
                accumulate(&mut data.f[p], &moved, false);
            }
        }
    );
}

#[inline(always)]
fn backward<L: Lane, J: OneDof<L>>(data: &mut Data, item: &Item, k: usize, joint: &J) {
    let f = Frc::<L>::load(&data.f[k]);
    joint
        .project(&f)
        .scatter(data.tau.as_mut_slice(), item.idx_v);
    if let Some(p) = item.parent {
        accumulate(&mut data.f[p], &joint.force_to_parent(&f), item.lone_parent);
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
    check_result("rnea: tau", data.tau.as_slice())?;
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
    check_result("nonlinear_effects: tau", data.tau.as_slice())?;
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
    check_result("generalized_gravity: tau", data.tau.as_slice())?;
    Ok(&data.tau)
}
