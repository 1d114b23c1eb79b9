//! After a `Data` is built, the algorithms allocate nothing: a counting global allocator sees no
//! allocation while they run.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Matrix6xX;
use solo12_model::{
    Data, ReferenceFrame, Solo12, aba, ccrba, center_of_mass, centroidal_drift, compute_all_terms,
    crba, difference, forward_kinematics, generalized_gravity, integrate, jacobian_center_of_mass,
    nonlinear_effects, rnea,
};
use test_support::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn algorithms_do_not_allocate() {
    let solo = Solo12::new().expect("Solo12 loads");
    let model = &solo.model;
    let mut data = Data::new(model);
    let q: Vec<f64> = solo.standing.iter().copied().collect();
    let v: Vec<f64> = (0..model.nv()).map(|i| 0.1 * i as f64 - 0.5).collect();
    let a: Vec<f64> = (0..model.nv()).map(|i| 0.3 - 0.05 * i as f64).collect();
    let mut jac = Matrix6xX::zeros(model.nv());
    let mut q_next = vec![0.0; model.nq()];
    let mut dq = vec![0.0; model.nv()];

    let ((), allocations) = count_allocations(|| {
        for _ in 0..3 {
            {
                let kin = forward_kinematics(model, &mut data, &q).expect("fk");
                for &foot in &solo.feet {
                    kin.frame_jacobian(foot, ReferenceFrame::LocalWorldAligned, &mut jac)
                        .expect("J");
                    let _ = kin.frame_placement(foot).expect("frame");
                }
            }
            center_of_mass(model, &mut data, &q).expect("com");
            jacobian_center_of_mass(model, &mut data, &q).expect("jcom");
            crba(model, &mut data, &q).expect("crba");
            compute_all_terms(model, &mut data, &q, &v).expect("all terms");
            rnea(model, &mut data, &q, &v, &a).expect("rnea");
            nonlinear_effects(model, &mut data, &q, &v).expect("nle");
            generalized_gravity(model, &mut data, &q).expect("g");
            aba(model, &mut data, &q, &v, &a).expect("aba");
            ccrba(model, &mut data, &q, &v).expect("ccrba");
            centroidal_drift(model, &mut data, &q, &v).expect("drift");
            integrate(model, &q, &v, &mut q_next).expect("integrate");
            difference(model, &q, &q_next, &mut dq).expect("difference");
        }
    });
    assert_eq!(allocations, 0, "allocations during the algorithms");
}
