//! Invariant: a flight phase is ballistic. Solo12 jumps (four feet lift off together, land
//! 0.2 s later 5 cm ahead): over the samples without contact, the linear momentum falls by
//! `m g Δ` per step in z and keeps its x, y components, the angular momentum is constant, and
//! the CoM follows the discrete parabola of the semi-implicit update
//! `x_{a+n} = x_a + n Δ l_a / m + g Δ² n(n+1)/2`, each to 1e-6 (SI).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::gait::solo12;
use centroidal_dynamics::{ContactPhase, ContactPlan, EffectorContacts, GRAVITY};
use kinodynamic_opt::{DynamicsStatus, optimize_dynamics};
use nalgebra::Vector3;

#[test]
fn flight_is_ballistic() {
    let feet = solo12::footholds();
    let hop = Vector3::new(0.05, 0.0, 0.0);
    let plan = ContactPlan::new(
        feet.names()
            .iter()
            .zip(feet.positions())
            .map(|(n, p)| {
                EffectorContacts::new(
                    n.clone(),
                    vec![
                        ContactPhase::flat(0.0, 0.5, *p, 0.8).unwrap(),
                        ContactPhase::flat(0.7, 5.0, p + hop, 0.8).unwrap(),
                    ],
                )
                .unwrap()
            })
            .collect(),
    )
    .unwrap();
    let mut d = common::at_rest(plan, 1.5, 0.2094);
    d.com_goal += hop;
    let s = optimize_dynamics(&d).unwrap();
    assert_eq!(s.status, DynamicsStatus::Converged);
    let st = s.trajectory.states();
    let (m, dt) = (d.mass, d.dt);
    // Samples 50..=69 are in flight (t in [0.5, 0.7)); sample a = 49 is the last in contact.
    let a = 49;
    let (xa, la, ka) = (st[a].com, st[a].linear_momentum, st[a].angular_momentum);
    let (mut dl, mut dk, mut dx) = (0.0_f64, 0.0_f64, 0.0_f64);
    for i in 50..70 {
        let n = (i - a) as f64;
        let step = st[i].linear_momentum - st[i - 1].linear_momentum;
        dl = dl.max((step - GRAVITY * m * dt).amax());
        dk = dk.max((st[i].angular_momentum - ka).amax());
        let parabola = xa + la * (n * dt / m) + GRAVITY * (dt * dt * n * (n + 1.0) / 2.0);
        dx = dx.max((st[i].com - parabola).amax());
    }
    let rise = st[59].com.z - st[a].com.z;
    println!(
        "flight 0.2 s: take-off l {:.3?}, apex {rise:.4} m above take-off; deviations: \
         Δl − m g Δ {dl:.2e}, k − k_a {dk:.2e}, x − parabola {dx:.2e}; {} subproblems, exact \
         residual {:.2e}",
        la,
        s.subproblems.len(),
        s.subproblems.last().unwrap().dynamics_residual.unwrap()
    );
    assert!(la.z > 0.5, "the robot must take off upwards");
    assert!(dl <= 1e-6 && dk <= 1e-6 && dx <= 1e-6, "{dl} {dk} {dx}");
    assert!(s.residual.max_dynamics() <= 1e-6 && s.residual.max_violation() <= 1e-6);
    // No force in flight.
    let forces = s.trajectory.forces().unwrap();
    assert!((50..70).all(|i| forces.samples()[i].iter().all(Option::is_none)));
}
