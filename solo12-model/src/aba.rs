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
//! Congruent joints (the left and right legs) run in pairs (the plan of [`crate::Data`]).

use nalgebra::DVector;

use crate::data::Data;
use crate::error::ModelError;
use crate::frame::FrameOps;
use crate::inertia::{ArticulatedInertia, CentroidalInertia};
use crate::input::{check_configuration, check_result, check_vector};
use crate::joint::OneDof;
use crate::kinematics::local_frame_pass;
use crate::lane::Lane;
use crate::model::Model;
use crate::plan::{Item, Plan, dispatch_item};
use crate::rnea::{gravity_acceleration, motion_at};
use crate::vector::{Frc, Mot, Packed, accumulate};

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
    local_frame_pass(model, data, q, true);
    let world = Mot::from(&gravity_acceleration(model));
    let singular = |joint: usize| ModelError::SingularArticulatedInertia {
        joint: model.joints[joint].name.clone(),
    };
    data.with_plan(|plan, data| {
        for k in 0..plan.items.len() {
            velocity_item(plan, data, k, v);
        }
        for k in (0..plan.items.len()).rev() {
            inertia_item(plan, data, k, tau).map_err(singular)?;
        }
        for k in 0..plan.items.len() {
            acceleration_item(plan, data, k, tau, &world).map_err(singular)?;
        }
        Ok::<(), ModelError>(())
    })?;
    check_result("aba: ddq", data.ddq.as_slice())?;
    Ok(&data.ddq)
}

/// Pass 1 for item `k`: its velocity, velocity product, and the body's articulated inertia and
/// bias force.
#[inline(always)]
fn velocity_item(plan: &Plan, data: &mut Data, k: usize, v: &[f64]) {
    let item = &plan.items[k];
    let (vi, ci) = dispatch_item!(
        item,
        data.sin_cos[k],
        data.local[k],
        |joint| velocity(data, item, k, &joint, v),
        free_flyer => {
            // S = 1 in the joint frame: v_i = iXλ v_λ + ν, c_i = v_i ×m ν (0 at a root).
            let nu = motion_at(v, item.idx_v[0]);
            let velocity = match item.parent {
                Some(p) => {
                    let vi = data.local[k].motion_to_child(&Mot::<f64>::load(&data.v[p])) + nu;
                    (vi, vi.cross_motion(&nu))
                }
                None => (nu, Mot::default()),
            };
            let body = CentroidalInertia::<f64>::load(&item.centroidal);
            data.pa[k] = body.bias(&velocity.0).store();
            (velocity.0.store(), velocity.1.store())
        }
    );
    data.v[k] = vi;
    data.c[k] = ci;
    data.ia[k] = ArticulatedInertia::from(&item.origin);
}

/// Pass 1 for a one-degree-of-freedom item: `v_i = iXλ v_λ + S_i q̇_i`,
/// `c_i = v_i ×m (S_i q̇_i)`, `p^A_i = v_i ×* (I_i v_i)`; returns `v_i` and `c_i`.
#[inline(always)]
fn velocity<L: Lane, J: OneDof<L>>(
    data: &mut Data,
    item: &Item,
    k: usize,
    joint: &J,
    v: &[f64],
) -> (Mot<crate::lane::F2>, Mot<crate::lane::F2>) {
    let vp = item
        .parent
        .map_or(Mot::default(), |p| Mot::<L>::load(&data.v[p]));
    let rate = L::gather(v, item.idx_v);
    let vi = joint.add_rate(&joint.motion_to_child(&vp), rate);
    let body = CentroidalInertia::<L>::load(&item.centroidal);
    data.pa[k] = body.bias(&vi).store();
    (vi.store(), joint.cross_rate(&vi, rate).store())
}

/// Pass 2 for item `k`; `Err(joint)` if a joint's `D` is not positive.
#[inline(always)]
fn inertia_item(plan: &Plan, data: &mut Data, k: usize, tau: &[f64]) -> Result<(), usize> {
    let item = &plan.items[k];
    dispatch_item!(
        item,
        data.sin_cos[k],
        data.local[k],
        |joint| inertia(data, item, k, &joint, tau),
        // The root free-flyer is solved in pass 3; below another joint, its subspace is not one
        // of a single degree of freedom.
        free_flyer => match item.parent {
            None => Ok(()),
            Some(_) => Err(item.joints[0]),
        }
    )
}

/// Pass 2 for a one-degree-of-freedom item: `U_i = I^A_i S_i`, `D_i = S_iᵀ U_i`,
/// `u_i = τ_i − S_iᵀ p^A_i`; the parent accumulates `λX*i I^a iXλ` and `λX*i p^a` with
/// `I^a = I^A_i − U_i D_i⁻¹ U_iᵀ`, `p^a = p^A_i + I^a c_i + U_i D_i⁻¹ u_i`.
#[inline(always)]
fn inertia<L: Lane, J: OneDof<L>>(
    data: &mut Data,
    item: &Item,
    k: usize,
    joint: &J,
    tau: &[f64],
) -> Result<(), usize> {
    let ia = ArticulatedInertia::<L>::load(&data.ia[k]);
    let u = joint.column(&ia);
    let d = joint.project(&u);
    if !d.all_positive() {
        let lane = (0..L::WIDTH).find(|&l| !d.lane(l).all_positive());
        return Err(item.joints[lane.unwrap_or(0)]);
    }
    let dinv = d.recip();
    let pa = Frc::<L>::load(&data.pa[k]);
    let bias = L::gather(tau, item.idx_v) - joint.project(&pa);
    data.u[k] = u.store();
    data.dinv[k] = dinv.pack();
    data.bias[k] = bias.pack();
    if let Some(p) = item.parent {
        let reduced = joint.reduce(&ia, &u, dinv);
        let c = Mot::<L>::load(&data.c[k]);
        let pa = pa + joint.apply_reduced(&reduced, &c) + u * (dinv * bias);
        accumulate(
            &mut data.ia[p],
            &joint.reduced_in_parent(&reduced),
            item.lone_parent,
        );
        accumulate(
            &mut data.pa[p],
            &joint.force_to_parent(&pa),
            item.lone_parent,
        );
    }
    Ok(())
}

/// Pass 3 for item `k`; `Err(joint)` if a free-flyer's articulated inertia is singular.
#[inline(always)]
fn acceleration_item(
    plan: &Plan,
    data: &mut Data,
    k: usize,
    tau: &[f64],
    world: &Mot<f64>,
) -> Result<(), usize> {
    let item = &plan.items[k];
    dispatch_item!(
        item,
        data.sin_cos[k],
        data.local[k],
        |joint| {
            acceleration(data, item, k, &joint, world);
            Ok(())
        },
        free_flyer => acceleration_free_flyer(data, item, k, tau, world)
    )
}

/// Pass 3 for a one-degree-of-freedom item: `a'_i = iXλ a_λ + c_i`,
/// `q̈_i = D_i⁻¹ (u_i − U_iᵀ a'_i)`, `a_i = a'_i + S_i q̈_i`.
#[inline(always)]
fn acceleration<L: Lane, J: OneDof<L>>(
    data: &mut Data,
    item: &Item,
    k: usize,
    joint: &J,
    world: &Mot<f64>,
) {
    let ap = item
        .parent
        .map_or(world.map(L::splat), |p| Mot::<L>::load(&data.a[p]));
    let a_prime = joint.motion_to_child(&ap) + Mot::<L>::load(&data.c[k]);
    let u = Frc::<L>::load(&data.u[k]);
    let qdd = L::unpack(data.dinv[k]) * (L::unpack(data.bias[k]) - u.dot(&a_prime));
    qdd.scatter(data.ddq.as_mut_slice(), item.idx_v);
    data.a[k] = joint.add_rate(&a_prime, qdd).store();
}

/// Pass 3 for the root free-flyer: `I^A_0 a_0 = τ_0 − p^A_0` (a 6×6 Cholesky solve), and
/// `ν̇ = a_0 − 0X_world a_world`.
fn acceleration_free_flyer(
    data: &mut Data,
    item: &Item,
    k: usize,
    tau: &[f64],
    world: &Mot<f64>,
) -> Result<(), usize> {
    let ap = item.parent.map_or(*world, |p| Mot::<f64>::load(&data.a[p]));
    let col = item.idx_v[0];
    let chol = ArticulatedInertia::<f64>::load(&data.ia[k])
        .matrix(0)
        .cholesky()
        .ok_or(item.joints[0])?;
    let pa = crate::spatial::Force::from(Frc::<f64>::load(&data.pa[k]));
    let rhs = crate::spatial::Motion::from(motion_at(tau, col)).to_vector() - pa.to_vector();
    let ai = chol.solve(&rhs);
    let a_prime = crate::spatial::Motion::from(data.local[k].motion_to_child(&ap)).to_vector();
    data.ddq.rows_mut(col, 6).copy_from(&(ai - a_prime));
    let ai = crate::spatial::Motion::from_vector(&ai);
    data.a[k] = Mot::from(&ai).store();
    Ok(())
}
