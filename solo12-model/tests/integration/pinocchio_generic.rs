//! A generic robot (unaligned and rotated revolute joints, a prismatic joint, fixed links with
//! rotated origins, a branch), with a fixed and with a floating base, agrees with Pinocchio 4.0.0:
//! frame placements and Jacobians, CoM and its Jacobian, mass matrix, RNEA, ABA, `A_g`, `h_g`.
//! The fixture is written by `tools/pinocchio/make_generic_fixture.py`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;

use nalgebra::Matrix6xX;
use serde::Deserialize;
use solo12_model::{
    BaseKind, Data, ReferenceFrame, aba, ccrba, center_of_mass, crba, forward_kinematics,
    jacobian_center_of_mass, model_from_str, rnea,
};

#[derive(Deserialize)]
struct FrameSample {
    translation: Vec<f64>,
    rotation: Vec<Vec<f64>>,
    jacobian_local_world_aligned: Vec<Vec<f64>>,
    jacobian_local: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    frames: HashMap<String, FrameSample>,
    com: Vec<f64>,
    com_jacobian: Vec<Vec<f64>>,
    mass_matrix: Vec<Vec<f64>>,
    rnea: Vec<f64>,
    aba: Vec<f64>,
    centroidal_map: Vec<Vec<f64>>,
    centroidal_momentum: Vec<f64>,
}

#[derive(Deserialize)]
struct Robot {
    nq: usize,
    nv: usize,
    joint_names: Vec<String>,
    samples: Vec<Sample>,
}

#[derive(Deserialize)]
struct Fixture {
    frames: Vec<String>,
    fixed: Robot,
    floating: Robot,
}

fn flatten(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn row_major<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

fn assert_close(what: &str, ours: &[f64], theirs: &[f64], tol: f64) {
    assert_eq!(ours.len(), theirs.len(), "{what}: size");
    let scale = theirs.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let err = ours
        .iter()
        .zip(theirs)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(err <= tol * scale, "{what}: {err:e}");
}

fn check(robot: &Robot, base: BaseKind, frames: &[String]) {
    let urdf = include_str!("../fixtures/generic_robot.urdf");
    let model = model_from_str(urdf, base).expect("loads");
    assert_eq!((model.nq(), model.nv()), (robot.nq, robot.nv));
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<&str> = robot.joint_names.iter().map(String::as_str).collect();
    assert_eq!(names, expected);
    let mut data = Data::new(&model);
    let mut jac = Matrix6xX::zeros(model.nv());
    for s in &robot.samples {
        let kin = forward_kinematics(&model, &mut data, &s.q).expect("fk");
        for name in frames {
            let id = model.frame_id(name).expect("frame");
            let theirs = &s.frames[name];
            let placement = kin.frame_placement(id).expect("frame");
            assert_close(
                "translation",
                placement.translation.as_slice(),
                &theirs.translation,
                1e-9,
            );
            assert_close(
                "rotation",
                &row_major(&placement.rotation),
                &flatten(&theirs.rotation),
                1e-9,
            );
            kin.frame_jacobian(id, ReferenceFrame::LocalWorldAligned, &mut jac)
                .expect("J");
            assert_close(
                &format!("{name} J lwa"),
                &row_major(&jac),
                &flatten(&theirs.jacobian_local_world_aligned),
                1e-9,
            );
            kin.frame_jacobian(id, ReferenceFrame::Local, &mut jac)
                .expect("J");
            assert_close(
                &format!("{name} J local"),
                &row_major(&jac),
                &flatten(&theirs.jacobian_local),
                1e-9,
            );
        }
        let com = center_of_mass(&model, &mut data, &s.q).expect("com");
        assert_close("com", com.as_slice(), &s.com, 1e-9);
        let jcom = jacobian_center_of_mass(&model, &mut data, &s.q).expect("jcom");
        assert_close(
            "com Jacobian",
            &row_major(jcom),
            &flatten(&s.com_jacobian),
            1e-9,
        );
        let m = crba(&model, &mut data, &s.q).expect("crba");
        assert_close("mass matrix", &row_major(m), &flatten(&s.mass_matrix), 1e-9);
        let tau = rnea(&model, &mut data, &s.q, &s.v, &s.a).expect("rnea");
        assert_close("rnea", tau.as_slice(), &s.rnea, 1e-9);
        let ddq = aba(&model, &mut data, &s.q, &s.v, &s.tau).expect("aba");
        assert_close("aba", ddq.as_slice(), &s.aba, 1e-8);
        let ag = ccrba(&model, &mut data, &s.q, &s.v).expect("ccrba");
        assert_close("A_g", &row_major(ag), &flatten(&s.centroidal_map), 1e-9);
        assert_close(
            "h_g",
            data.centroidal_momentum().as_slice(),
            &s.centroidal_momentum,
            1e-9,
        );
    }
}

#[test]
fn generic_robot_matches_pinocchio() {
    let fixture: Fixture =
        serde_json::from_str(include_str!("../fixtures/pinocchio_generic.json")).expect("fixture");
    check(&fixture.fixed, BaseKind::Fixed, &fixture.frames);
    check(&fixture.floating, BaseKind::Floating, &fixture.frames);
}
