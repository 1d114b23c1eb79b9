//! The whole experiment of §IV: datasets, training, test motions planned twice, tracked in
//! simulation, timed, reported.

use std::path::{Path, PathBuf};
use std::time::Instant;

use centroidal_dynamics::CentroidalTrajectory;
use centroidal_net::{CentroidalNet, Dataset, LearnedPlanner};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use wbc::{WbcSettings, WholeBodyController};

use crate::error::ExperimentError;
use crate::figures::{ErrorSeries, joint_figure, prediction_figure, tracking_figure};
use crate::learned::{self, TimedLearnedPlan};
use crate::motions::{Generators, Motion, MotionCounts};
use crate::original::{self, OptimizedMotion};
use crate::report;
use crate::summary::{
    Family, FamilySummary, PredictionError, Summary, TaskSummary, TaskTiming, Timing, TimingRow,
    TrainingSummary,
};
use crate::track::{TrackedRun, track_plan};
use crate::viewer::experiment::{TestMotion, motion_view};
use crate::viewer::{self, RobotView};

/// Simulator used for tracking.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// The pure-Rust simulator of legged-sim (default).
    Rust,
    /// MuJoCo 3.17 (needs the `mujoco` feature).
    Mujoco,
}

impl Backend {
    /// Name as in the summary.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Rust => "rust",
            Backend::Mujoco => "mujoco",
        }
    }
}

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Seed of every random choice (motion directions, network initialisation, noise).
    pub seed: u64,
    /// Reduced motion counts and epochs for a quick look.
    pub quick: bool,
    /// Report folder.
    pub out: PathBuf,
    /// Tracking simulator.
    pub backend: Backend,
    /// Training epochs (default: centroidal-net's, the paper's 64; quick runs 16).
    pub epochs: Option<usize>,
    /// Standard deviation of the training noise on the history inputs (default:
    /// centroidal-net's).
    pub noise_std: Option<f64>,
    /// Motion counts replacing those of the paper (or of `quick`).
    pub counts: Option<MotionCounts>,
    /// How many times each test motion is planned by each planner, alternating, for its
    /// timing (default [`TIMING_RUNS`]; quick runs 1). The fastest run of each planner is
    /// reported; the plans of every run are the same.
    pub timing_runs: Option<usize>,
    /// Progress bars on stderr.
    pub progress: bool,
}

/// Default [`Options::timing_runs`]. On a shared machine a single run of a plan of a few
/// milliseconds can take twice as long as the next (other processes, a virtual machine's
/// stolen time); the fastest of three is the one least disturbed, and both planners are
/// measured the same way.
pub const TIMING_RUNS: usize = 3;

/// One test motion's two plans and their tracking.
struct TestResult {
    motion: Motion,
    optimized: OptimizedMotion,
    learned: TimedLearnedPlan,
    original_run: TrackedRun,
    network_run: TrackedRun,
}

/// Runs everything and writes `report.md`, `summary.json`, the plots, the datasets and the
/// weights into `options.out`.
///
/// # Errors
/// The first stage that fails, with the motion it was working on.
pub fn run(options: &Options) -> Result<Summary, ExperimentError> {
    let started = Instant::now();
    let out = &options.out;
    create_dir(out)?;
    let counts = options.counts.unwrap_or(if options.quick {
        MotionCounts::quick()
    } else {
        MotionCounts::paper()
    });
    let generators = Generators::solo12(Default::default(), Default::default())?;
    let networks = train_networks(options, &generators, &counts)?;
    let tests = generators.test(&counts, options.seed)?;
    let timing_runs = options
        .timing_runs
        .unwrap_or(if options.quick { 1 } else { TIMING_RUNS })
        .max(1);
    let planned = plan_tests(options, tests, &networks.nets, timing_runs)?;
    let results = track_tests(options, planned)?;

    let tasks: Vec<TaskSummary> = results.iter().map(task_summary).collect();
    let families = Family::ALL
        .iter()
        .map(|&f| family_summary(f, &tasks))
        .collect();
    let table = timing_table(&tasks);
    let plots = write_figures(out, &results)?;
    write_viewer(out, &results, &tasks)?;
    let summary = Summary {
        seed: options.seed,
        quick: options.quick,
        backend: options.backend.name().into(),
        training: networks.training,
        families,
        tasks,
        timing: Timing {
            table,
            runs: timing_runs,
            datasets_s: networks.datasets_s,
            training_s: networks.training_s,
            total_s: started.elapsed().as_secs_f64(),
        },
    };
    write(
        &out.join("summary.json"),
        &serde_json::to_string_pretty(&summary).unwrap_or_default(),
    )?;
    write(&out.join("report.md"), &report::render(&summary, &plots))?;
    Ok(summary)
}

/// One network per family, with its training summary and the stages' wall-clock times.
struct TrainedNetworks {
    nets: Vec<(Family, CentroidalNet<f32>)>,
    training: Vec<TrainingSummary>,
    datasets_s: f64,
    training_s: f64,
}

/// Records each family's dataset from the optimizer's plans of its training motions (saved as
/// npy), trains one network per family on it and saves the weights.
fn train_networks(
    options: &Options,
    generators: &Generators,
    counts: &MotionCounts,
) -> Result<TrainedNetworks, ExperimentError> {
    let datasets_started = Instant::now();
    let mut datasets = Vec::new();
    for family in Family::ALL {
        let motions = generators.training(family, counts, options.seed)?;
        let dataset = record_dataset(options, family, &motions)?;
        datasets.push((family, motions.len(), dataset));
    }
    let datasets_s = datasets_started.elapsed().as_secs_f64();
    // The families train side by side, each on one thread (its products are single-threaded
    // and seeded, so the networks do not depend on the threads).
    let training_started = Instant::now();
    let epochs = options.epochs.or(options.quick.then_some(16));
    let progress = bar(options.progress, datasets.len(), "training the networks");
    let trained = datasets
        .par_iter()
        .map(|(family, motions, dataset)| {
            let trained = learned::train_family(
                *family,
                dataset,
                *motions,
                options.seed,
                epochs,
                options.noise_std,
                false,
            );
            progress.inc(1);
            trained.map(|(net, summary)| (*family, net, summary))
        })
        .collect::<Result<Vec<_>, ExperimentError>>()?;
    progress.finish_and_clear();
    let mut nets = Vec::new();
    let mut training = Vec::new();
    let folder = options.out.join("weights");
    create_dir(&folder)?;
    for (family, net, summary) in trained {
        let path = folder.join(format!("{}.safetensors", family.name()));
        net.save(&path)
            .map_err(|e| ExperimentError::stage("saving", family.name(), e))?;
        training.push(summary);
        nets.push((family, net));
    }
    Ok(TrainedNetworks {
        nets,
        training,
        datasets_s,
        training_s: training_started.elapsed().as_secs_f64(),
    })
}

/// The dataset of one family: its training motions optimized, recorded, saved as npy.
fn record_dataset(
    options: &Options,
    family: Family,
    motions: &[Motion],
) -> Result<Dataset, ExperimentError> {
    let optimized = optimize_all(
        motions,
        options.progress,
        &format!("optimizing {} training motions", family.name()),
    )?;
    let mut dataset = learned::empty_dataset()?;
    for (motion, plan) in motions.iter().zip(&optimized) {
        learned::record(&mut dataset, motion, &plan.whole_body, &plan.centroidal)?;
    }
    let folder = options.out.join("datasets").join(family.name());
    create_dir(&folder)?;
    dataset
        .save_npy(&folder)
        .map_err(|e| ExperimentError::stage("saving", family.name(), e))?;
    Ok(dataset)
}

/// Each test motion planned by the optimizer and by the network, `timing_runs` times each,
/// alternating, one at a time so that the timings do not disturb each other; the fastest run
/// of each planner is kept (the plans of every run are the same).
fn plan_tests(
    options: &Options,
    tests: Vec<Motion>,
    nets: &[(Family, CentroidalNet<f32>)],
    timing_runs: usize,
) -> Result<Vec<(Motion, OptimizedMotion, TimedLearnedPlan)>, ExperimentError> {
    let progress = bar(options.progress, tests.len(), "planning test motions");
    let mut planned = Vec::new();
    let mut planners: Vec<(Family, LearnedPlanner<f32>)> = Vec::new();
    for motion in tests {
        let mut optimized = original::optimize(&motion)?;
        // One planner per family, arranged for planning once, as loading the network is.
        let k = match planners.iter().position(|(f, _)| *f == motion.family) {
            Some(k) => k,
            None => {
                let planner = learned::planner(net_for(nets, motion.family)?, &motion)?;
                planners.push((motion.family, planner));
                planners.len() - 1
            }
        };
        let planner = &mut planners[k].1;
        let (q0, v0) = original::initial_robot_state(&optimized)?;
        let (q0, v0) = (q0.to_vec(), v0.to_vec());
        let initial = optimized.centroidal.states()[0];
        let ik = learned::ik_for_network(&motion)?;
        let mut learned = learned::plan_with_network(planner, ik, &motion, &q0, &v0, &initial)?;
        for _ in 1..timing_runs {
            let again = original::optimize(&motion)?;
            optimized.seconds = optimized.seconds.min(again.seconds);
            let ik = learned::ik_for_network(&motion)?;
            let again = learned::plan_with_network(planner, ik, &motion, &q0, &v0, &initial)?;
            learned.seconds = learned.seconds.min(again.seconds);
        }
        planned.push((motion, optimized, learned));
        progress.inc(1);
    }
    progress.finish_and_clear();
    Ok(planned)
}

/// Both plans of each test motion tracked in simulation, the motions in parallel.
fn track_tests(
    options: &Options,
    planned: Vec<(Motion, OptimizedMotion, TimedLearnedPlan)>,
) -> Result<Vec<TestResult>, ExperimentError> {
    let progress = bar(options.progress, planned.len(), "tracking in simulation");
    let results = planned
        .into_par_iter()
        .map(|(motion, optimized, learned)| {
            let original_run = track(
                options.backend,
                &motion,
                &optimized.centroidal,
                &optimized.whole_body,
            )?;
            let network_run = track(
                options.backend,
                &motion,
                &learned.reference,
                &learned.plan.whole_body,
            )?;
            progress.inc(1);
            Ok(TestResult {
                motion,
                optimized,
                learned,
                original_run,
                network_run,
            })
        })
        .collect::<Result<Vec<_>, ExperimentError>>();
    progress.finish_and_clear();
    results
}

fn optimize_all(
    motions: &[Motion],
    progress: bool,
    message: &str,
) -> Result<Vec<OptimizedMotion>, ExperimentError> {
    let bar = bar(progress, motions.len(), message);
    let plans = motions
        .par_iter()
        .map(|m| {
            let plan = original::optimize(m);
            bar.inc(1);
            plan
        })
        .collect();
    bar.finish_and_clear();
    plans
}

fn net_for(
    nets: &[(Family, CentroidalNet<f32>)],
    family: Family,
) -> Result<&CentroidalNet<f32>, ExperimentError> {
    nets.iter()
        .find(|(f, _)| *f == family)
        .map(|(_, n)| n)
        .ok_or(ExperimentError::InvalidOption {
            name: "family",
            reason: format!("no network for {}", family.name()),
        })
}

fn track(
    backend: Backend,
    motion: &Motion,
    centroidal: &CentroidalTrajectory,
    whole_body: &centroidal_dynamics::WholeBodyTrajectory,
) -> Result<TrackedRun, ExperimentError> {
    let mut wbc = WholeBodyController::solo12(WbcSettings::default())
        .map_err(|e| ExperimentError::stage("tracking", motion.name.clone(), e))?;
    let mut sim = crate::sim::make(backend, &motion.name)?;
    track_plan(
        sim.as_mut(),
        &mut wbc,
        &motion.name,
        centroidal,
        whole_body,
        motion.gait.contacts(),
    )
}

fn task_summary(r: &TestResult) -> TaskSummary {
    let optimizer_s = r.optimized.seconds;
    let network_s = r.learned.seconds;
    TaskSummary {
        name: r.motion.name.clone(),
        family: r.motion.family,
        cycles: r.motion.cycles(),
        direction_rad: r.motion.directions.first().copied().unwrap_or(0.0),
        duration_s: r.motion.gait.duration(),
        optimizer: r.optimized.summary.clone(),
        original: r.original_run.summary,
        network: r.network_run.summary,
        prediction: prediction_error(&r.optimized.centroidal, &r.learned.plan.centroidal),
        timing: TaskTiming {
            optimizer_s,
            network_s,
            speedup: optimizer_s / network_s,
        },
    }
}

/// RMS over the common samples `1..` (sample 0 is shared) of the differences.
fn prediction_error(
    optimizer: &CentroidalTrajectory,
    network: &CentroidalTrajectory,
) -> PredictionError {
    let n = optimizer.len().min(network.len());
    let mut sums = [0.0; 5];
    for i in 1..n {
        let (a, b) = (&optimizer.states()[i], &network.states()[i]);
        let (wa, wb) = (&optimizer.wrenches()[i], &network.wrenches()[i]);
        sums[0] += (a.com - b.com).norm_squared();
        sums[1] += (a.linear_momentum - b.linear_momentum).norm_squared();
        sums[2] += (a.angular_momentum - b.angular_momentum).norm_squared();
        sums[3] += (wa.force - wb.force).norm_squared();
        sums[4] += (wa.moment - wb.moment).norm_squared();
    }
    let rms = |s: f64| (s / (n.saturating_sub(1).max(1)) as f64).sqrt();
    PredictionError {
        com_mm: rms(sums[0]) * 1e3,
        linear_momentum: rms(sums[1]),
        angular_momentum: rms(sums[2]),
        force: rms(sums[3]),
        moment: rms(sums[4]),
    }
}

fn family_summary(family: Family, tasks: &[TaskSummary]) -> FamilySummary {
    let of: Vec<&TaskSummary> = tasks.iter().filter(|t| t.family == family).collect();
    let n = of.len().max(1) as f64;
    let mean = |f: fn(&TaskSummary) -> f64| of.iter().map(|t| f(t)).sum::<f64>() / n;
    let original_com = mean(|t| t.original.com_mean_mm);
    let network_com = mean(|t| t.network.com_mean_mm);
    FamilySummary {
        family,
        tasks: of.len(),
        original_falls: of.iter().filter(|t| t.original.fell).count(),
        network_falls: of.iter().filter(|t| t.network.fell).count(),
        original_com_mean_mm: original_com,
        network_com_mean_mm: network_com,
        com_error_ratio: network_com / original_com,
        original_orientation_mean_deg: mean(|t| t.original.orientation_mean_deg),
        network_orientation_mean_deg: mean(|t| t.network.orientation_mean_deg),
        prediction: PredictionError {
            com_mm: mean(|t| t.prediction.com_mm),
            linear_momentum: mean(|t| t.prediction.linear_momentum),
            angular_momentum: mean(|t| t.prediction.angular_momentum),
            force: mean(|t| t.prediction.force),
            moment: mean(|t| t.prediction.moment),
        },
    }
}

/// Which tasks a row of Table I averages over.
type TaskFilter = Box<dyn Fn(&TaskSummary) -> bool>;

/// Table I rows: the test walks, the marathon, the test jumps.
fn timing_table(tasks: &[TaskSummary]) -> Vec<TimingRow> {
    let groups: [(String, TaskFilter); 3] = [
        (
            String::from("walk"),
            Box::new(|t| t.family == Family::Walk && t.name != "marathon"),
        ),
        (String::from("marathon"), Box::new(|t| t.name == "marathon")),
        (String::from("jump"), Box::new(|t| t.family == Family::Jump)),
    ];
    groups
        .iter()
        .filter_map(|(name, select)| {
            let of: Vec<&TaskSummary> = tasks.iter().filter(|t| select(t)).collect();
            let first = of.first()?;
            let n = of.len() as f64;
            let optimizer_s = of.iter().map(|t| t.timing.optimizer_s).sum::<f64>() / n;
            let network_s = of.iter().map(|t| t.timing.network_s).sum::<f64>() / n;
            let unit = if first.family == Family::Walk {
                "cycles"
            } else {
                "jumps"
            };
            Some(TimingRow {
                task: format!("{name}, {} {unit}", first.cycles),
                duration_s: first.duration_s,
                optimizer_s,
                network_s,
                speedup: optimizer_s / network_s,
            })
        })
        .collect()
}

fn write_figures(
    out: &Path,
    results: &[TestResult],
) -> Result<Vec<(String, String)>, ExperimentError> {
    let mut plots = Vec::new();
    for family in Family::ALL {
        let of: Vec<&TestResult> = results
            .iter()
            .filter(|r| r.motion.family == family && r.motion.name != "marathon")
            .collect();
        if of.is_empty() {
            continue;
        }
        let original: Vec<&ErrorSeries> = of.iter().map(|r| &r.original_run.series).collect();
        let network: Vec<&ErrorSeries> = of.iter().map(|r| &r.network_run.series).collect();
        let stem = format!("fig3_{}", family.name());
        tracking_figure(family, &original, &network).write(&out.join(&stem))?;
        plots.push((
            format!("Fig. 3: tracking the test {}s", family.name()),
            format!("{stem}.png"),
        ));
    }
    if let Some(jump) = results.iter().find(|r| r.motion.family == Family::Jump) {
        let window = 2.0;
        prediction_figure(
            &jump.optimized.centroidal,
            &jump.learned.plan.centroidal,
            window,
            &jump.motion.name,
        )
        .write(&out.join("fig4_prediction"))?;
        plots.push((
            "Fig. 4: network prediction against the optimizer, first 2 s of a jump (in flight, the \
             ballistic continuation the IK follows)"
                .into(),
            "fig4_prediction.png".into(),
        ));
        joint_figure(
            &jump.optimized.whole_body,
            &jump.learned.plan.whole_body,
            jump.motion.gait.dt(),
            window,
            &jump.motion.name,
        )
        .write(&out.join("fig5_joints"))?;
        plots.push((
            "Fig. 5: joint trajectories after inverse kinematics, first 2 s of a jump".into(),
            "fig5_joints.png".into(),
        ));
    }
    Ok(plots)
}

/// Writes `viewer.html`: every test motion's plans and runs in 3D.
fn write_viewer(
    out: &Path,
    results: &[TestResult],
    tasks: &[TaskSummary],
) -> Result<(), ExperimentError> {
    let motions: Vec<_> = results
        .iter()
        .zip(tasks)
        .map(|(r, task)| {
            motion_view(&TestMotion {
                motion: &r.motion,
                optimized: &r.optimized,
                learned: &r.learned,
                original_run: &r.original_run,
                network_run: &r.network_run,
                task,
            })
        })
        .collect();
    viewer::write(out, &RobotView::solo12()?, &motions).map(|_| ())
}

fn bar(show: bool, len: usize, message: &str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) = ProgressStyle::with_template("{msg:32} [{bar:40}] {pos}/{len} {elapsed}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(message.to_owned());
    bar
}

fn create_dir(path: &Path) -> Result<(), ExperimentError> {
    std::fs::create_dir_all(path).map_err(|e| ExperimentError::io(path, e))
}

fn write(path: &Path, text: &str) -> Result<(), ExperimentError> {
    std::fs::write(path, text).map_err(|e| ExperimentError::io(path, e))
}
