//! The seed corpus reaches the checks behind the parsers: each seed file is accepted by the
//! API its target fuzzes (a rejected seed would leave the deeper calls unfuzzed).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzz_targets::corpus::default_dir;
use kinodynamic_opt::{DynamicsOptimizer, MotionDescription};

fn seed(target: &str, name: &str) -> Vec<u8> {
    let path = default_dir().join(target).join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn seed_text(target: &str, name: &str) -> String {
    String::from_utf8(seed(target, name)).expect("a text seed")
}

#[test]
fn robot_files_load() {
    for name in ["solo12.urdf", "two_links.urdf"] {
        let text = seed_text("urdf", name);
        assert!(solo12_model::model_from_str(&text, solo12_model::BaseKind::Floating).is_ok());
    }
    let solo = solo12_model::Solo12::new().expect("Solo12");
    let q = solo12_model::srdf::group_state_configuration(
        &solo.model,
        &seed_text("srdf", "solo.srdf"),
        "standing",
    )
    .expect("the standing pose");
    assert_eq!(q.as_slice(), solo.standing.as_slice());
}

#[test]
fn the_short_motion_solves_in_both_formats() {
    let toml = MotionDescription::from_toml(&seed_text("motion-toml", "stance-10-steps.toml"))
        .expect("TOML");
    let json = MotionDescription::from_json(&seed_text("motion-json", "stance-10-steps.json"))
        .expect("JSON");
    assert_eq!(toml, json);
    let mut optimizer = DynamicsOptimizer::new(&toml).expect("a valid description");
    assert_eq!(optimizer.steps(), 10);
    assert!(optimizer.solve().is_ok());
    let walk = MotionDescription::from_toml(&seed_text("motion-toml", "walk.toml")).expect("walk");
    assert!(kinodynamic_opt::KinodynamicOptimizer::new(&walk).is_ok());
}

#[test]
fn weights_and_arrays_load() {
    let f32_net = centroidal_net::CentroidalNet::<f32>::from_safetensors_bytes(&seed(
        "weights",
        "small-f32.safetensors",
    ));
    assert!(f32_net.is_ok());
    let f64_net = centroidal_net::CentroidalNet::<f64>::from_safetensors_bytes(&seed(
        "weights",
        "small-f64.safetensors",
    ));
    assert!(f64_net.is_ok());
    let (rows, cols, data) =
        centroidal_net::parse_npy(&seed("npy", "small.npy"), "small.npy").expect("npy");
    assert_eq!((rows, cols, data.len()), (3, 4, 12));
    let (rows, cols, _) =
        centroidal_net::parse_npy(&seed("npy", "dataset-inputs.npy"), "inputs.npy").expect("npy");
    assert_eq!((rows, cols), (5, 6));
}
