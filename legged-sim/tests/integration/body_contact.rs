//! Ground contact of the bodies other than the feet (`Simulator::body_contact`), in the Rust
//! backend: detection only.
//!
//! Invariants: the checked geometry comes from the model (spheres at the non-foot link origins,
//! the root link's inertia box) and leaves out the feet and the links whose origin is inside a
//! foot ball; a standing robot, held by a joint PD, has no body on the ground; a kneeling robot
//! (knees on the ground, base high and level) reports a knee; the check adds no force (the
//! kneeling robot's knees sink through the ground, and the foot forces alone carry it).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::solo12_model::{BaseKind, Placement, model_from_str};
use legged_sim::{BodyGeometry, BodyShape, RustSettings, Simulator, StepStatus, body_colliders};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// One leg on a base: a hip and a knee joint, a shin whose tip link `tip` carries the foot
/// frame `foot` 5 mm above its origin, and a massless sensor link fixed to the base.
const ONE_LEG: &str = r#"<robot name="one_leg">
  <link name="base"><inertial><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.045"/></inertial></link>
  <link name="imu"><inertial><mass value="0.0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="imu_fixed" type="fixed"><parent link="base"/><child link="imu"/><origin xyz="0 0 0.03"/></joint>
  <link name="thigh"><inertial><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-5"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><origin xyz="0.2 0.1 0"/><axis xyz="0 1 0"/><limit effort="3" velocity="10" lower="-3" upper="3"/></joint>
  <link name="shin"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-5"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="thigh"/><child link="shin"/><origin xyz="0 0 -0.16"/><axis xyz="0 1 0"/><limit effort="3" velocity="10" lower="-3" upper="3"/></joint>
  <link name="tip"><inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>
  <joint name="tip_fixed" type="fixed"><parent link="shin"/><child link="tip"/><origin xyz="0 0 -0.16"/></joint>
  <link name="foot"><inertial><mass value="0.0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="foot_fixed" type="fixed"><parent link="tip"/><child link="foot"/><origin xyz="0 0 0.005"/></joint>
</robot>"#;

#[test]
fn checked_geometry_comes_from_the_model_and_leaves_out_the_feet() {
    let model = model_from_str(ONE_LEG, BaseKind::Floating).unwrap();
    let foot = model.frame_id("foot").unwrap();
    let colliders = body_colliders(&model, &[foot], 0.016, &BodyGeometry::default()).unwrap();
    let names: Vec<&str> = colliders
        .iter()
        .map(|c| model.frames()[c.link].name.as_str())
        .collect();
    // `tip` lies 5 mm from the foot centre, inside the foot ball: it is the foot's geometry.
    // Links in the model's order (depth first, children by joint name: `hip` before `imu_fixed`).
    assert_eq!(names, ["base", "thigh", "shin", "imu"]);
    // The base: the box of its inertia (m 2, I = diag(0.01, 0.04, 0.045)), h_k² = 3 (I_a + I_b
    // − I_k) / (2 m).
    let BodyShape::Box { half_extents } = colliders[0].shape else {
        panic!("{:?}", colliders[0].shape)
    };
    let mut h: Vec<f64> = half_extents.iter().copied().collect();
    h.sort_by(f64::total_cmp);
    let expected = [0.75 * 0.005_f64, 0.75 * 0.015, 0.75 * 0.075].map(f64::sqrt);
    for (a, b) in h.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{h:?} vs {expected:?}");
    }
    // Without the box the base is a sphere at its origin like the others.
    let spheres = body_colliders(
        &model,
        &[foot],
        0.016,
        &BodyGeometry {
            link_radius: 0.03,
            base_box: false,
        },
    )
    .unwrap();
    assert!(
        spheres
            .iter()
            .all(|c| c.shape == BodyShape::Sphere { radius: 0.03 })
    );
    assert!(
        body_colliders(
            &model,
            &[foot],
            0.016,
            &BodyGeometry {
                link_radius: 0.0,
                base_box: true
            }
        )
        .is_err()
    );
}

#[test]
fn gap_is_the_height_of_the_lowest_point() {
    let model = model_from_str(ONE_LEG, BaseKind::Floating).unwrap();
    let foot = model.frame_id("foot").unwrap();
    let colliders = body_colliders(&model, &[foot], 0.016, &BodyGeometry::default()).unwrap();
    let (base, thigh) = (&colliders[0], &colliders[1]);
    assert_eq!(base.placement.translation, Vector3::zeros());
    let BodyShape::Box { half_extents } = base.shape else {
        panic!()
    };
    let level = Placement::new(Matrix3::identity(), Vector3::new(0.0, 0.0, 0.3));
    let axes = base.placement.rotation;
    let reach_z: f64 = (0..3).map(|k| axes[(2, k)].abs() * half_extents[k]).sum();
    assert!((base.gap(&level) - (0.3 - reach_z)).abs() < 1e-12);
    // Pitched by 90°: the box stands on its x extent.
    let pitched = Placement::new(
        *Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2).matrix(),
        Vector3::new(0.0, 0.0, 0.3),
    );
    let reach_x: f64 = (0..3).map(|k| axes[(0, k)].abs() * half_extents[k]).sum();
    assert!((base.gap(&pitched) - (0.3 - reach_x)).abs() < 1e-12);
    // A sphere: its centre's height minus its radius.
    assert!((thigh.gap(&level) - (0.3 - 0.02)).abs() < 1e-12);
}

#[test]
fn standing_robot_has_no_body_on_the_ground() {
    let (mut sim, solo) = common::solo(RustSettings::default());
    let q_ref = solo.standing.as_slice().to_vec();
    assert_eq!(
        sim.body_colliders().len(),
        13,
        "base box, 4 × (hip, thigh, knee)"
    );
    for _ in 0..1000 {
        assert_eq!(common::pd_step(&mut sim, &q_ref), StepStatus::Ok);
        assert_eq!(sim.body_contact(), None);
    }
    assert!(sim.contacts().iter().all(|c| c.in_contact));
}

/// Holds the kneeling pose with the joint PD for `steps` steps; returns the first body contact
/// reported and the base height then.
pub(crate) fn kneel(
    sim: &mut dyn Simulator,
    steps: usize,
) -> (legged_sim::BodyContact, f64, String) {
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let q = common::kneeling(&solo);
    sim.set_state(&q, &[0.0; 18]).unwrap();
    for _ in 0..steps {
        assert_eq!(common::pd_step(sim, &q), StepStatus::Ok);
        if let Some(c) = sim.body_contact() {
            let name = sim.link_name(c.link).unwrap().to_owned();
            return (c, sim.q()[2], name);
        }
    }
    panic!(
        "no body contact in {steps} steps of kneeling: {:?}",
        sim.q()
    );
}

#[test]
fn kneeling_robot_reports_a_knee_on_the_ground() {
    let (mut sim, _) = common::solo(RustSettings::default());
    let (contact, base_z, name) = kneel(&mut sim, 1);
    println!(
        "kneeling [rust]: {name} at gap {:.4} m, base z {base_z:.4} m",
        contact.gap
    );
    assert!(name.ends_with("_LOWER_LEG"), "{name}");
    assert!(contact.gap < 0.0);
    assert!(base_z > 0.12, "base z {base_z}");
    // The base stays level: no tilt rule would call this a fall.
    let q = sim.q();
    let tilt = 2.0 * (q[3] * q[3] + q[4] * q[4]).sqrt().asin();
    assert!(tilt < 0.05, "tilt {tilt}");
    // Detection only: over 0.2 s the knees sink deeper while the feet carry the weight.
    let gap0 = contact.gap;
    for _ in 0..200 {
        common::pd_step(
            &mut sim,
            &common::kneeling(&legged_sim::solo12_model::Solo12::new().unwrap()),
        );
    }
    let now = sim.body_contact().expect("still kneeling");
    let knee = sim
        .body_colliders()
        .iter()
        .find(|c| c.link == contact.link)
        .unwrap();
    assert_eq!(knee.shape, BodyShape::Sphere { radius: 0.02 });
    println!(
        "after 0.2 s: first body {} gap {:.4} m",
        sim.link_name(now.link).unwrap(),
        now.gap
    );
    assert!(now.gap <= gap0 + 1e-9, "{} vs {gap0}", now.gap);
}
