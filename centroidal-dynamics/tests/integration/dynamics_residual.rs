//! Invariant: the discrete centroidal dynamics (2b)–(2d) hold exactly (residual <= 1e-12) on a
//! ballistic flight (no contact: `l_z` drops by `m g Δ` per step, the CoM follows the discrete
//! parabola, `k` is constant) and on a static stance (4 feet carrying `m g / 4` each, CoM above
//! their centroid, zero momentum); perturbing a force, a CoM sample or a momentum sample makes
//! the corresponding residual non-zero. A rollout of arbitrary forces has zero residual.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::nalgebra::{UnitQuaternion, Vector2, Vector3};
use centroidal_dynamics::{
    AppliedForce, CentroidalState, CentroidalTrajectory, ContactForce, ContactForces, ContactPhase,
    ContactPlan, CopBox, EffectorContacts, GRAVITY, Wrench, contact_wrench,
};
use common::{DT, MASS};

const TOL: f64 = 1e-12;

/// The closed form of the semi-implicit flight: `l_i = l_0 + i m g Δ`,
/// `x_i = x_0 + i Δ l_0 / m + g Δ² i (i + 1) / 2`, `k_i = k_0`.
fn ballistic(n: usize) -> CentroidalTrajectory {
    let x0 = Vector3::new(0.1, -0.05, 0.3);
    let l0 = Vector3::new(0.5, -0.2, 2.0) * MASS;
    let k0 = Vector3::new(0.01, 0.02, -0.03);
    let states = (0..n)
        .map(|i| {
            let fi = i as f64;
            CentroidalState {
                com: x0 + l0 * (fi * DT / MASS) + GRAVITY * (DT * DT * fi * (fi + 1.0) / 2.0),
                linear_momentum: l0 + GRAVITY * (MASS * DT * fi),
                angular_momentum: k0,
            }
        })
        .collect();
    let forces = ContactForces::new(common::names(), vec![vec![None; 4]; n]).unwrap();
    CentroidalTrajectory::new(0.0, DT, states, vec![Wrench::zero(); n], Some(forces)).unwrap()
}

fn edit(
    traj: &CentroidalTrajectory,
    f: impl FnOnce(&mut Vec<CentroidalState>, &mut Vec<Vec<Option<ContactForce>>>),
) -> CentroidalTrajectory {
    let (t0, dt, mut states, wrenches, forces) = traj.clone().into_parts();
    let forces = forces.unwrap();
    let names = forces.effectors().to_vec();
    let mut rows = forces.samples().to_vec();
    f(&mut states, &mut rows);
    CentroidalTrajectory::new(
        t0,
        dt,
        states,
        wrenches,
        Some(ContactForces::new(names, rows).unwrap()),
    )
    .unwrap()
}

#[test]
fn ballistic_flight_is_exact() {
    let traj = ballistic(100);
    let r = common::model()
        .residual(&traj, &common::flight_plan(), &[])
        .unwrap();
    assert!(r.max_dynamics() <= TOL, "{r:?}");
    assert_eq!(r.max_violation(), 0.0);
    // l_z drops by m g Δ per step.
    let s = traj.states();
    assert!((s[1].linear_momentum.z - s[0].linear_momentum.z + MASS * 9.81 * DT).abs() <= TOL);
    // The step function reproduces the closed form.
    let model = common::model();
    let mut state = s[0];
    for expected in &s[1..] {
        state = model.step(&state, DT, []).unwrap();
        assert!((state.com - expected.com).amax() <= TOL);
        assert!((state.linear_momentum - expected.linear_momentum).amax() <= TOL);
        assert_eq!(state.angular_momentum, expected.angular_momentum);
    }
}

#[test]
fn static_stance_is_exact() {
    let traj = common::static_trajectory(50);
    let r = common::model()
        .residual(&traj, &common::stance_plan(10.0), &[])
        .unwrap();
    assert!(r.max_dynamics() <= TOL, "{r:?}");
    assert_eq!(r.max_violation(), 0.0, "{r:?}");
}

#[test]
fn perturbed_ballistic_is_detected() {
    let plan = common::flight_plan();
    let model = common::model();
    let com = edit(&ballistic(20), |s, _| s[7].com.x += 1e-4);
    let r = model.residual(&com, &plan, &[]).unwrap();
    assert!(r.com.value > 5e-5 && r.com.step == Some(7), "{r:?}");
    let lin = edit(&ballistic(20), |s, _| s[7].linear_momentum.z += 1e-4);
    let r = model.residual(&lin, &plan, &[]).unwrap();
    assert!(
        r.linear_momentum.value > 5e-5 && r.linear_momentum.step == Some(7),
        "{r:?}"
    );
    let ang = edit(&ballistic(20), |s, _| s[7].angular_momentum.y += 1e-4);
    let r = model.residual(&ang, &plan, &[]).unwrap();
    assert!(r.angular_momentum.value > 5e-5, "{r:?}");
    assert!(r.com.value <= TOL && r.linear_momentum.value <= TOL);
}

#[test]
fn perturbed_static_stance_is_detected() {
    let plan = common::stance_plan(10.0);
    let model = common::model();
    let force = edit(&common::static_trajectory(20), |_, rows| {
        if let Some(c) = rows[5][2].as_mut() {
            c.force.z += 1.0;
        }
    });
    let r = model.residual(&force, &plan, &[]).unwrap();
    assert!(
        (r.linear_momentum.value - DT).abs() < 1e-9 && r.linear_momentum.step == Some(5),
        "{r:?}"
    );
    assert!(r.angular_momentum.value > 1e-4, "{r:?}");
    assert!(r.wrench.value > 0.5, "{r:?}");
    let com = edit(&common::static_trajectory(20), |s, _| s[5].com.y -= 1e-4);
    let r = model.residual(&com, &plan, &[]).unwrap();
    assert!(r.com.value > 5e-5 && r.com.step == Some(5), "{r:?}");
    let lin = edit(&common::static_trajectory(20), |s, _| {
        s[5].linear_momentum.x += 1e-4
    });
    let r = model.residual(&lin, &plan, &[]).unwrap();
    assert!(r.linear_momentum.value > 5e-5, "{r:?}");
    let ang = edit(&common::static_trajectory(20), |s, _| {
        s[5].angular_momentum.z += 1e-4
    });
    let r = model.residual(&ang, &plan, &[]).unwrap();
    assert!(
        r.angular_momentum.value > 5e-5 && r.angular_momentum.step == Some(5),
        "{r:?}"
    );
}

#[test]
fn rollout_of_arbitrary_contacts_has_zero_residual() {
    // Tilted contacts with CoPs and yaw torques exercise every term of κ (2c)–(2d).
    let tilt = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let cop = CopBox::centered(Vector2::new(0.05, 0.05)).unwrap();
    let plan = ContactPlan::new(
        (0..4)
            .map(|j| {
                let p = ContactPhase::new(0.0, 10.0, common::foot(j), tilt, 1.0, cop).unwrap();
                EffectorContacts::new(common::FEET[j], vec![p]).unwrap()
            })
            .collect(),
    )
    .unwrap();
    let rows = (0..30)
        .map(|i| {
            (0..4)
                .map(|j| {
                    let s = (i * 4 + j) as f64;
                    Some(ContactForce {
                        force: Vector3::new(0.3 * s.sin(), 0.2 * s.cos(), 6.0 + (0.7 * s).sin()),
                        cop: Vector2::new(0.01 * s.cos(), -0.02 * s.sin()),
                        torque: 0.01 * (1.3 * s).sin(),
                    })
                })
                .collect()
        })
        .collect();
    let traj = common::rollout(&plan, rows);
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    assert!(r.max_dynamics() <= TOL, "{r:?}");
    assert_eq!(r.max_violation(), 0.0, "{r:?}");
}

#[test]
fn contact_moment_matches_the_paper_terms() {
    // κ = (p - x) × F + (R[:, x,y] z) × F + R[:, z] τ, term by term.
    let r = UnitQuaternion::from_euler_angles(0.3, 0.2, -0.5);
    let a = AppliedForce {
        position: Vector3::new(0.2, 0.1, 0.02),
        orientation: r,
        contact: ContactForce {
            force: Vector3::new(1.0, -2.0, 7.0),
            cop: Vector2::new(0.01, -0.03),
            torque: 0.05,
        },
    };
    let x = Vector3::new(0.01, 0.0, 0.25);
    let m = r.to_rotation_matrix().into_inner();
    let f = a.contact.force;
    let gamma = (m.column(0) * 0.01 + m.column(1) * -0.03).cross(&f) + m.column(2) * 0.05;
    let kappa = (a.position - x).cross(&f) + gamma;
    let w = contact_wrench(&x, [a]);
    assert_eq!(w.force, f);
    assert!((w.moment - kappa).amax() <= TOL);
}

#[test]
fn wrenches_through_the_states_of_a_rollout_are_its_wrenches() {
    // A rollout's momenta change by exactly its wrenches (plus gravity): the wrenches derived
    // from its states alone are the ones it was driven by, at every sample after the first.
    let plan = common::stance_plan(10.0);
    let rows = (0..25)
        .map(|i| {
            (0..4)
                .map(|j| {
                    let s = (i * 4 + j) as f64;
                    Some(ContactForce {
                        force: Vector3::new(0.4 * s.sin(), -0.3 * s.cos(), 6.0 + s.sin()),
                        cop: Vector2::zeros(),
                        torque: 0.0,
                    })
                })
                .collect()
        })
        .collect();
    let traj = common::rollout(&plan, rows);
    let model = common::model();
    let rebuilt = model
        .through_states(&traj.grid(), traj.states().to_vec())
        .unwrap();
    assert_eq!(rebuilt.states(), traj.states());
    for (i, (a, b)) in rebuilt
        .wrenches()
        .iter()
        .zip(traj.wrenches())
        .enumerate()
        .skip(1)
    {
        assert!((a.force - b.force).norm() <= 1e-9, "force {i}: {a:?} {b:?}");
        assert!(
            (a.moment - b.moment).norm() <= 1e-9,
            "moment {i}: {a:?} {b:?}"
        );
    }
    assert_eq!(rebuilt.wrenches()[0], rebuilt.wrenches()[1]);
    assert!(model.residual(&traj, &plan, &[]).unwrap().max_dynamics() <= TOL);
    // A single sample is held against gravity; no sample is an error.
    let one = model
        .through_states(&traj.grid(), vec![traj.states()[0]])
        .unwrap();
    assert_eq!(one.wrenches()[0].force, -GRAVITY * MASS);
    assert!(model.through_states(&traj.grid(), Vec::new()).is_err());
}
