//! The 1 kHz reference from a 100 Hz plan: exact on the grid, interpolated in between, held
//! outside the plan, consistent (foot velocities integrate to the foot positions; orientations
//! move at a constant rate along the shorter arc), and effectors matched by name.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{ContactPlan, EffectorContacts};
use legged_wbc::{PlanSampler, orientation_error};
use nalgebra::Vector3;
use solo12_model::{Data, Solo12, forward_kinematics};

fn setup() -> (common::plans::Plan, PlanSampler, Solo12) {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let plan = common::plans::static_walk(&q0, 3.0, 0.05);
    let wbc = common::controller();
    let sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
            .unwrap();
    (plan, sampler, solo)
}

#[test]
fn grid_samples_are_reproduced() {
    let (plan, sampler, solo) = setup();
    let mut data = Data::new(&solo.model);
    let mut r = sampler.empty_reference();
    let n = plan.centroidal.len();
    for i in (0..n).step_by(7).chain([n - 1]) {
        let t = plan.centroidal.time(i);
        sampler.sample(t, &mut r).unwrap();
        let s = &plan.centroidal.states()[i];
        assert!((r.com - s.com).norm() < 1e-12);
        assert!((r.linear_momentum - s.linear_momentum).norm() < 1e-12);
        assert!((r.angular_momentum - s.angular_momentum).norm() < 1e-12);
        let w = &plan.centroidal.wrenches()[(i + 1).min(n - 1)];
        assert_eq!(
            r.wrench, *w,
            "sample {i}: the wrench of the interval [t_i, t_i+1)"
        );
        let q = plan.whole_body.q(i).unwrap();
        let kin = forward_kinematics(&solo.model, &mut data, q).unwrap();
        for (f, foot) in r.feet.iter().enumerate() {
            let p = kin.frame_placement(solo.feet[f]).unwrap().translation;
            assert!((foot.position - p).norm() < 1e-12, "sample {i} foot {f}");
            let e = plan
                .contacts
                .effector_index(solo12_model::solo12::FOOT_FRAMES[f])
                .unwrap();
            assert_eq!(foot.in_contact, plan.contacts.is_in_contact(e, t));
        }
        let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[6], q[3], q[4], q[5],
        ));
        assert!(orientation_error(&quat, &r.base_orientation).norm() < 1e-12);
    }
}

#[test]
fn between_samples_the_reference_interpolates() {
    let (plan, sampler, _) = setup();
    let mut r = sampler.empty_reference();
    let (mut a, mut b) = (sampler.empty_reference(), sampler.empty_reference());
    let dt = plan.centroidal.dt();
    for i in [3usize, 40, 95, 170] {
        let ti = plan.centroidal.time(i);
        sampler.sample(ti, &mut a).unwrap();
        sampler.sample(ti + dt, &mut b).unwrap();
        for s in [0.1, 0.5, 0.83] {
            sampler.sample(ti + s * dt, &mut r).unwrap();
            assert!((r.com - a.com.lerp(&b.com, s)).norm() < 1e-12);
            assert!(
                (r.linear_momentum - a.linear_momentum.lerp(&b.linear_momentum, s)).norm() < 1e-12
            );
            assert_eq!(r.wrench, a.wrench, "the wrench holds over the interval");
            for f in 0..4 {
                let pa = a.feet[f].position;
                let pb = b.feet[f].position;
                assert!((r.feet[f].position - pa.lerp(&pb, s)).norm() < 1e-12);
                assert!((r.feet[f].velocity - (pb - pa) / dt).norm() < 1e-9);
            }
            // Constant-rate rotation along the shorter arc.
            let total = orientation_error(&b.base_orientation, &a.base_orientation);
            let part = orientation_error(&r.base_orientation, &a.base_orientation);
            assert!((part - total * s).norm() < 1e-12, "{part} vs {}", total * s);
        }
    }
}

#[test]
fn foot_velocities_integrate_to_the_positions() {
    let (_, sampler, _) = setup();
    let mut r = sampler.empty_reference();
    sampler.sample(0.0, &mut r).unwrap();
    let mut p: Vec<Vector3<f64>> = r.feet.iter().map(|f| f.position).collect();
    let h = 0.001;
    let steps = 2500;
    let mut worst = 0.0_f64;
    for k in 0..steps {
        let t = k as f64 * h;
        sampler.sample(t, &mut r).unwrap();
        for (pf, f) in p.iter_mut().zip(&r.feet) {
            *pf += f.velocity * h;
        }
        sampler.sample(t + h, &mut r).unwrap();
        for (pf, f) in p.iter().zip(&r.feet) {
            worst = worst.max((pf - f.position).norm());
        }
    }
    println!("2.5 s of 1 kHz foot velocities integrate to the positions within {worst:.1e} m");
    assert!(worst < 1e-9);
}

#[test]
fn outside_the_plan_the_ends_are_held() {
    let (plan, sampler, _) = setup();
    let (mut r, mut first, mut last) = (
        sampler.empty_reference(),
        sampler.empty_reference(),
        sampler.empty_reference(),
    );
    sampler.sample(sampler.start_time(), &mut first).unwrap();
    sampler.sample(sampler.end_time(), &mut last).unwrap();
    sampler.sample(-1.0, &mut r).unwrap();
    assert_eq!(r.com, first.com);
    assert_eq!(r.wrench, plan.centroidal.wrenches()[0]);
    assert!(r.feet.iter().all(|f| f.velocity == Vector3::zeros()));
    sampler.sample(sampler.end_time() + 5.0, &mut r).unwrap();
    assert_eq!(r.com, last.com);
    assert_eq!(r.wrench, *plan.centroidal.wrenches().last().unwrap());
    assert!(r.feet.iter().all(|f| f.velocity == Vector3::zeros()));
    assert_eq!(sampler.reference(1.234).unwrap().time, 1.234);
}

#[test]
fn effectors_are_matched_by_name() {
    let (plan, sampler, _) = setup();
    // The same plan with its effectors listed in reverse order.
    let reversed = ContactPlan::new(
        plan.contacts
            .effectors()
            .iter()
            .rev()
            .map(|e| EffectorContacts::new(e.name(), e.phases().to_vec()).unwrap())
            .collect(),
    )
    .unwrap();
    let wbc = common::controller();
    let other =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &reversed).unwrap();
    let (mut a, mut b) = (sampler.empty_reference(), sampler.empty_reference());
    let mut swings = 0;
    for k in 0..300 {
        let t = 0.01 * k as f64 + 0.003;
        sampler.sample(t, &mut a).unwrap();
        other.sample(t, &mut b).unwrap();
        assert_eq!(a, b);
        swings += a.feet.iter().filter(|f| !f.in_contact).count();
    }
    assert!(swings > 0, "the plan has swings");
}
