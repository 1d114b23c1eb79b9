//! Invariant: a kinematically feasible reference is reproduced. References are made by
//! integrating known velocities over 3 s from the Solo12 standing pose, `q_{i+1} =
//! integrate(q_i, v_{i+1} dt)`: a smooth base twist, and leg joint rates solved so that the
//! planted feet stay where they are (`J_leg q̇_leg = −J_base v_base + (p₀ − p)/dt`); in the
//! second case the FL leg follows prescribed joint rates instead and swings. Fed with the
//! reference's CoM, momentum `A_g(q_i) v_i`, base orientation and foot positions, the solver
//! reproduces feet and CoM within 1 mm and momentum within 1 % (of the largest reference
//! momentum norm).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

use crate::common;

use centroidal_dynamics::CentroidalTarget;
use diff_ik::{DiffIk, FootTarget, StepTargets};
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};
use solo12_model::nalgebra::Matrix6xX;
use solo12_model::{Data, ReferenceFrame, forward_kinematics, integrate};

struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    com: Vector3<f64>,
    h: Vector6<f64>,
    feet: [Vector3<f64>; 4],
}

fn base_twist(t: f64) -> [f64; 6] {
    let w = std::f64::consts::TAU * 0.5;
    [
        0.03 * (w * t).sin(),
        0.02 * (1.3 * w * t).sin(),
        0.015 * (0.7 * w * t).sin(),
        0.10 * (0.9 * w * t).sin(),
        0.08 * (1.1 * w * t).sin(),
        0.12 * (w * t).sin(),
    ]
}

/// The reference: 301 samples over 3 s. `swing_fl` prescribes FL's joint rates.
fn reference(ik: &mut DiffIk, swing_fl: bool) -> Vec<Sample> {
    let model = ik.model().clone();
    let feet_ids = ik.feet().to_vec();
    let mut data = Data::new(&model);
    let (nq, nv) = (ik.nq(), ik.nv());
    let dt = common::DT;
    let mut q = common::standing(ik);
    let mut v = vec![0.0; nv];
    let mut p0 = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut p0).unwrap();
    let mut jac = Matrix6xX::zeros(nv);
    let mut out = Vec::new();
    let record = |ik: &mut DiffIk, q: &[f64], v: &[f64], out: &mut Vec<Sample>| {
        let s = ik.centroidal_state(q, v).unwrap();
        let mut feet = [Vector3::zeros(); 4];
        ik.foot_positions(q, &mut feet).unwrap();
        out.push(Sample {
            q: q.to_vec(),
            v: v.to_vec(),
            com: s.com,
            h: s.momentum(),
            feet,
        });
    };
    record(ik, &q, &v, &mut out);
    for i in 1..=300 {
        let t = i as f64 * dt;
        let vb = base_twist(t);
        v[..6].copy_from_slice(&vb);
        let kin = forward_kinematics(&model, &mut data, &q).unwrap();
        for (f, &id) in feet_ids.iter().enumerate() {
            let cols = 6 + 3 * f;
            if swing_fl && f == 0 {
                let w = std::f64::consts::TAU * 0.8;
                v[cols] = 0.2 * (w * t).sin();
                v[cols + 1] = 1.2 * (w * t).sin();
                v[cols + 2] = -2.0 * (w * t).sin();
                continue;
            }
            kin.frame_jacobian(id, ReferenceFrame::LocalWorldAligned, &mut jac)
                .unwrap();
            let p = kin.frame_placement(id).unwrap().translation;
            let mut rhs = (p0[f] - p) / dt;
            for c in 0..6 {
                rhs -= Vector3::new(jac[(0, c)], jac[(1, c)], jac[(2, c)]) * vb[c];
            }
            let leg = Matrix3::from_fn(|r, c| jac[(r, cols + c)]);
            let qd = leg.lu().solve(&rhs).unwrap();
            v[cols..cols + 3].copy_from_slice(qd.as_slice());
        }
        let dq: Vec<f64> = v.iter().map(|x| x * dt).collect();
        let mut next = vec![0.0; nq];
        integrate(&model, &q, &dq, &mut next).unwrap();
        q = next;
        record(ik, &q, &v, &mut out);
    }
    out
}

fn base_orientation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]))
}

fn reproduce(swing_fl: bool) -> (f64, f64, f64) {
    let mut ik = common::solo_ik();
    let reference = reference(&mut ik, swing_fl);
    let dt = common::DT;
    let mut q = reference[0].q.clone();
    let mut v = reference[0].v.clone();
    let max_h = reference.iter().map(|s| s.h.norm()).fold(0.0, f64::max);
    let (mut e_feet, mut e_com, mut e_h) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut feet = [Vector3::zeros(); 4];
    for i in 1..reference.len() {
        let (prev, r) = (&reference[i - 1], &reference[i]);
        let targets: Vec<FootTarget> = (0..4)
            .map(|f| {
                let vel = (r.feet[f] - prev.feet[f]) / dt;
                if swing_fl && f == 0 {
                    FootTarget::swing(r.feet[f], vel)
                } else {
                    FootTarget::stance(r.feet[f])
                }
            })
            .collect();
        let (r0, r1) = (base_orientation(&prev.q), base_orientation(&r.q));
        let omega = (r1 * r0.inverse()).scaled_axis() / dt;
        let step = StepTargets {
            centroidal: CentroidalTarget {
                time: i as f64 * dt,
                com: r.com,
                linear_momentum: Vector3::new(r.h[0], r.h[1], r.h[2]),
                angular_momentum: Vector3::new(r.h[3], r.h[4], r.h[5]),
            },
            base_orientation: r1,
            base_angular_velocity: omega,
            feet: &targets,
        };
        ik.step(&step, &mut q, &mut v).unwrap();
        let s = ik.centroidal_state(&q, &v).unwrap();
        ik.foot_positions(&q, &mut feet).unwrap();
        for f in 0..4 {
            e_feet = e_feet.max((feet[f] - r.feet[f]).norm());
        }
        e_com = e_com.max((s.com - r.com).norm());
        e_h = e_h.max((s.momentum() - r.h).norm() / max_h);
        let _ = &r.v;
    }
    println!(
        "feasible reference (swinging FL: {swing_fl}), 3 s: max foot error {e_feet:.3e} m, max \
         CoM error {e_com:.3e} m, max momentum error {:.3} % of max |h| = {max_h:.3}",
        100.0 * e_h
    );
    (e_feet, e_com, e_h)
}

#[test]
fn planted_feet_and_moving_base_are_reproduced() {
    let (feet, com, h) = reproduce(false);
    assert!(feet <= 1e-3 && com <= 1e-3 && h <= 0.01, "{feet} {com} {h}");
}

#[test]
fn swinging_foot_is_reproduced() {
    let (feet, com, h) = reproduce(true);
    assert!(feet <= 1e-3 && com <= 1e-3 && h <= 0.01, "{feet} {com} {h}");
}
