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
use crate::error::{ModelError, check_vector};
use crate::inertia::Columns;
use crate::joint::{Axis, AxisPlacement, AxisX, AxisY, AxisZ, JointMotion, LocalFrame};
use crate::kinematics::{check_configuration, placement_pass};
use crate::lanes::V3;
use crate::local::{FrameOps, Subspace, dispatch_joint};
use crate::model::Model;
use crate::pairs::{Item, PairParent};
use crate::rnea::rnea_pass;
use crate::spatial::{Force, Motion};

/// Writes the world-frame momentum `oX*i f` of a local force, moved to the centre of mass `c`,
/// into column `k` of `A_g`.
#[inline(always)]
fn set_column(data: &mut Data, i: usize, k: usize, f: &Force, c: &Vector3<f64>) {
    let world = data.omi[i].act_force(f).moment_about(c);
    let col = &mut data.ag.as_mut_slice()[6 * k..6 * k + 6];
    col[..3].copy_from_slice(world.linear.as_slice());
    col[3..].copy_from_slice(world.angular.as_slice());
}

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
    data.ic.copy_from_slice(&model.origin_inertias);
    for (y, pair) in data.pair_ic.iter_mut().zip(&model.schedule.pairs) {
        *y = pair.origin;
    }
    for item in model.schedule.items.iter().rev() {
        match *item {
            Item::Single(i) => {
                if let Some(p) = model.joints[i].parent {
                    let y = data.ic[i];
                    let moved =
                        dispatch_joint!(&data.local_frames[i], &model.motions[i], |x, _s| y
                            .in_parent(&x));
                    data.ic[p] += moved;
                }
            }
            Item::Pair(k) => {
                let pair = &model.schedule.pairs[k];
                let (s, c) = data.pair_sc[k];
                let t = &pair.translation;
                let y = &data.pair_ic[k];
                let moved = match pair.axis {
                    Axis::X => y.in_parent::<AxisX>(s, c, t),
                    Axis::Y => y.in_parent::<AxisY>(s, c, t),
                    _ => y.in_parent::<AxisZ>(s, c, t),
                };
                match pair.parent {
                    PairParent::Shared(p) => data.ic[p] += moved.lane_sum(),
                    PairParent::Pair(p) => data.pair_ic[p] += moved,
                }
            }
        }
    }
    // The centre of mass from the roots' composite first moments, world frame.
    let mut mc = Vector3::zeros();
    let mut mass = 0.0;
    for (i, joint) in model.joints.iter().enumerate() {
        if joint.parent.is_none() {
            let (y, o) = (&data.ic[i], &data.omi[i]);
            mc += o.rotation * y.h + o.translation * y.mass;
            mass += y.mass;
        }
    }
    let c = if mass > 0.0 {
        mc / mass
    } else {
        Vector3::zeros()
    };
    data.com = c;
    let c2 = V3::splat(&c);
    for item in &model.schedule.items {
        match *item {
            Item::Single(i) => {
                let joint = &model.joints[i];
                let y = data.ic[i];
                let k = joint.idx_v;
                let motion = &model.motions[i];
                match motion {
                    JointMotion::FreeFlyer => {
                        // The unit motions as constants: a unit vector written by index and
                        // read back by halves would stall on store forwarding.
                        let (o, x, yy, z) =
                            (Vector3::zeros(), Vector3::x(), Vector3::y(), Vector3::z());
                        let units = [(x, o), (yy, o), (z, o), (o, x), (o, yy), (o, z)];
                        for (col, (linear, angular)) in units.into_iter().enumerate() {
                            let f = y.apply(&Motion::new(linear, angular));
                            set_column(data, i, k + col, &f, &c);
                        }
                    }
                    _ => {
                        let f =
                            dispatch_joint!(&data.local_frames[i], motion, |_x, s| s.column(&y));
                        set_column(data, i, k, &f, &c);
                    }
                }
            }
            Item::Pair(k) => {
                let pair = &model.schedule.pairs[k];
                let y = &data.pair_ic[k];
                let f = match pair.axis {
                    Axis::X => y.angular_column::<AxisX>(),
                    Axis::Y => y.angular_column::<AxisY>(),
                    _ => y.angular_column::<AxisZ>(),
                };
                let world = data.pair_omi[k].act_force(&f);
                // n_G = n_O − c × f.
                let angular = world.angular - c2.cross(&world.linear);
                for (lane, &col) in pair.idx_v.iter().enumerate() {
                    let out = &mut data.ag.as_mut_slice()[6 * col..6 * col + 6];
                    for r in 0..3 {
                        out[r] = world.linear.at(r).lane(lane);
                        out[3 + r] = angular.at(r).lane(lane);
                    }
                }
            }
        }
    }
    let mut h = Vector6::zeros();
    for (k, vk) in v.iter().enumerate() {
        h += data.ag.column(k) * *vk;
    }
    data.hg = h;
    Ok(&data.ag)
}

/// The centre of mass from the local placements of the last RNEA pass: first moments `(m, h)`
/// accumulated towards the roots (`h_λ += E h_i + m_i r`), then taken to the world by the roots'
/// placements.
/// The local placement of joint `i` from the last RNEA pass (a paired joint's from its pair's
/// angles).
fn local_frame_of(model: &Model, data: &Data, i: usize) -> LocalFrame {
    match model.schedule.lane_of[i] {
        Some((k, lane)) => {
            let (s, c) = data.pair_sc[k];
            LocalFrame::Axis(AxisPlacement {
                axis: model.schedule.pairs[k].axis,
                sin: s.lane(lane),
                cos: c.lane(lane),
                translation: model.joints[i].placement.translation,
            })
        }
        None => data.local_frames[i],
    }
}

fn com_from_local_frames(model: &Model, data: &mut Data) -> Vector3<f64> {
    for (y, body) in data.ic.iter_mut().zip(&model.origin_inertias) {
        y.mass = body.mass;
        y.h = body.h;
    }
    let mut mc = Vector3::zeros();
    let mut mass = 0.0;
    for i in (0..model.joints.len()).rev() {
        let (m, h) = (data.ic[i].mass, data.ic[i].h);
        match model.joints[i].parent {
            Some(p) => {
                let frame = local_frame_of(model, data, i);
                let moved = dispatch_joint!(&frame, &model.motions[i], |x, _s| x.rotate(&h)
                    + x.translation() * m);
                data.ic[p].mass += m;
                data.ic[p].h += moved;
            }
            None => {
                let o = &data.omi[i];
                mc += o.rotation * h + o.translation * m;
                mass += m;
            }
        }
    }
    if mass > 0.0 {
        mc / mass
    } else {
        Vector3::zeros()
    }
}

fn total_force_at_com(model: &Model, data: &Data) -> Vector6<f64> {
    let mut total = Force::zero();
    for (i, joint) in model.joints.iter().enumerate() {
        if joint.parent.is_none() {
            total += data.omi[i].act_force(&data.f_local[i]);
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
    data.com = com_from_local_frames(model, data);
    data.dag_v = total_force_at_com(model, data);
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
    data.com = com_from_local_frames(model, data);
    Ok(total_force_at_com(model, data))
}
