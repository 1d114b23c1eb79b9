//! The whole experiment of §IV: datasets, training, test motions planned twice, tracked in
//! simulation, timed, reported.

use std::path::{Path, PathBuf};
use std::time::Instant;

use centroidal_net::{CentroidalNet, Dataset, LearnedPlanner};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::aggregate::{family_summary, timing_table};
use crate::error::ExperimentError;
use crate::evaluation::{self, TestPlans, TestResult};
use crate::figures::{ErrorSeries, joint_figure, prediction_figure, tracking_figure};
use crate::learned::{self, TimedLearnedPlan};
use crate::motions::{Motion, MotionCounts};
use crate::original::{self, OptimizedMotion};
use crate::recovery::{self, RecoveryCounts, RecoverySettings};
use crate::report;
use crate::report_folder::ReportFolder;
use crate::robot_setup::RobotSetup;
use crate::summary::{
    Family, HEADLINE_REFERENCE, Planner, Summary, TaskSummary, Timing, TrainingSummary,
};
use crate::track::TrackedRun;
use crate::viewer;
use crate::viewer::experiment::{TestMotion, motion_view};
use centroidal_dynamics::gait::MAX_TURN;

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
    /// The robot: a built-in name (`solo12`, `go2`, `anymal_c`) or the path of a robot file
    /// (`.toml`), see [`RobotSetup::load`].
    pub robot: String,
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
    /// The hidden widths of the networks' three hidden layers, with the paper's activations
    /// (default: the paper's 32, 128, 128; [`centroidal_net::MlpConfig::paper_with_widths`]).
    pub widths: Option<[usize; 3]>,
    /// Motion counts replacing those of the paper (or of `quick`).
    pub counts: Option<MotionCounts>,
    /// How many times each test motion is planned by each planner, alternating, for its
    /// timing (default [`TIMING_RUNS`]; quick runs 1). The fastest run of each planner is
    /// reported; the plans of every run are the same.
    pub timing_runs: Option<usize>,
    /// Also run the online stage ([`crate::online::stage`]): the test motions online and the
    /// push benchmark.
    pub online: bool,
    /// Run the gaits' families ([`Family::GAITS`]: trot, pace, bound and gait sequences)
    /// instead of the paper's, planned by one network trained on every family's dataset.
    pub gaits: bool,
    /// With `gaits`: one network per family instead of the mixed one (the comparison).
    pub per_family_networks: bool,
    /// With `gaits`: the largest turn of a cycle or jump (degrees, at most 30), replacing
    /// that of the counts ([`MotionCounts::max_turn`]).
    pub max_turn_deg: Option<f64>,
    /// Also train on the optimizer's plans from pushed states ([`crate::recovery`]).
    pub recovery: Option<RecoverySettings>,
    /// Progress bars on stderr.
    pub progress: bool,
    /// Replace `out` even if it is a non-empty folder that holds no complete report (an
    /// earlier report, or an empty folder, is always replaced).
    pub replace: bool,
}

impl Options {
    /// Checks every option before any work: the counts, epochs, noise and timing runs, that
    /// the robot loads and that the tracking backend can be built for it. Returns the robot,
    /// set up.
    ///
    /// # Errors
    /// [`ExperimentError::InvalidOption`] naming the first bad option;
    /// [`ExperimentError::Stage`] for a robot that does not load.
    pub fn validate(&self) -> Result<RobotSetup, ExperimentError> {
        let invalid = |name, reason: String| Err(ExperimentError::InvalidOption { name, reason });
        if self.epochs == Some(0) {
            return invalid("epochs", "must be at least 1".into());
        }
        if let Some(w) = self.widths
            && w.contains(&0)
        {
            return invalid("widths", format!("{w:?} holds a zero width"));
        }
        if let Some(std) = self.noise_std
            && !(std.is_finite() && std >= 0.0)
        {
            return invalid("noise-std", format!("{std} is not a finite value >= 0"));
        }
        if let Some(recovery) = &self.recovery {
            recovery.validate()?;
            if let Some(f) = recovery
                .families
                .iter()
                .find(|f| !self.families().contains(f))
            {
                return invalid(
                    "recovery-data",
                    format!("this run trains no {} network", f.name()),
                );
            }
        }
        if self.timing_runs == Some(0) {
            return invalid("timing-runs", "must be at least 1".into());
        }
        if let Some(c) = &self.counts
            && (c.training == 0 || c.training_cycles == 0 || c.test_cycles == 0)
        {
            return invalid(
                "counts",
                "training motions, training cycles and test cycles must be at least 1".into(),
            );
        }
        if let Some(deg) = self.max_turn_deg {
            if !self.gaits {
                return invalid("max-turn", "turns are drawn for --gaits only".into());
            }
            let limit = MAX_TURN.to_degrees();
            if !(0.0..=limit + 1e-9).contains(&deg) {
                return invalid(
                    "max-turn",
                    format!("{deg} is not within [0, {limit}] degrees"),
                );
            }
        }
        if let Some(c) = &self.counts
            && !(0.0..=MAX_TURN).contains(&c.max_turn)
        {
            return invalid(
                "counts",
                format!("max_turn {} is not within [0, {MAX_TURN}] rad", c.max_turn),
            );
        }
        if self.gaits && self.online {
            return invalid(
                "online",
                "the online stage runs the paper's families, not --gaits".into(),
            );
        }
        if self.per_family_networks && !self.gaits {
            return invalid(
                "per-family-networks",
                "compares networks of the gaits run; give --gaits too".into(),
            );
        }
        let setup = RobotSetup::load(&self.robot)?;
        setup.simulator(self.backend, "validation")?;
        Ok(setup)
    }

    /// The motion families of the run: [`Family::GAITS`] with `gaits`, else [`Family::PAPER`].
    pub fn families(&self) -> &'static [Family] {
        if self.gaits {
            &Family::GAITS
        } else {
            &Family::PAPER
        }
    }

    /// Whether one network plans every family: the gaits run, unless `per_family_networks`.
    pub fn mixed_network(&self) -> bool {
        self.gaits && !self.per_family_networks
    }

    /// The options as the manifest records them.
    fn as_json(&self) -> serde_json::Value {
        serde_json::json!({
            "robot": self.robot,
            "seed": self.seed,
            "quick": self.quick,
            "backend": self.backend.name(),
            "epochs": self.epochs,
            "noise_std": self.noise_std,
            "widths": self.widths,
            "counts": self.counts.map(|c| serde_json::json!({
                "training": c.training,
                "training_cycles": c.training_cycles,
                "test": c.test,
                "test_cycles": c.test_cycles,
                "marathon_cycles": c.marathon_cycles,
                "max_turn": c.max_turn,
            })),
            "timing_runs": self.timing_runs,
            "online": self.online,
            "gaits": self.gaits,
            "per_family_networks": self.per_family_networks,
            "max_turn_deg": self.max_turn_deg,
            "recovery": self.recovery,
        })
    }
}

/// Default [`Options::timing_runs`]. On a shared machine a single run of a plan of a few
/// milliseconds can take twice as long as the next (other processes, a virtual machine's
/// stolen time); the fastest of three is the one least disturbed, and both planners are
/// measured the same way.
pub const TIMING_RUNS: usize = 3;

/// Runs everything and writes `report.md`, `summary.json`, the plots, the viewer, the
/// datasets and the weights into `options.out`, atomically ([`ReportFolder`]): the options are
/// checked first, the files are written into a staging folder, and the folder takes the place
/// of `options.out` with its `manifest.json` only when everything is written.
///
/// # Errors
/// The first option or stage that fails, with the motion it was working on; `options.out` is
/// then as it was.
pub fn run(options: &Options) -> Result<Summary, ExperimentError> {
    let setup = options.validate()?;
    let folder = ReportFolder::stage(&options.out, options.replace)?;
    let summary = run_into(&setup, options, folder.path())?;
    folder.commit(options.as_json())?;
    Ok(summary)
}

/// [`run`] into the folder `out`.
fn run_into(setup: &RobotSetup, options: &Options, out: &Path) -> Result<Summary, ExperimentError> {
    let started = Instant::now();
    let mut counts = options
        .counts
        .unwrap_or(match (options.quick, options.gaits) {
            (true, _) => MotionCounts::quick(),
            (false, true) => MotionCounts::gaits(),
            (false, false) => MotionCounts::paper(),
        });
    if let Some(deg) = options.max_turn_deg {
        counts.max_turn = deg.to_radians().min(MAX_TURN);
    }
    let generators = setup.generators();
    let networks = train_networks(setup, options, out, &counts)?;
    let tests = generators.test(&counts, options.seed, options.families())?;
    let timing_runs = options
        .timing_runs
        .unwrap_or(if options.quick { 1 } else { TIMING_RUNS })
        .max(1);
    let planned = plan_tests(setup, options, tests, &networks.nets, timing_runs)?;
    let results = track_tests(setup, options, planned)?;
    let online = online_stage(setup, options, &results, &networks.nets)?;

    let tasks: Vec<TaskSummary> = results.iter().map(evaluation::task_summary).collect();
    let families = options
        .families()
        .iter()
        .map(|&f| family_summary(f, &tasks))
        .collect();
    let table = timing_table(&tasks);
    let mut plots = write_figures(out, &results)?;
    if let Some(online) = &online {
        plots.extend(crate::online::figures::write(out, online)?);
    }
    write_viewer(setup, out, &results, &tasks)?;
    let summary = Summary {
        robot: setup.name().to_owned(),
        seed: options.seed,
        quick: options.quick,
        backend: options.backend.name().into(),
        training: networks.training,
        families,
        tasks,
        online,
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

/// The online stage, if the options ask for it.
fn online_stage(
    setup: &RobotSetup,
    options: &Options,
    results: &[TestResult],
    nets: &[(Family, CentroidalNet<f32>)],
) -> Result<Option<crate::online::summary::OnlineSummary>, ExperimentError> {
    if !options.online {
        return Ok(None);
    }
    let progress = bar(options.progress, 1, "online runs and pushes");
    let stage = crate::online::stage::StageOptions {
        backend: options.backend,
        pushes: if options.quick {
            crate::online::push::PushSettings::quick()
        } else {
            crate::online::push::PushSettings::default()
        },
        seed: options.seed,
    };
    let summary = crate::online::stage::run(setup, &stage, results, nets)?;
    progress.finish_and_clear();
    Ok(Some(summary))
}

/// One network per family, with its training summary and the stages' wall-clock times.
struct TrainedNetworks {
    nets: Vec<(Family, CentroidalNet<f32>)>,
    training: Vec<TrainingSummary>,
    datasets_s: f64,
    training_s: f64,
}

/// Records each family's dataset from the optimizer's plans of its training motions (saved as
/// npy), trains one network per family on it, or one on all of them
/// ([`Options::mixed_network`]), and saves the weights.
fn train_networks(
    setup: &RobotSetup,
    options: &Options,
    out: &Path,
    counts: &MotionCounts,
) -> Result<TrainedNetworks, ExperimentError> {
    let datasets_started = Instant::now();
    let mut datasets = Vec::new();
    for &family in options.families() {
        let motions = setup.generators().training(family, counts, options.seed)?;
        let (dataset, failed, recovery) = record_dataset(setup, options, out, family, &motions)?;
        datasets.push(FamilyData {
            families: vec![family],
            motions: motions.len(),
            failed,
            recovery,
            dataset,
        });
    }
    if options.mixed_network() {
        datasets = vec![mixed(datasets)?];
    }
    let datasets_s = datasets_started.elapsed().as_secs_f64();
    // The networks train side by side, each on one thread (its products are single-threaded
    // and seeded, so the networks do not depend on the threads).
    let training_started = Instant::now();
    let epochs = options.epochs.or(options.quick.then_some(16));
    let progress = bar(options.progress, datasets.len(), "training the networks");
    let trained = datasets
        .par_iter()
        .map(|data| {
            let trained = learned::train_family(
                data.families[0],
                &data.dataset,
                data.motions,
                options.seed,
                learned::TrainingChoices {
                    epochs,
                    noise_std: options.noise_std,
                    widths: options.widths,
                },
                false,
            );
            progress.inc(1);
            trained.map(|(net, summary)| {
                let summary = TrainingSummary {
                    failed_optimizations: data.failed,
                    recovery: data.recovery,
                    mixed: if data.families.len() > 1 {
                        data.families.clone()
                    } else {
                        Vec::new()
                    },
                    ..summary
                };
                (data.families.clone(), net, summary)
            })
        })
        .collect::<Result<Vec<_>, ExperimentError>>()?;
    progress.finish_and_clear();
    let mut nets = Vec::new();
    let mut training = Vec::new();
    let folder = out.join("weights");
    create_dir(&folder)?;
    for (families, net, summary) in trained {
        let name = if families.len() > 1 {
            "mixed"
        } else {
            families[0].name()
        };
        net.save(folder.join(format!("{name}.safetensors")))
            .map_err(|e| ExperimentError::stage("saving", name, e))?;
        training.push(summary);
        nets.extend(families.iter().map(|&f| (f, net.clone())));
    }
    Ok(TrainedNetworks {
        nets,
        training,
        datasets_s,
        training_s: training_started.elapsed().as_secs_f64(),
    })
}

/// A network's training data: the families it covers, their training motions, the
/// optimizations left out, the samples.
struct FamilyData {
    families: Vec<Family>,
    motions: usize,
    failed: usize,
    recovery: Option<RecoveryCounts>,
    dataset: Dataset,
}

/// One dataset of every family's samples.
fn mixed(parts: Vec<FamilyData>) -> Result<FamilyData, ExperimentError> {
    let mut parts = parts.into_iter();
    let Some(mut all) = parts.next() else {
        return Err(ExperimentError::InvalidOption {
            name: "gaits",
            reason: "no family to train a mixed network on".into(),
        });
    };
    for part in parts {
        all.dataset
            .append(&part.dataset)
            .map_err(|e| ExperimentError::stage("recording", "mixed dataset", e))?;
        all.families.extend(part.families);
        all.motions += part.motions;
        all.failed += part.failed;
        all.recovery = match (all.recovery, part.recovery) {
            (Some(mut a), Some(b)) => {
                a += b;
                Some(a)
            }
            (a, b) => a.or(b),
        };
    }
    Ok(all)
}

/// The dataset of one family: its training motions optimized, recorded (those whose
/// optimization converged), with the options' pushed starts ([`recovery::record_pushed`]),
/// saved as npy; the number left out, and what the pushed starts gave.
fn record_dataset(
    setup: &RobotSetup,
    options: &Options,
    out: &Path,
    family: Family,
    motions: &[Motion],
) -> Result<(Dataset, usize, Option<RecoveryCounts>), ExperimentError> {
    let optimized = optimize_all(
        setup,
        motions,
        options.progress,
        &format!("optimizing {} training motions", family.name()),
    )?;
    let mut dataset = learned::empty_dataset(setup)?;
    let mut failed = 0;
    for (motion, plan) in motions.iter().zip(&optimized) {
        if plan.summary.converged {
            learned::record(
                setup,
                &mut dataset,
                motion,
                &plan.whole_body,
                &plan.centroidal,
            )?;
        } else {
            failed += 1;
        }
    }
    let recovery = match options.recovery.as_ref() {
        Some(settings) if settings.families.contains(&family) => Some(record_recovery(
            setup,
            options,
            settings,
            &mut dataset,
            motions,
            &optimized,
        )?),
        _ => None,
    };
    let folder = out.join("datasets").join(family.name());
    create_dir(&folder)?;
    dataset
        .save_npy(&folder)
        .map_err(|e| ExperimentError::stage("saving", family.name(), e))?;
    Ok((dataset, failed, recovery))
}

/// Appends the pushed starts' samples of every converged training motion to `dataset`; the
/// plans are optimized in parallel and recorded in the motions' order, each motion's pushes
/// drawn from its own stream of the run's seed.
fn record_recovery(
    setup: &RobotSetup,
    options: &Options,
    settings: &RecoverySettings,
    dataset: &mut Dataset,
    motions: &[Motion],
    optimized: &[OptimizedMotion],
) -> Result<RecoveryCounts, ExperimentError> {
    let progress = bar(options.progress, motions.len(), "optimizing pushed starts");
    let parts = motions
        .par_iter()
        .zip(optimized)
        .enumerate()
        .filter(|(_, (_, plan))| plan.summary.converged)
        .map(|(i, (motion, plan))| {
            let mut part = learned::empty_dataset(setup)?;
            let seed = options.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ i as u64;
            let counts = recovery::record_pushed(setup, &mut part, motion, plan, settings, seed)?;
            progress.inc(1);
            Ok((part, counts))
        })
        .collect::<Result<Vec<_>, ExperimentError>>()?;
    progress.finish_and_clear();
    let mut total = RecoveryCounts::default();
    for (part, counts) in parts {
        dataset
            .append(&part)
            .map_err(|e| ExperimentError::stage("recording", "recovery dataset", e))?;
        total += counts;
    }
    Ok(total)
}

/// Each test motion planned by every planner ([`evaluation::plan_test`]), one at a time so
/// that the timings do not disturb each other.
fn plan_tests(
    setup: &RobotSetup,
    options: &Options,
    tests: Vec<Motion>,
    nets: &[(Family, CentroidalNet<f32>)],
    timing_runs: usize,
) -> Result<Vec<TestPlans>, ExperimentError> {
    let progress = bar(options.progress, tests.len(), "planning test motions");
    let mut planned = Vec::new();
    let mut planners: Vec<(Family, LearnedPlanner<f32>)> = Vec::new();
    let solver = setup.solver_settings();
    for motion in tests {
        // One planner per family, arranged for planning once, as loading the network is.
        let k = match planners.iter().position(|(f, _)| *f == motion.family) {
            Some(k) => k,
            None => {
                let planner = learned::planner(setup, net_for(nets, motion.family)?, &motion)?;
                planners.push((motion.family, planner));
                planners.len() - 1
            }
        };
        let plans = evaluation::plan_test(setup, motion, &mut planners[k].1, &solver, timing_runs)?;
        if !plans.optimized.summary.converged {
            progress.suspend(|| {
                eprintln!(
                    "{}: the optimizer did not converge ({}); the motion is reported as failed \
                     and left out of the ratios",
                    plans.motion.name, plans.optimized.summary.status
                );
            });
        }
        planned.push(plans);
        progress.inc(1);
    }
    progress.finish_and_clear();
    Ok(planned)
}

/// Every plan of each test motion tracked in simulation, the motions in parallel.
fn track_tests(
    setup: &RobotSetup,
    options: &Options,
    planned: Vec<TestPlans>,
) -> Result<Vec<TestResult>, ExperimentError> {
    let progress = bar(options.progress, planned.len(), "tracking in simulation");
    let results = planned
        .into_par_iter()
        .map(|plans| {
            let result = evaluation::track_test(setup, plans, options.backend);
            progress.inc(1);
            result
        })
        .collect::<Result<Vec<_>, ExperimentError>>();
    progress.finish_and_clear();
    results
}

fn optimize_all(
    setup: &RobotSetup,
    motions: &[Motion],
    progress: bool,
    message: &str,
) -> Result<Vec<OptimizedMotion>, ExperimentError> {
    let bar = bar(progress, motions.len(), message);
    let plans = motions
        .par_iter()
        .map(|m| {
            let plan = original::optimize(setup, m);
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

/// The headline pair of a test result: the optimizer's and the learned planner's plans and
/// their runs against [`HEADLINE_REFERENCE`] (`None` for a failed optimization).
fn headline(r: &TestResult) -> Option<(&TimedLearnedPlan, &TrackedRun, &TrackedRun)> {
    Some((
        r.plans.learned.as_ref()?,
        r.run(Planner::Optimizer, HEADLINE_REFERENCE)?,
        r.run(Planner::Network, HEADLINE_REFERENCE)?,
    ))
}

fn write_figures(
    out: &Path,
    results: &[TestResult],
) -> Result<Vec<(String, String)>, ExperimentError> {
    let mut plots = Vec::new();
    for family in Family::ALL {
        let of: Vec<_> = results
            .iter()
            .filter(|r| r.plans.motion.family == family && r.plans.motion.name != "marathon")
            .filter_map(headline)
            .collect();
        if of.is_empty() {
            continue;
        }
        let original: Vec<&ErrorSeries> = of.iter().map(|h| &h.1.series).collect();
        let network: Vec<&ErrorSeries> = of.iter().map(|h| &h.2.series).collect();
        let stem = format!("fig3_{}", family.name());
        tracking_figure(family, &original, &network).write(&out.join(&stem))?;
        plots.push((
            format!("Fig. 3: tracking the test {}s", family.name()),
            format!("{stem}.png"),
        ));
    }
    let jump = results
        .iter()
        .filter(|r| r.plans.motion.family == Family::Jump)
        .find_map(|r| Some((r, r.plans.learned.as_ref()?)));
    if let Some((jump, learned)) = jump {
        write_jump_figures(out, &jump.plans, learned, &mut plots)?;
    }
    Ok(plots)
}

/// Fig. 4 and Fig. 5 on the first 2 s of a test jump.
fn write_jump_figures(
    out: &Path,
    jump: &TestPlans,
    learned: &TimedLearnedPlan,
    plots: &mut Vec<(String, String)>,
) -> Result<(), ExperimentError> {
    let window = 2.0;
    prediction_figure(
        &jump.optimized.centroidal,
        &learned.plan.centroidal,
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
        &learned.plan.whole_body,
        jump.motion.gait.dt(),
        window,
        &jump.motion.name,
    )
    .write(&out.join("fig5_joints"))?;
    plots.push((
        "Fig. 5: joint trajectories after inverse kinematics, first 2 s of a jump".into(),
        "fig5_joints.png".into(),
    ));
    Ok(())
}

/// Writes `viewer.html`: every tracked test motion's headline plans and runs in 3D.
fn write_viewer(
    setup: &RobotSetup,
    out: &Path,
    results: &[TestResult],
    tasks: &[TaskSummary],
) -> Result<(), ExperimentError> {
    let motions: Vec<_> = results
        .iter()
        .zip(tasks)
        .filter_map(|(r, task)| {
            let (learned, original_run, network_run) = headline(r)?;
            Some(motion_view(&TestMotion {
                motion: &r.plans.motion,
                optimized: &r.plans.optimized,
                learned,
                original_run,
                network_run,
                task,
            }))
        })
        .collect();
    viewer::write(out, &setup.viewer()?, &motions).map(|_| ())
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
