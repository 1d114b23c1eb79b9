//! Finite but huge input: every public numerical function returns finite values or a typed
//! error (`NonFiniteResult` when the result overflows `f64`), never NaN or infinity as `Ok`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{Matrix6xX, Vector3};
use rand::SeedableRng;
use solo12_model::{
    BaseKind, Data, Model, ModelError, ReferenceFrame, Solo12, aba, ccrba, center_of_mass,
    centroidal_drift, centroidal_momentum_rate, compute_all_terms, crba, difference,
    forward_kinematics, generalized_gravity, integrate, jacobian_center_of_mass, model_from_str,
    nonlinear_effects, normalize, quaternion_to_rpy, random_configuration, rnea, rpy_to_quaternion,
};

const GENERIC: &str = include_str!("../fixtures/generic_robot.urdf");

fn finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

fn is_overflow(e: &ModelError, prefix: &str) -> bool {
    matches!(e, ModelError::NonFiniteResult { what, .. } if what.starts_with(prefix))
}

/// Velocities of 1e160: their products overflow, and RNEA, ABA, `compute_all_terms` and
/// `integrate` say so.
#[test]
fn huge_velocities_are_an_error_not_nan() {
    let solo = Solo12::new().unwrap();
    let model = &solo.model;
    let mut data = Data::new(model);
    let q = solo.standing.as_slice();
    let v = vec![1e160; model.nv()];
    let zero = vec![0.0; model.nv()];
    let e = rnea(model, &mut data, q, &v, &zero).unwrap_err();
    assert!(is_overflow(&e, "rnea"), "{e}");
    let e = nonlinear_effects(model, &mut data, q, &v).unwrap_err();
    assert!(is_overflow(&e, "nonlinear_effects"), "{e}");
    let e = aba(model, &mut data, q, &v, &zero).unwrap_err();
    assert!(is_overflow(&e, "aba"), "{e}");
    let e = compute_all_terms(model, &mut data, q, &v).unwrap_err();
    assert!(is_overflow(&e, "compute_all_terms"), "{e}");
    let e = centroidal_drift(model, &mut data, q, &v).unwrap_err();
    assert!(is_overflow(&e, "centroidal_drift"), "{e}");
    let mut out = vec![0.0; model.nq()];
    let e = integrate(model, q, &v, &mut out).unwrap_err();
    assert!(is_overflow(&e, "integrate"), "{e}");
    // The momentum itself, linear in v, is finite.
    let ag = ccrba(model, &mut data, q, &v).unwrap();
    assert!(finite(ag.as_slice()) && finite(data.centroidal_momentum().as_slice()));
}

/// Runs every algorithm at `(q, v, a)`; asserts that each `Ok` is finite and returns how many
/// returned an error.
fn errors_at(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) -> usize {
    let mut errors = 0;
    let mut count = |ok: Option<bool>| match ok {
        Some(finite) => assert!(finite),
        None => errors += 1,
    };
    count(
        rnea(model, data, q, v, a)
            .ok()
            .map(|t| finite(t.as_slice())),
    );
    count(
        nonlinear_effects(model, data, q, v)
            .ok()
            .map(|t| finite(t.as_slice())),
    );
    count(
        generalized_gravity(model, data, q)
            .ok()
            .map(|t| finite(t.as_slice())),
    );
    count(aba(model, data, q, v, a).ok().map(|d| finite(d.as_slice())));
    count(crba(model, data, q).ok().map(|m| finite(m.as_slice())));
    count(ccrba(model, data, q, v).ok().map(|g| finite(g.as_slice())));
    count(
        centroidal_drift(model, data, q, v)
            .ok()
            .map(|d| finite(d.as_slice())),
    );
    count(
        centroidal_momentum_rate(model, data, q, v, a)
            .ok()
            .map(|d| finite(d.as_slice())),
    );
    count(
        center_of_mass(model, data, q)
            .ok()
            .map(|c| finite(c.as_slice())),
    );
    count(
        jacobian_center_of_mass(model, data, q)
            .ok()
            .map(|j| finite(j.as_slice())),
    );
    let mut out = vec![0.0; model.nq()];
    count(integrate(model, q, v, &mut out).ok().map(|()| finite(&out)));
    let mut dq = vec![0.0; model.nv()];
    count(
        difference(model, &solo12_model::neutral(model), q, &mut dq)
            .ok()
            .map(|()| finite(&dq)),
    );
    let mut q_norm = q.to_vec();
    count(normalize(model, &mut q_norm).ok().map(|()| finite(&q_norm)));
    let all_terms = compute_all_terms(model, data, q, v).is_ok();
    count(
        all_terms.then(|| finite(data.mass_matrix().as_slice()) && finite(data.tau().as_slice())),
    );
    match forward_kinematics(model, data, q) {
        Ok(kin) => {
            let mut jac = Matrix6xX::zeros(model.nv());
            for id in (0..model.frames().len()).map(solo12_model::FrameId) {
                count(
                    kin.frame_placement(id)
                        .ok()
                        .map(|p| finite(p.rotation.as_slice()) && finite(p.translation.as_slice())),
                );
                for reference in [
                    ReferenceFrame::World,
                    ReferenceFrame::Local,
                    ReferenceFrame::LocalWorldAligned,
                ] {
                    count(
                        kin.frame_jacobian(id, reference, &mut jac)
                            .ok()
                            .map(|()| finite(jac.as_slice())),
                    );
                }
            }
        }
        Err(_) => errors += 1,
    }
    errors
}

/// Over Solo12 and a generic robot (a prismatic joint, unaligned axes, fixed and floating base),
/// at random states scaled by 1 to 1e308: no `Ok` holds a non-finite value; unscaled states give
/// no error, and the largest scales give errors.
#[test]
fn every_result_is_finite_or_an_error() {
    let models = [
        Solo12::new().unwrap().model,
        model_from_str(GENERIC, BaseKind::Floating).unwrap(),
        model_from_str(GENERIC, BaseKind::Fixed).unwrap(),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
    for model in &models {
        let mut data = Data::new(model);
        let floating = model.base() == BaseKind::Floating;
        for scale in [1.0, 1e10, 1e100, 1e150, 1e160, 1e200, 1e300, 1.7e308] {
            let mut q = random_configuration(model, &mut rng);
            // Every coordinate but the base quaternion grows with the scale.
            for (i, x) in q.iter_mut().enumerate() {
                if !(floating && (3..7).contains(&i)) {
                    *x *= scale;
                }
            }
            let v: Vec<f64> = (0..model.nv())
                .map(|i| scale * (0.3 + 0.1 * i as f64))
                .collect();
            let a: Vec<f64> = v.iter().map(|x| -0.5 * x).collect();
            let errors = errors_at(model, &mut data, &q, &v, &a);
            if scale == 1.0 {
                assert_eq!(errors, 0, "{}", model.name());
            }
            if scale > 1e300 {
                assert!(errors > 0, "{} at {scale:e}", model.name());
            }
        }
    }
}

/// A body of 1e300 kg whose centre of mass is 1e5 m from its joint: the model is finite and
/// loads, but its rotational inertia about the joint (`m c²` = 1e310) is not, and CRBA, RNEA and
/// CCRBA report the overflow.
#[test]
fn a_heavy_far_body_overflows_in_the_algorithms() {
    let text = r#"<robot name="heavy"><link name="a"><inertial><origin xyz="1e5 0 0"/>
      <mass value="1e300"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
      </inertial></link></robot>"#;
    let model = model_from_str(text, BaseKind::Floating).unwrap();
    assert_eq!(model.total_mass(), 1e300);
    let mut data = Data::new(&model);
    let q = solo12_model::neutral(&model);
    let v = vec![1.0; model.nv()];
    let e = crba(&model, &mut data, &q).unwrap_err();
    assert!(is_overflow(&e, "crba"), "{e}");
    let e = rnea(&model, &mut data, &q, &v, &v).unwrap_err();
    assert!(is_overflow(&e, "rnea"), "{e}");
    let e = ccrba(&model, &mut data, &q, &v).unwrap_err();
    assert!(is_overflow(&e, "ccrba"), "{e}");
}

#[test]
fn set_gravity_refuses_non_finite_values() {
    let mut model = Solo12::new().unwrap().model;
    for bad in [f64::NAN, f64::INFINITY] {
        let e = model
            .set_gravity(Vector3::new(0.0, bad, -9.81))
            .unwrap_err();
        assert!(
            matches!(&e, ModelError::NonFinite { what, index: 1 } if what == "gravity"),
            "{e}"
        );
    }
    assert_eq!(model.gravity(), Vector3::new(0.0, 0.0, -9.81));
    model.set_gravity(Vector3::new(0.0, 0.0, -1.62)).unwrap();
    assert_eq!(model.gravity().z, -1.62);
}

/// A base quaternion whose norm overflows cannot be normalised: it is refused, as a zero one is.
#[test]
fn a_base_quaternion_whose_norm_overflows_is_refused() {
    let solo = Solo12::new().unwrap();
    let mut data = Data::new(&solo.model);
    let mut q = solo.standing.as_slice().to_vec();
    q[3..7].copy_from_slice(&[1e200, 0.0, 0.0, 1e200]);
    let e = forward_kinematics(&solo.model, &mut data, &q).unwrap_err();
    assert!(matches!(e, ModelError::DegenerateQuaternion { norm } if norm.is_infinite()));
    let e = normalize(&solo.model, &mut q).unwrap_err();
    assert!(matches!(e, ModelError::DegenerateQuaternion { .. }));
}

#[test]
fn roll_pitch_yaw_conversions_check_their_input() {
    // A finite quaternion of any size is normalised without overflow.
    let big = quaternion_to_rpy([1e300, 0.0, 0.0, 1e300]).unwrap();
    let unit = quaternion_to_rpy([1.0, 0.0, 0.0, 1.0]).unwrap();
    assert!((big - unit).norm() < 1e-15);
    assert!((unit.x - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!(matches!(
        quaternion_to_rpy([0.0; 4]),
        Err(ModelError::DegenerateQuaternion { .. })
    ));
    assert!(matches!(
        quaternion_to_rpy([0.0, f64::NAN, 0.0, 1.0]),
        Err(ModelError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        rpy_to_quaternion(&Vector3::new(0.0, 0.0, f64::INFINITY)),
        Err(ModelError::NonFinite { index: 2, .. })
    ));
    let q = rpy_to_quaternion(&Vector3::new(1e300, -1e300, 3.0)).unwrap();
    assert!(finite(&q) && (q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
}

/// Joint limits of ±1e308 span a range wider than `f64`: sampling within them neither panics nor
/// leaves them.
#[test]
fn random_configurations_within_the_widest_limits() {
    let mut model = Solo12::new().unwrap().model;
    model
        .set_joint_limits("FL_HAA", -1e308, 1e308, 1.0)
        .unwrap();
    let index = model.joints()[model.joint_index("FL_HAA").unwrap()].idx_q;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for _ in 0..100 {
        let q = random_configuration(&model, &mut rng);
        assert!(finite(&q));
        assert!(q[index].abs() <= 1e308);
    }
}
