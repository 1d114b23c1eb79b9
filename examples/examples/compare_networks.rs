//! The mixed-gait network against one network per family: reads the `summary.json` of a
//! `reproduce --gaits` run and of a `reproduce --gaits --per-family-networks` run with the
//! same seed and prints, per family, the network's tracking errors in both runs (the headline
//! reference) and their ratio, mixed over per-family.
//!
//! ```sh
//! cargo run --release --example reproduce -- --gaits --out mixed
//! cargo run --release --example reproduce -- --gaits --per-family-networks --out per-family
//! cargo run --release --example compare_networks -- mixed/summary.json per-family/summary.json
//! ```

use std::process::ExitCode;

use experiments::summary::{Family, FamilyRow, HEADLINE_REFERENCE, Planner, Summary};

fn load(path: &str) -> Result<Summary, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))
}

fn network(summary: &Summary, family: Family) -> Option<&FamilyRow> {
    summary
        .families
        .iter()
        .find(|f| f.family == family)?
        .row(Planner::Network, HEADLINE_REFERENCE)
}

fn compare(mixed: &Summary, per_family: &Summary) -> Result<(), String> {
    if mixed.seed != per_family.seed || mixed.robot != per_family.robot {
        return Err("the two runs have another seed or robot".into());
    }
    println!(
        "| family | motions | falls mixed / per family | CoM mean mixed / per family (mm) | ratio | orientation mean mixed / per family (°) | ratio |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for f in &mixed.families {
        let (Some(a), Some(b)) = (network(mixed, f.family), network(per_family, f.family)) else {
            continue;
        };
        println!(
            "| {} | {} | {} / {} | {:.2} / {:.2} | {:.2} | {:.2} / {:.2} | {:.2} |",
            f.family.name(),
            a.motions,
            a.falls,
            b.falls,
            a.com_mean_mm,
            b.com_mean_mm,
            a.com_mean_mm / b.com_mean_mm,
            a.orientation_mean_deg,
            b.orientation_mean_deg,
            a.orientation_mean_deg / b.orientation_mean_deg,
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [mixed, per_family] = args.as_slice() else {
        eprintln!("usage: compare_networks MIXED/summary.json PER_FAMILY/summary.json");
        return ExitCode::from(2);
    };
    match load(mixed).and_then(|m| load(per_family).and_then(|p| compare(&m, &p))) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("compare_networks: {e}");
            ExitCode::FAILURE
        }
    }
}
