//! A contact plan from the static-walk generator, the centroidal dynamics of eq. (2b)–(2d)
//! rolled out under contact forces that share the weight, and the residual checker's report
//! on the result.
//!
//! `cargo run -p centroidal-dynamics --example gait_and_residual`
//!
//! The forces hold the weight, so the CoM stays where it starts; on three feet, equal shares
//! no longer balance the moments about the CoM, and the robot builds angular momentum. The
//! rollout is the dynamics itself (its residual is at rounding level) and its vertical forces
//! meet every constraint: the checker reports both.

use centroidal_dynamics::gait::{GroundPose, StaticWalk, WalkSettings, solo12};
use centroidal_dynamics::{CentroidalError, CentroidalModel, ContactForce, ContactForces};

fn main() -> Result<(), CentroidalError> {
    // One static-walk cycle straight ahead: each foot swings once, the others stand.
    let gait = StaticWalk::new(WalkSettings::default(), solo12::footholds())?
        .plan(&GroundPose::origin(), &[0.0])?;
    let plan = gait.contacts();
    for effector in plan.effectors() {
        let phases: Vec<String> = effector
            .phases()
            .iter()
            .map(|p| format!("[{:.2}, {:.2}) s", p.start(), p.end()))
            .collect();
        println!("{}: in contact {}", effector.name(), phases.join(", "));
    }

    // A 2.5 kg robot whose feet in contact share its weight equally at every grid step.
    let model = CentroidalModel::new(2.5)?;
    let grid = gait.grid();
    let samples = (gait.duration() / grid.dt()).round() as usize + 1;
    let rows = (0..samples)
        .map(|i| {
            let t = grid.time(i);
            let feet = plan.contact_count(t).max(1) as f64;
            (0..plan.len())
                .map(|e| {
                    plan.is_in_contact(e, t)
                        .then(|| ContactForce::from_force(-model.weight() / feet))
                })
                .collect()
        })
        .collect();
    let names = plan.names().map(str::to_owned).collect();
    let forces = ContactForces::new(names, rows)?;
    let trajectory = model.rollout(&gait.initial_state(), &grid, plan, forces)?;

    let last = trajectory.states()[trajectory.len() - 1];
    println!(
        "{} samples over {:.2} s; final CoM {:.4?} m, angular momentum {:.4?} kg·m²/s",
        trajectory.len(),
        gait.duration(),
        last.com.as_slice(),
        last.angular_momentum.as_slice()
    );
    let r = model.residual(&trajectory, plan, &[])?;
    println!(
        "dynamics residual {:.1e} (CoM {:.1e} m, l {:.1e} kg·m/s, k {:.1e} kg·m²/s)",
        r.max_dynamics(),
        r.com.value,
        r.linear_momentum.value,
        r.angular_momentum.value
    );
    println!(
        "constraint violations: friction {:.1e} N, unilaterality {:.1e} N, CoP {:.1e} m, \
         swing force {:.1e} N",
        r.friction.value, r.unilaterality.value, r.cop.value, r.swing_force.value
    );
    Ok(())
}
