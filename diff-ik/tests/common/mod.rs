//! Shared test support: Solo12 helpers and a static-walk generator.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::{
    CentroidalState, CentroidalTrajectory, ContactPhase, ContactPlan, EffectorContacts, Wrench,
};
use diff_ik::{DiffIk, IkSettings};
use nalgebra::Vector3;

pub const DT: f64 = 0.01;

pub fn solo_ik() -> DiffIk {
    DiffIk::solo12(IkSettings::default()).unwrap()
}

pub fn standing(ik: &DiffIk) -> Vec<f64> {
    ik.default_posture().to_vec()
}

fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// A static walk: one foot swinging at a time in the order FL, HR, FR, HL, each preceded by a
/// shift of the CoM (min-jerk, constant height) to the centroid of the support triangle of the
/// three other feet (halfway from the centre of the four feet), each step `step` forward. Returns the plan (names in the solver's foot
/// order), the centroidal reference on the grid `DT` over `[0, duration]`, and the initial
/// foot positions.
pub struct StaticWalk {
    pub plan: ContactPlan,
    pub reference: CentroidalTrajectory,
    pub feet0: [Vector3<f64>; 4],
}

pub fn static_walk(ik: &mut DiffIk, duration: f64, step: f64) -> StaticWalk {
    let q0 = standing(ik);
    let v0 = vec![0.0; ik.nv()];
    let mut feet0 = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet0).unwrap();
    let com0 = ik.centroidal_state(&q0, &v0).unwrap().com;
    let mass = ik.model().total_mass();
    // Foot order in the solver: FL FR HL HR; swing order FL, HR, FR, HL.
    let order = [0usize, 3, 1, 2];
    let (t_first, shift, swing) = (0.3, 0.6, 0.3);
    let period = shift + swing;
    let swings = ((duration - t_first - 0.3) / period).floor() as usize;
    let mut feet = feet0;
    let mut phases: Vec<Vec<ContactPhase>> = vec![Vec::new(); 4];
    let mut stance_start = [0.0_f64; 4];
    // CoM key points: (time, xy) at which a min-jerk shift ends.
    let mut shifts: Vec<(f64, f64, Vector3<f64>)> = Vec::new();
    let mut com = com0;
    for k in 0..swings {
        let f = order[k % 4];
        let t_shift = t_first + period * k as f64;
        let t_lift = t_shift + shift;
        let t_td = t_lift + swing;
        // Halfway from the centre of the four feet to the support triangle's centroid: inside
        // the triangle with a margin, and a shorter path between diagonal swings.
        let mut centroid = Vector3::zeros();
        let mut centre = Vector3::zeros();
        for (j, p) in feet.iter().enumerate() {
            centre += p / 4.0;
            if j != f {
                centroid += p / 3.0;
            }
        }
        let mid = (centre + centroid) * 0.5;
        let target = Vector3::new(mid.x, mid.y, com0.z);
        shifts.push((t_shift, t_lift, target));
        com = target;
        phases[f].push(ContactPhase::flat(stance_start[f], t_lift, feet[f], 0.8).unwrap());
        feet[f] += Vector3::new(step, 0.0, 0.0);
        stance_start[f] = t_td;
    }
    let _ = com;
    for f in 0..4 {
        phases[f].push(ContactPhase::flat(stance_start[f], duration + 1.0, feet[f], 0.8).unwrap());
    }
    let names = ik.foot_names().to_vec();
    let plan = ContactPlan::new(
        names
            .iter()
            .zip(phases)
            .map(|(n, p)| EffectorContacts::new(n.clone(), p).unwrap())
            .collect(),
    )
    .unwrap();
    let n = (duration / DT).round() as usize + 1;
    let com_at = |t: f64| {
        let mut c = com0;
        for &(t0, t1, target) in &shifts {
            if t >= t0 {
                let s = ((t - t0) / (t1 - t0)).min(1.0);
                let start = c;
                c = start + (target - start) * min_jerk(s);
            }
        }
        c
    };
    let mut states = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * DT;
        let c = com_at(t);
        let l = if i == 0 {
            Vector3::zeros()
        } else {
            (c - com_at(t - DT)) * (mass / DT)
        };
        states.push(CentroidalState {
            com: c,
            linear_momentum: l,
            angular_momentum: Vector3::zeros(),
        });
    }
    let reference =
        CentroidalTrajectory::new(0.0, DT, states, vec![Wrench::zero(); n], None).unwrap();
    StaticWalk {
        plan,
        reference,
        feet0,
    }
}

/// A jump in place: every foot in contact where it is at `q0` until `lift` (so a stepper with
/// no contact height offset starts with its feet on their first contacts), in the air until
/// `land`, then down again until `end`.
pub fn jump_plan(ik: &mut DiffIk, q0: &[f64], lift: f64, land: f64, end: f64) -> ContactPlan {
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(q0, &mut feet).unwrap();
    let effectors = ik
        .foot_names()
        .iter()
        .zip(feet)
        .map(|(name, p)| {
            let phases = vec![
                ContactPhase::flat(0.0, lift, p, 0.8).unwrap(),
                ContactPhase::flat(land, end, p, 0.8).unwrap(),
            ];
            EffectorContacts::new(name.clone(), phases).unwrap()
        })
        .collect();
    ContactPlan::new(effectors).unwrap()
}
