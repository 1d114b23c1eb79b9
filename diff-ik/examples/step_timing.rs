//! Minimum-over-batches timing of one `DiffIk::step` on Solo12 (robust to a loaded machine,
//! unlike a mean): `cargo run --release -p diff-ik --example step_timing`.
#![allow(missing_docs, clippy::unwrap_used)]
use centroidal_dynamics::CentroidalTarget;
use diff_ik::{DiffIk, FootTarget, IkSettings, StepTargets};
use nalgebra::{UnitQuaternion, Vector3};
use std::time::Instant;
fn main() {
    let mut ik = DiffIk::solo12(IkSettings::default()).unwrap();
    let q0 = ik.default_posture().to_vec();
    let v0 = vec![0.0; 18];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet).unwrap();
    let com = ik.centroidal_state(&q0, &v0).unwrap().com;
    let t: Vec<FootTarget> = feet.iter().map(|p| FootTarget::stance(*p)).collect();
    let st = StepTargets {
        centroidal: CentroidalTarget {
            time: 0.01,
            com: com + Vector3::new(0.001, 0.0, 0.0),
            linear_momentum: Vector3::new(0.25, 0.0, 0.0),
            angular_momentum: Vector3::zeros(),
        },
        base_orientation: UnitQuaternion::identity(),
        base_angular_velocity: Vector3::zeros(),
        feet: &t,
    };
    let (mut q, mut v) = (q0.clone(), v0.clone());
    let model = ik.model().clone();
    let mut data = solo12_model::Data::new(&model);
    let mut best = [f64::MAX; 2];
    for _ in 0..400 {
        let n = 200;
        let s = Instant::now();
        for _ in 0..n {
            q.copy_from_slice(&q0);
            v.copy_from_slice(&v0);
            std::hint::black_box(ik.step(&st, &mut q, &mut v).unwrap());
        }
        best[0] = best[0].min(s.elapsed().as_secs_f64() / n as f64);
        let s = Instant::now();
        for _ in 0..n {
            std::hint::black_box(solo12_model::ccrba(&model, &mut data, &q0, &v0).unwrap());
        }
        best[1] = best[1].min(s.elapsed().as_secs_f64() / n as f64);
    }
    println!(
        "min over batches: step {:.2} us, ccrba alone {:.2} us",
        best[0] * 1e6,
        best[1] * 1e6
    );
}
