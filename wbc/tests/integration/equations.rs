//! The controller computes eq. (3) and eq. (5) as written: recomputed here from the model at
//! random states and references, with independent tools — the orientation error through
//! nalgebra's own logarithm, the foot and contact-point Jacobians by central finite
//! differences through `integrate` (the contact point is the material point of the foot ball
//! `ρ` below the foot frame, on world axes) — and compared with the tick's output.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_wbc::{AllocationStatus, BaseStiffness, ControlStatus, WbcSettings};
use nalgebra::{DMatrix, Matrix3xX, Quaternion, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use solo12_model::{Data, Solo12, ccrba, forward_kinematics, generalized_gravity, integrate};

fn rotation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// Position of the material point that sits `offset` (world) from foot `f`'s frame at `q0`,
/// at configuration `q`.
fn material_point(
    solo: &Solo12,
    data: &mut Data,
    q0: &[f64],
    q: &[f64],
    f: usize,
    offset: &Vector3<f64>,
) -> Vector3<f64> {
    let kin = forward_kinematics(&solo.model, data, q0).unwrap();
    let r0 = kin.frame_placement(solo.feet[f]).unwrap().rotation;
    let local = r0.transpose() * offset;
    let kin = forward_kinematics(&solo.model, data, q).unwrap();
    let m = kin.frame_placement(solo.feet[f]).unwrap();
    m.translation + m.rotation * local
}

/// 3 × nv Jacobian of that material point by central differences through `integrate`.
fn fd_jacobian(
    solo: &Solo12,
    data: &mut Data,
    q: &[f64],
    f: usize,
    offset: &Vector3<f64>,
) -> Matrix3xX<f64> {
    let nv = solo.model.nv();
    let h = 1e-6;
    let mut j = Matrix3xX::zeros(nv);
    let (mut qp, mut qm) = (vec![0.0; q.len()], vec![0.0; q.len()]);
    for k in 0..nv {
        let mut dv = vec![0.0; nv];
        dv[k] = h;
        integrate(&solo.model, q, &dv, &mut qp).unwrap();
        dv[k] = -h;
        integrate(&solo.model, q, &dv, &mut qm).unwrap();
        let d = (material_point(solo, data, q, &qp, f, offset)
            - material_point(solo, data, q, &qm, f, offset))
            / (2.0 * h);
        j.set_column(k, &d);
    }
    j
}

#[test]
fn eq3_and_eq5_as_written() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let settings = WbcSettings::solo12().unwrap();
    let mut wbc = common::controller();
    let mut data = Data::new(&solo.model);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut worst = [0.0_f64; 3];
    let mut exact = 0;
    let mut unclamped = 0;
    for case in 0..60 {
        let mut r = |s: f64| rng.random_range(-s..s);
        let mut dq = vec![0.0; 18];
        for (k, x) in dq.iter_mut().enumerate() {
            *x = if k < 6 { r(0.01) } else { r(0.1) };
        }
        let mut q = vec![0.0; 19];
        integrate(&solo.model, &q0, &dq, &mut q).unwrap();
        let v: Vec<f64> = (0..18)
            .map(|k| if k < 6 { r(0.05) } else { r(1.0) })
            .collect();
        let mut reference = wbc.hold_reference(&q0).unwrap();
        reference.com += Vector3::new(r(0.01), r(0.01), r(0.01));
        reference.linear_momentum = Vector3::new(r(0.2), r(0.2), r(0.2));
        reference.angular_momentum = Vector3::new(r(0.02), r(0.02), r(0.02));
        reference.base_orientation = UnitQuaternion::from_euler_angles(r(0.05), r(0.05), r(0.05));
        reference.wrench.force += Vector3::new(r(2.0), r(2.0), r(3.0));
        reference.wrench.moment += Vector3::new(r(0.2), r(0.2), r(0.2));
        for (i, f) in reference.feet.iter_mut().enumerate() {
            f.position += Vector3::new(r(0.01), r(0.01), r(0.01));
            f.velocity = Vector3::new(r(0.1), r(0.1), r(0.1));
            f.in_contact = case % 5 != i;
        }
        let c = wbc.tick(&q, &v, &reference).unwrap().clone();
        assert_eq!(c.status, ControlStatus::Ok);
        if !c.clamp.any() {
            unclamped += 1;
        }
        if c.allocation == AllocationStatus::Exact {
            exact += 1;
        }

        // Eq. (3).
        ccrba(&solo.model, &mut data, &q, &v).unwrap();
        let com = *data.com();
        let h = *data.centroidal_momentum();
        let (l, k) = (
            h.fixed_rows::<3>(0).into_owned(),
            h.fixed_rows::<3>(3).into_owned(),
        );
        let e_rot = (reference.base_orientation * rotation(&q).inverse()).scaled_axis();
        let g = &settings.centroidal;
        let kc = g.com_frequency.component_mul(&g.com_frequency) * solo.model.total_mass();
        let BaseStiffness::Stiffness(kb) = g.kb else {
            panic!("Solo12's preset gives Kb in N·m/rad");
        };
        let force = reference.wrench.force
            + kc.component_mul(&(reference.com - com))
            + g.dc.component_mul(&(reference.linear_momentum - l));
        let moment = reference.wrench.moment
            + kb.component_mul(&e_rot)
            + g.db.component_mul(&(reference.angular_momentum - k));
        let dw = (c.desired_wrench.force - force)
            .amax()
            .max((c.desired_wrench.moment - moment).amax());
        worst[0] = worst[0].max(dw);

        // Eq. (5), with finite-difference Jacobians.
        let mut tau = DMatrix::from_column_slice(
            18,
            1,
            generalized_gravity(&solo.model, &mut data, &q)
                .unwrap()
                .as_slice(),
        );
        let vv = nalgebra::DVector::from_column_slice(&v);
        let rho = Vector3::new(0.0, 0.0, -settings.contact_offset);
        for f in 0..4 {
            let jf = fd_jacobian(&solo, &mut data, &q, f, &Vector3::zeros());
            let jc = fd_jacobian(&solo, &mut data, &q, f, &rho);
            let kin = forward_kinematics(&solo.model, &mut data, &q).unwrap();
            let p = kin.frame_placement(solo.feet[f]).unwrap().translation;
            let pd = &jf * &vv;
            let gains = if reference.feet[f].in_contact {
                &settings.stance
            } else {
                &settings.swing
            };
            let imp = gains
                .stiffness
                .component_mul(&(reference.feet[f].position - p))
                + gains
                    .damping
                    .component_mul(&(reference.feet[f].velocity - pd));
            tau += jc.transpose() * (-c.forces[f]) + jf.transpose() * imp;
            worst[2] = worst[2].max((c.feet[f] - p).amax());
        }
        for j in 0..12 {
            let limit = wbc.torque_limits()[j];
            worst[1] = worst[1].max((c.torques[j] - tau[6 + j].clamp(-limit, limit)).abs());
        }
    }
    println!(
        "60 random states ({exact} exact allocations, {unclamped} without clamping): max |W − W_eq3| {:.1e}, max |τ − τ_eq5| {:.1e} N·m (finite-difference Jacobians), max foot position error {:.1e} m",
        worst[0], worst[1], worst[2]
    );
    assert!(worst[0] < 1e-10, "eq. (3) off by {}", worst[0]);
    assert!(worst[1] < 1e-7, "eq. (5) off by {}", worst[1]);
    assert!(worst[2] < 1e-12);
    assert!(exact > 5 && unclamped > 10);
}
