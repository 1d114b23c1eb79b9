//! Train a centroidal network on a recorded motion, save the weights, load them, and plan with
//! them.
//!
//! The motion is a slow four-beat walk of a Solo12-sized robot, written down directly here (in
//! practice it comes from the kino-dynamic optimizer): the base moves forward at 0.1 m/s and
//! the feet step in turn. `append_samples` turns it into training samples exactly as the
//! planner encodes its own steps; `train` fits the paper's network to them (a few epochs, to
//! keep the example short); the weights go through a safetensors file; and `LearnedPlanner`
//! rolls the loaded network out, with a kinematics step that puts the base at the predicted
//! CoM (a stand-in for differential IK).
//!
//! `cargo run --release -p centroidal-net --example train_and_plan`

use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, CentroidalTrajectory, ContactPhase, ContactPlan,
    EffectorContacts, KinematicsStatus, KinematicsStep, MotionPattern, MotionPatterns,
    PatternFrame, WholeBodyTrajectory, Wrench,
};
use centroidal_net::features::PLANNING_DT;
use centroidal_net::{
    CentroidalNet, Dataset, FeatureEncoder, FeatureLayout, LearnedPlanner, MlpConfig, TrainConfig,
    append_samples, train,
};

/// Planning steps of the motion (4 s at 100 Hz).
const STEPS: usize = 400;
/// Base height (m) and forward speed (m/s).
const HEIGHT: f64 = 0.235;
const SPEED: f64 = 0.1;
/// Solo12's mass (kg), for the momenta of the recorded motion.
const MASS: f64 = 2.5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let layout = FeatureLayout::solo12();
    let (plan, patterns) = walk()?;
    let encoder = FeatureEncoder::new(layout, &plan, &patterns, 0.0, PLANNING_DT, STEPS)?;

    // 1. Record: training samples from the motion.
    let (whole_body, centroidal) = recorded_motion(&layout)?;
    let mut dataset = Dataset::new(layout.width(), centroidal_net::features::OUTPUT_DIM)?;
    append_samples(&mut dataset, &encoder, &whole_body, &centroidal)?;
    println!("recorded {} samples", dataset.len());

    // 2. Train the paper's architecture (a short schedule).
    let config = TrainConfig {
        epochs: 20,
        batch_size: 64,
        show_progress: false,
        ..TrainConfig::default()
    };
    let outcome = train::<f32>(&dataset, &MlpConfig::paper(layout.width()), &config)?;
    let last = outcome.history.last().map_or(f64::NAN, |e| e.train);
    println!(
        "trained: validation loss {:.3} -> {:.3}, training loss {last:.3}",
        outcome.initial_validation.unwrap_or(f64::NAN),
        outcome
            .history
            .last()
            .and_then(|e| e.validation)
            .unwrap_or(f64::NAN),
    );

    // 3. Save the weights and load them back.
    let path = std::env::temp_dir().join("centroidal-net-example.safetensors");
    outcome.net.save(&path)?;
    let net = CentroidalNet::<f32>::load(&path)?;
    println!("weights saved to and loaded from {}", path.display());

    // 4. Plan the same motion with the loaded network.
    let mut planner = LearnedPlanner::new(net, encoder)?;
    let q0 = whole_body.q(0).ok_or("empty motion")?;
    let v0 = whole_body.v(0).ok_or("empty motion")?;
    let start = centroidal.states()[0];
    let learned = planner.plan(q0, v0, &start, &mut BaseAtCom)?;
    let (planned, recorded) = (learned.centroidal.states(), centroidal.states());
    let worst = planned
        .iter()
        .zip(recorded)
        .map(|(p, r)| (p.com - r.com).norm())
        .fold(0.0, f64::max);
    println!(
        "planned {} steps; CoM after 4 s at x = {:.3} m (recorded {:.3} m), worst CoM gap {:.1} mm",
        learned.local_predictions.len(),
        planned[STEPS].com.x,
        recorded[STEPS].com.x,
        1e3 * worst
    );
    Ok(())
}

/// The walk's contacts (each foot steps 0.1 m forward once per second, in turn) and one motion
/// pattern whose frame is the world's.
fn walk() -> Result<(ContactPlan, MotionPatterns), Box<dyn std::error::Error>> {
    let feet = [(0.2, 0.15), (0.2, -0.15), (-0.2, 0.15), (-0.2, -0.15)];
    let order = [0.0, 0.5, 0.75, 0.25];
    let mut effectors = Vec::new();
    for (e, &(x, y)) in feet.iter().enumerate() {
        let mut phases = Vec::new();
        let mut start = 0.0;
        for k in 0..5 {
            let lift = k as f64 + 0.2 + 0.6 * order[e];
            let p = Vector3::new(x + 0.1 * k as f64, y, 0.0);
            phases.push(ContactPhase::flat(start, lift, p, 0.7)?);
            start = lift + 0.15;
        }
        effectors.push(EffectorContacts::new(format!("foot{e}"), phases)?);
    }
    let frame = PatternFrame::from_yaw(Vector3::zeros(), 0.0)?;
    let patterns = MotionPatterns::new(vec![MotionPattern::new(0.0, 5.0, frame, true)?])?;
    Ok((ContactPlan::new(effectors)?, patterns))
}

/// The recorded motion on the planning grid: the base at the CoM moving forward with a slight
/// sway, the joints still, and the wrench that holds the robot up.
fn recorded_motion(
    layout: &FeatureLayout,
) -> Result<(WholeBodyTrajectory, CentroidalTrajectory), Box<dyn std::error::Error>> {
    let (mut qs, mut vs, mut states, mut wrenches) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let legs = [
        0.1, 0.8, -1.6, -0.1, 0.8, -1.6, 0.1, -0.8, 1.6, -0.1, -0.8, 1.6,
    ];
    for i in 0..=STEPS {
        let t = i as f64 * PLANNING_DT;
        let sway = 0.01 * (std::f64::consts::PI * t).sin();
        let com = Vector3::new(SPEED * t, sway, HEIGHT);
        let velocity = Vector3::new(
            SPEED,
            0.01 * std::f64::consts::PI * (std::f64::consts::PI * t).cos(),
            0.0,
        );
        qs.extend_from_slice(&[com.x, com.y, com.z, 0.0, 0.0, 0.0, 1.0]);
        qs.extend_from_slice(&legs);
        vs.extend_from_slice(velocity.as_slice());
        vs.extend(std::iter::repeat_n(0.0, layout.nv - 3));
        states.push(CentroidalState {
            com,
            linear_momentum: MASS * velocity,
            angular_momentum: Vector3::zeros(),
        });
        wrenches.push(Wrench {
            force: Vector3::new(0.0, 0.0, MASS * 9.81),
            moment: Vector3::zeros(),
        });
    }
    let whole_body =
        WholeBodyTrajectory::from_flat(0.0, PLANNING_DT, layout.nq, layout.nv, qs, vs)?;
    let centroidal = CentroidalTrajectory::new(0.0, PLANNING_DT, states, wrenches, None)?;
    Ok((whole_body, centroidal))
}

/// A kinematics step that puts the base at the target CoM with the target's velocity: the
/// simplest stand-in for differential IK.
struct BaseAtCom;

impl KinematicsStep for BaseAtCom {
    type Error = std::convert::Infallible;
    fn nq(&self) -> usize {
        19
    }
    fn nv(&self) -> usize {
        18
    }
    fn step(
        &mut self,
        target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<KinematicsStatus, Self::Error> {
        q[..3].copy_from_slice(target.com.as_slice());
        let velocity = target.linear_momentum / MASS;
        v[..3].copy_from_slice(velocity.as_slice());
        Ok(KinematicsStatus::Tracked)
    }
}
