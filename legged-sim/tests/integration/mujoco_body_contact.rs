//! Ground contact of the bodies other than the feet in the MuJoCo backend: the detection geoms'
//! contacts with the ground, inactive in MuJoCo's solver.
//!
//! Invariants: a standing robot held by the joint PD has no body on the ground; a kneeling robot
//! reports the same knee as the Rust backend, base high and level; the detection contacts carry
//! no constraint (MuJoCo lists them as excluded, without a constraint row), so the knees sink
//! through the ground as in the Rust backend.
#![cfg(feature = "mujoco")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{MujocoSettings, MujocoSim, RustSettings, RustSim, Simulator, StepStatus};

#[test]
fn mujoco_standing_robot_has_no_body_on_the_ground() {
    let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let q_ref = solo.standing.as_slice().to_vec();
    assert_eq!(
        sim.mjcf().matches("class=\"body_contact\" type=").count(),
        13
    );
    for _ in 0..1000 {
        assert_eq!(common::pd_step(&mut sim, &q_ref), StepStatus::Ok);
        assert_eq!(sim.body_contact(), None);
    }
    assert!(sim.contacts().iter().all(|c| c.in_contact));
}

#[test]
fn mujoco_kneeling_robot_reports_a_knee_without_a_contact_force() {
    let (mut mj, mut rust) = (
        MujocoSim::solo12(MujocoSettings::default()).unwrap(),
        RustSim::solo12(RustSettings::default()).unwrap(),
    );
    let (contact, base_z, name) = crate::body_contact::kneel(&mut mj, 2);
    let (rust_contact, _, _) = crate::body_contact::kneel(&mut rust, 1);
    println!(
        "kneeling [mujoco]: {name} at gap {:.4} m (rust {:.4} m), base z {base_z:.4} m",
        contact.gap, rust_contact.gap
    );
    assert_eq!(contact.link, rust_contact.link);
    assert!(name.ends_with("_LOWER_LEG"), "{name}");
    assert!(contact.gap < 0.0);
    assert!(base_z > 0.12, "base z {base_z}");
    let q = mj.q();
    let tilt = 2.0 * (q[3] * q[3] + q[4] * q[4]).sqrt().asin();
    assert!(tilt < 0.05, "tilt {tilt}");
    // The knee's contacts are in MuJoCo's list, excluded from the solver.
    let data = mj.mj_data();
    let ncon = data.ncon() as usize;
    let knee_contacts: Vec<_> = data.contact()[..ncon]
        .iter()
        .filter(|c| c.exclude != 0)
        .collect();
    assert!(!knee_contacts.is_empty());
    assert!(knee_contacts.iter().all(|c| c.efc_address < 0));
    // Held 0.2 s by the same PD, the knees sink in both backends: no force holds them.
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let pose = common::kneeling(&solo);
    for _ in 0..200 {
        common::pd_step(&mut mj, &pose);
        common::pd_step(&mut rust, &pose);
    }
    let (m, r) = (mj.body_contact().unwrap(), rust.body_contact().unwrap());
    println!(
        "after 0.2 s: gap mujoco {:.4} m, rust {:.4} m",
        m.gap, r.gap
    );
    assert!(m.gap < contact.gap && r.gap < rust_contact.gap);
    assert!(
        (mj.q()[2] - rust.q()[2]).abs() < 5e-3,
        "{} vs {}",
        mj.q()[2],
        rust.q()[2]
    );
}
