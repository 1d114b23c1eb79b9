//! Plans a static walk of Solo12 with a learned centroidal planner (saved weights, diff-ik) and
//! tracks it with the whole-body controller in the simulator, then prints the tracking errors.
//!
//! ```sh
//! cargo run --release --example reproduce             # writes report/weights/walk.safetensors
//! cargo run --release -p legged-wbc --example track_learned_walk [-- WEIGHTS]
//! ```
//!
//! `WEIGHTS` is a walk network's safetensors file; the default is the one `reproduce` writes
//! (`report/weights/walk.safetensors`, relative to the current directory). Without that file
//! the example first trains a small network on a few optimized walks (about a minute in
//! release), saves it and plans with the saved file; such a network plans worse than the
//! paper's, but the controller tracks the whole-body plan it yields all the same.
//!
//! The reference the controller tracks is the centroidal motion the whole-body plan realizes
//! (CoM and momenta of each `(q_i, v_i)`, and the wrenches that move them), not the network's
//! raw predictions: those are made step by step and do not agree with each other.

use std::error::Error;
use std::path::PathBuf;

use centroidal_dynamics::gait::{
    GaitPlan, GroundPose, StaticWalk, WalkSettings, solo12 as gait_solo12,
};
use centroidal_dynamics::{CentroidalTrajectory, WholeBodyTrajectory};
use centroidal_net::{
    CentroidalNet, Dataset, FeatureEncoder, FeatureLayout, LearnedPlanner, MlpConfig, TrainConfig,
    append_samples, features::OUTPUT_DIM, train,
};
use diff_ik::{DiffIk, IkSettings, PlanStepper};
use kinodynamic_opt::{KinodynamicOptimizer, MotionDescription, solo12};
use legged_sim::{RustSettings, RustSim};
use legged_wbc::{PlanTracker, TrackingOutcome, WholeBodyController};

/// The weights `cargo run --release --example reproduce` writes for the walk family.
const DEFAULT_WEIGHTS: &str = "report/weights/walk.safetensors";

/// Directions (rad) of the walk's cycles, in its start heading frame.
const WALK: [f64; 4] = [0.0, 0.5, -0.8, 1.6];

fn main() -> Result<(), Box<dyn Error>> {
    let walk = StaticWalk::new(WalkSettings::default(), gait_solo12::footholds())?;
    let weights = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from(DEFAULT_WEIGHTS), PathBuf::from);
    let weights = if weights.exists() {
        weights
    } else {
        println!(
            "{} not found: training a small network on 6 optimized walks first",
            weights.display()
        );
        let path = std::env::temp_dir().join("track_learned_walk.safetensors");
        quick_network(&walk, 6, 24)?.save(&path)?;
        path
    };
    let net = CentroidalNet::<f32>::load(&weights)?;
    let gait = walk.plan(&GroundPose::origin(), &WALK)?;
    let outcome = plan_and_track(&net, &gait)?;
    let e = &outcome.errors;
    println!("weights {}", weights.display());
    println!(
        "walk of {} cycles, {:.2} s tracked at 1 kHz ({} of {} ticks, degraded {:?})",
        WALK.len(),
        outcome.ticks as f64 * 1e-3,
        outcome.ticks,
        outcome.planned_ticks,
        outcome.degraded,
    );
    match &outcome.first_fall {
        Some(fall) => println!("{fall}"),
        None => println!("no fall"),
    }
    println!(
        "CoM error mean {:.3} mm, max {:.3} mm; base orientation error mean {:.3}°, max {:.3}°",
        e.mean_com_error * 1e3,
        e.max_com_error * 1e3,
        e.mean_orientation_error.to_degrees(),
        e.max_orientation_error.to_degrees()
    );
    Ok(())
}

/// Plans `gait` with the network `net` and diff-ik from Solo12 standing at rest, then tracks
/// the plan with the default controller in the pure-Rust simulator.
fn plan_and_track(
    net: &CentroidalNet<f32>,
    gait: &GaitPlan,
) -> Result<TrackingOutcome, Box<dyn Error>> {
    let mut planner = LearnedPlanner::new(net.clone(), encoder(gait)?)?;
    let settings = IkSettings::learned_planner(gait_solo12::FOOT_RADIUS, gait.swing_height());
    let mut ik = DiffIk::solo12(settings)?;
    let (q0, v0) = ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS)?;
    let initial = ik.centroidal_state(&q0, &v0)?;
    let mut stepper = PlanStepper::new(ik, gait.contacts().clone(), &q0, 0.0)?;
    let plan = planner.plan(&q0, &v0, &initial, &mut stepper)?;
    let reference = stepper.into_ik().realized_centroidal(&plan.whole_body)?;
    let mut controller = WholeBodyController::solo12()?;
    let mut sim = RustSim::solo12(RustSettings::default())?;
    let mut tracker = PlanTracker::new(&controller, &reference, &plan.whole_body, gait.contacts())?;
    Ok(tracker.run(&mut sim, &mut controller, |_| {})?)
}

/// The feature encoder of `gait` on its planning grid.
fn encoder(gait: &GaitPlan) -> Result<FeatureEncoder, Box<dyn Error>> {
    Ok(FeatureEncoder::new(
        FeatureLayout::solo12(),
        gait.contacts(),
        gait.patterns(),
        0.0,
        gait.dt(),
        gait.steps(),
    )?)
}

/// A network trained for `epochs` on `motions` two-cycle walks optimized by kinodynamic-opt.
fn quick_network(
    walk: &StaticWalk,
    motions: usize,
    epochs: usize,
) -> Result<CentroidalNet<f32>, Box<dyn Error>> {
    let mut dataset = Dataset::new(FeatureLayout::solo12().width(), OUTPUT_DIM)?;
    for i in 0..motions {
        let a = i as f64;
        let gait = walk.plan(&GroundPose::origin(), &[1.3 * a - 3.0, 0.7 * a - 1.5])?;
        let (centroidal, whole_body) = optimize(&gait)?;
        append_samples(&mut dataset, &encoder(&gait)?, &whole_body, &centroidal)?;
    }
    let config = TrainConfig {
        epochs,
        show_progress: false,
        ..TrainConfig::default()
    };
    let arch = MlpConfig::paper(dataset.input_dim());
    Ok(train::<f32>(&dataset, &arch, &config)?.net)
}

/// The kino-dynamic optimization of `gait` from Solo12 standing at rest.
fn optimize(
    gait: &GaitPlan,
) -> Result<(CentroidalTrajectory, WholeBodyTrajectory), Box<dyn Error>> {
    let mut ik = DiffIk::solo12(IkSettings::momentum_first(
        gait_solo12::FOOT_RADIUS,
        gait.swing_height(),
    ))?;
    let (q0, v0) = ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS)?;
    let offset = ik.centroidal_state(&q0, &v0)?.com - gait.com_start();
    let mass = ik.model().total_mass();
    let reach = solo12::reach_limits(gait.start_pose().yaw)?;
    let description = MotionDescription::from_gait(gait, mass, reach, offset);
    let plan = KinodynamicOptimizer::new(&description)?.optimize(&mut ik, &q0, &v0)?;
    Ok((plan.centroidal, plan.whole_body))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// The flow of `main` on a network trained in seconds (two walks, a few epochs), through a
    /// saved weights file: the robot does not fall and the CoM follows the plan within
    /// millimetres.
    #[test]
    fn a_quickly_trained_network_plans_a_walk_the_controller_tracks() {
        let walk = StaticWalk::new(WalkSettings::default(), gait_solo12::footholds()).unwrap();
        let path =
            std::env::temp_dir().join(format!("track-walk-{}.safetensors", std::process::id()));
        quick_network(&walk, 2, 4).unwrap().save(&path).unwrap();
        let net = CentroidalNet::<f32>::load(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let gait = walk.plan(&GroundPose::origin(), &WALK[..2]).unwrap();
        let outcome = plan_and_track(&net, &gait).unwrap();
        assert!(outcome.ticks > 1000, "{outcome:?}");
        assert!(!outcome.fell(), "{outcome:?}");
        assert!(outcome.errors.mean_com_error < 2e-3, "{outcome:?}");
    }
}
