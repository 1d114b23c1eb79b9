//! The learned planner loop.
//!
//! Invariant: predictions are made in the motion pattern's local frame, so rolling out the
//! same motion translated and rotated (about the vertical) in the world gives the same local
//! predictions, and world outputs that are the transformed ones.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use crate::common;

use centroidal_net::{
    Dataset, FeatureEncoder, FeatureLayout, LearnedPlanner, NetError, append_samples,
    append_samples_from,
};
use common::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn rollout(world: &Isometry3<f64>, n: usize) -> centroidal_net::LearnedPlan {
    let (plan, patterns) = walk(world);
    let enc = FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, n).unwrap();
    let mut planner = LearnedPlanner::new(untrained_net::<f64>(3), enc).unwrap();
    let (q0, v0, s0) = initial_state(world);
    planner
        .plan(&q0, &v0, &s0, &mut DummyKinematics { dt: 0.01 })
        .unwrap()
}

#[test]
fn same_motion_translated_and_rotated_gives_the_same_local_predictions() {
    let n = 300; // 3 s: all three patterns, including the last one
    let a = rollout(&Isometry3::identity(), n);
    let moved = Isometry3::from_parts(
        Translation3::new(3.7, -12.25, 0.4),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.3),
    );
    let b = rollout(&moved, n);
    assert_eq!(a.local_predictions.len(), n);
    let mut worst: f64 = 0.0;
    for (pa, pb) in a.local_predictions.iter().zip(&b.local_predictions) {
        for (x, y) in pa.iter().zip(pb) {
            worst = worst.max((x - y).abs() / x.abs().max(1.0));
        }
    }
    // World outputs are the transformed ones.
    let mut worst_world: f64 = 0.0;
    for (sa, sb) in a.centroidal.states().iter().zip(b.centroidal.states()) {
        let c = moved.transform_point(&sa.com.into()).coords;
        worst_world = worst_world.max((c - sb.com).norm());
        worst_world =
            worst_world.max((moved.rotation * sa.linear_momentum - sb.linear_momentum).norm());
    }
    for (wa, wb) in a.centroidal.wrenches().iter().zip(b.centroidal.wrenches()) {
        worst_world = worst_world.max((moved.rotation * wa.force - wb.force).norm() / 25.0);
    }
    println!(
        "{n} steps: worst local-prediction difference {worst:.2e}, worst world mismatch {worst_world:.2e}"
    );
    assert!(worst <= 1e-9, "local predictions differ by {worst}");
    assert!(worst_world <= 1e-9, "world outputs differ by {worst_world}");
    // The last-pattern flag and pattern switches happened: predictions change across patterns.
    assert_ne!(a.local_predictions[50], a.local_predictions[250]);
    assert_eq!(a.whole_body.len(), n + 1);
    assert_eq!(a.centroidal.len(), n + 1);
}

#[test]
fn encoder_writes_the_documented_layout() {
    let l = FeatureLayout::solo12();
    assert_eq!(l.width(), 1977);
    assert_eq!(l.history_columns(), 0..360);
    assert_eq!(l.contact_columns(), 360..1976);
    assert_eq!(l.flag_column(), 1976);
    let world = Isometry3::from_parts(
        Translation3::new(1.0, 2.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5),
    );
    let (plan, patterns) = walk(&world);
    let enc = FeatureEncoder::new(l, &plan, &patterns, 0.0, 0.01, 300).unwrap();
    let (q0, v0, _) = initial_state(&world);
    let mut x = vec![0.0; l.width()];
    // Step 210 is in the last pattern (2 s .. 3 s).
    enc.encode(210, |_| (&q0[..], &v0[..]), &mut x).unwrap();
    assert_eq!(x[l.flag_column()], 10.0);
    enc.encode(30, |_| (&q0[..], &v0[..]), &mut x).unwrap();
    assert_eq!(x[l.flag_column()], 0.0);
    // History: base in pattern 0's frame (= `world`), rpy local, joints and v unchanged.
    assert!((x[0] - 0.0).abs() < 1e-12 && (x[2] - 0.235).abs() < 1e-12);
    assert!(
        (x[3] - 0.01).abs() < 1e-12 && (x[4] + 0.02).abs() < 1e-12 && (x[5] - 0.1).abs() < 1e-12
    );
    assert_eq!(&x[6..18], &q0[7..]);
    assert_eq!(&x[18..36], &v0[..]);
    assert_eq!(&x[9 * 36..10 * 36], &x[0..36]);
    // Contact window at t = 0.3 s (step 30): sample 50 is now. FL (effector 0) lifts at
    // 0.2 s and lands at 0.35 s: time until contact 0.05 s, location its second foothold.
    let c = l.contact_column(50, 0);
    assert!((x[c + 3] - 0.05).abs() < 1e-9, "{}", x[c + 3]);
    assert!((x[c] - 0.25).abs() < 1e-9 && (x[c + 1] - 0.15).abs() < 1e-9);
    // HR (effector 3) is in contact at 0.3 s (lifts at 0.4 s).
    assert_eq!(x[l.contact_column(50, 3) + 3], 0.0);
    // 50 steps back (t = −0.2 s, before the plan): as at t0, in contact at the first foothold.
    assert!((x[l.contact_column(0, 0) + 3] - 0.0).abs() < 1e-9);
    assert!((x[l.contact_column(0, 0)] - 0.2).abs() < 1e-9);
}

#[test]
fn planner_rejects_bad_input_with_typed_errors() {
    let world = Isometry3::identity();
    let (plan, patterns) = walk(&world);
    let enc =
        FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, 10).unwrap();
    let mut planner = LearnedPlanner::new(untrained_net::<f32>(1), enc.clone()).unwrap();
    let (q0, v0, s0) = initial_state(&world);
    let mut kin = DummyKinematics { dt: 0.01 };
    assert!(matches!(
        planner.step(&mut kin),
        Err(NetError::InvalidSetting { .. })
    ));
    // Nothing recorded yet: not a trajectory.
    assert!(matches!(
        planner.finish(),
        Err(NetError::InvalidPlan { what, .. }) if what == "centroidal plan"
    ));
    assert!(matches!(
        planner.plan(&q0[..18], &v0, &s0, &mut kin),
        Err(NetError::DimensionMismatch { what, expected: 19, actual: 18 }) if what == "q0"
    ));
    let mut bad = q0.clone();
    bad[8] = f64::NAN;
    assert!(matches!(
        planner.plan(&bad, &v0, &s0, &mut kin),
        Err(NetError::NonFinite { what, index: 8 }) if what == "q0"
    ));
    let mut zero_quat = q0.clone();
    zero_quat[3..7].fill(0.0);
    assert!(matches!(
        planner.plan(&zero_quat, &v0, &s0, &mut kin),
        Err(NetError::OutOfRange { value: 0.0, .. })
    ));
    assert!(planner.plan(&q0, &v0, &s0, &mut kin).is_ok());
    assert!(matches!(
        planner.step(&mut kin),
        Err(NetError::OutOfRange { value: 10.0, .. })
    ));
    // A network of the wrong width.
    let small = {
        let mlp = centroidal_net::Mlp::<f32>::new(&centroidal_net::MlpConfig::paper(7), 0).unwrap();
        centroidal_net::CentroidalNet::new(
            mlp,
            centroidal_net::Standardization::identity(7),
            centroidal_net::Standardization::identity(15),
        )
        .unwrap()
    };
    assert!(matches!(
        LearnedPlanner::new(small, enc),
        Err(NetError::Incompatible { .. })
    ));
    // Wrong number of effectors for the layout.
    assert!(
        FeatureEncoder::new(
            FeatureLayout::new(19, 18, 2).unwrap(),
            &plan,
            &patterns,
            0.0,
            0.01,
            10
        )
        .is_err()
    );
}

/// A walk of `n` steps rolled out by an untrained planner, with its encoder.
fn rolled_out_walk(n: usize) -> (FeatureEncoder, centroidal_net::LearnedPlan) {
    let world = Isometry3::identity();
    let (plan, patterns) = walk(&world);
    let enc = FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, n).unwrap();
    let mut planner = LearnedPlanner::new(untrained_net::<f64>(9), enc.clone()).unwrap();
    let (q0, v0, s0) = initial_state(&world);
    let out = planner
        .plan(&q0, &v0, &s0, &mut DummyKinematics { dt: 0.01 })
        .unwrap();
    (enc, out)
}

#[test]
fn samples_from_a_rollout_reproduce_the_planner_inputs_and_targets() {
    // A dataset built from a plan with append_samples sees exactly what the planner saw.
    let n = 40;
    let (enc, out) = rolled_out_walk(n);
    let mut data = Dataset::new(1977, 15).unwrap();
    append_samples(&mut data, &enc, &out.whole_body, &out.centroidal).unwrap();
    assert_eq!(data.len(), n);
    // Targets are the local predictions (to f32 storage precision).
    for i in 0..n {
        for (a, b) in data
            .target(i)
            .unwrap()
            .iter()
            .zip(&out.local_predictions[i])
        {
            assert!((f64::from(*a) - b).abs() <= 1e-5 * b.abs().max(1.0));
        }
    }
}

#[test]
fn samples_from_an_instant_are_the_tail_of_the_whole_plans_samples() {
    // The instants from `first` on, with the history before `first` read from the plan.
    let n = 40;
    let (enc, out) = rolled_out_walk(n);
    let mut all = Dataset::new(1977, 15).unwrap();
    append_samples(&mut all, &enc, &out.whole_body, &out.centroidal).unwrap();
    let first = 13;
    let mut tail = Dataset::new(1977, 15).unwrap();
    append_samples_from(&mut tail, &enc, &out.whole_body, &out.centroidal, first).unwrap();
    assert_eq!(tail.len(), n - first);
    for i in 0..tail.len() {
        assert_eq!(tail.input(i), all.input(first + i));
        assert_eq!(tail.target(i), all.target(first + i));
    }
    let mut none = Dataset::new(1977, 15).unwrap();
    append_samples_from(&mut none, &enc, &out.whole_body, &out.centroidal, n + 5).unwrap();
    assert!(none.is_empty());
}

/// The planner updates its features incrementally within a motion pattern, and takes the
/// first layer's product with the contact window over runs of equal samples; every prediction
/// equals the network applied to the features `FeatureEncoder::encode` writes from scratch, to
/// the rounding of the network's type (`tol`, relative to the output's spread), across all
/// three patterns and both pattern switches, in f32 and f64.
fn incremental_features_match_encoding_from_scratch<T: centroidal_net::Scalar>(tol: f64) {
    let world = Isometry3::from_parts(
        Translation3::new(0.4, -1.1, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.7),
    );
    let (plan, patterns) = walk(&world);
    let n = 300;
    let enc = FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, n).unwrap();
    let net = untrained_net::<T>(5);
    let mut planner = LearnedPlanner::new(net.clone(), enc.clone()).unwrap();
    let (q0, v0, s0) = initial_state(&world);
    let out = planner
        .plan(&q0, &v0, &s0, &mut DummyKinematics { dt: 0.01 })
        .unwrap();
    let wb = &out.whole_body;
    let mut ws = net.workspace();
    let mut x = vec![0.0; enc.layout().width()];
    let mut y = [0.0; 15];
    let mut worst = 0.0_f64;
    for (i, p) in out.local_predictions.iter().enumerate() {
        let hist = |s: usize| {
            let k = (i + s).saturating_sub(9);
            (wb.q(k).unwrap(), wb.v(k).unwrap())
        };
        enc.encode(i, hist, &mut x).unwrap();
        net.predict(&mut ws, &x, &mut y).unwrap();
        for (k, (a, b)) in y.iter().zip(p).enumerate() {
            let scale = net.output_norm().std[k];
            worst = worst.max((a - b).abs() / scale);
        }
    }
    println!("worst difference over {n} steps: {worst:.2e} of the output's spread");
    assert!(worst <= tol, "worst {worst:e} > {tol:e}");
    // Predicting again at the same step (no state change) gives the same answer.
    planner.reset(&q0, &v0, &s0).unwrap();
    let first = *planner.predict().unwrap();
    assert_eq!(*planner.predict().unwrap(), first);
    assert_eq!(first, out.local_predictions[0]);
}

#[test]
fn incremental_features_match_encoding_from_scratch_f32() {
    incremental_features_match_encoding_from_scratch::<f32>(1e-5);
}

#[test]
fn incremental_features_match_encoding_from_scratch_f64() {
    incremental_features_match_encoding_from_scratch::<f64>(1e-12);
}

#[test]
fn a_retargeted_planner_plans_as_a_new_one() {
    // One planner, arranged for planning once, then retargeted to a longer motion elsewhere:
    // its plan equals, bit for bit, that of a planner built for that motion.
    let net = untrained_net::<f32>(4);
    let here = Isometry3::identity();
    let there = Isometry3::from_parts(
        Translation3::new(-2.0, 0.5, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.1),
    );
    let encoder = |world: &Isometry3<f64>, n: usize| {
        let (plan, patterns) = walk(world);
        FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, n).unwrap()
    };
    let mut kin = DummyKinematics { dt: 0.01 };
    let mut planner = LearnedPlanner::new(net.clone(), encoder(&here, 80)).unwrap();
    let (q0, v0, s0) = initial_state(&here);
    let first = planner.plan(&q0, &v0, &s0, &mut kin).unwrap();
    assert_eq!(first.whole_body.len(), 81);

    planner.retarget(encoder(&there, 250)).unwrap();
    assert_eq!(planner.steps_taken(), 0);
    assert!(matches!(
        planner.step(&mut kin),
        Err(NetError::InvalidSetting { .. })
    ));
    let (q1, v1, s1) = initial_state(&there);
    let retargeted = planner.plan(&q1, &v1, &s1, &mut kin).unwrap();
    let fresh = LearnedPlanner::new(net, encoder(&there, 250))
        .unwrap()
        .plan(&q1, &v1, &s1, &mut kin)
        .unwrap();
    assert_eq!(retargeted.whole_body.len(), 251);
    assert_eq!(retargeted.local_predictions, fresh.local_predictions);
    assert_eq!(retargeted.whole_body, fresh.whole_body);
    assert_eq!(retargeted.centroidal, fresh.centroidal);

    // Another layout is refused, and the planner keeps its motion.
    let (plan, patterns) = walk(&there);
    let other = FeatureEncoder::new(
        FeatureLayout::new(25, 24, 4).unwrap(),
        &plan,
        &patterns,
        0.0,
        0.01,
        10,
    )
    .unwrap();
    assert!(matches!(
        planner.retarget(other),
        Err(NetError::Incompatible { .. })
    ));
    assert_eq!(planner.encoder().n_steps(), 250);
    let again = planner.plan(&q1, &v1, &s1, &mut kin).unwrap();
    assert_eq!(again.local_predictions, fresh.local_predictions);
}

/// [`DummyKinematics`], except over the steps to the grid instants in `flight`, where it
/// steers towards the ballistic continuation of the last target it reached, whatever it is
/// given. With `prescribes`, it tells the planner so.
struct Ballistic {
    inner: DummyKinematics,
    flight: std::ops::Range<usize>,
    last: Option<centroidal_dynamics::CentroidalTarget>,
    prescribes: bool,
}

impl Ballistic {
    fn continuation(&self, time: f64) -> Option<centroidal_dynamics::CentroidalTarget> {
        let step = (time / self.inner.dt).round() as usize;
        let last = self.last?;
        self.flight.contains(&step).then(|| {
            let dt = self.inner.dt;
            let linear_momentum = last.linear_momentum + Vector3::new(0.0, 0.0, -9.81 * MASS * dt);
            centroidal_dynamics::CentroidalTarget {
                time,
                com: last.com + linear_momentum * (dt / MASS),
                linear_momentum,
                angular_momentum: last.angular_momentum,
            }
        })
    }
}

impl centroidal_dynamics::KinematicsStep for Ballistic {
    type Error = Never;
    fn nq(&self) -> usize {
        19
    }
    fn nv(&self) -> usize {
        18
    }
    fn step(
        &mut self,
        target: &centroidal_dynamics::CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<centroidal_dynamics::KinematicsStatus, Never> {
        let steered = self.continuation(target.time).unwrap_or(*target);
        self.last = Some(steered);
        self.inner.step(&steered, q, v)
    }
    fn prescribed_target(
        &mut self,
        time: f64,
        _q: &[f64],
        _v: &[f64],
    ) -> Result<Option<centroidal_dynamics::CentroidalTarget>, Never> {
        Ok(self.continuation(time).filter(|_| self.prescribes))
    }
}

#[test]
fn a_prescribed_step_skips_the_network_and_keeps_the_features_current() {
    // Two flights, the second across the pattern switch at 1 s. A planner told of the
    // prescribed targets plans the same whole-body motion as one that is not told; it records
    // the prescribed states with a zero wrench, and after each flight it predicts, bit for
    // bit, what the planner that evaluated the network throughout predicts.
    let (plan, patterns) = walk(&Isometry3::identity());
    let n = 160;
    let enc = FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, n).unwrap();
    let net = untrained_net::<f32>(6);
    let (q0, v0, s0) = initial_state(&Isometry3::identity());
    let run = |flight: std::ops::Range<usize>, prescribes: bool| {
        let mut kin = Ballistic {
            inner: DummyKinematics { dt: 0.01 },
            flight,
            last: None,
            prescribes,
        };
        LearnedPlanner::new(net.clone(), enc.clone())
            .unwrap()
            .plan(&q0, &v0, &s0, &mut kin)
            .unwrap()
    };
    for flight in [30..45, 95..110] {
        let told = run(flight.clone(), true);
        let untold = run(flight.clone(), false);
        assert_eq!(told.status.prescribed_steps, flight.len());
        assert_eq!(untold.status.prescribed_steps, 0);
        assert_eq!(told.whole_body, untold.whole_body);
        for i in 1..=n {
            let (state, wrench) = (told.centroidal.states()[i], told.centroidal.wrenches()[i]);
            if flight.contains(&i) {
                // The dummy kinematics puts the base at the CoM it steers to.
                let reached = &told.whole_body.q(i).unwrap()[..3];
                assert_eq!(state.com.as_slice(), reached, "step to {i}");
                assert_eq!(wrench.force, Vector3::zeros());
                assert_eq!(wrench.moment, Vector3::zeros());
            } else {
                assert_eq!(
                    told.local_predictions[i - 1],
                    untold.local_predictions[i - 1]
                );
                assert_eq!(state, untold.centroidal.states()[i]);
            }
        }
    }
}
