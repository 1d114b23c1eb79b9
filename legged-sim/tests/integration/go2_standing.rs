//! A quadruped other than Solo12 (Unitree Go2, 16 kg, 12 joints, feet of 0.023 m) in the Rust
//! backend and in the MJCF generator: nothing in the simulator assumes Solo12.
//!
//! Physical invariant: Go2 placed at its SRDF standing pose on flat ground and held by a joint
//! PD comes to rest standing: no body other than the feet touches the ground, the base stays
//! level and drops only by the legs' PD compliance, every foot stays in contact.

use crate::go2;

use legged_sim::mjcf::{foot_geom_name, mjcf};
use legged_sim::{MujocoSettings, RustSettings, RustSim, Simulator, StepStatus};

/// Joint PD gains (N·m/rad, N·m·s/rad) for a robot of Go2's size.
const KP: f64 = 150.0;
const KD: f64 = 3.0;

#[test]
fn go2_stands_for_two_seconds_under_joint_pd() {
    let robot = go2::go2();
    let nv = robot.model.nv();
    let mut sim = RustSim::new(
        robot.model.clone(),
        &robot.feet,
        go2::FOOT_RADIUS,
        RustSettings::default(),
    )
    .unwrap();
    sim.set_state(&robot.standing, &vec![0.0; nv]).unwrap();
    let q_ref = robot.standing.clone();
    let z0 = q_ref[2];
    let steps = (2.0 / sim.period()).round() as usize;
    let mut tau = vec![0.0; nv - 6];
    let (mut lowest, mut tilt, mut max_torque) = (f64::INFINITY, 0.0_f64, 0.0_f64);
    for k in 0..steps {
        for (j, t) in tau.iter_mut().enumerate() {
            *t = KP * (q_ref[7 + j] - sim.q()[7 + j]) - KD * sim.v()[6 + j];
            max_torque = max_torque.max(t.abs());
        }
        sim.set_joint_torques(&tau).unwrap();
        assert_eq!(sim.step(), StepStatus::Ok, "step {k}");
        assert!(
            sim.body_contact().is_none(),
            "body on the ground at step {k}"
        );
        let q = sim.q();
        lowest = lowest.min(q[2]);
        // Roll/pitch from the quaternion's x, y (small angles: 2·qx, 2·qy).
        tilt = tilt.max(2.0 * q[3].hypot(q[4]));
    }
    let contacts = sim.contacts().iter().filter(|c| c.in_contact).count();
    println!(
        "go2 standing 2 s: base z {z0:.4} → min {lowest:.4} m, tilt max {tilt:.2e} rad, max |τ| {max_torque:.1} N·m, {contacts} feet in contact"
    );
    assert_eq!(contacts, 4);
    assert!(z0 - lowest < 0.03, "the base sank {} m", z0 - lowest);
    assert!(tilt < 0.02, "the base tilted {tilt} rad");
    assert!(sim.v()[..6].iter().all(|x| x.abs() < 1e-2), "not at rest");
}

#[test]
fn the_mjcf_of_go2_has_its_feet_joints_and_torque_limits() {
    let robot = go2::go2();
    let xml = mjcf(
        &robot.model,
        &robot.feet,
        go2::FOOT_RADIUS,
        &MujocoSettings::default(),
    )
    .unwrap();
    for &f in &robot.feet {
        let name = foot_geom_name(&robot.model, f);
        let geom = xml
            .lines()
            .find(|l| l.contains(&format!("name=\"{name}\"")))
            .unwrap_or_else(|| panic!("no geom {name}"));
        assert_eq!(
            numbers(attribute(geom, "size")),
            [go2::FOOT_RADIUS],
            "{geom}"
        );
    }
    for name in robot.model.actuated_joint_names() {
        assert!(
            xml.contains(&format!("<joint name=\"{name}\"")),
            "joint {name}"
        );
        let limit = if name.contains("calf") {
            go2::KNEE_TORQUE
        } else {
            go2::HIP_THIGH_TORQUE
        };
        let motor = xml
            .lines()
            .find(|l| l.contains("<motor") && l.contains(&format!("joint=\"{name}\"")))
            .unwrap_or_else(|| panic!("no motor for {name}"));
        assert_eq!(
            numbers(attribute(motor, "ctrlrange")),
            [-limit, limit],
            "{motor}"
        );
    }
}

/// The value of attribute `name` in an XML tag line.
fn attribute<'a>(line: &'a str, name: &str) -> &'a str {
    let key = format!(" {name}=\"");
    let start = line
        .find(&key)
        .unwrap_or_else(|| panic!("no {name} in {line}"))
        + key.len();
    let len = line[start..].find('"').unwrap();
    &line[start..start + len]
}

/// The numbers of a space-separated attribute value.
fn numbers(value: &str) -> Vec<f64> {
    value.split(' ').map(|x| x.parse().unwrap()).collect()
}
