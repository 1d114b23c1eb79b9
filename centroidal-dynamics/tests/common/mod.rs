//! Fixtures shared by the integration tests: a Solo12-like quadruped on flat ground.
#![allow(dead_code)]

use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{
    CentroidalModel, CentroidalState, CentroidalTrajectory, ContactForce, ContactForces,
    ContactPhase, ContactPlan, EffectorContacts, GRAVITY, TimeGrid, Wrench,
};

pub const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
pub const MASS: f64 = 2.5;
pub const DT: f64 = 0.01;
pub const MU: f64 = 0.5;
pub const COM: Vector3<f64> = Vector3::new(0.0, 0.0, 0.25);

/// Foot positions, symmetric about the origin (their centroid).
pub fn foot(j: usize) -> Vector3<f64> {
    let x = if j % 4 < 2 { 0.2 } else { -0.2 };
    let y = if j.is_multiple_of(2) { 0.15 } else { -0.15 };
    Vector3::new(x, y, 0.0)
}

pub fn model() -> CentroidalModel {
    CentroidalModel::new(MASS).unwrap()
}

pub fn names() -> Vec<String> {
    FEET.iter().map(|s| (*s).to_owned()).collect()
}

/// All four feet in contact over [0, end) (point feet, flat ground), except `FL_FOOT`, which
/// lifts off at `fl_end`.
pub fn stance_plan_with_fl_end(end: f64, fl_end: f64) -> ContactPlan {
    ContactPlan::new(
        (0..4)
            .map(|j| {
                let e = if j == 0 { fl_end } else { end };
                EffectorContacts::new(
                    FEET[j],
                    vec![ContactPhase::flat(0.0, e, foot(j), MU).unwrap()],
                )
                .unwrap()
            })
            .collect(),
    )
    .unwrap()
}

pub fn stance_plan(end: f64) -> ContactPlan {
    stance_plan_with_fl_end(end, end)
}

/// The four feet, never in contact.
pub fn flight_plan() -> ContactPlan {
    ContactPlan::new(
        FEET.iter()
            .map(|n| EffectorContacts::new(*n, vec![]).unwrap())
            .collect(),
    )
    .unwrap()
}

/// Each foot carrying a quarter of the weight, `n` steps.
pub fn static_rows(n: usize) -> Vec<Vec<Option<ContactForce>>> {
    let f = ContactForce::from_force(Vector3::new(0.0, 0.0, MASS * 9.81 / 4.0));
    vec![vec![Some(f); 4]; n]
}

/// A static stance: CoM above the feet centroid, zero momentum, F_z = m g / 4 per foot.
pub fn static_trajectory(n: usize) -> CentroidalTrajectory {
    let states = vec![CentroidalState::at_rest(COM); n];
    let wrenches = vec![
        Wrench {
            force: -GRAVITY * MASS,
            moment: Vector3::zeros(),
        };
        n
    ];
    let forces = ContactForces::new(names(), static_rows(n)).unwrap();
    CentroidalTrajectory::new(0.0, DT, states, wrenches, Some(forces)).unwrap()
}

/// Integrates the dynamics from rest at `COM` with the given rows.
pub fn rollout(plan: &ContactPlan, rows: Vec<Vec<Option<ContactForce>>>) -> CentroidalTrajectory {
    let forces = ContactForces::new(names(), rows).unwrap();
    model()
        .rollout(
            &CentroidalState::at_rest(COM),
            &TimeGrid::new(0.0, DT).unwrap(),
            plan,
            forces,
        )
        .unwrap()
}
