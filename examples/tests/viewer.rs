#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The viewer's files for Solo12 (meshes) and for a robot drawn with URDF primitives only, and
//! the inputs it rejects.

use std::path::{Path, PathBuf};

use experiments::ExperimentError;
use experiments::robot_setup::RobotSetup;
use experiments::viewer::{self, RobotView, TrackView, sweep::joint_sweep};
use serde_json::Value;
use solo12_model::BaseKind;

fn folder(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("experiments-viewer-{name}-{}", std::process::id()))
}

/// `window.VIEWER_DATA` of a written viewer.
fn data_of(out: &Path) -> Value {
    let script = std::fs::read_to_string(out.join("viewer/data.js")).unwrap();
    let json = script
        .strip_prefix("window.VIEWER_DATA = ")
        .and_then(|s| s.trim_end().strip_suffix(';'))
        .unwrap();
    serde_json::from_str(json).unwrap()
}

fn shapes(data: &Value) -> Vec<String> {
    data["robot"]["links"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|l| l["visuals"].as_array().unwrap().clone())
        .map(|v| v["shape"]["kind"].as_str().unwrap().to_owned())
        .collect()
}

fn primitives() -> RobotView {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/primitives.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    RobotView::from_urdf(&text, BaseKind::Floating, path.parent().unwrap()).unwrap()
}

#[test]
fn a_robot_of_primitives_is_drawn_from_its_link_geometry() {
    let robot = primitives();
    let feet = vec!["left_foot".to_owned(), "right_foot".to_owned()];
    let motion = joint_sweep(&robot.model, 2.0, 0.01, &feet);
    let out = folder("primitives");
    let files = viewer::write(&out, &robot, &[motion]).unwrap();
    assert!(files.html.is_file());
    let html = std::fs::read_to_string(&files.html).unwrap();
    assert!(html.contains("<title>primitives"));
    for script in [
        "three.min.js",
        "OrbitControls.js",
        "STLLoader.js",
        "data.js",
        "viewer.js",
    ] {
        assert!(html.contains(&format!("src=\"viewer/{script}\"")));
        assert!(out.join("viewer").join(script).is_file(), "{script}");
    }
    assert!(out.join("viewer/three-LICENSE.txt").is_file());
    let data = data_of(&out);
    let mut kinds = shapes(&data);
    kinds.sort();
    assert_eq!(
        kinds,
        [
            "box", "box", "box", "capsule", "cylinder", "cylinder", "sphere", "sphere"
        ]
    );
    assert_eq!(data["robot"]["meshes"].as_array().unwrap().len(), 0);
    let links = data["robot"]["links"].as_array().unwrap();
    let imu = links.iter().find(|l| l["name"] == "imu").unwrap();
    assert!(imu["visuals"].as_array().unwrap().is_empty());
    let body = links.iter().find(|l| l["name"] == "body").unwrap();
    assert_eq!(body["visuals"][0]["color"][1].as_f64(), Some(0.6));
    assert_eq!(body["visuals"][1]["color"][0].as_f64(), Some(0.9));
    let joints = data["robot"]["joints"].as_array().unwrap();
    let kinds: Vec<&str> = joints.iter().map(|j| j["kind"].as_str().unwrap()).collect();
    assert_eq!(
        kinds,
        ["free", "revolute", "prismatic", "revolute", "prismatic"]
    );
    let motion = &data["motions"][0];
    assert_eq!(motion["frames"].as_u64(), Some(200));
    assert_eq!(motion["tracks"].as_array().unwrap().len(), 2);
    // The root link and both feet, at two times.
    assert_eq!(motion["checks"].as_array().unwrap().len(), 6);
    assert_eq!(motion["tracks"][1]["pushes"].as_array().unwrap().len(), 1);
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn solo12_is_drawn_from_its_meshes_with_their_licence() {
    let robot = RobotSetup::load("solo12").unwrap().viewer().unwrap();
    let motion = joint_sweep(&robot.model, 1.0, 0.01, &[]);
    let out = folder("solo12");
    let files = viewer::write(&out, &robot, &[motion]).unwrap();
    let data = data_of(&out);
    let kinds = shapes(&data);
    // The base, and per leg its hip, upper leg, lower leg and foot.
    assert_eq!(kinds.len(), 17);
    assert!(kinds.iter().all(|k| k == "mesh"));
    let meshes = data["robot"]["meshes"].as_array().unwrap();
    // Each file once: the base, four hips, two upper and two lower legs, the foot.
    assert_eq!(meshes.len(), 10);
    assert!(meshes.iter().any(|m| m["name"] == "solo_12_base.stl"));
    let licence = std::fs::read_to_string(out.join("viewer/meshes-LICENSE-0.txt")).unwrap();
    assert!(licence.contains("BSD 3-Clause License"));
    assert!(
        files.bytes > 1_000_000 && files.bytes < 5_000_000,
        "{}",
        files.bytes
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_missing_visual_mesh_is_listed_and_its_link_drawn_with_its_collision_geometry() {
    let urdf = r#"<robot name="m"><link name="a"><inertial><mass value="1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
        <visual><geometry><mesh filename="package://nowhere/meshes/gone.stl"/></geometry></visual>
        <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
        </link></robot>"#;
    let robot = RobotView::from_urdf(urdf, BaseKind::Floating, Path::new(".")).unwrap();
    assert_eq!(robot.missing_meshes, ["package://nowhere/meshes/gone.stl"]);
    assert_eq!(robot.link_shapes("a"), ["box"]);
}

#[test]
fn a_track_that_does_not_fit_the_robot_is_rejected() {
    let robot = primitives();
    let mut motion = joint_sweep(&robot.model, 1.0, 0.01, &[]);
    motion.tracks.push(TrackView {
        label: "short".into(),
        q: vec![0.0; robot.model.nq() + 1],
        ..TrackView::default()
    });
    let out = folder("rejected");
    let err = viewer::write(&out, &robot, &[motion]).unwrap_err();
    assert!(
        matches!(err, ExperimentError::InvalidOption { ref reason, .. } if reason.contains("short")),
        "{err}"
    );
    let mut motion = joint_sweep(&robot.model, 1.0, 0.01, &[]);
    motion.tracks[0].com = Some(vec![0.0; 5]);
    let err = viewer::write(&out, &robot, &[motion]).unwrap_err();
    assert!(format!("{err}").contains("com"), "{err}");
}
