//! The command line of `reproduce` (the main command), parsed into [`Options`].

use std::path::PathBuf;

use clap::{Parser, ValueEnum};

use crate::pipeline::{Backend, Options};
use crate::recovery::RecoverySettings;
use crate::summary::Family;

/// The tracking simulator, as the command line names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    /// The pure-Rust simulator.
    Rust,
    /// MuJoCo (a build with `--features mujoco`).
    Mujoco,
}

/// Reproduce Viereck & Righetti (ICRA 2021) §IV on a simulated quadruped (Solo12 by default).
///
/// Negative numbers are read as values (`--noise-std -1` is the value −1, which the options'
/// validation then rejects), not as flags.
#[derive(Debug, Parser)]
#[command(name = "reproduce", version, about, allow_negative_numbers = true)]
pub struct Args {
    /// The robot: `solo12`, `go2`, `anymal_c`, or the path of a robot file (`.toml`).
    #[arg(long, default_value = "solo12")]
    pub robot: String,
    /// Reduced motion counts and 16 epochs: a look at the whole pipeline in a minute or two.
    #[arg(long)]
    pub quick: bool,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Report folder.
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Tracking simulator (mujoco needs a build with `--features mujoco`).
    #[arg(long, value_enum, default_value = "rust")]
    pub backend: BackendArg,
    /// Training epochs (default 64, or 16 with --quick).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Standard deviation of the training noise on the position and velocity history
    /// (default centroidal-net's).
    #[arg(long)]
    pub noise_std: Option<f64>,
    /// The widths of the networks' three hidden layers, comma-separated (default the
    /// paper's 32,128,128); the layers keep the paper's activations.
    #[arg(long, value_parser = parse_widths)]
    pub widths: Option<[usize; 3]>,
    /// Times each test motion is planned by each planner for the timing table (default 3, or
    /// 1 with --quick).
    #[arg(long)]
    pub timing_runs: Option<usize>,
    /// Also run the test motions online (the learned planner replanning at 100 Hz from the
    /// measured state, with adaptive footholds) and the push benchmark (4 directions and 1
    /// seed with --quick, else 12 and 5).
    #[arg(long)]
    pub online: bool,
    /// Run the gaits users run instead of the paper's families: trot, pace, bound and gait
    /// sequences (walk, trot, pace, bound and jump in random order), planned by one network
    /// trained on all of them.
    #[arg(long)]
    pub gaits: bool,
    /// With --gaits: one network per family instead of the mixed one.
    #[arg(long)]
    pub per_family_networks: bool,
    /// With --gaits: the largest turn of a cycle or jump, in degrees (at most 30; default 0:
    /// straight). Each turns by an angle drawn uniformly up to it, either way.
    #[arg(long)]
    pub max_turn: Option<f64>,
    /// Also train the networks of these families (comma-separated: walk, jump, trot, pace,
    /// bound, transition) on the optimizer's plans from pushed states along their training
    /// motions (see `experiments::recovery`).
    #[arg(long, value_delimiter = ',', value_parser = parse_family)]
    pub recovery_data: Vec<Family>,
    /// With --recovery-data: the largest horizontal velocity a push gives the base (m/s;
    /// default 0.1).
    #[arg(long)]
    pub recovery_speed: Option<f64>,
    /// With --recovery-data: start each pushed plan's optimization from the nominal plan's
    /// tail instead of the optimizer's default guess.
    #[arg(long)]
    pub recovery_warm_start: bool,
    /// No progress bars.
    #[arg(long)]
    pub no_progress: bool,
    /// Replace --out even if it is a non-empty folder that is not a complete report (an
    /// earlier report is always replaced, and only once the new one is complete).
    #[arg(long)]
    pub replace: bool,
}

impl Args {
    /// The run's options (not yet validated: [`Options::validate`], which
    /// [`crate::pipeline::run`] calls first).
    pub fn options(&self) -> Options {
        Options {
            robot: self.robot.clone(),
            seed: self.seed,
            quick: self.quick,
            out: self.out.clone(),
            backend: match self.backend {
                BackendArg::Rust => Backend::Rust,
                BackendArg::Mujoco => Backend::Mujoco,
            },
            epochs: self.epochs,
            noise_std: self.noise_std,
            widths: self.widths,
            counts: None,
            timing_runs: self.timing_runs,
            online: self.online,
            gaits: self.gaits,
            per_family_networks: self.per_family_networks,
            recovery: self.recovery(),
            max_turn_deg: self.max_turn,
            progress: !self.no_progress,
            replace: self.replace,
        }
    }
}

impl Args {
    /// The recovery data's settings, if any of its flags is given (validation refuses the
    /// flags without families).
    fn recovery(&self) -> Option<RecoverySettings> {
        let given = !self.recovery_data.is_empty()
            || self.recovery_speed.is_some()
            || self.recovery_warm_start;
        given.then(|| {
            let defaults = RecoverySettings::default();
            RecoverySettings {
                families: self.recovery_data.clone(),
                max_speed: self.recovery_speed.unwrap_or(defaults.max_speed),
                warm_start: self.recovery_warm_start,
                ..defaults
            }
        })
    }
}

/// A family by its name ([`Family::name`]).
fn parse_family(name: &str) -> Result<Family, String> {
    Family::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
        format!("{name} is not a family ({})", names.join(", "))
    })
}

/// Three comma-separated positive widths.
fn parse_widths(text: &str) -> Result<[usize; 3], String> {
    let widths: Vec<usize> = text
        .split(',')
        .map(|w| match w.trim().parse::<usize>() {
            Ok(0) | Err(_) => Err(format!("{w:?} is not a positive width")),
            Ok(w) => Ok(w),
        })
        .collect::<Result<_, _>>()?;
    widths
        .try_into()
        .map_err(|w: Vec<usize>| format!("{} widths given, 3 needed", w.len()))
}
