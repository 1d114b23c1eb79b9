//! Invariant: unreachable or singular targets never produce NaN. A foot target 1 m away, a
//! fully stretched leg pulled further, and a CoM target far outside the support give a bounded,
//! damped motion (velocities within the settings' bounds) and the status `Damped`; `q` and `v`
//! stay finite. Non-finite targets or states are a typed error and leave `q`, `v` untouched.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

use crate::common;

use centroidal_dynamics::{CentroidalTarget, KinematicsStatus};
use diff_ik::{DiffIk, FootTarget, IkError, StepTargets};
use nalgebra::{UnitQuaternion, Vector3};

fn bounded(ik: &DiffIk, q: &[f64], v: &[f64]) {
    let s = ik.settings();
    assert!(q.iter().chain(v).all(|x| x.is_finite()));
    assert!(Vector3::new(v[0], v[1], v[2]).norm() <= s.max_base_speed * (1.0 + 1e-12));
    assert!(Vector3::new(v[3], v[4], v[5]).norm() <= s.max_base_rate * (1.0 + 1e-12));
    assert!(
        v[6..]
            .iter()
            .all(|x| x.abs() <= s.max_joint_rate * (1.0 + 1e-12))
    );
}

/// Runs `steps` steps with `feet` targets (FL replaced by `fl`) and a CoM target `com`.
fn run(ik: &mut DiffIk, q: &mut [f64], fl: FootTarget, com: Vector3<f64>, steps: usize) -> usize {
    let mut v = vec![0.0; ik.nv()];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(q, &mut feet).unwrap();
    let mut targets: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
    targets[0] = fl;
    let mut damped = 0;
    for i in 1..=steps {
        let report = ik
            .step(
                &StepTargets {
                    centroidal: CentroidalTarget {
                        time: i as f64 * 0.01,
                        com,
                        linear_momentum: Vector3::zeros(),
                        angular_momentum: Vector3::zeros(),
                    },
                    base_orientation: UnitQuaternion::identity(),
                    base_angular_velocity: Vector3::zeros(),
                    feet: &targets,
                },
                q,
                &mut v,
            )
            .unwrap();
        bounded(ik, q, &v);
        if report.status == KinematicsStatus::Damped {
            damped += 1;
        }
    }
    damped
}

#[test]
fn foot_target_one_metre_away() {
    let mut ik = common::solo_ik();
    let mut q = common::standing(&ik);
    let com = ik.centroidal_state(&q, &[0.0; 18]).unwrap().com;
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet).unwrap();
    for fl in [
        FootTarget::stance(feet[0] + Vector3::new(1.0, 0.0, 0.0)),
        FootTarget::swing(feet[0] + Vector3::new(0.0, 0.6, -0.8), Vector3::zeros()),
    ] {
        let damped = run(&mut ik, &mut q, fl, com, 300);
        println!(
            "1 m foot target ({}): {damped}/300 steps Damped",
            fl.in_contact
        );
        assert!(damped > 250);
    }
}

#[test]
fn fully_stretched_leg_pulled_further() {
    let mut ik = common::solo_ik();
    let mut q = common::standing(&ik);
    // FL straight down (HFE = KFE = 0): a singular leg.
    q[8] = 0.0;
    q[9] = 0.0;
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet).unwrap();
    let com = ik.centroidal_state(&q, &[0.0; 18]).unwrap().com;
    let fl = FootTarget::swing(feet[0] + Vector3::new(0.0, 0.0, -0.2), Vector3::zeros());
    let damped = run(&mut ik, &mut q, fl, com, 200);
    println!("stretched leg pulled 0.2 m further: {damped}/200 steps Damped");
    assert!(damped > 150);
    // A CoM target 1 m outside the support with all feet planted.
    let mut q = common::standing(&ik);
    ik.foot_positions(&q, &mut feet).unwrap();
    let damped = run(
        &mut ik,
        &mut q,
        FootTarget::stance(feet[0]),
        com + Vector3::new(1.0, 0.0, 0.3),
        200,
    );
    println!("CoM target 1 m away: {damped}/200 steps Damped");
    assert!(damped > 150);
}

#[test]
fn non_finite_input_is_an_error_and_leaves_the_state_untouched() {
    let mut ik = common::solo_ik();
    let q0 = common::standing(&ik);
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet).unwrap();
    let good: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
    let centroidal = CentroidalTarget {
        time: 0.01,
        com: Vector3::new(0.0, 0.0, 0.2),
        linear_momentum: Vector3::zeros(),
        angular_momentum: Vector3::zeros(),
    };
    let mut bad_feet = good.clone();
    bad_feet[2].position.y = f64::NAN;
    let mut bad_com = centroidal;
    bad_com.com.x = f64::NAN;
    let mut bad_l = centroidal;
    bad_l.linear_momentum.z = f64::INFINITY;
    let cases: Vec<(CentroidalTarget, Vec<FootTarget>)> = vec![
        (centroidal, bad_feet),
        (bad_com, good.clone()),
        (bad_l, good.clone()),
    ];
    let v0 = vec![0.1; ik.nv()];
    for (c, f) in &cases {
        let (mut q, mut v) = (q0.clone(), v0.clone());
        let err = ik
            .step(
                &StepTargets {
                    centroidal: *c,
                    base_orientation: UnitQuaternion::identity(),
                    base_angular_velocity: Vector3::zeros(),
                    feet: f,
                },
                &mut q,
                &mut v,
            )
            .unwrap_err();
        println!("NaN target -> {err}");
        assert!(matches!(err, IkError::NonFinite { .. }));
        assert_eq!(q, q0);
        assert_eq!(v, v0);
    }
    // NaN in the state, and a wrong number of foot targets.
    let (mut q, mut v) = (q0.clone(), v0.clone());
    v[7] = f64::NAN;
    let targets = StepTargets {
        centroidal,
        base_orientation: UnitQuaternion::identity(),
        base_angular_velocity: Vector3::zeros(),
        feet: &good,
    };
    assert!(matches!(
        ik.step(&targets, &mut q, &mut v),
        Err(IkError::NonFinite { what, index: 7 }) if what == "v"
    ));
    assert_eq!(q, q0);
    let mut v = v0.clone();
    let short = StepTargets {
        feet: &good[..3],
        ..targets
    };
    assert!(matches!(
        ik.step(&short, &mut q, &mut v),
        Err(IkError::DimensionMismatch { .. })
    ));
    assert_eq!((q, v), (q0, v0));
}

#[test]
fn resting_on_the_ground_puts_the_lowest_foot_at_the_clearance() {
    let mut ik = DiffIk::solo12(diff_ik::IkSettings::default()).unwrap();
    let (q, v) = ik.at_rest_on_ground(0.016).unwrap();
    assert!(v.iter().all(|&x| x == 0.0));
    assert_eq!(q[3..], ik.default_posture()[3..]);
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet).unwrap();
    let lowest = feet.iter().map(|f| f.z).fold(f64::INFINITY, f64::min);
    assert!((lowest - 0.016).abs() <= 1e-12, "{lowest}");
    assert!(matches!(
        ik.at_rest_on_ground(f64::NAN),
        Err(IkError::NonFinite { .. })
    ));
}

/// A foot target 4e265 m away from a base at `z = 1.2e-149` (a fuzzed input): the squares of
/// the error overflow, its norm does not. The report's errors are the finite distances, and
/// targets whose terms leave the world range of the model (`MAX_POSITION`) are an
/// `OutOfRange` that leaves `q` and `v` untouched.
#[test]
fn far_finite_targets_give_finite_errors_or_a_range_error() {
    use solo12_model::limits::MAX_POSITION;
    let mut ik = DiffIk::solo12(diff_ik::IkSettings::default()).unwrap();
    let mut q0 = ik.default_posture().to_vec();
    q0[2] = 1.228_807_549_429_473_3e-149;
    let v0 = vec![0.0; ik.nv()];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet).unwrap();
    let mut targets: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
    targets[2].position.x = -4.010_558_424_212_425e265;
    let centroidal = CentroidalTarget {
        time: 0.01,
        com: Vector3::new(0.0, 0.0, 0.2),
        linear_momentum: Vector3::zeros(),
        angular_momentum: Vector3::zeros(),
    };
    let step = |ik: &mut DiffIk, centroidal: CentroidalTarget, feet: &[FootTarget]| {
        let (mut q, mut v) = (q0.clone(), v0.clone());
        let targets = StepTargets {
            centroidal,
            base_orientation: UnitQuaternion::identity(),
            base_angular_velocity: Vector3::zeros(),
            feet,
        };
        (ik.step(&targets, &mut q, &mut v), q, v)
    };
    let (report, q, v) = step(&mut ik, centroidal, &targets);
    let report = report.unwrap();
    assert_eq!(report.status, KinematicsStatus::Damped);
    let expected = 4.010_558_424_212_425e265;
    assert!(
        (report.max_foot_error / expected - 1.0).abs() < 1e-12,
        "{report:?}"
    );
    assert!(report.com_error.is_finite() && report.orientation_error.is_finite());
    bounded(&ik, &q, &v);

    // Beyond the range: a foot position, the CoM, the linear momentum, and (with a step long
    // enough that `dt · f64::MAX` exceeds the range) a foot velocity.
    let mut far_foot = targets.clone();
    far_foot[2].position.x = -2.0 * MAX_POSITION;
    let mut far_com = centroidal;
    far_com.com.y = f64::MAX;
    let mut huge_l = centroidal;
    huge_l.linear_momentum.x = -f64::MAX;
    let cases = [
        (
            centroidal,
            far_foot,
            "foot target position of foot 2, axis 0",
        ),
        (far_com, targets.clone(), "target CoM[1]"),
    ];
    for (c, f, name) in cases {
        let (err, q, v) = step(&mut ik, c, &f);
        let err = err.unwrap_err();
        println!("{err}");
        assert!(
            matches!(err, IkError::OutOfRange { ref what, .. } if what == name),
            "{err:?}"
        );
        assert_eq!((q, v), (q0.clone(), v0.clone()));
    }
    let mut long_steps = DiffIk::solo12(diff_ik::IkSettings {
        dt: 0.1,
        k_com: 10.0,
        k_foot: 10.0,
        k_orientation: 10.0,
        k_posture: 10.0,
        ..diff_ik::IkSettings::default()
    })
    .unwrap();
    let mut fast_foot = targets.clone();
    fast_foot[2] = FootTarget::stance(feet[2]);
    fast_foot[1].velocity.z = f64::MAX;
    let cases = [
        (
            centroidal,
            fast_foot,
            "foot target velocity of foot 1, axis 2",
        ),
        (huge_l, targets.clone(), "target linear momentum[0]"),
    ];
    for (c, f, name) in cases {
        // At dt = 0.01 both are within the range: finite errors.
        let (report, q, v) = step(&mut ik, c, &f);
        let report = report.unwrap();
        assert!(report.max_foot_error.is_finite() && report.com_error.is_finite());
        bounded(&ik, &q, &v);
        let (err, q, v) = step(&mut long_steps, c, &f);
        let err = err.unwrap_err();
        assert!(
            matches!(err, IkError::OutOfRange { ref what, .. } if what == name),
            "{err:?}"
        );
        assert_eq!((q, v), (q0.clone(), v0.clone()));
    }
}
