//! Invariant: the controller holds a quadruped other than Solo12 — Unitree Go2 (16 kg, feet of
//! 0.023 m, 23.7 / 45.43 N·m) — at its SRDF standing pose in the simulator with the default,
//! robot-independent gains: dropped from 1 cm above the ground it lands, stands 2 s without a
//! fall or a body on the ground, and settles with the CoM on its reference and the allocated
//! forces carrying the weight.

use crate::go2;

use legged_sim::{RustSettings, RustSim, Simulator};
use legged_wbc::{ControlStatus, FallDetector, TrackingMetrics, WbcSettings, WholeBodyController};

#[test]
fn go2_stands_for_two_seconds_under_the_controller() {
    let robot = go2::go2();
    let nv = robot.model.nv();
    let settings = WbcSettings {
        contact_offset: go2::FOOT_RADIUS,
        ..WbcSettings::default()
    };
    let mut wbc = WholeBodyController::with_nominal(
        robot.model.clone(),
        &robot.feet,
        &robot.standing,
        settings,
    )
    .unwrap();
    let mut sim = RustSim::new(
        robot.model.clone(),
        &robot.feet,
        go2::FOOT_RADIUS,
        RustSettings::default(),
    )
    .unwrap();
    let mut start = robot.standing.clone();
    start[2] += 0.01;
    sim.set_state(&start, &vec![0.0; nv]).unwrap();
    let reference = wbc.hold_reference(&robot.standing).unwrap();
    let mg = wbc.mass() * 9.81;
    let steps = (2.0 / sim.period()).round() as usize;
    let mut metrics = TrackingMetrics::with_series(steps);
    let detector = FallDetector::default();
    let (mut weight_error, mut max_torque) = (0.0_f64, 0.0_f64);
    for k in 0..steps {
        let t = sim.time();
        let command = wbc.tick(sim.q(), sim.v(), &reference).unwrap();
        assert_eq!(command.status, ControlStatus::Ok, "tick {k}");
        metrics.push_command(t, command);
        if k >= steps / 2 {
            let allocated: f64 = command.forces.iter().map(|f| f.z).sum();
            weight_error = weight_error.max((allocated - mg).abs());
        }
        max_torque = command
            .torques
            .iter()
            .fold(max_torque, |m, x| m.max(x.abs()));
        sim.set_joint_torques(&command.torques).unwrap();
        sim.step();
        let fall = detector.check_with_body_contact(sim.q(), sim.body_contact().map(|c| c.link));
        assert!(fall.is_none(), "fell at step {k}: {fall:?}");
    }
    let m = metrics.summary();
    let settled = metrics
        .samples()
        .iter()
        .filter(|x| x.time >= 1.0)
        .map(|x| x.com_error)
        .fold(0.0, f64::max);
    println!(
        "go2 drop of 1 cm and standing 2 s [rust]: mass {:.2} kg, Kc {:.0} N/m, Kb {:.1?} N·m/rad; CoM error max {:.2e} m, {settled:.2e} m from 1 s on; orientation error max {:.2e} rad; last 1 s allocated Σ F_z − m g within {weight_error:.1e} N; max |τ| {max_torque:.1} N·m",
        wbc.mass(),
        wbc.com_stiffness().x,
        wbc.base_stiffness().as_slice(),
        m.max_com_error,
        m.max_orientation_error,
    );
    assert!(m.max_com_error < 2e-2, "CoM error {}", m.max_com_error);
    assert!(settled < 1e-3, "CoM error {settled} from 1 s on");
    assert!(m.max_orientation_error < 2e-2);
    assert!(weight_error < 1e-2 * mg, "Σ F_z − m g = {weight_error}");
    assert!(sim.contacts().iter().all(|c| c.in_contact));
}
