//! Invariant: standing still is static. Solo12 on its four feet for 2 s, at rest with the CoM
//! goal where it starts: at every sample the contact forces sum to the weight `−m g` with no
//! moment about the CoM, and both momenta stay zero, each to 1e-6 (SI).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::GRAVITY;
use kinodynamic_opt::{DynamicsStatus, optimize_dynamics};

#[test]
fn standing_forces_carry_the_weight_and_momentum_stays_zero() {
    let d = common::at_rest(common::four_feet(10.0), 2.0, 0.2094);
    let s = optimize_dynamics(&d).unwrap();
    assert_eq!(s.status, DynamicsStatus::Converged);
    let t = &s.trajectory;
    assert_eq!(t.len(), 201);
    let (mut force, mut moment, mut momentum, mut com) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (state, wrench) in t.states().iter().zip(t.wrenches()) {
        force = force.max((wrench.force + GRAVITY * d.mass).amax());
        moment = moment.max(wrench.moment.amax());
        momentum = momentum
            .max(state.linear_momentum.amax())
            .max(state.angular_momentum.amax());
        com = com.max((state.com - d.initial_state.com).amax());
    }
    // Every foot carries a share: the distribution is the one closest to equal shares.
    let forces = t.forces().unwrap();
    let mut share = 0.0_f64;
    for row in forces.samples() {
        for f in row {
            let f = f.expect("every foot is in contact");
            share = share.max((f.force.z - d.mass * 9.81 / 4.0).abs());
        }
    }
    println!(
        "standing 2 s: {} subproblems; max |ΣF + m g| {force:.2e} N, |Σκ| {moment:.2e} N·m, \
         |h| {momentum:.2e}, CoM drift {com:.2e} m, largest deviation from an equal share {share:.2e} N; \
         checker {:?}",
        s.subproblems.len(),
        s.residual
    );
    assert!(force <= 1e-6, "{force}");
    assert!(moment <= 1e-6, "{moment}");
    assert!(momentum <= 1e-6, "{momentum}");
    assert!(com <= 1e-6, "{com}");
    assert!(share <= 1e-6, "{share}");
    assert!(s.residual.max_dynamics() <= 1e-6 && s.residual.max_violation() <= 1e-6);
}
