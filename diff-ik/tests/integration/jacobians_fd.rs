//! Invariant: every task Jacobian the solver uses is the derivative of its task map along the
//! configuration manifold. Each column `k` is compared with the central difference
//! `(f(q ⊕ ε e_k) − f(q ⊕ −ε e_k)) / 2ε` taken through `integrate`:
//! - linear momentum rows of `A_g`: `f = m c(q)` (the CoM);
//! - angular momentum rows of `A_g`: the sum over bodies `Σ_b R_b I_b R_bᵀ ω_b + m_b (c_b − c) ×
//!   ċ_b`, with `ω_b`, `ċ_b` the finite-difference rates of each body's rotation and CoM;
//! - base orientation: `f = log(R(q') R(q)ᵀ)` (world angular displacement of the base);
//! - feet: `f = p_f(q)` (foot frame positions, world);
//! - posture: `f = q_joints`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

use crate::common;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use solo12_model::{Data, forward_kinematics, integrate, random_configuration};

const EPS: f64 = 1e-6;

struct Maps {
    com: Vector3<f64>,
    base: Matrix3<f64>,
    feet: [Vector3<f64>; 4],
    bodies: Vec<(Matrix3<f64>, Vector3<f64>)>,
    joints: Vec<f64>,
}

fn maps(ik: &mut diff_ik::DiffIk, data: &mut Data, q: &[f64]) -> Maps {
    let model = ik.model().clone();
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(q, &mut feet).unwrap();
    let v = vec![0.0; ik.nv()];
    let com = ik.centroidal_state(q, &v).unwrap().com;
    let kin = forward_kinematics(&model, data, q).unwrap();
    let bodies = (0..model.joints().len())
        .map(|i| {
            let p = kin.joint_placement(i).unwrap();
            (p.rotation, p.act_point(&model.joints()[i].inertia.lever))
        })
        .collect();
    let base = kin.joint_placement(0).unwrap().rotation;
    Maps {
        com,
        base,
        feet,
        bodies,
        joints: q[7..].to_vec(),
    }
}

/// The rotation vector of `r`, through the quaternion (accurate for tiny angles, unlike `acos`).
fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)).scaled_axis()
}

#[test]
fn task_jacobians_match_finite_differences_through_integrate() {
    let mut ik = common::solo_ik();
    let model = ik.model().clone();
    let mut data = Data::new(&model);
    let (nq, nv) = (ik.nq(), ik.nv());
    let mass = model.total_mass();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut configs = vec![common::standing(&ik)];
    for _ in 0..4 {
        configs.push(random_configuration(&model, &mut rng));
    }
    let mut worst = [0.0_f64; 5];
    for q in &configs {
        let v = vec![0.0; nv];
        let lin = ik.linearize(q, &v).unwrap();
        let ag = lin.momentum.clone();
        let jr = lin.orientation_jacobian();
        let jp = lin.posture_jacobian();
        let jf: Vec<_> = lin.foot_jacobians.to_vec();
        let at = maps(&mut ik, &mut data, q);
        for k in 0..nv {
            let mut dv = vec![0.0; nv];
            let (mut qp, mut qm) = (vec![0.0; nq], vec![0.0; nq]);
            dv[k] = EPS;
            integrate(&model, q, &dv, &mut qp).unwrap();
            dv[k] = -EPS;
            integrate(&model, q, &dv, &mut qm).unwrap();
            let (p, m) = (maps(&mut ik, &mut data, &qp), maps(&mut ik, &mut data, &qm));
            let d = 2.0 * EPS;
            // Linear momentum.
            let fd_l = (p.com - m.com) * (mass / d);
            let an_l = Vector3::new(ag[(0, k)], ag[(1, k)], ag[(2, k)]);
            worst[0] = worst[0].max((fd_l - an_l).norm());
            // Angular momentum about the CoM from the bodies' rates.
            let mut fd_k = Vector3::zeros();
            for (b, joint) in model.joints().iter().enumerate() {
                let (r, c) = at.bodies[b];
                let w = log(&(p.bodies[b].0 * m.bodies[b].0.transpose())) / d;
                let cdot = (p.bodies[b].1 - m.bodies[b].1) / d;
                let i_world = r * joint.inertia.rotational * r.transpose();
                fd_k += i_world * w + (c - at.com).cross(&cdot) * joint.inertia.mass;
            }
            let an_k = Vector3::new(ag[(3, k)], ag[(4, k)], ag[(5, k)]);
            worst[1] = worst[1].max((fd_k - an_k).norm());
            // Base orientation.
            let fd_r = log(&(p.base * m.base.transpose())) / d;
            worst[2] = worst[2].max((fd_r - jr.column(k)).norm());
            // Feet.
            for f in 0..4 {
                let fd = (p.feet[f] - m.feet[f]) / d;
                let an = Vector3::new(jf[f][(0, k)], jf[f][(1, k)], jf[f][(2, k)]);
                worst[3] = worst[3].max((fd - an).norm());
            }
            // Posture.
            for j in 0..12 {
                let fd = (p.joints[j] - m.joints[j]) / d;
                worst[4] = worst[4].max((fd - jp[(j, k)]).abs());
            }
        }
    }
    println!(
        "max |FD − analytic| over {} configurations: linear momentum {:.2e}, angular momentum \
         {:.2e}, orientation {:.2e}, feet {:.2e}, posture {:.2e}",
        configs.len(),
        worst[0],
        worst[1],
        worst[2],
        worst[3],
        worst[4]
    );
    for (name, w) in [
        "linear momentum",
        "angular momentum",
        "orientation",
        "feet",
        "posture",
    ]
    .iter()
    .zip(worst)
    {
        assert!(w < 1e-6, "{name} Jacobian off by {w}");
    }
}
