#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The main command's options: read as given (negative numbers are values), and every bad one
//! refused before any work, with nothing written.

use std::time::Instant;

use clap::Parser;
use experiments::ExperimentError;
use experiments::cli::Args;
use experiments::pipeline::run;
use experiments::summary::Family;

fn parse(args: &[&str]) -> Args {
    Args::try_parse_from(std::iter::once("reproduce").chain(args.iter().copied())).unwrap()
}

/// Runs with `args` into a fresh folder and returns the error, after checking that it came
/// at once and that nothing was written.
fn refused(args: &[&str]) -> ExperimentError {
    let root = std::env::temp_dir().join(format!(
        "experiments-options-{}-{}",
        std::process::id(),
        args.join("_").replace(['/', '-'], "")
    ));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let out = root.join("report");
    let mut all: Vec<&str> = args.to_vec();
    let out_text = out.to_string_lossy().into_owned();
    all.extend(["--out", &out_text, "--no-progress"]);
    let started = Instant::now();
    let err = run(&parse(&all).options()).unwrap_err();
    assert!(
        started.elapsed().as_secs_f64() < 1.0,
        "{err}: {:?}",
        started.elapsed()
    );
    let left: Vec<_> = std::fs::read_dir(&root).unwrap().collect();
    assert!(left.is_empty(), "{err}: wrote {left:?}");
    std::fs::remove_dir_all(&root).unwrap();
    err
}

fn assert_invalid(err: &ExperimentError, option: &str) {
    assert!(
        matches!(err, ExperimentError::InvalidOption { name, .. } if *name == option),
        "{err}"
    );
}

#[test]
fn negative_numbers_are_values_and_refused_at_once() {
    assert_eq!(parse(&["--noise-std", "-1"]).noise_std, Some(-1.0));
    let err = refused(&["--noise-std", "-1"]);
    assert_invalid(&err, "noise-std");
    println!("{err}");
}

#[test]
fn non_finite_noise_and_zero_counts_are_refused_at_once() {
    assert_invalid(&refused(&["--noise-std", "NaN"]), "noise-std");
    assert_invalid(&refused(&["--noise-std", "inf"]), "noise-std");
    assert_invalid(&refused(&["--epochs", "0"]), "epochs");
    assert_invalid(&refused(&["--timing-runs", "0"]), "timing-runs");
}

#[cfg(not(feature = "mujoco"))]
#[test]
fn an_unavailable_backend_is_refused_before_any_work() {
    assert_invalid(&refused(&["--backend", "mujoco"]), "backend");
}

#[test]
fn an_unwritable_folder_is_refused_before_any_work() {
    let started = Instant::now();
    let err =
        run(&parse(&["--out", "/proc/experiments-report", "--no-progress"]).options()).unwrap_err();
    assert!(matches!(err, ExperimentError::Io { .. }), "{err}");
    assert!(started.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn online_is_off_unless_asked_for() {
    assert!(!parse(&[]).options().online);
    assert!(parse(&["--online", "--quick"]).options().online);
}

#[test]
fn the_gaits_run_takes_the_gaits_families_and_one_network() {
    let paper = parse(&[]).options();
    assert_eq!(paper.families(), &Family::PAPER);
    assert!(!paper.mixed_network());
    let gaits = parse(&["--gaits"]).options();
    assert_eq!(gaits.families(), &Family::GAITS);
    assert!(gaits.mixed_network());
    assert!(
        !parse(&["--gaits", "--per-family-networks"])
            .options()
            .mixed_network()
    );
}

#[test]
fn gaits_options_that_do_not_fit_are_refused_at_once() {
    assert_invalid(&refused(&["--gaits", "--online"]), "online");
    assert_invalid(&refused(&["--per-family-networks"]), "per-family-networks");
    assert_invalid(&refused(&["--max-turn", "5"]), "max-turn");
    assert_invalid(&refused(&["--gaits", "--max-turn", "31"]), "max-turn");
    assert_invalid(&refused(&["--gaits", "--max-turn", "-1"]), "max-turn");
    assert_invalid(&refused(&["--gaits", "--max-turn", "NaN"]), "max-turn");
    assert_eq!(
        parse(&["--gaits", "--max-turn", "5"])
            .options()
            .max_turn_deg,
        Some(5.0)
    );
}

#[test]
fn recovery_data_names_families_and_bad_settings_are_refused_at_once() {
    let args = parse(&["--recovery-data", "walk,jump", "--recovery-speed", "0.05"]);
    let recovery = args.options().recovery.unwrap();
    assert_eq!(recovery.families, vec![Family::Walk, Family::Jump]);
    assert_eq!(recovery.max_speed, 0.05);
    assert!(!recovery.warm_start);
    let warm = parse(&["--recovery-data", "jump", "--recovery-warm-start"]).options();
    assert!(warm.recovery.unwrap().warm_start);
    assert!(parse(&[]).options().recovery.is_none());
    let unknown = Args::try_parse_from(["reproduce", "--recovery-data", "gallop"]).unwrap_err();
    assert!(
        unknown.to_string().contains("gallop is not a family"),
        "{unknown}"
    );
    for bad in [
        &["--recovery-data", "walk", "--recovery-speed", "-1"][..],
        &["--recovery-data", "walk", "--recovery-speed", "NaN"][..],
        &["--recovery-speed", "0.1"][..],
        &["--recovery-warm-start"][..],
        &["--recovery-data", "trot"][..],
    ] {
        assert_invalid(&refused(bad), "recovery-data");
    }
}

#[test]
fn widths_are_three_positive_numbers_and_a_zero_is_refused_at_once() {
    assert_eq!(parse(&[]).options().widths, None);
    assert_eq!(
        parse(&["--widths", "64,256,128"]).options().widths,
        Some([64, 256, 128])
    );
    for bad in ["64,128", "64,128,128,15", "64,x,128", "64,0,128", "1,-2,3"] {
        let parsed =
            Args::try_parse_from(["reproduce", "--widths", bad]).map(|a| a.options().widths);
        assert!(parsed.is_err(), "{bad}: {parsed:?}");
    }
    let mut options = parse(&[]).options();
    options.widths = Some([32, 0, 128]);
    let err = options.validate().unwrap_err();
    assert_invalid(&err, "widths");
    println!("{err}");
}
