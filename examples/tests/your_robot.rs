#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The workspace README's "Your robot" guide, followed as written: its robot file for Go2,
//! written beside a copy of Go2's URDF and SRDF, loads, and passes the three checks of
//! `check_robot` (the standing pose holds, the plans of a walk and a jump are feasible and
//! tracked without a fall, the training loss falls).

use std::path::PathBuf;

use experiments::pipeline::Backend;
use experiments::robot_check::check_robot;
use experiments::robot_setup::RobotSetup;

/// The first TOML block of the README's "Your robot" section.
fn guide_robot_file() -> String {
    let readme = include_str!("../../README.md");
    let section = readme
        .split("\n## Your robot\n")
        .nth(1)
        .expect("the README has a \"Your robot\" section");
    let block = section
        .split("```toml\n")
        .nth(1)
        .and_then(|rest| rest.split("\n```").next())
        .expect("the section has a TOML block");
    block.to_owned()
}

/// A fresh folder `name` with the guide's robot file beside a copy of Go2's URDF and SRDF.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "experiments-your-robot-{name}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let go2 = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../solo12-model/robots/go2");
    for file in ["go2.urdf", "go2.srdf"] {
        std::fs::copy(go2.join(file), dir.join(file)).unwrap();
    }
    std::fs::write(dir.join("my_go2.toml"), guide_robot_file()).unwrap();
    dir
}

#[test]
fn the_guides_go2_robot_file_passes_the_three_checks() {
    let dir = folder("guide");
    let path = dir.join("my_go2.toml");
    let setup = RobotSetup::load(path.to_str().unwrap()).unwrap();
    assert_eq!(setup.name(), "my_go2");
    let check = check_robot(&setup, Backend::Rust).unwrap();
    println!("{}", serde_json::to_string_pretty(&check).unwrap());
    assert_eq!(check.failures(), Vec::<String>::new());
    assert!((check.mass_kg - 16.085).abs() < 0.01, "{}", check.mass_kg);
    assert_eq!(check.plans.len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_robot_file_with_a_bad_field_is_an_error_naming_it() {
    let dir = folder("bad-field");
    let text = guide_robot_file().replace("radius = 0.023", "radius = -0.023");
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let err = RobotSetup::load(path.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(err.contains("feet.radius"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
