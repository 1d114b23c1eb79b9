//! Invariant: the gains of eq. (3) are robot-independent settings that the controller turns
//! into stiffnesses with the robot's own mass and inertia — `Kc = m ω_c²`, and
//! `Kb = diag(I_G) ∘ ω_b²` at the nominal configuration — and the default frequencies give back
//! Solo12's tuned stiffnesses; the Solo12 preset is the robot file's plain numbers.

use legged_wbc::{BaseStiffness, WbcSettings, WholeBodyController};
use nalgebra::Vector3;
use solo12_model::{ControllerGains, Robot};
use solo12_model::{Data, Solo12, ccrba};

#[test]
fn default_frequencies_give_solo12_its_tuned_stiffnesses() {
    let solo = Solo12::new().unwrap();
    let wbc = WholeBodyController::with_nominal(
        solo.model.clone(),
        &solo.feet,
        solo.standing.as_slice(),
        WbcSettings::default(),
    )
    .unwrap();
    let m = solo.model.total_mass();
    assert!((wbc.com_stiffness() - Vector3::repeat(400.0 * m)).amax() < 1e-12);
    let kb = wbc.base_stiffness();
    let tuned = Vector3::new(10.0, 20.0, 20.0);
    let relative = (kb - tuned).component_div(&tuned).amax();
    println!(
        "Solo12 Kb from the default frequencies: {kb:?} N·m/rad ({relative:.3} off the tuned one)"
    );
    assert!(relative < 0.025, "Kb {kb:?}");
    // The preset gives the tuned numbers exactly.
    let preset = WholeBodyController::solo12().unwrap();
    assert_eq!(*preset.base_stiffness(), tuned);
}

#[test]
fn base_stiffness_follows_the_composite_inertia_at_the_nominal_pose() {
    let solo = Solo12::new().unwrap();
    let mut q = solo.standing.as_slice().to_vec();
    // A yawed, shifted base changes nothing: the inertia is taken on the base axes.
    q[0] = 0.3;
    q[5] = 0.2_f64.sin();
    q[6] = 0.2_f64.cos();
    let w = Vector3::new(11.0, 13.0, 17.0);
    let settings = WbcSettings {
        centroidal: legged_wbc::CentroidalGains {
            kb: BaseStiffness::NaturalFrequency(w),
            ..Default::default()
        },
        ..WbcSettings::default()
    };
    let wbc =
        WholeBodyController::with_nominal(solo.model.clone(), &solo.feet, &q, settings).unwrap();
    // Independently: I_G from the angular momentum of a unit base rotation about each axis.
    let mut data = Data::new(&solo.model);
    let standing = solo.standing.as_slice();
    let mut diagonal = Vector3::zeros();
    for axis in 0..3 {
        let mut v = vec![0.0; 18];
        v[3 + axis] = 1.0;
        ccrba(&solo.model, &mut data, standing, &v).unwrap();
        diagonal[axis] = data.centroidal_momentum()[3 + axis];
    }
    let expected = diagonal.component_mul(&w.component_mul(&w));
    assert!((wbc.base_stiffness() - expected).amax() < 1e-12);
    // Another pose, another inertia: legs straight (the neutral configuration) is wider.
    let neutral = WholeBodyController::new(solo.model, &solo.feet, settings).unwrap();
    assert!((0..3).all(|i| neutral.base_stiffness()[i] > wbc.base_stiffness()[i]));
}

#[test]
fn from_gains_maps_the_robot_files_numbers() {
    let g = ControllerGains {
        com_frequency: 12.0,
        com_damping: 25.0,
        base_stiffness: [300.0, 500.0, 400.0],
        base_damping: 20.0,
        swing_stiffness: 2000.0,
        swing_damping: 40.0,
        stance_damping: 5.0,
        safe_damping: 0.5,
    };
    let s = WbcSettings::from_gains(&g, 0.03);
    assert_eq!(s.centroidal.com_frequency, Vector3::repeat(12.0));
    assert_eq!(s.centroidal.dc, Vector3::repeat(25.0));
    assert_eq!(
        s.centroidal.kb,
        BaseStiffness::Stiffness(Vector3::new(300.0, 500.0, 400.0))
    );
    assert_eq!(s.centroidal.db, Vector3::repeat(20.0));
    assert_eq!(s.swing.stiffness, Vector3::repeat(2000.0));
    assert_eq!(s.swing.damping, Vector3::repeat(40.0));
    assert_eq!(s.stance.stiffness, Vector3::zeros());
    assert_eq!(s.stance.damping, Vector3::repeat(5.0));
    assert_eq!((s.safe_damping, s.contact_offset), (0.5, 0.03));
    assert!(s.gravity_compensation);
    // Solo12's preset: its tuned numbers and foot radius; the default has point feet.
    let solo = WbcSettings::solo12().unwrap();
    let robot = Robot::solo12().unwrap();
    assert_eq!(
        solo,
        WbcSettings::from_gains(&robot.controller_gains(), 0.016)
    );
    assert_eq!(solo, WbcSettings::for_robot(&robot));
    assert_eq!(solo.contact_offset, solo12_model::solo12::FOOT_RADIUS);
    assert_eq!(WbcSettings::default().contact_offset, 0.0);
}
