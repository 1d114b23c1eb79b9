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

use crate::com::subtree_pass;
use crate::crba::composite_pass;
use crate::data::Data;
use crate::error::{Error, check_vector};
use crate::kinematics::{check_configuration, inertia_pass, jacobian_pass, placement_pass};
use crate::model::Model;
use crate::rnea::rnea_pass;
use crate::spatial::{Force, Motion};

/// The centroidal momentum matrix `A_g(q)` and momentum `h_g = A_g v` (CCRBA); also updates the
/// centre of mass. Read them with [`Data::centroidal_map`] and [`Data::centroidal_momentum`].
pub fn ccrba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a Matrix6xX<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    placement_pass(model, data, q);
    jacobian_pass(model, data);
    inertia_pass(model, data);
    subtree_pass(model, data);
    composite_pass(model, data);
    let c = data.com;
    for (i, joint) in model.joints.iter().enumerate() {
        let y = data.oy[i];
        for k in joint.idx_v..joint.idx_v + joint.kind.nv() {
            let f = y * data.j.column(k);
            let lin = Vector3::new(f[0], f[1], f[2]);
            let ang = Vector3::new(f[3], f[4], f[5]) - c.cross(&lin);
            let mut col = data.ag.column_mut(k);
            col[0] = lin.x;
            col[1] = lin.y;
            col[2] = lin.z;
            col[3] = ang.x;
            col[4] = ang.y;
            col[5] = ang.z;
        }
    }
    let mut h = Vector6::zeros();
    for (k, vk) in v.iter().enumerate() {
        h += data.ag.column(k) * *vk;
    }
    data.hg = h;
    Ok(&data.ag)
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
) -> Result<Vector6<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    rnea_pass(model, data, q, Some(v), None, Motion::zero());
    subtree_pass(model, data);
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
) -> Result<Vector6<f64>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    check_vector("a", a, model.nv)?;
    rnea_pass(model, data, q, Some(v), Some(a), Motion::zero());
    subtree_pass(model, data);
    Ok(total_force_at_com(model, data))
}
