//! Optimizes the motion of a TOML description with the kino-dynamic consensus, diff-ik as the
//! kinematics, and prints how the plan ended and its residuals.
//!
//! `cargo run --release -p kinodynamic-opt --example optimize_toml [description.toml]`
//! (default: `examples/walk.toml` of this crate, one static-walk cycle of Solo12).
//!
//! The description holds the motion (contacts, horizon, goal, via points, reach limits); the
//! robot model supplies the mass, and the kinematics starts from Solo12 standing at rest on
//! its feet, whose centroidal state is the description's initial state.

use std::error::Error;

use centroidal_dynamics::gait::solo12;
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{KinodynamicOptimizer, MotionDescription};

/// Apex height of the swing feet above their contacts (m), a setting of the kinematics.
const SWING_APEX_HEIGHT: f64 = 0.05;

fn main() -> Result<(), Box<dyn Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/examples/walk.toml").to_owned());
    let text = std::fs::read_to_string(&path)?;
    let mut description = MotionDescription::from_toml(&text)?;

    // diff-ik with the momentum tasks above the base orientation, so that the legs' angular
    // momentum shows in the kinematics as the dynamics needs it; feet one ball radius above
    // their ground contacts.
    let settings = IkSettings::momentum_first(solo12::FOOT_RADIUS, SWING_APEX_HEIGHT);
    let mut ik = DiffIk::solo12(settings)?;
    description.mass = ik.model().total_mass();
    let (q0, v0) = ik.at_rest_on_ground(solo12::FOOT_RADIUS)?;

    let plan = KinodynamicOptimizer::new(&description)?.optimize(&mut ik, &q0, &v0)?;
    println!(
        "{path}: {} samples, {:?} after {} subproblems in {:.3} s",
        plan.centroidal.len(),
        plan.status,
        plan.iterations.len(),
        plan.timings.total
    );
    let r = &plan.dynamics_check;
    println!(
        "exact dynamics residual {:.1e} (SI); violations: friction {:.1e} N, unilaterality \
         {:.1e} N, reach {:.1e} m",
        plan.dynamics_residual, r.friction.value, r.unilaterality.value, r.reach.value
    );
    let c = &plan.consensus_residual;
    println!(
        "consensus with the kinematics: CoM {:.1e} m, linear momentum {:.1e} kg·m/s, angular \
         momentum {:.1e} kg·m²/s",
        c.com.value, c.linear_momentum.value, c.angular_momentum.value
    );
    Ok(())
}
