//! Probe: optimize and track two-beat gaits on a robot.
use centroidal_dynamics::gait::{FootPairing, GroundPose, TwoBeatGait, solo12};
use experiments::motions::Motion;
use experiments::original::optimize;
use experiments::pipeline::Backend;
use experiments::robot_setup::RobotSetup;
use experiments::summary::Family;
use experiments::track::track_plan;

fn env(name: &str, d: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(d)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let robot = args.get(1).cloned().unwrap_or("solo12".into());
    let cycles = env("CYCLES", 4.0) as usize;
    let setup = RobotSetup::load(&robot)?;
    let footholds = setup.robot().footholds()?;
    let only = std::env::var("ONLY").unwrap_or_default();
    for pairing in FootPairing::ALL {
        if !only.is_empty() && !only.contains(pairing.name()) {
            continue;
        }
        let mut s = solo12::two_beat_settings(pairing);
        s.com_height = setup.robot().walk_settings().com_height;
        s.stride_length = env("STRIDE", s.stride_length);
        s.stance_duration = env("STANCE", s.stance_duration);
        s.swing_duration = env("SWING", s.swing_duration);
        let g = TwoBeatGait::new(s, footholds.clone())?;
        let dir = env("DIR", 0.0);
        let dirs: Vec<f64> = (0..cycles)
            .map(|k| dir + env("DDIR", 0.0) * k as f64)
            .collect();
        let gait = g.plan(&GroundPose::origin(), &dirs)?;
        let motion = Motion {
            name: format!("{}-probe", pairing.name()),
            family: Family::Walk,
            directions: dirs,
            gait,
        };
        let t = std::time::Instant::now();
        let plan = optimize(&setup, &motion)?;
        println!(
            "{} speed {:.2} m/s: {:?} iters {} dyn {:.1e} viol {:.1e} cons {:.1e} ({:.1}s)",
            pairing.name(),
            g.speed(),
            plan.summary.status,
            plan.summary.iterations,
            plan.summary.dynamics_residual,
            plan.summary.constraint_violation,
            plan.summary.consensus_residual,
            t.elapsed().as_secs_f64()
        );
        let mut wbc = setup.controller(&motion.name)?;
        let mut sim = setup.simulator(Backend::Rust, &motion.name)?;
        let run = track_plan(
            sim.as_mut(),
            &mut wbc,
            setup.fall_detector(),
            &motion.name,
            &plan.realized,
            &plan.whole_body,
            motion.gait.contacts(),
        )?;
        let r = &run.summary;
        println!(
            "   tracked: fall {:?} com {:.2}/{:.2} mm orient {:.2}/{:.2} deg degraded {:?}",
            r.fall.as_ref().map(|f| (f.time_s, f.cause.clone())),
            r.com_mean_mm,
            r.com_max_mm,
            r.orientation_mean_deg,
            r.orientation_max_deg,
            r.degraded
        );
    }
    Ok(())
}
