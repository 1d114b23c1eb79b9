//! Centroidal dynamics of the multibody system (Orin, Goswami & Lee, "Centroidal dynamics of a
//! humanoid robot", Autonomous Robots 2013).
//!
//! The centroidal momentum `h_g = [l; k]` (linear momentum, angular momentum about the centre of
//! mass, world axes) is linear in `v`: `h_g = A_g(q) v`. With the composite inertias of the CRBA,
//! the column of joint `j` is `A_g[:, j] = gX*o (oY_j oS_j)`: the momentum of the subtree moved by
//! `j`, shifted from the world origin to the centre of mass (`n_G = n_O − c × f`). This is the
//! CCRBA (Wensing & Orin 2016).
//!
//! Its rate is `ḣ_g = A_g a + (dA_g/dt) v`. The drift `(dA_g/dt) v` is the rate of momentum at zero
//! joint acceleration without gravity: the total spatial force `Σ_i of_i` of an RNEA pass with
//! `a = 0`, `g = 0`, shifted to the centre of mass (the shift's own rate `ċ × l` vanishes because
//! `l = m ċ`).

use nalgebra::{Matrix6xX, Vector3, Vector6};

use crate::data::Data;
use crate::error::ModelError;
use crate::frame::FrameOps;
use crate::inertia::{Columns, OriginInertia};
use crate::input::{check_configuration, check_result, check_vector};
use crate::joint::OneDof;
use crate::kinematics::placement_pass;
use crate::lane::Lane;
use crate::model::Model;
use crate::plan::{Item, Plan, dispatch_item};
use crate::rnea::rnea_pass;
use crate::spatial::{Force, Motion};
use crate::symmetric::Sym3;
use crate::vector::{Frc, Mot, Packed, Pose, V3, accumulate};

/// The centroidal momentum matrix `A_g(q)` and momentum `h_g = A_g v` (CCRBA); also updates the
/// centre of mass, the joint placements and the world joint Jacobian
/// ([`Data::joint_placements`], [`Data::joint_jacobians`]). Read them with
/// [`Data::centroidal_map`] and [`Data::centroidal_momentum`].
///
/// The composite inertias are accumulated in the joint frames as in [`crate::crba()`]; the column of
/// coordinate `k` of joint `i` is then `gX*o oX*i (I^c_i S_i)`.
pub fn ccrba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a Matrix6xX<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    placement_pass(model, data, q, true);
    data.with_plan(|plan, data| {
        for (ic, item) in data.ic.iter_mut().zip(&plan.items) {
            *ic = item.origin;
        }
        for k in (0..plan.items.len()).rev() {
            let item = &plan.items[k];
            if item.parent.is_some() {
                dispatch_item!(
                    item,
                    data.sin_cos[k],
                    data.local[k],
                    |joint| composite_to_parent(data, item, k, &joint),
                    free_flyer => {
                        let x = data.local[k];
                        composite_to_parent(data, item, k, &x)
                    }
                );
            }
        }
        data.com = com_of_roots(plan, data);
        let com = V3::from(&data.com);
        for (k, item) in plan.items.iter().enumerate() {
            dispatch_item!(
                item,
                data.sin_cos[k],
                data.local[k],
                |joint| momentum_columns(data, item, k, &joint, &com),
                free_flyer => free_flyer_momentum_columns(data, item, k, &com)
            );
        }
    });
    let mut h = Vector6::zeros();
    for (k, vk) in v.iter().enumerate() {
        h += data.ag.column(k) * *vk;
    }
    data.hg = h;
    check_result("ccrba: centre of mass", data.com.as_slice())?;
    check_result("ccrba: centroidal momentum matrix", data.ag.as_slice())?;
    check_result("ccrba: centroidal momentum", data.hg.as_slice())?;
    Ok(&data.ag)
}

/// `I^c_λ += λX*i I^c_i iXλ`.
#[inline(always)]
fn composite_to_parent<L: Lane, F: FrameOps<L>>(data: &mut Data, item: &Item, k: usize, x: &F) {
    if let Some(p) = item.parent {
        let y = OriginInertia::<L>::load(&data.ic[k]);
        accumulate(&mut data.ic[p], &y.in_parent(x), item.lone_parent);
    }
}

/// The centre of mass from the roots' composite first moments, world frame.
fn com_of_roots(plan: &Plan, data: &Data) -> Vector3<f64> {
    let mut mc = V3([0.0; 3]);
    let mut mass = 0.0;
    for (k, item) in plan.items.iter().enumerate() {
        if item.parent.is_none() {
            let y = OriginInertia::<f64>::load(&data.ic[k]);
            let o = Pose::<f64>::load(&data.world[k]);
            mc += o.rotate(&y.h) + o.translation * y.mass;
            mass += y.mass;
        }
    }
    if mass > 0.0 {
        Vector3::from(mc) / mass
    } else {
        Vector3::zeros()
    }
}

/// Writes the world-frame momentum `oX*i f` of a local force, moved to the centre of mass `c`
/// (`n_G = n_O − c × f`), into column `col` of `A_g`.
#[inline(always)]
fn set_column(data: &mut Data, col: usize, f: &Frc<f64>) {
    let out = &mut data.ag.as_mut_slice()[6 * col..6 * col + 6];
    out[..3].copy_from_slice(&f.linear.0);
    out[3..].copy_from_slice(&f.angular.0);
}

/// The columns `gX*o oX*i (I^c_i S_i)` of a one-degree-of-freedom item.
#[inline(always)]
fn momentum_columns<L: Lane, J: OneDof<L>>(
    data: &mut Data,
    item: &Item,
    k: usize,
    joint: &J,
    com: &V3<f64>,
) {
    let y = OriginInertia::<L>::load(&data.ic[k]);
    let f = joint.column(&y);
    let world = Pose::<L>::load(&data.world[k])
        .act_force(&f)
        .moment_about(&com.map(L::splat));
    for l in 0..L::WIDTH {
        set_column(data, item.idx_v[l], &world.map(|x| x.lane(l)));
    }
}

/// The six columns `gX*o oX*i I^c_i` of a free-flyer.
fn free_flyer_momentum_columns(data: &mut Data, item: &Item, k: usize, com: &V3<f64>) {
    let y = OriginInertia::<f64>::load(&data.ic[k]);
    let o = Pose::<f64>::load(&data.world[k]);
    // The unit motions as constants: a unit vector written by index and read back by halves
    // would stall on store forwarding.
    let (z, x, yy, zz) = (
        V3([0.0; 3]),
        V3([1.0, 0.0, 0.0]),
        V3([0.0, 1.0, 0.0]),
        V3([0.0, 0.0, 1.0]),
    );
    let units = [(x, z), (yy, z), (zz, z), (z, x), (z, yy), (z, zz)];
    for (c, (linear, angular)) in units.into_iter().enumerate() {
        let f = y.apply(&Mot { linear, angular });
        set_column(data, item.idx_v[0] + c, &o.act_force(&f).moment_about(com));
    }
}

/// `h_λ += E h_i + m_i r`, `m_λ += m_i`: the first moments of the subtrees, towards the roots.
#[inline(always)]
fn first_moment_to_parent<L: Lane, F: FrameOps<L>>(data: &mut Data, item: &Item, k: usize, x: &F) {
    if let Some(p) = item.parent {
        let y = OriginInertia::<L>::load(&data.ic[k]);
        let moved = OriginInertia {
            mass: y.mass,
            h: x.rotate(&y.h) + x.translation() * y.mass,
            rotational: Sym3::default(),
        };
        accumulate(&mut data.ic[p], &moved, item.lone_parent);
    }
}

/// The centre of mass from the local placements of the last RNEA pass: first moments `(m, h)`
/// accumulated towards the roots, then taken to the world by the roots' placements.
fn com_from_local_frames(data: &mut Data) -> Vector3<f64> {
    data.with_plan(|plan, data| {
        for (ic, item) in data.ic.iter_mut().zip(&plan.items) {
            *ic = item.origin;
        }
        let mut mc = Vector3::zeros();
        let mut mass = 0.0;
        for k in (0..plan.items.len()).rev() {
            let item = &plan.items[k];
            if item.parent.is_none() {
                let y = OriginInertia::<f64>::load(&data.ic[k]);
                let o = &data.omi[item.joints[0]];
                mc += o.rotation * Vector3::from(y.h) + o.translation * y.mass;
                mass += y.mass;
                continue;
            }
            dispatch_item!(
                item,
                data.sin_cos[k],
                data.local[k],
                |joint| first_moment_to_parent(data, item, k, &joint),
                free_flyer => {
                    let x = data.local[k];
                    first_moment_to_parent(data, item, k, &x)
                }
            );
        }
        if mass > 0.0 {
            mc / mass
        } else {
            Vector3::zeros()
        }
    })
}

fn total_force_at_com(data: &Data) -> Vector6<f64> {
    let mut total = Force::zero();
    for (k, item) in data.plan.items.iter().enumerate() {
        if item.parent.is_none() {
            let f = Force::from(Frc::<f64>::load(&data.f[k]));
            total += data.omi[item.joints[0]].act_force(&f);
        }
    }
    total.moment_about(&data.com).to_vector()
}

/// The centroidal drift `(dA_g/dt)(q, v) v`, world axes, about the centre of mass. Read it again
/// with [`Data::centroidal_drift`].
pub fn centroidal_drift(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<Vector6<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    rnea_pass(model, data, Some(q), Some(v), None, Motion::zero());
    data.com = com_from_local_frames(data);
    data.dag_v = total_force_at_com(data);
    check_result("centroidal_drift: centre of mass", data.com.as_slice())?;
    check_result("centroidal_drift", data.dag_v.as_slice())?;
    Ok(data.dag_v)
}

/// The rate of centroidal momentum `ḣ_g = A_g a + (dA_g/dt) v` for acceleration `a` (without
/// external forces, this is the net external wrench the motion requires, minus gravity's).
pub fn centroidal_momentum_rate(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<Vector6<f64>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    check_vector("a", a, model.nv)?;
    rnea_pass(model, data, Some(q), Some(v), Some(a), Motion::zero());
    data.com = com_from_local_frames(data);
    let rate = total_force_at_com(data);
    check_result(
        "centroidal_momentum_rate: centre of mass",
        data.com.as_slice(),
    )?;
    check_result("centroidal_momentum_rate", rate.as_slice())?;
    Ok(rate)
}
