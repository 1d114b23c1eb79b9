//! The first checks of a robot (see the workspace README's "Your robot"): the standing pose
//! holds in simulation, the optimizer's plans of a short walk and a short jump are feasible and
//! tracked without a fall, and the training loss of a small network falls.
//!
//! ```text
//! cargo run --release --example check_robot -- --robot go2
//! cargo run --release --example check_robot -- --robot path/to/my_robot.toml
//! ```

use std::process::ExitCode;

use clap::{Parser, ValueEnum};
use experiments::pipeline::Backend;
use experiments::robot_check::{RobotCheck, check_robot};
use experiments::robot_setup::RobotSetup;

#[derive(Clone, Copy, Debug, ValueEnum)]
enum BackendArg {
    Rust,
    Mujoco,
}

/// Checks a robot before running the experiments on it.
#[derive(Debug, Parser)]
#[command(name = "check_robot", version, about)]
struct Args {
    /// A built-in robot (`solo12`, `go2`, `anymal_c`) or the path of a robot file (`.toml`).
    #[arg(long, default_value = "solo12")]
    robot: String,
    /// Tracking simulator (mujoco needs a build with `--features mujoco`).
    #[arg(long, value_enum, default_value = "rust")]
    backend: BackendArg,
}

fn print(check: &RobotCheck) {
    println!(
        "{}: {:.3} kg, standing CoM height {:.3} m",
        check.robot, check.mass_kg, check.standing_com_height_m
    );
    for w in &check.warnings {
        println!("  URDF warning: {w}");
    }
    let s = &check.standing;
    println!(
        "  1. standing: held {:.2} s, largest CoM error {:.2} mm, {}",
        s.seconds,
        s.max_com_error_mm,
        s.fall.as_deref().unwrap_or("no fall")
    );
    for p in &check.plans {
        println!(
            "  2. {}: {} in {:.2} s, dynamics residual {:.1e}, constraint violation {:.1e}; tracked: CoM error {:.2} mm, {}",
            p.family.name(),
            p.status,
            p.seconds,
            p.dynamics_residual,
            p.constraint_violation,
            p.com_mean_mm,
            p.fall.as_deref().unwrap_or("no fall")
        );
    }
    let t = &check.training;
    println!(
        "  3. training: {} samples, {} epochs, loss {:.3e} -> {:.3e}",
        t.samples, t.epochs, t.train_loss.0, t.train_loss.1
    );
}

fn main() -> ExitCode {
    let args = Args::parse();
    let backend = match args.backend {
        BackendArg::Rust => Backend::Rust,
        BackendArg::Mujoco => Backend::Mujoco,
    };
    let check = RobotSetup::load(&args.robot).and_then(|setup| check_robot(&setup, backend));
    match check {
        Ok(check) => {
            print(&check);
            let failures = check.failures();
            for f in &failures {
                eprintln!("check_robot: {f}");
            }
            if failures.is_empty() {
                println!("every check passed");
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("check_robot: {e}");
            ExitCode::FAILURE
        }
    }
}
