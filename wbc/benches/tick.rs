//! One control tick on Solo12 (CCRBA, gravity torques, forward kinematics and foot Jacobians,
//! eq. 3, the allocation QP, eq. 5, clamping), and the allocation QP alone, dense
//! Goldfarb–Idnani against Clarabel (one solver object reused through its data updates), on
//! the same problems.
//!
//! States come from a closed-loop static walk in the Rust simulator: standing on four feet,
//! and mid-swing on three.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;

use centroidal_dynamics::{
    CentroidalState, CentroidalTrajectory, ContactPhase, ContactPlan, EffectorContacts,
    TrackingReference, TrajectoryKinematics, Wrench,
};
use criterion::{Criterion, criterion_group, criterion_main};
use diff_ik::{DiffIk, IkSettings};
use legged_sim::{RustSettings, RustSim, Simulator};
use legged_wbc::{
    AllocationSettings, ClarabelAllocation, ForceAllocation, PlanSampler, WholeBodyController,
};
use nalgebra::{Vector3, Vector6};
use solo12_model::{Solo12, forward_kinematics, solo12::FOOT_RADIUS};

/// A measured state and its reference.
struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    reference: TrackingReference,
    /// The allocation problem the tick solved there.
    wrench: Vector6<f64>,
    levers: [Vector3<f64>; 4],
    contact: [bool; 4],
}

/// Solo12 standing with its feet on the ground (the SRDF pose lowered ~3 mm).
fn grounded(solo: &Solo12) -> Vec<f64> {
    let mut q = solo.standing.as_slice().to_vec();
    let mut data = solo12_model::Data::new(&solo.model);
    let kin = forward_kinematics(&solo.model, &mut data, &q).unwrap();
    let lowest = solo
        .feet
        .iter()
        .map(|&f| kin.frame_placement(f).unwrap().translation.z)
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest - FOOT_RADIUS;
    q
}

/// Two states of a closed-loop walk: four feet at 0.5 s, front-left swing at 1.05 s.
fn samples() -> (WholeBodyController, Vec<Sample>) {
    let solo = Solo12::new().unwrap();
    let q0 = grounded(&solo);
    let mut ik = DiffIk::solo12(IkSettings::default()).unwrap();
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet).unwrap();
    let v0 = vec![0.0; 18];
    let com0 = ik.centroidal_state(&q0, &v0).unwrap().com;
    let mass = ik.model().total_mass();
    // CoM shift towards the support triangle of FL's swing over [0.3, 0.9), swing [0.9, 1.2).
    let target =
        (feet[1] + feet[2] + feet[3]) / 3.0 * 0.5 + (feet.iter().sum::<Vector3<f64>>() / 4.0) * 0.5;
    let target = Vector3::new(target.x, target.y, com0.z);
    let com_at = |t: f64| {
        let s = ((t - 0.3) / 0.6).clamp(0.0, 1.0);
        com0 + (target - com0) * (s * s * s * (10.0 - 15.0 * s + 6.0 * s * s))
    };
    let n = 201;
    let states: Vec<CentroidalState> = (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            CentroidalState {
                com: com_at(t),
                linear_momentum: (com_at(t) - com_at(t - 0.01)) * (mass / 0.01),
                angular_momentum: Vector3::zeros(),
            }
        })
        .collect();
    let mut wrenches: Vec<Wrench> = Vec::with_capacity(n);
    for i in 0..n {
        let dl = if i == 0 {
            Vector3::zeros()
        } else {
            (states[i].linear_momentum - states[i - 1].linear_momentum) / 0.01
        };
        wrenches.push(Wrench {
            force: dl + Vector3::new(0.0, 0.0, mass * 9.81),
            moment: Vector3::zeros(),
        });
    }
    let phases: Vec<Vec<ContactPhase>> = (0..4)
        .map(|f| {
            if f == 0 {
                vec![
                    ContactPhase::flat(0.0, 0.9, feet[0], 0.8).unwrap(),
                    ContactPhase::flat(1.2, 3.0, feet[0] + Vector3::new(0.05, 0.0, 0.0), 0.8)
                        .unwrap(),
                ]
            } else {
                vec![ContactPhase::flat(0.0, 3.0, feet[f], 0.8).unwrap()]
            }
        })
        .collect();
    let contacts = ContactPlan::new(
        ik.foot_names()
            .iter()
            .zip(phases)
            .map(|(name, p)| EffectorContacts::new(name.clone(), p).unwrap())
            .collect(),
    )
    .unwrap();
    let reference = CentroidalTrajectory::new(0.0, 0.01, states, wrenches, None).unwrap();
    let motion = ik.track(&reference, &contacts, &q0, &v0).unwrap();
    let mut wbc = WholeBodyController::solo12().unwrap();
    let sampler =
        PlanSampler::for_controller(&wbc, &reference, &motion.whole_body, &contacts).unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    sim.set_state(&q0, &v0).unwrap();
    let mut r = sampler.empty_reference();
    let mut out = Vec::new();
    for k in 0..1100 {
        let t = sim.time();
        sampler.sample(t, &mut r).unwrap();
        let c = wbc.tick(sim.q(), sim.v(), &r).unwrap().clone();
        if k == 500 || k == 1050 {
            let com = c.com;
            let levers =
                [0, 1, 2, 3].map(|i| c.feet[i] - Vector3::new(0.0, 0.0, FOOT_RADIUS) - com);
            let w = c.desired_wrench.to_vector();
            out.push(Sample {
                q: sim.q().to_vec(),
                v: sim.v().to_vec(),
                reference: r.clone(),
                wrench: w,
                levers,
                contact: [0, 1, 2, 3].map(|i| r.feet[i].in_contact),
            });
        }
        sim.set_joint_torques(&c.torques).unwrap();
        sim.step();
    }
    (wbc, out)
}

fn bench(c: &mut Criterion) {
    let (mut wbc, samples) = samples();
    let names = ["stance4", "swing3"];
    let mut group = c.benchmark_group("wbc_tick");
    for (s, name) in samples.iter().zip(names) {
        group.bench_function(name, |b| {
            b.iter(|| {
                let c = wbc
                    .tick(black_box(&s.q), black_box(&s.v), black_box(&s.reference))
                    .unwrap();
                black_box(c.torques[0])
            })
        });
    }
    group.finish();

    let settings = AllocationSettings::default();
    let mut dense = ForceAllocation::new(4, settings).unwrap();
    let mut clarabel = ClarabelAllocation::new(4, settings).unwrap();
    // The same problems with an infeasible moment: the relaxed stage runs.
    let mut problems: Vec<Problem> = Vec::new();
    for (s, name) in samples.iter().zip(names) {
        problems.push((name.to_owned(), s.wrench, s.levers, s.contact));
        let mut w = s.wrench;
        w[5] += 5.0; // a yaw moment beyond what friction gives
        problems.push((format!("{name}_infeasible"), w, s.levers, s.contact));
    }
    let mut group = c.benchmark_group("allocation");
    for (name, w, r, contact) in &problems {
        group.bench_function(format!("dense/{name}"), |b| {
            b.iter(|| {
                black_box(
                    dense
                        .solve(black_box(w), black_box(r), black_box(contact))
                        .unwrap(),
                )
            })
        });
        group.bench_function(format!("clarabel/{name}"), |b| {
            b.iter(|| {
                black_box(
                    clarabel
                        .solve(black_box(w), black_box(r), black_box(contact))
                        .unwrap(),
                )
            })
        });
        group.bench_function(format!("dense_relaxed_only/{name}"), |b| {
            b.iter(|| {
                black_box(
                    dense
                        .solve_relaxed(black_box(w), black_box(r), black_box(contact))
                        .unwrap(),
                )
            })
        });
        group.bench_function(format!("clarabel_relaxed_only/{name}"), |b| {
            b.iter(|| {
                black_box(
                    clarabel
                        .solve_relaxed(black_box(w), black_box(r), black_box(contact))
                        .unwrap(),
                )
            })
        });
    }
    group.finish();
    for (name, w, r, contact) in &problems {
        let d = dense.solve(w, r, contact).unwrap();
        let cl = clarabel.solve(w, r, contact).unwrap();
        println!(
            "{name}: dense {d:?} ({} active-set changes), Clarabel {cl:?} ({} iterations)",
            dense.qp_iterations(),
            clarabel.iterations()
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

/// An allocation problem: name, desired wrench, lever arms, contact flags.
type Problem = (String, Vector6<f64>, [Vector3<f64>; 4], [bool; 4]);
