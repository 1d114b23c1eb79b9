//! Invariant: after construction, a step allocates nothing. A counting global allocator counts
//! the allocations made on this thread while [`DiffIk::step`] and the plan stepper's
//! [`KinematicsStep::step`] run (stance, swing, damped and ballistic flight steps included),
//! and while the stepper moves footholds online ([`PlanStepper::move_contact`]): zero.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use centroidal_dynamics::{CentroidalTarget, KinematicsStep};
use diff_ik::{DiffIk, FootTarget, IkSettings, PlanStepper, StepTargets};
use nalgebra::{UnitQuaternion, Vector3};
use test_support::{CountingAllocator, count_allocations as counted};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn steps_allocate_nothing() {
    // The counter works: an allocation on this thread is seen.
    let (_, seen) = counted(|| std::hint::black_box(Vec::<u8>::with_capacity(8)));
    assert!(seen > 0);
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 3.0, 0.05);
    let mut q = common::standing(&ik);
    let mut v = vec![0.0; ik.nv()];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet).unwrap();
    let mut targets: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
    // One reachable target, then an unreachable one (damping escalation and clamping).
    targets[0] = FootTarget::swing(feet[0] + Vector3::new(0.0, 0.0, 0.02), Vector3::zeros());
    let com = ik.centroidal_state(&q, &v).unwrap().com;
    let mut total = 0;
    for (k, offset) in [0.0, 1.0].into_iter().enumerate() {
        targets[1] = FootTarget::stance(feet[1] + Vector3::new(offset, 0.0, 0.0));
        for i in 0..50 {
            let step = StepTargets {
                centroidal: CentroidalTarget {
                    time: (i + 1) as f64 * 0.01,
                    com,
                    linear_momentum: Vector3::zeros(),
                    angular_momentum: Vector3::zeros(),
                },
                base_orientation: UnitQuaternion::identity(),
                base_angular_velocity: Vector3::zeros(),
                feet: &targets,
            };
            let (r, n) = counted(|| ik.step(&step, &mut q, &mut v));
            r.unwrap();
            total += n;
        }
        println!("DiffIk::step, case {k}: allocations so far {total}");
    }
    let q0 = common::standing(&ik);
    let mut stepper = PlanStepper::new(ik.clone(), walk.plan.clone(), &q0, 0.0).unwrap();
    let (mut q, mut v) = (q0.clone(), vec![0.0; ik.nv()]);
    for (i, s) in walk.reference.states().iter().enumerate().skip(1) {
        let target = CentroidalTarget {
            time: walk.reference.time(i),
            com: s.com,
            linear_momentum: s.linear_momentum,
            angular_momentum: s.angular_momentum,
        };
        if i % 25 == 0 {
            // A foothold moved online: the next one of a foot, 2 mm ahead.
            let foot = (i / 25) % 4;
            let contacts = stepper.foot_plan().plan().effector(foot).unwrap();
            let last = contacts.phases().len() - 1;
            let phase = match contacts.next_contact(target.time) {
                Some(c) if c.time_until > 0.0 => c.phase,
                Some(c) => (c.phase + 1).min(last),
                None => last,
            };
            let p = contacts.phases()[phase].position() + Vector3::new(0.002, 0.0, 0.0);
            let (r, n) = counted(|| stepper.move_contact(foot, phase, p));
            r.unwrap();
            total += n;
        }
        let (r, n) = counted(|| stepper.step(&target, &mut q, &mut v));
        r.unwrap();
        total += n;
    }
    println!(
        "PlanStepper::step over a 3 s walk ({} steps, a foothold moved every 25): total \
         allocations {total}",
        walk.reference.len() - 1
    );
    // A jump with ballistic flight: all feet up from 0.3 s to 0.5 s.
    let ballistic = IkSettings {
        ballistic_flight: true,
        ..IkSettings::default()
    };
    let mut ik = DiffIk::solo12(ballistic).unwrap();
    let plan = common::jump_plan(&mut ik, &q0, 0.3, 0.5, 1.0);
    let mut stepper = PlanStepper::new(ik, plan, &q0, 0.0).unwrap();
    let (mut q, mut v) = (q0.clone(), vec![0.0; q0.len() - 1]);
    for i in 1..=80 {
        let target = CentroidalTarget {
            time: i as f64 * 0.01,
            com,
            linear_momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
        };
        let (r, n) = counted(|| stepper.prescribed_target(target.time, &q, &v));
        r.unwrap();
        total += n;
        let (r, n) = counted(|| stepper.step(&target, &mut q, &mut v));
        r.unwrap();
        total += n;
    }
    println!(
        "and 80 steps of a jump with ballistic flight, each asked for its prescribed target: \
         total allocations {total}"
    );
    // The walk again with two end-point iterations per step.
    let end_point = IkSettings {
        end_point_iterations: 2,
        ..IkSettings::default()
    };
    let mut stepper =
        PlanStepper::new(DiffIk::solo12(end_point).unwrap(), walk.plan, &q0, 0.0).unwrap();
    let (mut q, mut v) = (q0.clone(), vec![0.0; q0.len() - 1]);
    for (i, s) in walk.reference.states().iter().enumerate().skip(1) {
        let target = CentroidalTarget {
            time: walk.reference.time(i),
            com: s.com,
            linear_momentum: s.linear_momentum,
            angular_momentum: s.angular_momentum,
        };
        let (r, n) = counted(|| stepper.step(&target, &mut q, &mut v));
        r.unwrap();
        total += n;
    }
    println!("and the walk with two end-point iterations per step: total allocations {total}");
    assert_eq!(total, 0);
}
