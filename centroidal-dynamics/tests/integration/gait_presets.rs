//! Invariant: the Solo12 preset holds the settings of the paper's Solo12 experiments (the
//! defaults are that preset), and the generators take any robot's footholds and CoM height:
//! nothing in them assumes Solo12.

use centroidal_dynamics::Footholds;
use centroidal_dynamics::gait::{GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings, solo12};
use centroidal_dynamics::nalgebra::Vector3;

#[test]
fn the_solo12_preset_holds_the_papers_settings_and_is_the_default() {
    let w = solo12::walk_settings();
    let walk = [
        w.step_length,
        w.swing_height,
        w.stance_duration,
        w.swing_duration,
        w.final_stance,
        w.com_height,
        w.friction,
        w.dt,
    ];
    assert_eq!(walk, [0.06, 0.05, 0.1, 0.25, 0.1, 0.2125, 0.5, 0.01]);
    let j = solo12::jump_settings();
    let jump = [
        j.distance,
        j.flight_duration,
        j.ground_duration,
        j.final_stance,
        j.swing_height,
        j.com_height,
        j.friction,
        j.dt,
    ];
    assert_eq!(jump, [0.1, 0.2, 0.8, 1.0, 0.05, 0.2125, 0.5, 0.01]);
    assert_eq!(WalkSettings::default(), w);
    assert_eq!(JumpSettings::default(), j);
    let f = solo12::footholds();
    assert_eq!(f.names(), solo12::FOOT_NAMES);
    assert_eq!(f.positions()[3], Vector3::new(-0.1946, -0.16891, 0.0));
    assert_eq!(f.swing_order(), [0, 3, 1, 2]);
    assert_eq!(solo12::FOOT_RADIUS, 0.016);
}

/// Go2-sized footholds (feet named as in its URDF) and its CoM height.
fn go2_footholds() -> Footholds {
    let names = ["FL_foot", "FR_foot", "RL_foot", "RR_foot"];
    let (x, y) = (0.19, 0.14);
    let positions = vec![
        Vector3::new(x, y, 0.0),
        Vector3::new(x, -y, 0.0),
        Vector3::new(-x, y, 0.0),
        Vector3::new(-x, -y, 0.0),
    ];
    Footholds::new(names.iter().map(|n| (*n).to_owned()).collect(), positions)
        .unwrap()
        .with_swing_order(&["FL_foot", "RR_foot", "FR_foot", "RL_foot"])
        .unwrap()
}

#[test]
fn another_robots_walk_and_jump_use_its_footholds_and_com_height() {
    let com_height = 0.27;
    let settings = WalkSettings {
        com_height,
        step_length: 0.1,
        ..WalkSettings::default()
    };
    let plan = StaticWalk::new(settings, go2_footholds())
        .unwrap()
        .plan(&GroundPose::origin(), &[0.0, 0.0])
        .unwrap();
    assert_eq!(plan.com_start(), Vector3::new(0.0, 0.0, com_height));
    assert!((plan.com_goal() - Vector3::new(0.2, 0.0, com_height)).norm() < 1e-12);
    let names: Vec<_> = plan
        .contacts()
        .effectors()
        .iter()
        .map(|e| e.name())
        .collect();
    assert_eq!(names, ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]);
    let jumps = JumpSettings {
        com_height,
        ..JumpSettings::default()
    };
    let plan = Jump::new(jumps, go2_footholds())
        .unwrap()
        .plan(&GroundPose::origin(), &[0.0])
        .unwrap();
    assert_eq!(plan.com_start().z, com_height);
}
