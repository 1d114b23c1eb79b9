//! One differential-IK step on Solo12 (target: ≤ 10 µs): [`DiffIk::step`] with explicit
//! targets (four planted feet, FL swinging, and a momentum whose velocity leaves the bounds, so
//! that the damping grows), the plan stepper's `KinematicsStep::step`
//! during a static walk, and the CCRBA pass a step linearizes with (its share of the step).
//! Models and inputs are built outside the timed closure.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;

use centroidal_dynamics::{
    CentroidalTarget, ContactPhase, ContactPlan, EffectorContacts, KinematicsStep,
};
use criterion::{Criterion, criterion_group, criterion_main};
use diff_ik::{DiffIk, FootTarget, IkSettings, PlanStepper, StepTargets};
use nalgebra::{UnitQuaternion, Vector3};

fn bench_step(c: &mut Criterion) {
    let mut ik = DiffIk::solo12(IkSettings::default()).unwrap();
    let q0 = ik.default_posture().to_vec();
    let v0 = vec![0.0; ik.nv()];
    let mut v1 = v0.clone();
    v1[6] = 1e-3;
    let starts = [v0.clone(), v1];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet).unwrap();
    let com = ik.centroidal_state(&q0, &v0).unwrap().com;
    let centroidal = CentroidalTarget {
        time: 0.01,
        com: com + Vector3::new(0.001, 0.0005, 0.0),
        linear_momentum: Vector3::new(0.25, 0.125, 0.0),
        angular_momentum: Vector3::zeros(),
    };
    let stance: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
    let mut swing = stance.clone();
    swing[0] = FootTarget::swing(
        feet[0] + Vector3::new(0.001, 0.0, 0.002),
        Vector3::new(0.1, 0.0, 0.2),
    );
    // A momentum far past what the velocity bounds allow: the damping grows to its largest
    // value, a factorization for each.
    let unreachable = CentroidalTarget {
        linear_momentum: Vector3::new(40.0, 0.0, 20.0),
        ..centroidal
    };
    for (name, centroidal, targets) in [
        ("diff_ik_step_stance", centroidal, &stance),
        ("diff_ik_step_swing", centroidal, &swing),
        ("diff_ik_step_damping_retries", unreachable, &stance),
    ] {
        let step = StepTargets {
            centroidal,
            base_orientation: UnitQuaternion::identity(),
            base_angular_velocity: Vector3::zeros(),
            feet: targets,
        };
        let (mut q, mut v) = (q0.clone(), v0.clone());
        let report = ik.step(&step, &mut q, &mut v).unwrap();
        assert_eq!(
            report.damping > IkSettings::default().damping,
            name == "diff_ik_step_damping_retries",
            "{name}: damping {}",
            report.damping
        );
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                // Restart from one of two states (a copy of 37 numbers, negligible): the solver
                // keeps the linearization of the state it last linearized, and a step from
                // the other one computes it afresh, as every step of a plan does.
                k ^= 1;
                q.copy_from_slice(&q0);
                v.copy_from_slice(&starts[k]);
                black_box(ik.step(black_box(&step), &mut q, &mut v).unwrap())
            });
        });
    }

    let names = ik.foot_names().to_vec();
    let effectors = names
        .iter()
        .zip(feet)
        .enumerate()
        .map(|(k, (n, p))| {
            let phases = if k == 0 {
                vec![
                    ContactPhase::flat(0.0, 0.5, p, 0.8).unwrap(),
                    ContactPhase::flat(0.8, 2.0, p + Vector3::new(0.05, 0.0, 0.0), 0.8).unwrap(),
                ]
            } else {
                vec![ContactPhase::flat(0.0, 2.0, p, 0.8).unwrap()]
            };
            EffectorContacts::new(n.clone(), phases).unwrap()
        })
        .collect();
    let plan = ContactPlan::new(effectors).unwrap();
    let mut stepper = PlanStepper::new(ik.clone(), plan, &q0, 0.0).unwrap();
    let target = CentroidalTarget {
        time: 0.65,
        ..centroidal
    };
    let (mut q, mut v) = (q0.clone(), v0.clone());
    let mut k = 0;
    c.bench_function("plan_stepper_step_swing", |b| {
        b.iter(|| {
            k ^= 1;
            q.copy_from_slice(&q0);
            v.copy_from_slice(&starts[k]);
            black_box(stepper.step(black_box(&target), &mut q, &mut v).unwrap())
        });
    });
}

/// The CCRBA a step linearizes with, alone, alternating the same two states as the steps.
fn bench_ccrba(c: &mut Criterion) {
    let ik = DiffIk::solo12(IkSettings::default()).unwrap();
    let model = ik.model().clone();
    let mut data = solo12_model::Data::new(&model);
    let q = ik.default_posture().to_vec();
    let v0 = vec![0.0; ik.nv()];
    let mut v1 = v0.clone();
    v1[6] = 1e-3;
    let starts = [v0, v1];
    let mut k = 0;
    c.bench_function("ccrba_of_a_step", |b| {
        b.iter(|| {
            k ^= 1;
            let ag = solo12_model::ccrba(&model, &mut data, black_box(&q), &starts[k]).unwrap();
            black_box(ag[(0, 0)])
        });
    });
}

criterion_group!(benches, bench_step, bench_ccrba);
criterion_main!(benches);
