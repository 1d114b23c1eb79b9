//! Drops Solo12 from 0.30 m onto the ground and lets a joint PD hold its standing posture, in the
//! pure-Rust simulator; prints the base height and the ground forces as it settles.
//!
//! ```sh
//! cargo run --release -p legged-sim --example drop_and_stand
//! ```

use legged_sim::solo12_model::Solo12;
use legged_sim::{RustSettings, RustSim, SimError, Simulator, StepStatus};

/// Joint PD gains of the standing posture (N·m/rad, N·m·s/rad).
const KP: f64 = 5.0;
const KD: f64 = 0.1;

fn main() -> Result<(), SimError> {
    let solo = Solo12::new()?;
    let mut sim = RustSim::solo12(RustSettings::default())?;
    let posture = solo.standing.as_slice().to_vec();
    let mut q = posture.clone();
    q[2] = 0.30;
    sim.set_state(&q, &vec![0.0; sim.nv()])?;
    let weight = solo.model.total_mass() * 9.81;
    println!("   t (s)   base z (m)   feet in contact   Σ F_z / m g");
    let mut tau = vec![0.0; sim.nv() - 6];
    for tick in 1..=1500 {
        let (q, v) = (sim.q(), sim.v());
        for (j, t) in tau.iter_mut().enumerate() {
            *t = KP * (posture[7 + j] - q[7 + j]) - KD * v[6 + j];
        }
        sim.set_joint_torques(&tau)?;
        if sim.step() == StepStatus::Diverged {
            println!("the step diverged at t = {:.3} s", sim.time());
            break;
        }
        if tick % 100 == 0 {
            let contacts = sim.contacts();
            let in_contact = contacts.iter().filter(|c| c.in_contact).count();
            let fz: f64 = contacts.iter().map(|c| c.force.z).sum();
            println!(
                "{:8.2} {:12.5} {:17} {:13.4}",
                sim.time(),
                sim.q()[2],
                in_contact,
                fz / weight
            );
        }
    }
    Ok(())
}
