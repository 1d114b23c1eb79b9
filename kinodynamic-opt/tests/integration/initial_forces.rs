//! Invariant: the first force sample of a plan holds the initial state. No update of the
//! dynamics uses sample 0's contact forces; the plan carries there the forces a controller
//! needs at `t_0`: from rest, the weight with no horizontal force and no moment about the CoM,
//! within the friction cones. Where the start contacts cannot hold the robot (the CoM beyond
//! their support polygon), the forces stay within their friction cones.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use kinodynamic_opt::{DynamicsStatus, optimize_dynamics};
use nalgebra::Vector3;

#[test]
fn dynamics_plans_of_a_walk_and_a_jump_start_in_equilibrium() {
    for (label, gait) in [
        ("walk 3", common::walk(&common::directions(3, 3))),
        ("jump 3", common::jump(&common::directions(103, 3))),
    ] {
        let s = common::setup(&gait);
        let solution = optimize_dynamics(&s.description).unwrap();
        assert_eq!(solution.status, DynamicsStatus::Converged, "{label}");
        common::check_first_forces(label, &solution.trajectory, s.description.mass);
        // Within the friction cones: the checker covers sample 0 too.
        assert!(
            solution.residual.max_violation() <= common::TOLERANCE,
            "{label}"
        );
    }
}

#[test]
fn standing_starts_in_equilibrium_off_the_centre_of_the_feet() {
    let mut d = common::at_rest(common::four_feet(10.0), 0.5, 0.2094);
    d.initial_state.com += Vector3::new(0.05, -0.03, 0.0);
    d.com_goal = d.initial_state.com;
    let solution = optimize_dynamics(&d).unwrap();
    common::check_first_forces("standing off-centre", &solution.trajectory, d.mass);
    let forces = solution.trajectory.forces().unwrap();
    // The feet nearer the CoM carry more.
    let row = &forces.samples()[0];
    let vertical: Vec<f64> = row.iter().map(|f| f.unwrap().force.z).collect();
    assert!(vertical.iter().all(|&f| f > 0.0), "{vertical:?}");
    assert!(
        (vertical[0] - vertical[3]).abs() > 0.1,
        "off-centre, the shares differ: {vertical:?}"
    );
}

#[test]
fn a_start_beyond_the_support_polygon_keeps_the_forces_in_their_cones() {
    let mut d = common::at_rest(common::four_feet(10.0), 0.2, 0.2094);
    d.reach.clear();
    d.initial_state.com += Vector3::new(0.4, 0.0, 0.0);
    d.com_goal = d.initial_state.com;
    let solution = optimize_dynamics(&d).unwrap();
    let forces = solution.trajectory.forces().unwrap();
    let mut net = Vector3::zeros();
    for f in forces.samples()[0].iter().flatten() {
        assert!(f.force.iter().all(|v| v.is_finite()));
        assert!(f.force.xy().norm() <= 0.8 * f.force.z + 1e-9, "{f:?}");
        net += f.force;
    }
    let moment = solution.trajectory.wrenches()[0].moment;
    println!("beyond the support polygon: sample 0 net force {net:?}, moment {moment:?}");
    // No distribution holds the robot there: the moment about the CoM cannot vanish.
    assert!(moment.norm() > 1e-3, "{moment:?}");
    assert!(net.z > 0.0, "{net:?}");
}
