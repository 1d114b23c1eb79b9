//! Runs `N` control ticks (or allocations) at fixed Solo12 states, for instruction counts that
//! do not depend on the machine's load:
//!
//! ```sh
//! cargo bench -p legged-wbc --bench instructions -- tick 3 1000     # runs it once
//! bin=$(cargo bench -p legged-wbc --bench instructions --no-run --message-format=json \
//!     | grep -o '"executable":"[^"]*instructions[^"]*"' | cut -d'"' -f4)
//! for n in 0 1000; do valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     "$bin" tick 3 $n; done   # (I(1000) − I(0)) / 1000
//! ```
//!
//! Arguments: `tick|dense|dense_relaxed|clarabel`, the number of feet in contact (3 or 4), `N`,
//! and the scale of the offsets between state and reference (1: an infeasible wrench; 0.1: a
//! feasible one). Arguments starting with `--` (the `--bench` cargo passes) are ignored.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;

use legged_wbc::{AllocationSettings, ClarabelAllocation, ForceAllocation, WholeBodyController};
use nalgebra::{UnitQuaternion, Vector3, Vector6};
use solo12_model::{Solo12, integrate};

fn main() {
    let args: Vec<String> = std::env::args().filter(|a| !a.starts_with("--")).collect();
    let what = args.get(1).map_or("tick", String::as_str).to_owned();
    let feet: usize = args.get(2).map_or(4, |s| s.parse().unwrap());
    let n: usize = args.get(3).map_or(1000, |s| s.parse().unwrap());
    // Scale of the state's and the reference's offsets: 1 gives an infeasible wrench (the
    // relaxed stage runs too), 0.1 a feasible one.
    let scale: f64 = args.get(4).map_or(1.0, |s| s.parse().unwrap());
    let solo = Solo12::new().unwrap();
    let mut wbc = WholeBodyController::solo12().unwrap();
    // A state near the standing pose, moving, and a reference a little away from it.
    let q0 = solo.standing.as_slice().to_vec();
    let dq: Vec<f64> = (0..18)
        .map(|k| scale * 0.003 * ((k * 7 % 11) as f64 - 5.0))
        .collect();
    let mut q = vec![0.0; 19];
    integrate(&solo.model, &q0, &dq, &mut q).unwrap();
    let v: Vec<f64> = (0..18)
        .map(|k| scale * 0.02 * ((k * 5 % 9) as f64 - 4.0))
        .collect();
    let mut reference = wbc.hold_reference(&q0).unwrap();
    reference.com += Vector3::new(0.01, -0.005, 0.002) * scale;
    reference.base_orientation =
        UnitQuaternion::from_euler_angles(0.01 * scale, -0.02 * scale, 0.03 * scale);
    for (i, f) in reference.feet.iter_mut().enumerate() {
        f.in_contact = i >= 4 - feet;
        f.velocity = Vector3::new(0.1, 0.0, 0.05);
    }
    let c = wbc.tick(&q, &v, &reference).unwrap().clone();
    let w: Vector6<f64> = c.desired_wrench.to_vector();
    let levers: Vec<Vector3<f64>> = c
        .feet
        .iter()
        .map(|p| p - Vector3::new(0.0, 0.0, 0.016) - c.com)
        .collect();
    let contact: Vec<bool> = reference.feet.iter().map(|f| f.in_contact).collect();
    let mut dense = ForceAllocation::new(4, AllocationSettings::default()).unwrap();
    let mut clarabel = ClarabelAllocation::new(4, AllocationSettings::default()).unwrap();
    let mut sink = 0.0;
    for _ in 0..n {
        match what.as_str() {
            "tick" => {
                sink += wbc
                    .tick(black_box(&q), black_box(&v), black_box(&reference))
                    .unwrap()
                    .torques[0]
            }
            "dense" => {
                sink += dense
                    .solve(black_box(&w), &levers, &contact)
                    .map(|_| dense.forces()[3].z)
                    .unwrap()
            }
            "dense_relaxed" => {
                sink += dense
                    .solve_relaxed(black_box(&w), &levers, &contact)
                    .map(|_| dense.forces()[3].z)
                    .unwrap()
            }
            "clarabel" => {
                sink += clarabel
                    .solve(black_box(&w), &levers, &contact)
                    .map(|_| clarabel.forces()[3].z)
                    .unwrap()
            }
            other => panic!("unknown `{other}`"),
        }
    }
    println!(
        "{what} × {n} ({feet} feet, allocation {:?}): {sink}",
        c.allocation
    );
}
