//! Shared test support: Solo12 with diff-ik set up for the consensus, gait descriptions, and
//! the checks every converged plan must pass.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::gait::{
    FootPairing, Gait, GaitSegment, GroundPose, Jump, JumpSettings, StaticWalk, TwoBeatGait,
    WalkSettings, plan_sequence, solo12 as gait_solo12,
};
use centroidal_dynamics::{
    CentroidalState, CentroidalTrajectory, ContactPhase, ContactPlan, EffectorContacts, GaitPlan,
    MotionPatterns,
};
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{
    ConsensusStatus, KinodynamicPlan, MotionDescription, SolverSettings, solo12,
};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Solo12's total mass (kg), from its model.
pub fn solo12_mass() -> f64 {
    solo12_model::Solo12::new().unwrap().model.total_mass()
}

/// Largest dynamics residual and constraint violation a plan may have (SI).
pub const TOLERANCE: f64 = 1e-6;

/// diff-ik for the consensus (see [`IkSettings::momentum_first`]).
pub fn ik_settings(gait: &GaitPlan) -> IkSettings {
    IkSettings::momentum_first(gait_solo12::FOOT_RADIUS, gait.swing_height())
}

/// The robot standing on its feet (foot frames one ball radius above the ground) and at rest.
pub fn standing(ik: &mut DiffIk) -> (Vec<f64>, Vec<f64>) {
    ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS).unwrap()
}

/// A gait's description, its CoM moved to the standing robot's, and the kinematics.
pub struct Setup {
    pub description: MotionDescription,
    pub ik: DiffIk,
    pub q0: Vec<f64>,
    pub v0: Vec<f64>,
}

pub fn setup(gait: &GaitPlan) -> Setup {
    let mut ik = DiffIk::solo12(ik_settings(gait)).unwrap();
    let (q0, v0) = standing(&mut ik);
    let com = ik.centroidal_state(&q0, &v0).unwrap().com;
    let offset = com - gait.com_start();
    let description = MotionDescription::from_gait(
        gait,
        ik.model().total_mass(),
        solo12::reach_limits(gait.start_pose().yaw).unwrap(),
        offset,
    );
    Setup {
        description,
        ik,
        q0,
        v0,
    }
}

pub fn walk(directions: &[f64]) -> GaitPlan {
    walk_turning(directions, &[])
}

/// A walk turning by `turns[k]` (rad) over cycle `k`.
pub fn walk_turning(directions: &[f64], turns: &[f64]) -> GaitPlan {
    StaticWalk::new(WalkSettings::default(), gait_solo12::footholds())
        .unwrap()
        .plan_turning(&GroundPose::origin(), directions, turns)
        .unwrap()
}

pub fn jump(directions: &[f64]) -> GaitPlan {
    jump_turning(directions, &[])
}

/// Jumps turning by `turns[k]` (rad) over jump `k`.
pub fn jump_turning(directions: &[f64], turns: &[f64]) -> GaitPlan {
    Jump::new(JumpSettings::default(), gait_solo12::footholds())
        .unwrap()
        .plan_turning(&GroundPose::origin(), directions, turns)
        .unwrap()
}

pub fn two_beat(pairing: FootPairing, directions: &[f64]) -> GaitPlan {
    two_beat_turning(pairing, directions, &[])
}

/// Solo12's trot, pace or bound turning by `turns[k]` (rad) over cycle `k`.
pub fn two_beat_turning(pairing: FootPairing, directions: &[f64], turns: &[f64]) -> GaitPlan {
    TwoBeatGait::new(
        gait_solo12::two_beat_settings(pairing),
        gait_solo12::footholds(),
    )
    .unwrap()
    .plan_turning(&GroundPose::origin(), directions, turns)
    .unwrap()
}

/// A chain of every gait, walk → trot → pace → bound → jump, one direction each.
pub fn every_gait(directions: &[f64; 5]) -> GaitPlan {
    every_gait_turning(directions, 0.0)
}

/// [`every_gait`] turning by `turn` (rad) over every cycle or jump.
pub fn every_gait_turning(directions: &[f64; 5], turn: f64) -> GaitPlan {
    let footholds = gait_solo12::footholds();
    let two_beat = |p| {
        Gait::TwoBeat(
            TwoBeatGait::new(gait_solo12::two_beat_settings(p), footholds.clone()).unwrap(),
        )
    };
    let gaits = [
        Gait::StaticWalk(StaticWalk::new(WalkSettings::default(), footholds.clone()).unwrap()),
        two_beat(FootPairing::Trot),
        two_beat(FootPairing::Pace),
        two_beat(FootPairing::Bound),
        Gait::Jump(Jump::new(JumpSettings::default(), footholds.clone()).unwrap()),
    ];
    let segments: Vec<GaitSegment> = gaits
        .into_iter()
        .zip(directions)
        .map(|(gait, &d)| GaitSegment {
            turns: if turn == 0.0 {
                Vec::new()
            } else {
                vec![turn; 2]
            },
            ..GaitSegment::straight(gait, vec![d; 2])
        })
        .collect();
    plan_sequence(&GroundPose::origin(), &segments).unwrap()
}

/// `n` directions (rad) drawn uniformly from a seeded generator.
pub fn directions(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        .collect()
}

/// Solo12's feet standing on the ground at the nominal footholds, in contact over
/// `[0, end)`.
pub fn four_feet(end: f64) -> ContactPlan {
    let feet = gait_solo12::footholds();
    ContactPlan::new(
        feet.names()
            .iter()
            .zip(feet.positions())
            .map(|(n, p)| {
                EffectorContacts::new(
                    n.clone(),
                    vec![ContactPhase::flat(0.0, end, *p, 0.8).unwrap()],
                )
                .unwrap()
            })
            .collect(),
    )
    .unwrap()
}

/// A description of Solo12 at rest at CoM height `h` over `plan` for `horizon` s.
pub fn at_rest(plan: ContactPlan, horizon: f64, h: f64) -> MotionDescription {
    let com = Vector3::new(0.0, 0.0, h);
    let mut d = MotionDescription::new(
        plan,
        MotionPatterns::new(Vec::new()).unwrap(),
        solo12_mass(),
        horizon,
        CentroidalState::at_rest(com),
        com,
    );
    d.reach = solo12::reach_limits(0.0).unwrap();
    d
}

/// Asserts that a kino-dynamic plan converged with its dynamics residual, constraint violations
/// and consensus residual within their tolerances, and prints its numbers.
pub fn check_plan(label: &str, plan: &KinodynamicPlan, settings: &SolverSettings) {
    let r = &plan.dynamics_check;
    let c = &plan.consensus_residual;
    let subproblems = plan.iterations.len();
    println!(
        "{label}: {:?} in {:.2} s ({subproblems} subproblems, {} conic iterations), exact dynamics \
         residual {:.2e}, checker: com {:.1e} l {:.1e} k {:.1e} friction {:.1e} unilateral {:.1e} \
         cop {:.1e} swing {:.1e} reach {:.1e}; consensus com {:.2e} m, l {:.2e}, k {:.2e}; kinematics {:?}",
        plan.status,
        plan.timings.total,
        plan.iterations
            .iter()
            .map(|i| i.subproblem.conic_iterations)
            .sum::<u32>(),
        plan.dynamics_residual,
        r.com.value,
        r.linear_momentum.value,
        r.angular_momentum.value,
        r.friction.value,
        r.unilaterality.value,
        r.cop.value,
        r.swing_force.value,
        r.reach.value,
        c.com.value,
        c.linear_momentum.value,
        c.angular_momentum.value,
        plan.kinematics_status,
    );
    assert_eq!(plan.status, ConsensusStatus::Converged, "{label}");
    assert!(plan.dynamics_residual <= TOLERANCE, "{label}");
    assert!(r.max_dynamics() <= TOLERANCE, "{label}: {r:?}");
    assert!(r.max_violation() <= TOLERANCE, "{label}: {r:?}");
    assert!(c.relative(settings) <= 1.0, "{label}: {c:?}");
    assert_eq!(plan.whole_body.len(), plan.centroidal.len(), "{label}");
}

/// Asserts that the first force sample of `plan` holds a robot at rest: its contact forces add
/// up to no horizontal force (below 1e-6 N) and to the weight `m g` vertically (to 1e-6
/// relative), with no moment about the CoM (below 1e-6 N·m). Returns the net force.
pub fn check_first_forces(label: &str, plan: &CentroidalTrajectory, mass: f64) -> Vector3<f64> {
    let forces = plan.forces().expect("the optimizer's plans carry forces");
    let net: Vector3<f64> = forces.samples()[0].iter().flatten().map(|f| f.force).sum();
    let weight = mass * 9.81;
    let wrench = plan.wrenches()[0];
    println!(
        "{label}: sample 0 net force {:.2e} N horizontal, {:.2e} relative vertical, moment {:.2e} N·m",
        net.xy().norm(),
        (net.z - weight).abs() / weight,
        wrench.moment.norm()
    );
    assert!(net.xy().norm() < 1e-6, "{label}: {net:?}");
    assert!((net.z - weight).abs() <= 1e-6 * weight, "{label}: {net:?}");
    assert!((wrench.force - net).norm() <= 1e-9, "{label}: {wrench:?}");
    assert!(wrench.moment.norm() < 1e-6, "{label}: {wrench:?}");
    net
}

/// The description with every contact phase that starts at or after `from` (s) on a surface
/// tilted by `tilt` (rad) about the world x axis: a walk that goes on up a ramp.
pub fn onto_ramp(d: &MotionDescription, from: f64, tilt: f64) -> MotionDescription {
    let q = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt);
    let plan = ContactPlan::new(
        d.contact_plan
            .effectors()
            .iter()
            .map(|e| {
                let phases = e
                    .phases()
                    .iter()
                    .map(|p| {
                        let o = if p.start() >= from {
                            q
                        } else {
                            p.orientation()
                        };
                        ContactPhase::new(
                            p.start(),
                            p.end(),
                            p.position(),
                            o,
                            p.friction(),
                            p.cop_box(),
                        )
                        .unwrap()
                    })
                    .collect();
                EffectorContacts::new(e.name(), phases).unwrap()
            })
            .collect(),
    )
    .unwrap();
    MotionDescription {
        contact_plan: plan,
        ..d.clone()
    }
}
