//! The generated MJCF is the rigid-body model, and the state conventions convert exactly.
//!
//! Invariants: (1) at random configurations, MuJoCo's joint-space mass matrix (`mj_forward`, then
//! `mj_fullM`), mapped to the workspace's velocity convention (`M = Tᵀ M_mj T`, `T = diag(R, I₃,
//! I)`), equals `solo12_model::crba` to 1e-10 — this validates the bodies, placements, inertias
//! and joint axes of the MJCF; (2) the state maps `pinocchio_to_mujoco` / `mujoco_to_pinocchio`
//! are inverse to each other, and with them the velocity of each foot sphere's centre computed by
//! MuJoCo (`mj_objectVelocity`) equals the one of `solo12_model`'s frame Jacobian
//! (`J(q) v`, world axes) — this validates the velocity conversion (base frame ↔ world frame) and
//! the quaternion order; (3) the foot spheres sit at the foot frames.
#![cfg(feature = "mujoco")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_sim::mujoco_backend::{mujoco_to_pinocchio, pinocchio_to_mujoco};
use legged_sim::mujoco_rs::prelude::MjtObjBase;
use legged_sim::nalgebra::{DVector, Matrix6xX};
use legged_sim::solo12_model::{
    Data, ReferenceFrame, Solo12, crba, forward_kinematics, random_configuration,
};
use legged_sim::{MujocoSettings, MujocoSim, Simulator};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_v(rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..18).map(|_| rng.random_range(-2.0..2.0)).collect()
}

#[test]
fn mass_matrix_matches_crba() {
    let solo = Solo12::new().unwrap();
    let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let mut data = Data::new(&solo.model);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut m_mj = vec![0.0; 18 * 18];
    let mut worst: f64 = 0.0;
    let mut configurations = vec![solo.standing.as_slice().to_vec()];
    for _ in 0..20 {
        configurations.push(random_configuration(&solo.model, &mut rng));
    }
    for q in &configurations {
        sim.set_state(q, &[0.0; 18]).unwrap();
        sim.mass_matrix(&mut m_mj).unwrap();
        let m = crba(&solo.model, &mut data, q).unwrap();
        for r in 0..18 {
            for c in 0..18 {
                worst = worst.max((m[(r, c)] - m_mj[r * 18 + c]).abs());
            }
        }
    }
    println!(
        "max |M_mujoco − M_crba| over {} configurations: {worst:.2e}",
        configurations.len()
    );
    assert!(worst < 1e-10, "mass matrices differ by {worst}");
}

#[test]
fn state_conversion_round_trips() {
    let solo = Solo12::new().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..50 {
        let q = random_configuration(&solo.model, &mut rng);
        let v = random_v(&mut rng);
        let (mut qpos, mut qvel) = (vec![0.0; 19], vec![0.0; 18]);
        pinocchio_to_mujoco(&q, &v, &mut qpos, &mut qvel);
        // Quaternion order: (x y z w) → (w x y z).
        assert_eq!(qpos[3], q[6]);
        assert_eq!(&qpos[4..7], &q[3..6]);
        // Angular velocity and joints unchanged; linear velocity rotated, same norm.
        assert_eq!(&qvel[3..], &v[3..]);
        let n = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!((n(&qvel[..3]) - n(&v[..3])).abs() < 1e-14);
        let (mut q2, mut v2) = (vec![0.0; 19], vec![0.0; 18]);
        mujoco_to_pinocchio(&qpos, &qvel, &mut q2, &mut v2);
        for (a, b) in q.iter().zip(&q2).chain(v.iter().zip(&v2)) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }
}

#[test]
fn foot_velocities_agree_through_the_conversion() {
    let solo = Solo12::new().unwrap();
    let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let mut data = Data::new(&solo.model);
    let mut j = Matrix6xX::zeros(18);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut worst_v: f64 = 0.0;
    let mut worst_p: f64 = 0.0;
    for _ in 0..20 {
        let mut q = random_configuration(&solo.model, &mut rng);
        q[2] += 2.0; // no contact
        let v = random_v(&mut rng);
        sim.set_state(&q, &v).unwrap();
        // The state reads back (the quaternion renormalised, to rounding).
        assert!(sim.q().iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-15));
        assert_eq!(sim.v(), &v[..]);
        sim.forward();
        let kin = forward_kinematics(&solo.model, &mut data, &q).unwrap();
        for (i, &foot) in solo.feet.iter().enumerate() {
            kin.frame_jacobian(foot, ReferenceFrame::LocalWorldAligned, &mut j)
                .unwrap();
            let expected = &j * DVector::from_column_slice(&v);
            let name = format!(
                "{}_sphere",
                legged_sim::solo12_model::solo12::FOOT_FRAMES[i]
            );
            let mj = sim.mj_data();
            let id = mj
                .model()
                .name_to_id(MjtObjBase::mjOBJ_GEOM, &name)
                .unwrap();
            // [angular; linear], world axes, at the geom's centre.
            let got = mj.object_velocity(MjtObjBase::mjOBJ_GEOM, id, false);
            for k in 0..3 {
                worst_v = worst_v.max((got[3 + k] - expected[k]).abs());
                worst_v = worst_v.max((got[k] - expected[3 + k]).abs());
            }
            let p = kin.frame_placement(foot).unwrap().translation;
            let c = sim.contacts()[i].center;
            worst_p = worst_p.max((p - c).norm());
        }
    }
    println!("foot twist |MuJoCo − J v| ≤ {worst_v:.2e}, foot centre |Δp| ≤ {worst_p:.2e} m");
    assert!(worst_v < 1e-10);
    assert!(worst_p < 1e-12);
}
