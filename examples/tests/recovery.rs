#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Recovery data: a pushed state keeps every foot's velocity (checked by finite differences of
//! the forward kinematics, not by the Jacobian the push is solved with) and moves the base by
//! the push; the optimizer plans the rest of a walk from it in consensus; the pushed starts'
//! samples are the instants from each push on; the settings reject what they cannot draw.

use centroidal_dynamics::gait::GroundPose;
use experiments::learned;
use experiments::motions::Motion;
use experiments::original::{self, OptimizedMotion};
use experiments::recovery::{
    Push, RecoverySettings, draw_pushes, optimize_pushed, pushed_velocity, record_pushed,
};
use experiments::robot_setup::RobotSetup;
use experiments::summary::Family;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn walk(setup: &RobotSetup) -> Motion {
    setup
        .generators()
        .motion_at(
            "recovery-walk".into(),
            Family::Walk,
            vec![0.3, -0.2],
            &GroundPose::new(0.0, 0.0, 0.0),
        )
        .unwrap()
}

fn optimized(setup: &RobotSetup, motion: &Motion) -> OptimizedMotion {
    let plan = original::optimize(setup, motion).unwrap();
    assert!(plan.summary.converged);
    plan
}

#[test]
fn a_pushed_state_keeps_the_feet_and_moves_the_base() {
    let setup = RobotSetup::load("solo12").unwrap();
    let motion = walk(&setup);
    let plan = optimized(&setup, &motion);
    let mut start = original::optimizer_start(&setup, &motion).unwrap();
    let ik = &mut start.ik;
    let model = ik.model().clone();
    let dv = Vector3::new(0.12, -0.07, 0.0);
    let feet = ik.feet().len();
    for step in [40, 95, 150] {
        let (q, v) = (
            plan.whole_body.q(step).unwrap(),
            plan.whole_body.v(step).unwrap(),
        );
        let pushed = pushed_velocity(ik, q, v, &dv).unwrap().unwrap();
        // Foot and base velocities by central differences of the kinematics along v and v'.
        let h = 1e-6;
        let moved = |ik: &mut diff_ik::DiffIk, v: &[f64], s: f64| {
            let scaled: Vec<f64> = v.iter().map(|x| x * s).collect();
            let mut out = vec![0.0; q.len()];
            solo12_model::integrate(&model, q, &scaled, &mut out).unwrap();
            let mut p = vec![Vector3::zeros(); feet];
            ik.foot_positions(&out, &mut p).unwrap();
            (p, Vector3::new(out[0], out[1], out[2]))
        };
        let rate = |ik: &mut diff_ik::DiffIk, v: &[f64]| {
            let (pa, ba) = moved(ik, v, h);
            let (pb, bb) = moved(ik, v, -h);
            let feet: Vec<Vector3<f64>> = pa
                .iter()
                .zip(&pb)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            (feet, (ba - bb) / (2.0 * h))
        };
        let (feet_before, base_before) = rate(ik, v);
        let (feet_after, base_after) = rate(ik, &pushed);
        for (a, b) in feet_before.iter().zip(&feet_after) {
            assert!((a - b).norm() < 1e-6, "step {step}: foot {a} -> {b}");
        }
        assert!(
            (base_after - base_before - dv).norm() < 1e-6,
            "step {step}: base {base_before} -> {base_after}"
        );
        // The CoM moves with the base, less what the legs' rates take back.
        let before = ik.centroidal_state(q, v).unwrap();
        let after = ik.centroidal_state(q, &pushed).unwrap();
        let dcom = (after.linear_momentum - before.linear_momentum) / model.total_mass();
        assert!(
            dcom.dot(&dv) > 0.5 * dv.norm_squared(),
            "step {step}: {dcom}"
        );
    }
}

#[test]
fn the_optimizer_plans_the_rest_of_a_walk_from_a_pushed_state() {
    let setup = RobotSetup::load("solo12").unwrap();
    let motion = walk(&setup);
    let plan = optimized(&setup, &motion);
    let push = Push {
        step: 120,
        velocity: Vector3::new(-0.1, 0.15, 0.0),
    };
    let pushed = optimize_pushed(
        &setup,
        &motion,
        &plan,
        &push,
        &setup.solver_settings(),
        false,
    )
    .unwrap()
    .unwrap();
    assert!(pushed.summary.converged, "{:?}", pushed.summary);
    let dt = plan.whole_body.dt();
    assert!((pushed.whole_body.t0() - push.step as f64 * dt).abs() < 1e-9);
    assert_eq!(
        pushed.whole_body.len() + push.step,
        plan.whole_body.len(),
        "the pushed plan ends where the nominal one does"
    );
    assert_eq!(pushed.whole_body.q(0), plan.whole_body.q(push.step));
    let m = plan.centroidal.states()[0].linear_momentum.norm().max(1.0);
    let dl = pushed.centroidal.states()[0].linear_momentum
        - plan.centroidal.states()[push.step].linear_momentum;
    assert!(dl.dot(&push.velocity) > 0.0, "{dl}");
    assert!(dl.norm() > 0.05 * m, "{dl}");
    // Both end at the same goal.
    let end = |p: &OptimizedMotion| p.centroidal.states().last().unwrap().com;
    assert!((end(&pushed) - end(&plan)).norm() < 0.02);

    let mut dataset = learned::empty_dataset(&setup).unwrap();
    let settings = RecoverySettings {
        starts: 2,
        ..RecoverySettings::default()
    };
    let counts = record_pushed(&setup, &mut dataset, &motion, &plan, &settings, 7).unwrap();
    assert_eq!((counts.starts, counts.recorded), (2, 2));
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let pushes = draw_pushes(&settings, plan.whole_body.len(), &mut rng);
    let expected: usize = pushes
        .iter()
        .map(|p| plan.whole_body.len() - 1 - p.step)
        .sum();
    assert_eq!((counts.samples, dataset.len()), (expected, expected));
}

#[test]
fn pushes_are_drawn_within_their_settings() {
    let settings = RecoverySettings {
        families: vec![Family::Walk],
        starts: 500,
        max_speed: 0.3,
        window: (0.2, 0.6),
        warm_start: false,
    };
    let draw = |seed| draw_pushes(&settings, 1000, &mut ChaCha8Rng::seed_from_u64(seed));
    let pushes = draw(3);
    assert_eq!(pushes.len(), 500);
    assert_eq!(pushes, draw(3));
    assert_ne!(pushes, draw(4));
    for p in &pushes {
        assert!((200..=600).contains(&p.step), "{p:?}");
        assert!(
            p.velocity.z == 0.0 && p.velocity.norm() <= 0.3 + 1e-12,
            "{p:?}"
        );
    }
    // Both ends of the window and of the speed are reached, roughly.
    assert!(pushes.iter().any(|p| p.step < 220) && pushes.iter().any(|p| p.step > 580));
    assert!(pushes.iter().any(|p| p.velocity.norm() > 0.28));
    assert!(draw_pushes(&settings, 0, &mut ChaCha8Rng::seed_from_u64(1)).is_empty());
}

#[test]
fn settings_that_cannot_be_drawn_are_rejected() {
    let ok = RecoverySettings::default();
    assert!(ok.validate().is_ok());
    for bad in [
        RecoverySettings {
            families: Vec::new(),
            ..ok.clone()
        },
        RecoverySettings {
            starts: 0,
            ..ok.clone()
        },
        RecoverySettings {
            max_speed: 0.0,
            ..ok.clone()
        },
        RecoverySettings {
            max_speed: f64::NAN,
            ..ok.clone()
        },
        RecoverySettings {
            window: (0.5, 0.5),
            ..ok.clone()
        },
        RecoverySettings {
            window: (-0.1, 0.5),
            ..ok.clone()
        },
        RecoverySettings {
            window: (0.1, 1.5),
            ..ok.clone()
        },
    ] {
        let err = bad.validate().unwrap_err();
        assert!(err.to_string().contains("recovery-data"), "{err}");
    }
}

#[test]
fn a_jump_restarted_without_a_push_continues_its_plan_when_warm_started() {
    // Warm-started with the nominal plan's tail, the optimizer's plan from a state on the plan
    // stays near that tail; from the default guess it misses it by centimetres.
    let setup = RobotSetup::load("solo12").unwrap();
    let motion = setup
        .generators()
        .motion_at(
            "recovery-jump".into(),
            Family::Jump,
            vec![0.4, -1.0, 2.0],
            &GroundPose::new(0.0, 0.0, 0.0),
        )
        .unwrap();
    let plan = optimized(&setup, &motion);
    let n = plan.whole_body.len();
    let settings = setup.solver_settings();
    let mut worst_cold = 0.0_f64;
    for step in [n / 5, n / 2, 4 * n / 5] {
        let push = Push {
            step,
            velocity: Vector3::zeros(),
        };
        let gap = |warm_start| {
            let tail = optimize_pushed(&setup, &motion, &plan, &push, &settings, warm_start)
                .unwrap()
                .unwrap();
            assert!(tail.summary.converged, "{step}: {:?}", tail.summary);
            let nominal = &plan.centroidal.states()[step..];
            let (mut com, mut momentum) = (0.0_f64, 0.0_f64);
            for (a, b) in tail.centroidal.states().iter().zip(nominal) {
                com = com.max((a.com - b.com).norm());
                momentum = momentum.max((a.linear_momentum - b.linear_momentum).norm());
            }
            (com, momentum)
        };
        let (com, momentum) = gap(true);
        assert!(
            com < 0.015 && momentum < 0.35,
            "{step}: {com} m, {momentum} kg m/s"
        );
        worst_cold = worst_cold.max(gap(false).0);
    }
    assert!(worst_cold > 0.03, "from the default guess: {worst_cold} m");
}
