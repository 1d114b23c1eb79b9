//! The paper's experiments end to end on the simulated Solo12: training data from the
//! kino-dynamic optimizer, one network per motion family, held-out walks, a marathon and jumps
//! planned by both, tracked by the whole-body controller at 1 kHz, timed; writes `report.md`,
//! `summary.json` and the plots.
//!
//! ```text
//! cargo run --release --example reproduce                 # everything, defaults (seed 0)
//! cargo run --release --example reproduce -- --quick      # a reduced run
//! cargo run --release --example reproduce -- --seed 7 --out report-7
//! cargo run --release --features mujoco --example reproduce -- --backend mujoco
//! ```

use std::process::ExitCode;

use clap::Parser;
use experiments::cli::Args;
use experiments::pipeline::run;
use experiments::summary::{FamilySummary, HEADLINE_REFERENCE, Planner};

fn main() -> ExitCode {
    let args = Args::parse();
    let options = args.options();
    match run(&options) {
        Ok(summary) => {
            for row in &summary.timing.table {
                println!(
                    "{:>20}: {:5.1} s motion, optimizer {:7.3} s, network {:7.4} s, speedup {:6.0}x",
                    row.task, row.duration_s, row.optimizer_s, row.network_s, row.speedup
                );
            }
            for f in &summary.families {
                print_family(f);
            }
            let folder = args.out.canonicalize().unwrap_or(args.out);
            println!("report: {}", folder.join("report.md").display());
            println!("summary: {}", folder.join("summary.json").display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("reproduce: {e}");
            ExitCode::FAILURE
        }
    }
}

/// One family's headline: falls, failed optimizations and the ratios of the learned plans'
/// tracking errors to the optimizer's, for every planner against the headline reference.
fn print_family(f: &FamilySummary) {
    let name = f.family.name();
    if f.failed_optimizations > 0 {
        println!(
            "{name:>20}: {} of {} optimizations did not converge: reported as failed, left out of the ratios",
            f.failed_optimizations, f.tasks
        );
    }
    for planner in Planner::ALL {
        if let Some(r) = f.row(planner, HEADLINE_REFERENCE) {
            println!(
                "{name:>20}: {:<24} falls {}/{}, CoM {:.2} mm (ratio {:.2}), orientation mean {:.2}° / max {:.2}° (ratios {:.2} / {:.2}), degraded ticks {}",
                r.planner.label(),
                r.falls,
                r.motions,
                r.com_mean_mm,
                r.ratios.com_mean,
                r.orientation_mean_deg,
                r.orientation_max_deg,
                r.ratios.orientation_mean,
                r.ratios.orientation_max,
                r.degraded.total
            );
        }
    }
}
