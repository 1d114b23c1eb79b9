//! `IkSettings::end_point_iterations`: with two legs swinging fast, the explicit step meets
//! the momentum target where it starts, and misses it where it ends by the change of `A_g`
//! over the step; the end-point step meets it where it ends, and keeps the feet's tasks.

use centroidal_dynamics::CentroidalTarget;
use diff_ik::{DiffIk, FootTarget, IkSettings, StepTargets};
use nalgebra::{UnitQuaternion, Vector3};

use crate::common;

/// Over ten steps from standing, the front feet swing forward at 2 m/s while the hind feet
/// stand and the centroidal target holds the CoM at rest (no CoM feedback, so the momentum
/// task asks exactly for zero): the largest `|A_g(q_end) v|` of the linear and the angular
/// momentum, and the largest foot error.
fn swing_momentum(end_point_iterations: usize) -> (f64, f64, f64) {
    let settings = IkSettings {
        k_com: 0.0,
        end_point_iterations,
        ..IkSettings::momentum_first(0.0, 0.05)
    };
    let mut ik = DiffIk::solo12(settings).unwrap();
    let (mut q, mut v) = ik.at_rest_on_ground(0.0).unwrap();
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet).unwrap();
    let com = ik.centroidal_state(&q, &v).unwrap().com;
    let speed = Vector3::new(2.0, 0.0, 0.0);
    let (mut linear, mut angular, mut foot_error) = (0.0_f64, 0.0_f64, 0.0_f64);
    for i in 1..=10 {
        let t = i as f64 * common::DT;
        // FL and FR are the first two feet of Solo12's foot order.
        let targets: Vec<FootTarget> = feet
            .iter()
            .enumerate()
            .map(|(k, p)| {
                if k < 2 {
                    FootTarget::swing(p + speed * t, speed)
                } else {
                    FootTarget::stance(*p)
                }
            })
            .collect();
        let step = StepTargets {
            centroidal: CentroidalTarget {
                time: t,
                com,
                linear_momentum: Vector3::zeros(),
                angular_momentum: Vector3::zeros(),
            },
            base_orientation: UnitQuaternion::identity(),
            base_angular_velocity: Vector3::zeros(),
            feet: &targets,
        };
        let report = ik.step(&step, &mut q, &mut v).unwrap();
        let end = ik.centroidal_state(&q, &v).unwrap();
        linear = linear.max(end.linear_momentum.norm());
        angular = angular.max(end.angular_momentum.norm());
        foot_error = foot_error.max(report.max_foot_error);
    }
    (linear, angular, foot_error)
}

#[test]
fn the_end_point_step_meets_the_momentum_where_it_ends() {
    let explicit = swing_momentum(0);
    let one = swing_momentum(1);
    let two = swing_momentum(2);
    println!(
        "max |l(q_end, v)|, |k(q_end, v)| (kg·m/s, kg·m²/s), max foot error (m): explicit \
         {explicit:?}, one end-point iteration {one:?}, two {two:?}"
    );
    // The explicit step's miss is the change of A_g over a step of fast legs: well measurable.
    assert!(explicit.0 > 1e-3, "{explicit:?}");
    assert!(one.0 < 0.3 * explicit.0, "{one:?} against {explicit:?}");
    assert!(two.0 <= one.0 * 1.01, "{two:?} against {one:?}");
    assert!(one.1 <= explicit.1 * 1.01, "{one:?} against {explicit:?}");
    // The feet keep their tasks: no foot further off than in the explicit step (and 2 mm).
    assert!(
        one.2 <= explicit.2.max(2e-3),
        "{one:?} against {explicit:?}"
    );
}

#[test]
fn without_iterations_the_step_is_the_explicit_one() {
    let settings = IkSettings::momentum_first(0.0, 0.05);
    assert_eq!(settings.end_point_iterations, 0);
    assert_eq!(IkSettings::default().end_point_iterations, 0);
}
