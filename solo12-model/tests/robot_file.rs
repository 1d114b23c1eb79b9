//! A bad robot file is a typed error that names the field: each case below breaks one thing in
//! an otherwise valid file for Solo12's URDF and SRDF, and checks the variant and that the
//! message names the field.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use solo12_model::{ModelError, Robot, solo12};

/// A valid robot file for Solo12's URDF and SRDF, with `extra` appended to its top level and
/// `[feet]` given by `feet`.
fn file(feet: &str, extra: &str) -> String {
    format!(
        "name = \"test\"\nurdf = \"solo12.urdf\"\nsrdf = \"solo.srdf\"\n{extra}\n[feet]\n{feet}\n"
    )
}

const FEET: &str = "frames = [\"FL_FOOT\", \"FR_FOOT\", \"HL_FOOT\", \"HR_FOOT\"]\nradius = 0.016";

fn load(toml: &str) -> Result<Robot, ModelError> {
    Robot::from_parts(toml, solo12::URDF, solo12::SRDF)
}

/// Loads `toml`, which must fail; returns the error and checks that its message names `field`.
fn error_naming(toml: &str, field: &str) -> ModelError {
    let e = load(toml).expect_err("the file is refused");
    assert!(
        e.to_string().contains(field),
        "the message `{e}` names `{field}`"
    );
    e
}

/// `[limits]` with `body` after the feet.
fn with_limits(body: &str) -> String {
    format!("{}\n[limits]\n{body}\n", file(FEET, ""))
}

#[test]
fn the_valid_file_loads() {
    let robot = load(&file(FEET, "")).unwrap();
    assert_eq!(robot.foot_names, solo12::FOOT_FRAMES);
}

#[test]
fn missing_foot_frame() {
    let feet = "frames = [\"FL_FOOT\", \"FR_FOOT\", \"HL_FOOT\", \"XX_FOOT\"]\nradius = 0.016";
    let e = error_naming(&file(feet, ""), "feet.frames");
    assert!(matches!(e, ModelError::UnknownName { ref name, .. } if name == "XX_FOOT"));
}

#[test]
fn foot_that_is_not_a_leaf() {
    let feet = "frames = [\"FL_UPPER_LEG\", \"FR_FOOT\", \"HL_FOOT\", \"HR_FOOT\"]\nradius = 0.016";
    let e = error_naming(&file(feet, ""), "feet.frames");
    assert!(matches!(e, ModelError::RobotFile { ref reason, .. } if reason.contains("FL_KFE")));
}

#[test]
fn fewer_than_four_feet() {
    let feet = "frames = [\"FL_FOOT\", \"FR_FOOT\", \"HL_FOOT\"]\nradius = 0.016";
    let e = error_naming(&file(feet, ""), "feet.frames");
    assert!(matches!(
        e,
        ModelError::DimensionMismatch {
            expected: 4,
            actual: 3,
            ..
        }
    ));
}

#[test]
fn more_than_four_feet() {
    let feet = "frames = [\"FL_FOOT\", \"FR_FOOT\", \"HL_FOOT\", \"HR_FOOT\", \"HR_FOOT\"]\nradius = 0.016";
    let e = error_naming(&file(feet, ""), "feet.frames");
    assert!(matches!(
        e,
        ModelError::DimensionMismatch {
            expected: 4,
            actual: 5,
            ..
        }
    ));
}

#[test]
fn a_foot_named_twice() {
    let feet = "frames = [\"FL_FOOT\", \"FR_FOOT\", \"HL_FOOT\", \"FL_FOOT\"]\nradius = 0.016";
    let e = error_naming(&file(feet, ""), "feet.frames");
    assert!(matches!(e, ModelError::RobotFile { .. }));
}

#[test]
fn feet_from_an_srdf_without_end_effectors() {
    let srdf = solo12::SRDF.replace("<end_effector", "<not_an_end_effector");
    let e =
        Robot::from_parts(&file("radius = 0.016", ""), solo12::URDF, &srdf).expect_err("no feet");
    assert!(e.to_string().contains("SRDF end_effector"), "{e}");
    assert!(matches!(
        e,
        ModelError::DimensionMismatch {
            expected: 4,
            actual: 0,
            ..
        }
    ));
}

#[test]
fn negative_radius() {
    let feet = FEET.replace("0.016", "-0.016");
    let e = error_naming(&file(&feet, ""), "feet.radius");
    assert!(matches!(e, ModelError::OutOfRange { value, .. } if value == -0.016));
}

#[test]
fn zero_radius() {
    let feet = FEET.replace("0.016", "0.0");
    let e = error_naming(&file(&feet, ""), "feet.radius");
    assert!(matches!(e, ModelError::OutOfRange { ref valid, .. } if valid == "> 0"));
}

#[test]
fn non_finite_radius() {
    let feet = FEET.replace("0.016", "nan");
    let e = error_naming(&file(&feet, ""), "feet.radius");
    assert!(matches!(e, ModelError::NonFinite { index: 0, .. }));
}

#[test]
fn missing_radius() {
    let feet = "frames = [\"FL_FOOT\", \"FR_FOOT\", \"HL_FOOT\", \"HR_FOOT\"]";
    let e = error_naming(&file(feet, ""), "radius");
    assert!(matches!(e, ModelError::RobotFile { .. }));
}

#[test]
fn unknown_field() {
    let e = error_naming(&file(FEET, "colour = \"blue\""), "colour");
    assert!(matches!(e, ModelError::RobotFile { .. }));
}

#[test]
fn unknown_field_in_a_section() {
    let toml = format!("{}\n[controller]\ncom_stiffness = 3.0\n", file(FEET, ""));
    let e = error_naming(&toml, "com_stiffness");
    assert!(matches!(e, ModelError::RobotFile { .. }));
}

#[test]
fn zero_torque_limit() {
    let e = error_naming(&with_limits("torque = 0.0"), "limits.torque");
    assert!(matches!(e, ModelError::OutOfRange { value, .. } if value == 0.0));
}

#[test]
fn negative_torque_override() {
    let e = error_naming(
        &with_limits("torque_overrides = { FL_KFE = -1.0 }"),
        "limits.torque_overrides.FL_KFE",
    );
    assert!(matches!(e, ModelError::OutOfRange { value, .. } if value == -1.0));
}

#[test]
fn infinite_torque_limit() {
    let e = error_naming(&with_limits("torque = inf"), "limits.torque");
    assert!(matches!(e, ModelError::NonFinite { .. }));
}

#[test]
fn unknown_joint_in_torque_overrides() {
    let e = error_naming(
        &with_limits("torque_overrides = { FL_KNEE = 3.0 }"),
        "limits.torque_overrides",
    );
    assert!(matches!(e, ModelError::UnknownName { ref name, .. } if name == "FL_KNEE"));
}

#[test]
fn unknown_joint_in_ranges() {
    let e = error_naming(
        &with_limits("ranges = { FL_KNEE = [-1.0, 1.0] }"),
        "limits.ranges",
    );
    assert!(matches!(e, ModelError::UnknownName { ref name, .. } if name == "FL_KNEE"));
}

#[test]
fn unknown_suffix_in_ranges_by_suffix() {
    let e = error_naming(
        &with_limits("ranges_by_suffix = { KNEE = [-1.0, 1.0] }"),
        "limits.ranges_by_suffix",
    );
    assert!(matches!(e, ModelError::UnknownName { ref name, .. } if name == "KNEE"));
}

#[test]
fn inverted_range() {
    let e = error_naming(
        &with_limits("ranges = { FL_HAA = [1.0, -1.0] }"),
        "limits.ranges.FL_HAA",
    );
    assert!(matches!(e, ModelError::OutOfRange { value, .. } if value == 1.0));
}

#[test]
fn non_finite_range() {
    let e = error_naming(
        &with_limits("ranges = { FL_HAA = [-1.0, nan] }"),
        "limits.ranges.FL_HAA",
    );
    assert!(matches!(e, ModelError::NonFinite { index: 1, .. }));
}

#[test]
fn standing_state_missing_from_the_srdf() {
    let e = error_naming(
        &file(FEET, "standing_state = \"sitting\""),
        "standing_state",
    );
    assert!(matches!(e, ModelError::UnknownName { ref name, .. } if name == "sitting"));
}

#[test]
fn zero_friction() {
    let toml = format!("{}\n[contact]\nfriction = 0.0\n", file(FEET, ""));
    let e = error_naming(&toml, "contact.friction");
    assert!(matches!(e, ModelError::OutOfRange { .. }));
}

#[test]
fn leg_extension_beyond_one() {
    let toml = format!("{}\n[reach]\nleg_extension = 1.5\n", file(FEET, ""));
    let e = error_naming(&toml, "reach.leg_extension");
    assert!(matches!(e, ModelError::OutOfRange { ref valid, .. } if valid == "(0, 1]"));
}

#[test]
fn reach_that_misses_the_standing_feet() {
    let toml = format!("{}\n[reach]\nmax_leg_length = 0.2\n", file(FEET, ""));
    let e = error_naming(&toml, "reach.max_leg_length");
    assert!(matches!(e, ModelError::OutOfRange { value, .. } if value == 0.2));
    assert!(e.to_string().contains("FL_FOOT"), "{e}");
}

#[test]
fn negative_hip_offset() {
    let toml = format!("{}\n[reach]\nhip_offset = [0.2, -0.1]\n", file(FEET, ""));
    let e = error_naming(&toml, "reach.hip_offset");
    assert!(matches!(e, ModelError::OutOfRange { .. }));
}

#[test]
fn non_finite_gain() {
    let toml = format!("{}\n[controller]\nswing_stiffness = inf\n", file(FEET, ""));
    let e = error_naming(&toml, "controller.swing_stiffness");
    assert!(matches!(e, ModelError::NonFinite { .. }));
}

#[test]
fn zero_joint_rate() {
    let toml = format!("{}\n[ik]\nmax_joint_rate = 0.0\n", file(FEET, ""));
    let e = error_naming(&toml, "ik.max_joint_rate");
    assert!(matches!(e, ModelError::OutOfRange { .. }));
}

#[test]
fn negative_link_radius() {
    let toml = format!("{}\n[body]\nlink_radius = -0.02\n", file(FEET, ""));
    let e = error_naming(&toml, "body.link_radius");
    assert!(matches!(e, ModelError::OutOfRange { .. }));
}

#[test]
fn walk_step_the_gait_generator_refuses() {
    let toml = format!("{}\n[walk]\nstep_length = 0.5\n", file(FEET, ""));
    let e = error_naming(&toml, "walk.step_length");
    assert!(matches!(e, ModelError::OutOfRange { value, .. } if value == 0.5));
}

#[test]
fn non_finite_jump_distance() {
    let toml = format!("{}\n[jump]\ndistance = nan\n", file(FEET, ""));
    let e = error_naming(&toml, "jump.distance");
    assert!(matches!(e, ModelError::NonFinite { .. }));
}

#[test]
fn two_beat_strides_the_gait_generator_refuses() {
    for (section, value) in [("trot", "0.5"), ("pace", "-0.1"), ("bound", "0.31")] {
        let toml = format!("{}\n[{section}]\nstride_length = {value}\n", file(FEET, ""));
        let e = error_naming(&toml, &format!("{section}.stride_length"));
        assert!(matches!(e, ModelError::OutOfRange { .. }), "{section}: {e}");
    }
}

#[test]
fn non_finite_trot_swing() {
    let toml = format!("{}\n[trot]\nswing_duration = inf\n", file(FEET, ""));
    let e = error_naming(&toml, "trot.swing_duration");
    assert!(matches!(e, ModelError::NonFinite { .. }));
}

#[test]
fn unknown_builtin_robot() {
    let e = Robot::builtin("spot").expect_err("not built in");
    assert!(e.to_string().contains("built-in robot"), "{e}");
    assert!(matches!(e, ModelError::UnknownName { ref name, .. } if name == "spot"));
}

#[test]
fn robot_file_naming_a_missing_urdf() {
    let dir = std::env::temp_dir().join(format!("robot-file-missing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("robot.toml");
    std::fs::write(&path, file(FEET, "")).unwrap();
    let e = Robot::from_file(&path).expect_err("no URDF beside the file");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(matches!(e, ModelError::RobotFile { ref field, .. } if field == "urdf"));
    assert!(e.to_string().contains("urdf"), "{e}");
}
