//! Every algorithm agrees with Pinocchio 4.0.0 on Solo12 at the fixture's random states.
//!
//! The fixture is written by `tools/pinocchio/make_fixture.py` from the vendored URDF; this test
//! needs no Python. Tolerance 1e-9 (1e-8 for ABA), relative to the magnitude of each quantity.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;

use nalgebra::{DMatrix, Matrix6xX};
use serde::Deserialize;
use solo12_model::{
    Data, ReferenceFrame, Solo12, aba, ccrba, center_of_mass, centroidal_drift,
    centroidal_momentum_rate, crba, difference, forward_kinematics, generalized_gravity, integrate,
    jacobian_center_of_mass, nonlinear_effects, rnea,
};

#[derive(Deserialize)]
struct Placement {
    translation: Vec<f64>,
    rotation: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Jacobians {
    local_world_aligned: Vec<Vec<f64>>,
    local: Vec<Vec<f64>>,
    world: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Sample {
    label: String,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    foot_placements: HashMap<String, Placement>,
    foot_jacobians: HashMap<String, Jacobians>,
    com: Vec<f64>,
    com_jacobian: Vec<Vec<f64>>,
    mass_matrix: Vec<Vec<f64>>,
    rnea: Vec<f64>,
    nonlinear_effects: Vec<f64>,
    gravity_torques: Vec<f64>,
    centroidal_map: Vec<Vec<f64>>,
    centroidal_momentum: Vec<f64>,
    centroidal_map_time_variation_times_v: Vec<f64>,
    centroidal_momentum_time_variation: Vec<f64>,
    aba: Vec<f64>,
    integrate_v: Vec<f64>,
    integrate_result: Vec<f64>,
    difference: Vec<f64>,
}

#[derive(Deserialize)]
struct Fixture {
    nq: usize,
    nv: usize,
    total_mass: f64,
    joint_names: Vec<String>,
    feet: Vec<String>,
    samples: Vec<Sample>,
}

fn fixture() -> Fixture {
    let text = include_str!("../fixtures/pinocchio_solo12.json");
    serde_json::from_str(text).expect("fixture parses")
}

fn rows(m: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(m.len(), m[0].len(), |i, j| m[i][j])
}

/// Asserts `ours ≈ theirs` entry-wise within `tol · max(1, ‖theirs‖∞)`.
fn assert_close(what: &str, label: &str, ours: &[f64], theirs: &[f64], tol: f64) {
    assert_eq!(ours.len(), theirs.len(), "{what} ({label}): size");
    let scale = theirs.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let err = ours
        .iter()
        .zip(theirs)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err <= tol * scale,
        "{what} ({label}): max error {err:e} > {tol:e} × {scale}"
    );
}

fn assert_matrix(what: &str, label: &str, ours: &DMatrix<f64>, theirs: &[Vec<f64>], tol: f64) {
    let theirs = rows(theirs);
    assert_eq!(ours.shape(), theirs.shape(), "{what} ({label}): shape");
    assert_close(what, label, ours.as_slice(), theirs.as_slice(), tol);
}

fn dyn6(m: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, m.ncols(), |i, j| m[(i, j)])
}

#[test]
fn model_matches_pinocchio_structure() {
    let fx = fixture();
    let solo = Solo12::new().expect("Solo12 loads");
    assert_eq!(solo.model.nq(), fx.nq);
    assert_eq!(solo.model.nv(), fx.nv);
    let names: Vec<&str> = solo
        .model
        .joints()
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(names, fx.joint_names);
    assert!((solo.model.total_mass() - fx.total_mass).abs() < 1e-12);
    assert!(fx.samples.len() >= 20);
}

#[test]
fn kinematics_matches_pinocchio() {
    let fx = fixture();
    let solo = Solo12::new().expect("Solo12 loads");
    let model = &solo.model;
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(model.nv());
    for s in &fx.samples {
        let kin = forward_kinematics(model, &mut data, &s.q).expect("valid q");
        for foot in &fx.feet {
            let id = model.frame_id(foot).expect("foot frame");
            let placement = kin.frame_placement(id).expect("frame");
            let expected = &s.foot_placements[foot];
            assert_close(
                "foot translation",
                &s.label,
                placement.translation.as_slice(),
                &expected.translation,
                1e-9,
            );
            let r = DMatrix::from_fn(3, 3, |i, j| placement.rotation[(i, j)]);
            assert_matrix("foot rotation", &s.label, &r, &expected.rotation, 1e-9);
            let jacobians = &s.foot_jacobians[foot];
            for (reference, theirs) in [
                (
                    ReferenceFrame::LocalWorldAligned,
                    &jacobians.local_world_aligned,
                ),
                (ReferenceFrame::Local, &jacobians.local),
                (ReferenceFrame::World, &jacobians.world),
            ] {
                kin.frame_jacobian(id, reference, &mut jac)
                    .expect("jacobian");
                assert_matrix(
                    &format!("{foot} Jacobian {reference:?}"),
                    &s.label,
                    &dyn6(&jac),
                    theirs,
                    1e-9,
                );
            }
        }
        let com = center_of_mass(model, &mut data, &s.q).expect("com");
        assert_close("com", &s.label, com.as_slice(), &s.com, 1e-9);
        let jcom = jacobian_center_of_mass(model, &mut data, &s.q).expect("jcom");
        let jcom = DMatrix::from_fn(3, model.nv(), |i, j| jcom[(i, j)]);
        assert_matrix("com Jacobian", &s.label, &jcom, &s.com_jacobian, 1e-9);
    }
}

#[test]
fn dynamics_matches_pinocchio() {
    let fx = fixture();
    let solo = Solo12::new().expect("Solo12 loads");
    let model = &solo.model;
    let mut data = Data::new(model);
    for s in &fx.samples {
        let m = crba(model, &mut data, &s.q).expect("crba").clone();
        assert_matrix("mass matrix", &s.label, &m, &s.mass_matrix, 1e-9);
        let tau = rnea(model, &mut data, &s.q, &s.v, &s.a).expect("rnea");
        assert_close("rnea", &s.label, tau.as_slice(), &s.rnea, 1e-9);
        let b = nonlinear_effects(model, &mut data, &s.q, &s.v).expect("nle");
        assert_close(
            "nonlinear effects",
            &s.label,
            b.as_slice(),
            &s.nonlinear_effects,
            1e-9,
        );
        let g = generalized_gravity(model, &mut data, &s.q).expect("gravity");
        assert_close("gravity", &s.label, g.as_slice(), &s.gravity_torques, 1e-9);
        let ddq = aba(model, &mut data, &s.q, &s.v, &s.tau).expect("aba");
        assert_close("aba", &s.label, ddq.as_slice(), &s.aba, 1e-8);
    }
}

#[test]
fn centroidal_quantities_match_pinocchio() {
    let fx = fixture();
    let solo = Solo12::new().expect("Solo12 loads");
    let model = &solo.model;
    let mut data = Data::new(model);
    for s in &fx.samples {
        let ag = dyn6(ccrba(model, &mut data, &s.q, &s.v).expect("ccrba"));
        assert_matrix("A_g", &s.label, &ag, &s.centroidal_map, 1e-9);
        assert_close(
            "h_g",
            &s.label,
            data.centroidal_momentum().as_slice(),
            &s.centroidal_momentum,
            1e-9,
        );
        let drift = centroidal_drift(model, &mut data, &s.q, &s.v).expect("drift");
        assert_close(
            "dA_g v",
            &s.label,
            drift.as_slice(),
            &s.centroidal_map_time_variation_times_v,
            1e-9,
        );
        let rate = centroidal_momentum_rate(model, &mut data, &s.q, &s.v, &s.a).expect("rate");
        assert_close(
            "dh_g",
            &s.label,
            rate.as_slice(),
            &s.centroidal_momentum_time_variation,
            1e-9,
        );
    }
}

#[test]
fn configuration_operations_match_pinocchio() {
    let fx = fixture();
    let solo = Solo12::new().expect("Solo12 loads");
    let model = &solo.model;
    let mut q1 = vec![0.0; model.nq()];
    let mut dv = vec![0.0; model.nv()];
    for s in &fx.samples {
        integrate(model, &s.q, &s.integrate_v, &mut q1).expect("integrate");
        // The quaternion's sign is arbitrary: compare the rotations it represents.
        let sign = if q1[3..7]
            .iter()
            .zip(&s.integrate_result[3..7])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            < 0.0
        {
            -1.0
        } else {
            1.0
        };
        let mut ours = q1.clone();
        ours[3..7].iter_mut().for_each(|x| *x *= sign);
        assert_close("integrate", &s.label, &ours, &s.integrate_result, 1e-9);
        difference(model, &s.q, &s.integrate_result, &mut dv).expect("difference");
        assert_close("difference", &s.label, &dv, &s.difference, 1e-9);
    }
}
