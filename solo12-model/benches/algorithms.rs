//! Timings of each algorithm on Solo12 at a random state (inputs built outside the timed closure).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Matrix6xX;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use solo12_model::{
    Data, ReferenceFrame, Solo12, aba, ccrba, center_of_mass, centroidal_drift, crba,
    forward_kinematics, integrate, jacobian_center_of_mass, random_configuration, rnea,
};

fn algorithms(c: &mut Criterion) {
    let Ok(solo) = Solo12::new() else {
        return;
    };
    let model = &solo.model;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let q = random_configuration(model, &mut rng);
    let v: Vec<f64> = (0..model.nv())
        .map(|i| ((i * 37 % 11) as f64 - 5.0) * 0.2)
        .collect();
    let a: Vec<f64> = (0..model.nv())
        .map(|i| ((i * 53 % 7) as f64 - 3.0) * 0.5)
        .collect();
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(model.nv());
    let mut q_next = vec![0.0; model.nq()];

    c.bench_function("rnea", |b| {
        b.iter(|| {
            rnea(
                model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .map(|t| t[6])
        })
    });
    c.bench_function("crba", |b| {
        b.iter(|| crba(model, &mut data, black_box(&q)).map(|m| m[(0, 0)]))
    });
    c.bench_function("aba", |b| {
        b.iter(|| {
            aba(
                model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .map(|t| t[6])
        })
    });
    c.bench_function("ccrba", |b| {
        b.iter(|| ccrba(model, &mut data, black_box(&q), black_box(&v)).map(|m| m[(0, 0)]))
    });
    c.bench_function("centroidal_drift", |b| {
        b.iter(|| centroidal_drift(model, &mut data, black_box(&q), black_box(&v)))
    });
    c.bench_function("forward_kinematics", |b| {
        b.iter(|| forward_kinematics(model, &mut data, black_box(&q)).is_ok())
    });
    c.bench_function("fk_and_four_foot_jacobians", |b| {
        b.iter(|| {
            let kin = forward_kinematics(model, &mut data, black_box(&q))?;
            for &foot in &solo.feet {
                kin.frame_jacobian(foot, ReferenceFrame::LocalWorldAligned, &mut jac)?;
            }
            Ok::<f64, solo12_model::ModelError>(jac[(0, 0)])
        })
    });
    c.bench_function("center_of_mass", |b| {
        b.iter(|| center_of_mass(model, &mut data, black_box(&q)))
    });
    c.bench_function("jacobian_center_of_mass", |b| {
        b.iter(|| jacobian_center_of_mass(model, &mut data, black_box(&q)).map(|j| j[(0, 0)]))
    });
    c.bench_function("integrate", |b| {
        b.iter(|| integrate(model, black_box(&q), black_box(&v), &mut q_next))
    });
}

criterion_group!(benches, algorithms);
criterion_main!(benches);
