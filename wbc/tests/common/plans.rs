//! Plans made by diff-ik from simple centroidal references: a static walk and a sequence of
//! jumps, for Solo12 standing on the ground.
//!
//! The CoM reference is a chain of quintic polynomials (position, velocity and acceleration
//! continuous); its momentum follows the semi-implicit dynamics of the planning grid,
//! `l_i = m (x_i − x_{i−1}) / dt`. diff-ik turns it into a whole-body plan; the plan handed to
//! the controller is what diff-ik achieved (CoM and momenta through CCRBA of its `q`, `v`), with
//! the reference wrench of the same dynamics, `W_i = [(l_i − l_{i−1})/dt − m g; (k_i − k_{i−1})/dt]`.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::{
    CentroidalState, CentroidalTrajectory, ContactPhase, ContactPlan, EffectorContacts,
    TrajectoryKinematics, WholeBodyTrajectory, Wrench,
};
use diff_ik::{DiffIk, IkSettings};
use nalgebra::Vector3;

pub const DT: f64 = 0.01;
const G: f64 = 9.81;

/// A plan as both planners produce it.
pub struct Plan {
    pub centroidal: CentroidalTrajectory,
    pub whole_body: WholeBodyTrajectory,
    pub contacts: ContactPlan,
    pub q0: Vec<f64>,
    pub duration: f64,
}

/// A quintic from `(p0, v0, a0)` to `(p1, v1, a1)` over `T`, evaluated at `tau ∈ [0, T]`.
#[derive(Clone, Copy, Debug)]
pub struct Quintic {
    c: [Vector3<f64>; 6],
    duration: f64,
}

impl Quintic {
    pub fn new(
        p0: Vector3<f64>,
        v0: Vector3<f64>,
        a0: Vector3<f64>,
        p1: Vector3<f64>,
        v1: Vector3<f64>,
        a1: Vector3<f64>,
        t: f64,
    ) -> Self {
        let d = p1 - p0;
        let c3 =
            (d * 20.0 - (v1 * 8.0 + v0 * 12.0) * t - (a0 * 3.0 - a1) * t * t) / (2.0 * t.powi(3));
        let c4 = (d * -30.0 + (v1 * 14.0 + v0 * 16.0) * t + (a0 * 3.0 - a1 * 2.0) * t * t)
            / (2.0 * t.powi(4));
        let c5 = (d * 12.0 - (v1 + v0) * 6.0 * t + (a1 - a0) * t * t) / (2.0 * t.powi(5));
        Self {
            c: [p0, v0, a0 * 0.5, c3, c4, c5],
            duration: t,
        }
    }

    pub fn rest_to_rest(p0: Vector3<f64>, p1: Vector3<f64>, t: f64) -> Self {
        let z = Vector3::zeros();
        Self::new(p0, z, z, p1, z, z, t)
    }

    pub fn at(&self, tau: f64) -> Vector3<f64> {
        let tau = tau.clamp(0.0, self.duration);
        let mut p = Vector3::zeros();
        for c in self.c.iter().rev() {
            p = p * tau + c;
        }
        p
    }
}

/// A CoM position as a function of a segment's local time.
type Segment = Box<dyn Fn(f64) -> Vector3<f64>>;

/// A CoM path: consecutive segments `(start time, duration, position)`; before the first it
/// holds the first segment's start, after the last its end.
pub struct Path {
    segments: Vec<(f64, f64, Segment)>,
}

impl Path {
    fn new() -> Self {
        Self {
            segments: Vec::new(),
        }
    }

    fn end(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.0 + s.1)
    }

    fn push(&mut self, duration: f64, f: impl Fn(f64) -> Vector3<f64> + 'static) {
        let start = self.end();
        self.segments.push((start, duration, Box::new(f)));
    }

    fn at(&self, t: f64) -> Vector3<f64> {
        for (start, duration, f) in &self.segments {
            if t < start + duration {
                return f((t - start).max(0.0));
            }
        }
        let (_, duration, f) = self.segments.last().unwrap();
        f(*duration)
    }
}

fn solo_ik() -> DiffIk {
    DiffIk::solo12(IkSettings::default()).unwrap()
}

/// Runs diff-ik over the CoM path and contact plan from `q0` at rest, and rebuilds the
/// centroidal trajectory from what it achieved.
fn make_plan(
    ik: &mut DiffIk,
    path: &Path,
    contacts: ContactPlan,
    q0: Vec<f64>,
    duration: f64,
) -> Plan {
    let mass = ik.model().total_mass();
    let n = (duration / DT).round() as usize + 1;
    let mut states = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * DT;
        let c = path.at(t);
        let l = if i == 0 {
            Vector3::zeros()
        } else {
            (c - path.at(t - DT)) * (mass / DT)
        };
        states.push(CentroidalState {
            com: c,
            linear_momentum: l,
            angular_momentum: Vector3::zeros(),
        });
    }
    let reference =
        CentroidalTrajectory::new(0.0, DT, states, vec![Wrench::zero(); n], None).unwrap();
    let v0 = vec![0.0; ik.nv()];
    let motion = ik.track(&reference, &contacts, &q0, &v0).unwrap();
    let achieved = motion.achieved;
    let mut wrenches = Vec::with_capacity(n);
    let weight = Vector3::new(0.0, 0.0, mass * G);
    for i in 0..n {
        if i == 0 {
            wrenches.push(Wrench {
                force: weight,
                moment: Vector3::zeros(),
            });
        } else {
            let (a, b) = (&achieved[i - 1], &achieved[i]);
            wrenches.push(Wrench {
                force: (b.linear_momentum - a.linear_momentum) / DT + weight,
                moment: (b.angular_momentum - a.angular_momentum) / DT,
            });
        }
    }
    let centroidal = CentroidalTrajectory::new(0.0, DT, achieved, wrenches, None).unwrap();
    Plan {
        centroidal,
        whole_body: motion.whole_body,
        contacts,
        q0,
        duration,
    }
}

fn contact_plan(ik: &DiffIk, phases: Vec<Vec<ContactPhase>>) -> ContactPlan {
    ContactPlan::new(
        ik.foot_names()
            .iter()
            .zip(phases)
            .map(|(n, p)| EffectorContacts::new(n.clone(), p).unwrap())
            .collect(),
    )
    .unwrap()
}

/// A static walk from `q0` (standing on the ground): one foot at a time in the order FL, HR,
/// FR, HL, each swing (0.3 s) preceded by a 0.6 s shift of the CoM to halfway between the centre
/// of the four feet and the centroid of the three that stay; `step` forward per swing. The CoM
/// is still during swings. Contact positions are the foot frames' (ball centres).
pub fn static_walk(q0: &[f64], duration: f64, step: f64) -> Plan {
    let mut ik = solo_ik();
    let v0 = vec![0.0; ik.nv()];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(q0, &mut feet).unwrap();
    let com0 = ik.centroidal_state(q0, &v0).unwrap().com;
    let order = [0usize, 3, 1, 2];
    let (t_first, shift, swing) = (0.3, 0.6, 0.3);
    let period = shift + swing;
    let swings = ((duration - t_first - 0.3) / period).floor() as usize;
    let mut phases: Vec<Vec<ContactPhase>> = vec![Vec::new(); 4];
    let mut stance_start = [0.0_f64; 4];
    let mut path = Path::new();
    path.push(t_first, move |_| com0);
    let mut com = com0;
    for k in 0..swings {
        let f = order[k % 4];
        let t_lift = t_first + period * k as f64 + shift;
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
        let q = Quintic::rest_to_rest(com, target, shift);
        path.push(shift, move |tau| q.at(tau));
        path.push(swing, move |_| target);
        com = target;
        phases[f].push(ContactPhase::flat(stance_start[f], t_lift, feet[f], 0.8).unwrap());
        feet[f] += Vector3::new(step, 0.0, 0.0);
        stance_start[f] = t_lift + swing;
    }
    for f in 0..4 {
        phases[f].push(ContactPhase::flat(stance_start[f], duration + 1.0, feet[f], 0.8).unwrap());
    }
    let contacts = contact_plan(&ik, phases);
    make_plan(&mut ik, &path, contacts, q0.to_vec(), duration)
}

/// `count` jumps from `q0` (standing on the ground), each `distance` forward with a flight of
/// `flight` s: rest 0.3 s, crouch 3 cm in 0.3 s, push-off 0.2 s to 2 cm above standing (CoM
/// acceleration −g at lift-off), ballistic flight, landing absorption 0.25 s to 2 cm below
/// standing (−g at touchdown), rise 0.3 s, rest 0.25 s.
pub fn jumps(q0: &[f64], count: usize, distance: f64, flight: f64) -> Plan {
    let mut ik = solo_ik();
    let v0 = vec![0.0; ik.nv()];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(q0, &mut feet).unwrap();
    let com0 = ik.centroidal_state(q0, &v0).unwrap().com;
    let (rest, crouch, push, absorb, rise, settle) = (0.3, 0.3, 0.2, 0.25, 0.3, 0.25);
    let (down, up, land) = (0.03, 0.02, 0.02);
    let vz = G * flight / 2.0;
    let total_time = push + flight + absorb;
    // Horizontal speed v with d = v (push/2 + flight + absorb/2).
    let vx = distance / (push / 2.0 + flight + absorb / 2.0);
    let mut path = Path::new();
    let mut phases: Vec<Vec<ContactPhase>> = vec![Vec::new(); 4];
    let mut stance_start = 0.0;
    let mut base = com0;
    let gv = Vector3::new(0.0, 0.0, -G);
    let z = Vector3::zeros();
    for _ in 0..count {
        let start = path.end();
        let b = base;
        path.push(rest, move |_| b);
        let crouched = base - Vector3::new(0.0, 0.0, down);
        let qc = Quintic::rest_to_rest(base, crouched, crouch);
        path.push(crouch, move |tau| qc.at(tau));
        let v_to = Vector3::new(vx, 0.0, vz);
        let p_to = Vector3::new(base.x + vx * push / 2.0, base.y, com0.z + up);
        let qp = Quintic::new(crouched, z, z, p_to, v_to, gv, push);
        path.push(push, move |tau| qp.at(tau));
        path.push(flight, move |tau| {
            p_to + v_to * tau + gv * (0.5 * tau * tau)
        });
        let p_td = p_to + Vector3::new(vx * flight, 0.0, 0.0);
        let v_td = Vector3::new(vx, 0.0, -vz);
        let p_low = Vector3::new(p_td.x + vx * absorb / 2.0, base.y, com0.z - land);
        let qa = Quintic::new(p_td, v_td, gv, p_low, z, z, absorb);
        path.push(absorb, move |tau| qa.at(tau));
        let next = Vector3::new(p_low.x, base.y, com0.z);
        let qr = Quintic::rest_to_rest(p_low, next, rise);
        path.push(rise, move |tau| qr.at(tau));
        path.push(settle, move |_| next);
        let t_lo = start + rest + crouch + push;
        let t_td = t_lo + flight;
        for f in 0..4 {
            phases[f].push(ContactPhase::flat(stance_start, t_lo, feet[f], 0.8).unwrap());
            feet[f] += Vector3::new(distance, 0.0, 0.0);
        }
        stance_start = t_td;
        base = next;
        let _ = total_time;
    }
    let duration = (path.end() / DT).round() * DT;
    for f in 0..4 {
        phases[f].push(ContactPhase::flat(stance_start, duration + 1.0, feet[f], 0.8).unwrap());
    }
    let contacts = contact_plan(&ik, phases);
    make_plan(&mut ik, &path, contacts, q0.to_vec(), duration)
}
