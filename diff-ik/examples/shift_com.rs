//! Differential IK on a prescribed target: Solo12 stands on its four feet and moves its
//! centre of mass 2 cm forward in 0.5 s (a minimum-jerk profile), the feet planted where they
//! stand. The result is read back through forward kinematics: where the CoM and the feet are.
//!
//! `cargo run -p diff-ik --example shift_com`

use centroidal_dynamics::{CentroidalTarget, KinematicsStatus};
use diff_ik::nalgebra::{UnitQuaternion, Vector3};
use diff_ik::{DiffIk, FootTarget, IkError, IkSettings, StepTargets};

/// `s ↦ 10s³ − 15s⁴ + 6s⁵` and its derivative: from 0 to 1 with zero velocity at both ends.
fn min_jerk(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let value = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let rate = 30.0 * s * s * (1.0 - s) * (1.0 - s);
    (value, rate)
}

fn main() -> Result<(), IkError> {
    let mut ik = DiffIk::solo12(IkSettings::default())?;
    let (dt, mass) = (ik.settings().dt, ik.model().total_mass());
    // Standing, the foot frames 1.6 cm above the ground (the feet's ball radius).
    let (mut q, mut v) = ik.at_rest_on_ground(0.016)?;
    let q_start = q.clone();
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet)?;
    let com_start = ik.centroidal_state(&q, &v)?.com;
    let stance: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();

    // The shift, then 0.2 s holding the end.
    let (shift, duration) = (Vector3::new(0.02, 0.0, 0.0), 0.5);
    let steps = ((duration + 0.2) / dt).round() as usize;
    let mut damped = 0;
    for i in 1..=steps {
        let t = i as f64 * dt;
        let (s, ds) = min_jerk(t / duration);
        let report = ik.step(
            &StepTargets {
                centroidal: CentroidalTarget {
                    time: t,
                    com: com_start + shift * s,
                    linear_momentum: shift * (mass * ds / duration),
                    angular_momentum: Vector3::zeros(),
                },
                base_orientation: UnitQuaternion::identity(),
                base_angular_velocity: Vector3::zeros(),
                feet: &stance,
            },
            &mut q,
            &mut v,
        )?;
        damped += usize::from(report.status == KinematicsStatus::Damped);
    }

    let moved = ik.centroidal_state(&q, &v)?.com - com_start;
    let mut feet_end = [Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet_end)?;
    println!("{steps} steps of {dt} s, {damped} of them damped");
    println!(
        "CoM moved ({:+.2}, {:+.2}, {:+.2}) mm, target (+20, 0, 0) mm",
        moved.x * 1e3,
        moved.y * 1e3,
        moved.z * 1e3
    );
    println!("base moved {:+.2} mm in x", (q[0] - q_start[0]) * 1e3);
    for (name, (end, start)) in ik.foot_names().iter().zip(feet_end.iter().zip(&feet)) {
        println!("{name} moved {:.4} mm", (end - start).norm() * 1e3);
    }
    Ok(())
}
