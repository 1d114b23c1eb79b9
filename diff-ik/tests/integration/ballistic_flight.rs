//! `IkSettings::ballistic_flight`: with no foot in contact, a step follows the centroidal
//! dynamics from the state it starts at, whatever its centroidal target; with a foot in
//! contact, the setting changes nothing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::{CentroidalTarget, ContactPlan, GRAVITY, KinematicsStep};
use diff_ik::{DiffIk, IkSettings, PlanStepper};

use crate::common;
use nalgebra::Vector3;

/// Solo12's IK (with or without ballistic flight), its standing pose, rising at 0.6 m/s and
/// pitching at `pitch_rate` (base frame), and a jump plan with its flight from 0.5 s to 0.8 s.
fn rising_robot(ballistic: bool, pitch_rate: f64) -> (DiffIk, Vec<f64>, Vec<f64>, ContactPlan) {
    let settings = IkSettings {
        ballistic_flight: ballistic,
        ..IkSettings::momentum_first(0.0, 0.05)
    };
    let mut ik = DiffIk::solo12(settings).unwrap();
    // The feet on the ground, where the plan's first contacts are (no contact height offset).
    let (q0, mut v0) = ik.at_rest_on_ground(0.0).unwrap();
    v0[2] = 0.6;
    v0[4] = pitch_rate;
    let plan = common::jump_plan(&mut ik, &q0, 0.5, 0.8, 2.0);
    (ik, q0, v0, plan)
}

/// One step at `t → t + dt` from a rising robot towards a target that is nowhere near the
/// dynamics; returns the momenta the step starts from and achieves.
fn step_at(t: f64, ballistic: bool) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, f64) {
    let (mut ik, q0, v0, plan) = rising_robot(ballistic, 0.0);
    let start = ik.centroidal_state(&q0, &v0).unwrap();
    let mass = ik.model().total_mass();
    let mut stepper = PlanStepper::new(ik.clone(), plan, &q0, t).unwrap();
    let target = CentroidalTarget {
        time: t + 0.01,
        com: start.com + Vector3::new(0.02, 0.0, -0.01),
        linear_momentum: Vector3::new(0.5, 0.0, 2.0),
        angular_momentum: Vector3::new(0.0, 0.05, 0.0),
    };
    let (mut q, mut v) = (q0.clone(), v0.clone());
    stepper.step_with_report(&target, &mut q, &mut v).unwrap();
    let end = ik.centroidal_state(&q, &v).unwrap();
    (
        start.linear_momentum,
        end.linear_momentum,
        end.angular_momentum - start.angular_momentum,
        mass,
    )
}

#[test]
fn flight_steps_follow_the_centroidal_dynamics_and_stance_steps_are_unchanged() {
    let dt = 0.01;
    let (l0, l1, dk, mass) = step_at(0.6, true);
    let ballistic = l0 + GRAVITY * (mass * dt);
    let error = (l1 - ballistic).norm();
    println!(
        "flight: |l − (l₀ + m g dt)| = {error:.2e} kg·m/s, |Δk| = {:.2e} kg·m²/s",
        dk.norm()
    );
    // To the first order of the step (the momentum is A_g(q) v at the configuration the step
    // ends at, not the one it linearized at) and the swing feet's pull, which lifts them off
    // the ground towards their apex.
    assert!(error < 0.15 * (mass * 9.81 * dt), "{error}");
    assert!(dk.norm() < 1e-3);
    // The same step without the setting follows the target instead.
    let (_, l1_target, _, _) = step_at(0.6, false);
    let off = (l1_target - ballistic).norm();
    println!("without the setting: |l − (l₀ + m g dt)| = {off:.2e} kg·m/s");
    assert!(off > 20.0 * error, "{off}");
    // In stance the setting changes nothing, bit for bit.
    assert_eq!(step_at(0.2, true), step_at(0.2, false));
}

#[test]
fn a_stepper_prescribes_the_ballistic_target_exactly_in_flight() {
    // Flight from 0.5 s to 0.8 s. The prescribed target is the ballistic continuation of the
    // state the step starts at, and stepping towards it or towards anything else gives the same
    // motion, bit for bit; in stance, or without the setting, nothing is prescribed.
    let (mut ik, q0, v0, plan) = rising_robot(true, 0.3);
    let settings = *ik.settings();
    let (dt, mass) = (0.01, ik.model().total_mass());
    let start = ik.centroidal_state(&q0, &v0).unwrap();
    let mut stepper = PlanStepper::new(ik.clone(), plan.clone(), &q0, 0.6).unwrap();
    let prescribed = stepper.prescribed_target(0.61, &q0, &v0).unwrap().unwrap();
    let l = start.linear_momentum + GRAVITY * (mass * dt);
    assert_eq!(prescribed.time, 0.61);
    assert!((prescribed.linear_momentum - l).norm() < 1e-12);
    assert!((prescribed.com - (start.com + l * (dt / mass))).norm() < 1e-12);
    assert!((prescribed.angular_momentum - start.angular_momentum).norm() < 1e-12);

    let elsewhere = CentroidalTarget {
        time: 0.61,
        com: start.com + Vector3::new(0.1, 0.0, -0.05),
        linear_momentum: Vector3::new(1.0, 0.0, -2.0),
        angular_momentum: Vector3::new(0.0, 0.2, 0.0),
    };
    let step = |stepper: &mut PlanStepper, target: &CentroidalTarget| {
        let (mut q, mut v) = (q0.clone(), v0.clone());
        stepper.step(target, &mut q, &mut v).unwrap();
        (q, v)
    };
    // After the query (which linearized at (q0, v0)), and on a fresh stepper.
    let towards_prescribed = step(&mut stepper, &prescribed);
    let mut fresh = PlanStepper::new(ik.clone(), plan.clone(), &q0, 0.6).unwrap();
    assert_eq!(step(&mut fresh, &elsewhere), towards_prescribed);

    // The step to 0.5 s starts in stance, the one to 0.81 s ends in it.
    for t in [0.5, 0.81, 1.2] {
        let mut stepper = PlanStepper::new(ik.clone(), plan.clone(), &q0, t - dt).unwrap();
        assert_eq!(stepper.prescribed_target(t, &q0, &v0).unwrap(), None, "{t}");
    }
    let plain = IkSettings {
        ballistic_flight: false,
        ..settings
    };
    let mut stepper =
        PlanStepper::new(DiffIk::solo12(plain).unwrap(), plan.clone(), &q0, 0.6).unwrap();
    assert_eq!(stepper.prescribed_target(0.61, &q0, &v0).unwrap(), None);
    // Bad input is an error.
    let mut nan = v0.clone();
    nan[3] = f64::NAN;
    let mut stepper = PlanStepper::new(ik, plan, &q0, 0.6).unwrap();
    assert!(stepper.prescribed_target(0.61, &q0, &nan).is_err());
    assert!(stepper.prescribed_target(f64::NAN, &q0, &v0).is_err());
}
