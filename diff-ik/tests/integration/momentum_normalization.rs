//! The momentum tasks' weights are normalized by the robot's mass and length: Solo12's
//! defaults are exactly its tuned SI weights, and a heavier robot of the same shape gets SI
//! weights smaller by the square of its mass ratio, the same weights per unit of velocity.

use diff_ik::{DiffIk, IkSettings, solo12};
use solo12_model::{BaseKind, Solo12, model_from_str};

/// Solo12's URDF with every link's mass and inertia multiplied by `k`.
fn heavier_solo12_urdf(k: f64) -> String {
    let scale = |line: &str, keys: &[&str]| {
        let mut out = line.to_owned();
        for key in keys {
            let tag = format!("{key}=\"");
            let Some(start) = out.find(&tag).map(|i| i + tag.len()) else {
                continue;
            };
            let end = start + out[start..].find('"').unwrap();
            let value: f64 = out[start..end].parse().unwrap();
            out.replace_range(start..end, &format!("{}", value * k));
        }
        out
    };
    solo12_model::solo12::URDF
        .lines()
        .map(|line| {
            if line.contains("<mass ") {
                scale(line, &["value"])
            } else if line.contains("<inertia ") {
                scale(line, &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
            } else {
                line.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn solo12_gets_its_tuned_si_weights() {
    let ik = DiffIk::solo12(IkSettings::default()).unwrap();
    assert_eq!(ik.model().total_mass(), solo12::MASS);
    assert_eq!(ik.length_scale(), solo12::LENGTH_SCALE);
    assert_eq!(
        ik.momentum_weights(),
        [100.0, 100.0, 100.0, 10.0, 10.0, 10.0]
    );
    let consensus = DiffIk::solo12(IkSettings::momentum_first(0.016, 0.05)).unwrap();
    assert_eq!(consensus.momentum_weights(), [1e3, 1e3, 1e3, 1e4, 1e4, 1e4]);
}

#[test]
fn the_length_scale_is_the_standing_com_height_above_the_feet() {
    let mut ik = DiffIk::solo12(IkSettings::default()).unwrap();
    let q = ik.default_posture().to_vec();
    let v = vec![0.0; ik.nv()];
    let com = ik.centroidal_state(&q, &v).unwrap().com;
    let mut feet = [nalgebra::Vector3::zeros(); 4];
    ik.foot_positions(&q, &mut feet).unwrap();
    let lowest = feet.iter().map(|f| f.z).fold(f64::INFINITY, f64::min);
    assert!((ik.length_scale() - (com.z - lowest)).abs() < 1e-15);
    // Raising the base does not change it.
    let mut raised = q.clone();
    raised[2] += 0.4;
    let solo = Solo12::new().unwrap();
    let other = DiffIk::new(solo.model, &solo.feet, &raised, IkSettings::default()).unwrap();
    assert!((other.length_scale() - ik.length_scale()).abs() < 1e-12);
}

#[test]
fn a_heavier_robot_gets_the_same_weights_per_velocity() {
    let solo = Solo12::new().unwrap();
    let k = 6.0;
    let heavy = model_from_str(&heavier_solo12_urdf(k), BaseKind::Floating).unwrap();
    assert!((heavy.total_mass() - k * solo.model.total_mass()).abs() < 1e-9);
    let light = DiffIk::new(
        solo.model,
        &solo.feet,
        solo.standing.as_slice(),
        IkSettings::default(),
    )
    .unwrap();
    let heavy = DiffIk::new(
        heavy,
        &solo.feet,
        solo.standing.as_slice(),
        IkSettings::default(),
    )
    .unwrap();
    // The same geometry: the same length; weights per (kg·m/s)² smaller by k².
    assert!((heavy.length_scale() - light.length_scale()).abs() < 1e-12);
    for (h, l) in heavy
        .momentum_weights()
        .iter()
        .zip(light.momentum_weights())
    {
        assert!((h * k * k - l).abs() <= 1e-12 * l, "{h} {l}");
    }
}
