//! The example's motion description (`examples/walk.toml`, one static-walk cycle) reads, takes
//! its mass from the robot model, and converges in consensus with diff-ik within the plan
//! tolerances.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::gait::solo12;
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{KinodynamicOptimizer, MotionDescription};

#[test]
fn the_example_description_converges() {
    let mut d = MotionDescription::from_toml(include_str!("../../examples/walk.toml")).unwrap();
    assert_eq!(d.contact_plan.len(), 4);
    assert_eq!(d.reach.len(), 4);
    let mut ik = DiffIk::solo12(IkSettings::momentum_first(solo12::FOOT_RADIUS, 0.05)).unwrap();
    d.mass = ik.model().total_mass();
    let (q0, v0) = common::standing(&mut ik);
    let plan = KinodynamicOptimizer::new(&d)
        .unwrap()
        .optimize(&mut ik, &q0, &v0)
        .unwrap();
    assert_eq!(plan.centroidal.len(), 151);
    common::check_plan("examples/walk.toml", &plan, &d.settings);
}
