//! Solo12 standing at the standing pose for 10 s under the controller, in both
//! simulator backends. Invariants: the CoM stays within 1 mm of the reference; the allocated
//! forces sum to the weight `m g`; the forces the simulator applies at the feet are the
//! allocated ones (the controller's torques realise its wrench); after a drop onto the ground
//! and a push the CoM returns within 1 mm.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{BaseWrench, RustSettings, RustSim, Simulator};
use legged_wbc::{ControlStatus, FallDetector, TrackingMetrics, WbcSettings, WholeBodyController};
use nalgebra::Vector3;
use solo12_model::Solo12;

/// What a standing run measured.
struct Standing {
    metrics: TrackingMetrics,
    fell: bool,
    not_ok: usize,
    /// Largest |Σ F_z,allocated − m g| (N).
    weight_error: f64,
    /// Largest per-foot |F_sim − F_allocated| over the last second (N).
    force_mismatch: f64,
    /// Largest |Σ F_z,sim − m g| over the last second (N).
    sim_weight_error: f64,
}

/// Holds the grounded standing pose for `seconds` from `q_start` at rest; optionally a base
/// force `push = (time, force)` for 0.2 s.
fn stand(
    sim: &mut dyn Simulator,
    settings: WbcSettings,
    q_start: &[f64],
    seconds: f64,
    push: Option<(f64, Vector3<f64>)>,
) -> Standing {
    let solo = Solo12::new().unwrap();
    let q_ref = common::standing_on_ground(&solo);
    let mut wbc = WholeBodyController::new(solo.model.clone(), &solo.feet, settings).unwrap();
    let reference = wbc.hold_reference(&q_ref).unwrap();
    sim.set_state(q_start, &[0.0; 18]).unwrap();
    let steps = (seconds / sim.period()).round() as usize;
    let mg = wbc.mass() * 9.81;
    let mut out = Standing {
        metrics: TrackingMetrics::with_series(steps),
        fell: false,
        not_ok: 0,
        weight_error: 0.0,
        force_mismatch: 0.0,
        sim_weight_error: 0.0,
    };
    let detector = FallDetector::default();
    for k in 0..steps {
        let t = sim.time();
        if let Some((at, force)) = push
            && k == (at / sim.period()).round() as usize
        {
            sim.apply_base_wrench(&BaseWrench::force(force, 0.2))
                .unwrap();
        }
        let command = wbc.tick(sim.q(), sim.v(), &reference).unwrap();
        out.metrics.push_command(t, command);
        if command.status != ControlStatus::Ok {
            out.not_ok += 1;
        }
        let allocated: f64 = command.forces.iter().map(|f| f.z).sum();
        out.weight_error = out.weight_error.max((allocated - mg).abs());
        let forces = command.forces.clone();
        sim.set_joint_torques(&command.torques).unwrap();
        sim.step();
        out.fell |= detector
            .check_with_body_contact(sim.q(), sim.body_contact().map(|c| c.link))
            .is_some();
        if k + 1000 >= steps {
            // The forces the simulator applied during this step, against the allocated ones.
            let mut total = 0.0;
            for (contact, f) in sim.contacts().iter().zip(&forces) {
                out.force_mismatch = out.force_mismatch.max((contact.force - f).norm());
                total += contact.force.z;
            }
            out.sim_weight_error = out.sim_weight_error.max((total - mg).abs());
        }
    }
    out
}

fn report(name: &str, backend: &str, s: &Standing) {
    let m = s.metrics.summary();
    println!(
        "{name} [{backend}]: {} ticks, CoM error mean {:.2e} m max {:.2e} m, orientation error mean {:.2e} rad max {:.2e} rad; allocated Σ F_z − m g within {:.1e} N; last 1 s: simulator forces within {:.1e} N of the allocated ones, simulator Σ F_z − m g within {:.1e} N",
        m.ticks,
        m.mean_com_error,
        m.max_com_error,
        m.mean_orientation_error,
        m.max_orientation_error,
        s.weight_error,
        s.force_mismatch,
        s.sim_weight_error
    );
}

fn check_standing(s: &Standing) {
    let m = s.metrics.summary();
    assert!(!s.fell);
    assert_eq!(m.ticks, 10_000);
    assert!(m.max_com_error < 1e-3, "CoM error {}", m.max_com_error);
    // Exactly m g at rest; the soft MuJoCo contact settles by micrometres in the first ticks,
    // and the PD's response to that motion shows in the allocated total (measured 7.5e-3 N).
    assert!(s.weight_error < 1e-2, "Σ F_z − m g = {}", s.weight_error);
    assert_eq!(s.not_ok, 0);
}

/// Largest CoM error from `t0` on (m).
fn worst_after(s: &Standing, t0: f64) -> f64 {
    s.metrics
        .samples()
        .iter()
        .filter(|x| x.time >= t0)
        .map(|x| x.com_error)
        .fold(0.0, f64::max)
}

#[test]
fn standing_ten_seconds_rust() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let s = stand(&mut sim, WbcSettings::solo12().unwrap(), &q0, 10.0, None);
    report("standing 10 s", "rust", &s);
    check_standing(&s);
    assert!(
        s.force_mismatch < 1e-3,
        "simulator forces differ by {}",
        s.force_mismatch
    );
}

#[test]
fn drop_and_push_recover_rust() {
    // The SRDF pose holds the feet ~3 mm above the ground: the robot drops onto it, then a
    // 3 N sideways push acts for 0.2 s. Within 1 s of each the CoM is back within 1 mm.
    let solo = Solo12::new().unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let s = stand(
        &mut sim,
        WbcSettings::solo12().unwrap(),
        solo.standing.as_slice(),
        4.0,
        Some((2.0, Vector3::new(0.0, 3.0, 0.0))),
    );
    report("drop + push", "rust", &s);
    check_drop_and_push(&s, "rust");
}

fn check_drop_and_push(s: &Standing, backend: &str) {
    let drop = s
        .metrics
        .samples()
        .iter()
        .take(1000)
        .map(|x| x.com_error)
        .fold(0.0, f64::max);
    let (settled, push, recovered) = (
        worst_after(s, 1.0).min(f64::INFINITY),
        worst_after(s, 2.0),
        worst_after(s, 3.2),
    );
    let before_push = s
        .metrics
        .samples()
        .iter()
        .filter(|x| (1.0..2.0).contains(&x.time))
        .map(|x| x.com_error)
        .fold(0.0, f64::max);
    let _ = settled;
    println!(
        "drop + push [{backend}]: peak CoM error {drop:.2e} m in the drop, {before_push:.2e} m from 1 s after it; {push:.2e} m peak under the push, {recovered:.2e} m from 1 s after it"
    );
    assert!(!s.fell);
    assert!(push > 1e-3, "the push must move the CoM");
    assert!(before_push < 1e-3, "CoM error {before_push} after the drop");
    assert!(recovered < 1e-3, "CoM error {recovered} after the push");
}

#[test]
fn gravity_compensation_keeps_the_com_on_target() {
    // Without the legs' gravity torques (eq. 5 as printed) the allocated forces are not what
    // reaches the ground and the CoM settles off its reference.
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let without = WbcSettings {
        gravity_compensation: false,
        ..WbcSettings::solo12().unwrap()
    };
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let s = stand(&mut sim, without, &q0, 3.0, None);
    report("standing without gravity compensation", "rust", &s);
    let settled = s.metrics.samples().last().unwrap().com_error;
    println!("without gravity compensation the CoM settles {settled:.2e} m off");
    assert!(
        settled > 1e-3,
        "expected a bias of millimetres, got {settled}"
    );
}

#[cfg(feature = "mujoco")]
mod mujoco {
    use super::*;
    use legged_sim::{MujocoSettings, MujocoSim};

    #[test]
    fn standing_ten_seconds_mujoco() {
        let solo = Solo12::new().unwrap();
        let q0 = common::standing_on_ground(&solo);
        let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
        let s = stand(&mut sim, WbcSettings::solo12().unwrap(), &q0, 10.0, None);
        report("standing 10 s", "mujoco", &s);
        check_standing(&s);
        // MuJoCo's contact is soft: its forces match to the creep of a regularised solver.
        assert!(
            s.force_mismatch < 0.1,
            "simulator forces differ by {}",
            s.force_mismatch
        );
    }

    #[test]
    fn drop_and_push_recover_mujoco() {
        let solo = Solo12::new().unwrap();
        let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
        let s = stand(
            &mut sim,
            WbcSettings::solo12().unwrap(),
            solo.standing.as_slice(),
            4.0,
            Some((2.0, Vector3::new(0.0, 3.0, 0.0))),
        );
        report("drop + push", "mujoco", &s);
        check_drop_and_push(&s, "mujoco");
    }
}
