//! The built-in robots load with sane derived quantities; Solo12's robot file keeps every
//! number of the Solo12 preset; a robot file written from scratch loads from disk; the derived
//! quantities are those of the robot ground frame, whatever the base's heading.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use approx::assert_relative_eq;
use solo12_model::nalgebra::Vector3;
use solo12_model::{BUILTIN_ROBOTS, Data, Robot, Solo12, forward_kinematics, solo12};

/// The checks every quadruped passes: four distinct feet in the FL, FR, HL, HR quadrants of
/// the robot frame, resting on the ground, reach balls that hold the standing feet.
fn check_quadruped(robot: &Robot) {
    assert_eq!(robot.feet.len(), 4);
    assert_eq!(robot.foot_names.len(), 4);
    let footholds = robot.nominal_footholds();
    let signs = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
    for (f, (sx, sy)) in footholds.iter().zip(signs) {
        assert!(f.x * sx > 0.05 && f.y * sy > 0.05, "{f} in its quadrant");
        assert!(f.z.abs() < 1e-9, "{f} on the ground");
    }
    let com = Vector3::new(0.0, 0.0, robot.standing_com_height());
    for (f, hip) in footholds.iter().zip(robot.hip_offsets()) {
        let reach = (f - (com + hip)).norm();
        assert!(
            reach < robot.max_leg_length(),
            "{}: standing foot {reach} m from its hip, within {}",
            robot.name,
            robot.max_leg_length()
        );
    }
    assert!(robot.max_leg_length() < robot.stretched_leg_length() + robot.foot_radius());
    let footholds = robot.footholds().unwrap();
    assert_eq!(footholds.swing_order(), &[0, 3, 1, 2]);
    let gains = robot.controller_gains();
    assert_relative_eq!(gains.com_frequency, 20.0);
    assert!(robot.max_joint_rate().is_some());
}

#[test]
fn solo12_keeps_the_preset_numbers() {
    let robot = Robot::solo12().unwrap();
    check_quadruped(&robot);
    let preset = Solo12::new().unwrap();
    assert_eq!(robot.model, preset.model);
    assert_eq!(robot.feet, preset.feet.to_vec());
    assert_eq!(robot.standing, preset.standing);
    assert_eq!(robot.foot_names, solo12::FOOT_FRAMES);
    assert_eq!(robot.foot_radius(), solo12::FOOT_RADIUS);
    assert_relative_eq!(robot.mass(), 2.50000279, epsilon = 1e-9);
    let model = &robot.model;
    for (k, name) in solo12::JOINT_NAMES.iter().enumerate() {
        let range = solo12::JOINT_RANGES[k % 3];
        assert_eq!(model.effort_limit()[6 + k], solo12::TORQUE_LIMIT, "{name}");
        assert_eq!(model.lower_position_limit()[7 + k], -range, "{name}");
        assert_eq!(model.upper_position_limit()[7 + k], range, "{name}");
    }
    // momentumopt's kinematic constraint.
    assert_eq!(robot.max_leg_length(), 0.26);
    assert_eq!(robot.hip_offsets()[3], Vector3::new(-0.2, -0.142, 0.0));
}

#[test]
fn solo12_gaits_gains_and_footholds_are_todays() {
    let robot = Robot::solo12().unwrap();
    let walk = robot.walk_settings();
    let expected = [0.06, 0.05, 0.1, 0.25, 0.1, 0.2125, 0.5, 0.01];
    let got = [
        walk.step_length,
        walk.swing_height,
        walk.stance_duration,
        walk.swing_duration,
        walk.final_stance,
        walk.com_height,
        walk.friction,
        walk.dt,
    ];
    assert_eq!(got, expected);
    let jump = robot.jump_settings();
    let expected = [0.1, 0.2, 0.8, 1.0, 0.05, 0.2125, 0.5, 0.01];
    let got = [
        jump.distance,
        jump.flight_duration,
        jump.ground_duration,
        jump.final_stance,
        jump.swing_height,
        jump.com_height,
        jump.friction,
        jump.dt,
    ];
    assert_eq!(got, expected);
    let g = robot.controller_gains();
    assert_eq!(
        [
            g.com_damping,
            g.base_damping,
            g.swing_stiffness,
            g.swing_damping,
            g.stance_damping,
            g.safe_damping
        ],
        [40.0, 30.0, 300.0, 6.0, 1.0, 0.05]
    );
    assert_eq!(g.base_stiffness, [10.0, 20.0, 20.0]);
    assert_eq!(robot.max_joint_rate(), Some(25.0));
    assert_eq!(robot.body_link_radius(), 0.02);
    assert_eq!(robot.ground_friction(), 0.8);
    let footholds = robot.footholds().unwrap();
    let reference = centroidal_dynamics::gait::solo12::footholds();
    assert_eq!(footholds.names(), reference.names());
    assert_eq!(footholds.swing_order(), reference.swing_order());
    for (a, b) in footholds.positions().iter().zip(reference.positions()) {
        assert!((a - b).norm() < 1e-6, "{a} against {b}");
    }
}

#[test]
fn solo12_derived_reach_is_near_momentumopts() {
    let toml = solo12::ROBOT_FILE.replace("hip_offset = [0.2, 0.142]\nmax_leg_length = 0.26", "");
    let robot = Robot::from_parts(&toml, solo12::URDF, solo12::SRDF).unwrap();
    check_quadruped(&robot);
    let stretched = robot.stretched_leg_length();
    assert!((stretched - 0.3232).abs() < 1e-4, "{stretched}");
    // The standing margin of momentumopt's reach (1.18) on the derived hip points, within the
    // stretched leg; 10 % longer than momentumopt's 0.26, whose ball centres sit at the CoM's
    // height rather than at the hip joints.
    let reach = robot.max_leg_length();
    assert!(reach < 0.95 * stretched + 0.016, "{reach}");
    assert!((reach - 0.26).abs() < 0.03, "{reach}");
    let hip = robot.hip_offsets()[0];
    assert!((hip.x - 0.1946).abs() < 1e-6, "{hip}");
    assert!(hip.y > 0.09 && hip.y < 0.142, "{hip}");
    assert_eq!(robot.file.reach.hip_offset, None);
    assert_eq!(
        robot.file.reach.max_leg_length,
        Some(robot.max_leg_length())
    );
}

#[test]
fn go2_loads() {
    let robot = Robot::builtin("go2").unwrap();
    check_quadruped(&robot);
    assert_eq!(
        robot.foot_names,
        ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
    );
    assert!(
        robot.mass() > 15.0 && robot.mass() < 16.5,
        "{}",
        robot.mass()
    );
    let h = robot.standing_com_height();
    assert!(h > 0.25 && h < 0.4, "{h}");
    let model = &robot.model;
    for joint in ["FL_hip_joint", "RR_thigh_joint"] {
        let v = model.joints()[model.joint_index(joint).unwrap()].idx_v;
        assert_eq!(model.effort_limit()[v], 23.7, "{joint}");
    }
    for joint in [
        "FL_calf_joint",
        "FR_calf_joint",
        "RL_calf_joint",
        "RR_calf_joint",
    ] {
        let v = model.joints()[model.joint_index(joint).unwrap()].idx_v;
        assert_eq!(model.effort_limit()[v], 45.43, "{joint}");
    }
    // The URDF's real ranges stay.
    let knee = &model.joints()[model.joint_index("FL_calf_joint").unwrap()];
    assert_eq!(model.upper_position_limit()[knee.idx_q], -0.83776);
    assert_eq!(robot.walk_settings().com_height, h);
}

fn check_anymal(robot: &Robot) {
    check_quadruped(robot);
    assert_eq!(
        robot.foot_names,
        ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"]
    );
    assert!(
        robot.mass() > 50.0 && robot.mass() < 53.0,
        "{}",
        robot.mass()
    );
    let h = robot.standing_com_height();
    assert!(h > 0.4 && h < 0.6, "{h}");
    assert!(
        robot
            .model
            .effort_limit()
            .iter()
            .skip(6)
            .all(|&e| e == 80.0)
    );
}

#[test]
fn anymal_c_loads() {
    check_anymal(&Robot::builtin("anymal_c").unwrap());
}

#[test]
fn every_builtin_name_is_listed() {
    for name in BUILTIN_ROBOTS {
        match Robot::builtin(name) {
            Ok(robot) => assert_eq!(robot.name, name),
            // ANYmal C: see `anymal_c_loads`.
            Err(solo12_model::ModelError::InvalidInertia { .. }) => assert_eq!(name, "anymal_c"),
            Err(e) => panic!("{name}: {e}"),
        }
    }
}

#[test]
fn a_robot_file_written_from_scratch_loads_from_disk() {
    let dir = std::env::temp_dir().join(format!("robot-file-scratch-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("description")).unwrap();
    std::fs::write(dir.join("description/robot.urdf"), solo12::URDF).unwrap();
    std::fs::write(dir.join("description/robot.srdf"), solo12::SRDF).unwrap();
    let toml = "name = \"scratch\"\nurdf = \"description/robot.urdf\"\n\
                srdf = \"description/robot.srdf\"\n[feet]\nradius = 0.016\n";
    std::fs::write(dir.join("scratch.toml"), toml).unwrap();
    let loaded = Robot::from_file(&dir.join("scratch.toml"));
    std::fs::remove_dir_all(&dir).unwrap();
    let robot = loaded.unwrap();
    check_quadruped(&robot);
    // The feet come from the SRDF's end effectors, sorted FL, FR, HL, HR.
    assert_eq!(robot.foot_names, solo12::FOOT_FRAMES);
    // Every robot-dependent default is filled in.
    let h = robot.standing_com_height();
    assert_eq!(robot.file.walk.com_height, Some(h));
    assert_eq!(robot.file.jump.com_height, Some(h));
    let i = robot.standing_inertia();
    let g = robot.controller_gains();
    assert_relative_eq!(g.base_stiffness[1], i.y * 400.0, max_relative = 1e-12);
    assert_relative_eq!(
        g.swing_stiffness,
        120.0 * robot.mass(),
        max_relative = 1e-12
    );
    assert_eq!(robot.file.controller.com_damping, Some(40.0));
    // The URDF's placeholder limits stay when the file gives none.
    assert_eq!(robot.model.effort_limit()[6], 1000.0);
    assert_eq!(robot.max_joint_rate(), Some(1000.0));
    assert_eq!(robot.body_link_radius(), 0.016);
}

#[test]
fn standing_com_height_rests_the_lowest_foot_ball_on_the_ground() {
    let robot = Robot::solo12().unwrap();
    let mut data = Data::new(&robot.model);
    let kin = forward_kinematics(&robot.model, &mut data, robot.standing.as_slice()).unwrap();
    let foot_z = kin.frame_placement(robot.feet[0]).unwrap().translation.z;
    // The SRDF's base height 0.235 puts the foot frames 0.0191 m up and the CoM 0.21247 m up.
    assert_relative_eq!(
        robot.standing_com_height(),
        0.21247 - (foot_z - 0.016),
        epsilon = 1e-5
    );
}

#[test]
fn derived_quantities_do_not_depend_on_the_base_heading() {
    let robot = Robot::solo12().unwrap();
    // Yaw 90° about z, and the base moved: the robot frame turns and moves with it.
    let (s, c) = std::f64::consts::FRAC_PI_4.sin_cos();
    let turned = solo12::SRDF.replace(
        "value=\"0. 0. 0.235 0. 0. 0. 1.\"",
        &format!("value=\"1.0 -2.0 0.235 0. 0. {s} {c}\""),
    );
    assert_ne!(turned, solo12::SRDF);
    let other = Robot::from_parts(solo12::ROBOT_FILE, solo12::URDF, &turned).unwrap();
    for (a, b) in other
        .nominal_footholds()
        .iter()
        .zip(robot.nominal_footholds())
    {
        assert!((a - b).norm() < 1e-12, "{a} against {b}");
    }
    assert_relative_eq!(
        other.standing_com_height(),
        robot.standing_com_height(),
        epsilon = 1e-12
    );
    let diff = other.standing_inertia() - robot.standing_inertia();
    assert!(diff.norm() < 1e-12, "{diff}");
}
