//! Internal consistency of the algorithms on random Solo12 states: each algorithm agrees with
//! another that computes the same quantity differently, and every Jacobian agrees with finite
//! differences taken on the configuration manifold (through `integrate`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use solo12_model::{
    Data, Placement, ReferenceFrame, Solo12, aba, ccrba, center_of_mass, centroidal_drift,
    centroidal_momentum_rate, crba, difference, forward_kinematics, integrate,
    jacobian_center_of_mass, random_configuration, rnea,
};

fn solo() -> Solo12 {
    Solo12::new().expect("Solo12 loads")
}

fn normal(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let x: f64 = StandardNormal.sample(rng);
            scale * x
        })
        .collect::<Vec<f64>>()
}

fn state(seed: u64, nv: usize, solo: &Solo12) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let q = random_configuration(&solo.model, &mut rng);
    let v = normal(&mut rng, nv, 1.0);
    let a = normal(&mut rng, nv, 1.0);
    (q, v, a)
}

fn max_abs(x: impl IntoIterator<Item = f64>) -> f64 {
    x.into_iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The rotation vector of a rotation close to the identity, from its skew part (`acos` of the
/// trace loses half the digits at small angles).
fn small_rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5
}

fn displaced(solo: &Solo12, q: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut dv = vec![0.0; solo.model.nv()];
    dv[k] = h;
    let mut out = vec![0.0; solo.model.nq()];
    integrate(&solo.model, q, &dv, &mut out).expect("integrate");
    out
}

proptest! {
    // A fixed seed keeps CI reproducible; the tolerances hold with margin on these 48 states.
    #![proptest_config(ProptestConfig {
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_213),
        ..ProptestConfig::with_cases(48)
    })]

    #[test]
    fn aba_inverts_rnea(seed in any::<u64>()) {
        let solo = solo();
        let model = &solo.model;
        let mut data = Data::new(model);
        let (q, v, a) = state(seed, model.nv(), &solo);
        let tau = rnea(model, &mut data, &q, &v, &a).expect("rnea").clone();
        let ddq = aba(model, &mut data, &q, &v, tau.as_slice()).expect("aba");
        let err = max_abs(ddq.iter().zip(&a).map(|(x, y)| x - y));
        prop_assert!(err < 1e-8, "ABA(RNEA(a)) − a = {err:e}");
    }

    #[test]
    fn crba_equals_mass_matrix_from_rnea(seed in any::<u64>()) {
        let solo = solo();
        let model = &solo.model;
        let nv = model.nv();
        let mut data = Data::new(model);
        let (q, v, _) = state(seed, nv, &solo);
        let b = rnea(model, &mut data, &q, &v, &vec![0.0; nv]).expect("rnea").clone();
        let mut from_rnea = DMatrix::zeros(nv, nv);
        for k in 0..nv {
            let mut e = vec![0.0; nv];
            e[k] = 1.0;
            let col = rnea(model, &mut data, &q, &v, &e).expect("rnea") - &b;
            from_rnea.set_column(k, &col);
        }
        let m = crba(model, &mut data, &q).expect("crba");
        let err = max_abs((m - &from_rnea).iter().copied());
        prop_assert!(err < 1e-10, "CRBA − RNEA columns = {err:e}");
        prop_assert!(max_abs((m - m.transpose()).iter().copied()) == 0.0);
    }

    #[test]
    fn centroidal_map_is_base_rows_of_mass_matrix_at_com(seed in any::<u64>()) {
        let solo = solo();
        let model = &solo.model;
        let nv = model.nv();
        let mut data = Data::new(model);
        let (q, v, _) = state(seed, nv, &solo);
        let m = crba(model, &mut data, &q).expect("crba").clone();
        let com = center_of_mass(model, &mut data, &q).expect("com");
        let base = *forward_kinematics(model, &mut data, &q).expect("fk").joint_placement(0).expect("base");
        // Base rows of M are the robot's momentum in the base frame, at the base origin; move them
        // to the CoM on world axes.
        let to_com = Placement::new(base.rotation, base.translation - com);
        let ag = ccrba(model, &mut data, &q, &v).expect("ccrba").clone();
        for k in 0..nv {
            let col = m.column(k);
            let f = solo12_model::Force::new(
                Vector3::new(col[0], col[1], col[2]),
                Vector3::new(col[3], col[4], col[5]),
            );
            let expected = to_com.act_force(&f).to_vector();
            let err = max_abs((ag.column(k) - expected).iter().copied());
            prop_assert!(err < 1e-12, "column {k}: {err:e}");
        }
        let h = data.centroidal_momentum();
        let hv = &ag * DVector::from_column_slice(&v);
        prop_assert!(max_abs((h - hv).iter().copied()) < 1e-12);
    }

    #[test]
    fn frame_jacobians_match_finite_differences(seed in any::<u64>()) {
        let solo = solo();
        let model = &solo.model;
        let nv = model.nv();
        let mut data = Data::new(model);
        let (q, _, _) = state(seed, nv, &solo);
        let h = 1e-6;
        for &foot in &solo.feet {
            let mut j = Matrix6xX::zeros(nv);
            let mut j_local = Matrix6xX::zeros(nv);
            let mut j_world = Matrix6xX::zeros(nv);
            let (p0, r0) = {
                let kin = forward_kinematics(model, &mut data, &q).expect("fk");
                kin.frame_jacobian(foot, ReferenceFrame::LocalWorldAligned, &mut j).expect("J");
                kin.frame_jacobian(foot, ReferenceFrame::Local, &mut j_local).expect("J");
                kin.frame_jacobian(foot, ReferenceFrame::World, &mut j_world).expect("J");
                let m = kin.frame_placement(foot).expect("frame");
                (m.translation, m.rotation)
            };
            for k in 0..nv {
                let plus = forward_kinematics(model, &mut data, &displaced(&solo, &q, k, h)).expect("fk").frame_placement(foot).expect("f");
                let minus = forward_kinematics(model, &mut data, &displaced(&solo, &q, k, -h)).expect("fk").frame_placement(foot).expect("f");
                let dp = (plus.translation - minus.translation) / (2.0 * h);
                let dw = small_rotation_vector(&(plus.rotation * minus.rotation.transpose())) / (2.0 * h);
                let col = j.column(k);
                let err_lin = max_abs((Vector3::new(col[0], col[1], col[2]) - dp).iter().copied());
                let err_ang = max_abs((Vector3::new(col[3], col[4], col[5]) - dw).iter().copied());
                prop_assert!(err_lin < 1e-7 && err_ang < 1e-7, "LWA column {k}: {err_lin:e} {err_ang:e}");
                // Local is the same motion on the frame's axes; World is at the world origin.
                let rt: Matrix3<f64> = r0.transpose();
                let cl = j_local.column(k);
                prop_assert!(max_abs((Vector3::new(cl[0], cl[1], cl[2]) - rt * dp).iter().copied()) < 1e-7);
                prop_assert!(max_abs((Vector3::new(cl[3], cl[4], cl[5]) - rt * dw).iter().copied()) < 1e-7);
                let cw = j_world.column(k);
                let v_origin = dp - dw.cross(&p0);
                prop_assert!(max_abs((Vector3::new(cw[0], cw[1], cw[2]) - v_origin).iter().copied()) < 1e-7);
            }
        }
    }

    #[test]
    fn com_jacobian_and_centroidal_drift_match_finite_differences(seed in any::<u64>()) {
        let solo = solo();
        let model = &solo.model;
        let nv = model.nv();
        let mut data = Data::new(model);
        let (q, v, _) = state(seed, nv, &solo);
        let h = 1e-6;
        let jcom = jacobian_center_of_mass(model, &mut data, &q).expect("jcom").clone();
        for k in 0..nv {
            let plus = center_of_mass(model, &mut data, &displaced(&solo, &q, k, h)).expect("com");
            let minus = center_of_mass(model, &mut data, &displaced(&solo, &q, k, -h)).expect("com");
            let err = max_abs((jcom.column(k) - (plus - minus) / (2.0 * h)).iter().copied());
            prop_assert!(err < 1e-8, "CoM Jacobian column {k}: {err:e}");
        }
        // (dA_g/dt) v = d/dt [A_g(q(t))] v along q(t) = q ⊕ t v.
        let drift = centroidal_drift(model, &mut data, &q, &v).expect("drift");
        let step = |s: f64| {
            let dv: Vec<f64> = v.iter().map(|x| x * s).collect();
            let mut qs = vec![0.0; model.nq()];
            integrate(model, &q, &dv, &mut qs).expect("integrate");
            qs
        };
        let ag_plus = ccrba(model, &mut Data::new(model), &step(h), &v).expect("ccrba").clone();
        let ag_minus = ccrba(model, &mut Data::new(model), &step(-h), &v).expect("ccrba").clone();
        let fd = (ag_plus - ag_minus) / (2.0 * h) * DVector::from_column_slice(&v);
        let err = max_abs((drift - fd).iter().copied());
        prop_assert!(err < 1e-6 * (1.0 + max_abs(drift.iter().copied())), "drift: {err:e}");
    }

    #[test]
    fn difference_inverts_integrate(seed in any::<u64>(), scale in 0.01f64..1.0) {
        let solo = solo();
        let model = &solo.model;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let q = random_configuration(model, &mut rng);
        let mut dv = normal(&mut rng, model.nv(), scale);
        // The logarithm inverts the exponential for rotations of angle below π.
        let angle = (dv[3] * dv[3] + dv[4] * dv[4] + dv[5] * dv[5]).sqrt();
        if angle > 3.0 {
            dv[3..6].iter_mut().for_each(|w| *w *= 3.0 / angle);
        }
        let mut q1 = vec![0.0; model.nq()];
        integrate(model, &q, &dv, &mut q1).expect("integrate");
        let mut back = vec![0.0; model.nv()];
        difference(model, &q, &q1, &mut back).expect("difference");
        let err = max_abs(back.iter().zip(&dv).map(|(a, b)| a - b));
        prop_assert!(err < 1e-10, "difference(q, integrate(q, dv)) − dv = {err:e}");
    }

    #[test]
    fn free_fall_changes_momentum_by_gravity_only(seed in any::<u64>()) {
        let solo = solo();
        let model = &solo.model;
        let nv = model.nv();
        let mut data = Data::new(model);
        let (q, v, _) = state(seed, nv, &solo);
        let ddq = aba(model, &mut data, &q, &v, &vec![0.0; nv]).expect("aba").clone();
        let rate = centroidal_momentum_rate(model, &mut data, &q, &v, ddq.as_slice()).expect("rate");
        let m = model.total_mass();
        let expected = [0.0, 0.0, -9.81 * m, 0.0, 0.0, 0.0];
        let err = max_abs(rate.iter().zip(&expected).map(|(a, b)| a - b));
        prop_assert!(err < 1e-9, "dh/dt − (m g, 0) = {err:e}");
    }
}
