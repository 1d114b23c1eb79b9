//! Writes the 3D viewer (`viewer.html` and `viewer/`) of any URDF robot, with a motion that
//! sweeps every joint through its range: a look at a robot's description (meshes, primitive
//! shapes, joint axes and limits) in the same page the experiments write.
//!
//! ```text
//! cargo run --release --example view_urdf -- --urdf examples/tests/fixtures/primitives.urdf --out primitives-viewer
//! cargo run --release --example view_urdf -- --out solo12-viewer      # Solo12
//! cargo run --release --example view_urdf -- --robot go2 --out go2-viewer
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use experiments::ExperimentError;
use experiments::robot_setup::RobotSetup;
use experiments::viewer::{self, RobotView, sweep::joint_sweep};
use solo12_model::BaseKind;

/// The viewer of a URDF robot sweeping its joints.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    /// The URDF (default: `--robot`'s); mesh names resolve beside it.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// A built-in robot (`solo12`, `go2`, `anymal_c`) or a robot file (`.toml`), when no
    /// `--urdf` is given.
    #[arg(long, default_value = "solo12")]
    robot: String,
    /// The robot's root link is fixed to the world (default: a free-flying base).
    #[arg(long)]
    fixed_base: bool,
    /// Link names whose (sweep) contact forces the page draws.
    #[arg(long, value_delimiter = ',')]
    effectors: Vec<String>,
    /// Length of the sweep (s).
    #[arg(long, default_value_t = 6.0)]
    seconds: f64,
    /// Output folder.
    #[arg(long, default_value = "urdf-viewer")]
    out: PathBuf,
}

fn run(args: &Args) -> Result<viewer::ViewerFiles, ExperimentError> {
    let base = if args.fixed_base {
        BaseKind::Fixed
    } else {
        BaseKind::Floating
    };
    let robot = match &args.urdf {
        None => RobotSetup::load(&args.robot)?.viewer()?,
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| ExperimentError::io(path, e))?;
            let folder = path.parent().map(PathBuf::from).unwrap_or_default();
            RobotView::from_urdf(&text, base, &folder)?
        }
    };
    for mesh in &robot.missing_meshes {
        eprintln!("view_urdf: {mesh} is missing or not STL: its link shows its collision geometry");
    }
    let motion = joint_sweep(&robot.model, args.seconds, 0.01, &args.effectors);
    std::fs::create_dir_all(&args.out).map_err(|e| ExperimentError::io(&args.out, e))?;
    viewer::write(&args.out, &robot, &[motion])
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(files) => {
            println!(
                "viewer: {} ({:.2} MB with its files)",
                files.html.display(),
                files.bytes as f64 / 1e6
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("view_urdf: {e}");
            ExitCode::FAILURE
        }
    }
}
