//! MLP inference benches: single sample (hand-written loop and faer GEMV) and batches, for the
//! paper's architecture at the paper's input width (1977 for Solo12), in f32 and f64; and the
//! single sample in f32 for wider hidden layers (`MlpConfig::paper_with_widths`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use std::hint::black_box;

use centroidal_net::{BatchWorkspace, FeatureLayout, Mlp, MlpConfig, Scalar};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn inputs<T: Scalar>(n: usize, d: usize) -> Vec<T> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..n * d)
        .map(|_| T::from_f64(rng.random_range(-2.0..2.0)))
        .collect()
}

fn single<T: Scalar>(c: &mut Criterion, name: &str) {
    let d = FeatureLayout::solo12().width();
    let Ok(mlp) = Mlp::<T>::new(&MlpConfig::paper(d), 0) else {
        return;
    };
    let x = inputs::<T>(1, d);
    let mut y = vec![T::zero_(); 15];
    let mut ws = mlp.workspace();
    c.bench_function(&format!("single_sample_{name}_hand_written"), |b| {
        b.iter(|| {
            let r = mlp.forward_one(&mut ws, black_box(&x), &mut y);
            black_box((&r, &y));
        })
    });
    let mut bws = BatchWorkspace::new(&mlp, 1);
    c.bench_function(&format!("single_sample_{name}_faer"), |b| {
        b.iter(|| {
            let r = mlp.forward_batch_into(&mut bws, black_box(&x), 1, &mut y);
            black_box((&r, &y));
        })
    });
}

fn batch(c: &mut Criterion) {
    let d = FeatureLayout::solo12().width();
    let Ok(mlp) = Mlp::<f32>::new(&MlpConfig::paper(d), 0) else {
        return;
    };
    let mut g = c.benchmark_group("batch_inference_f32");
    for n in [64usize, 256, 1024] {
        let x = inputs::<f32>(n, d);
        let mut y = vec![0.0f32; 15 * n];
        let mut ws = BatchWorkspace::new(&mlp, n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| {
                let r = mlp.forward_batch_into(&mut ws, black_box(&x), n, &mut y);
                black_box((&r, &y));
            })
        });
    }
    g.finish();
}

/// The hand-written single-sample kernel in f32 for the paper's widths and wider ones.
fn widths(c: &mut Criterion) {
    let d = FeatureLayout::solo12().width();
    let x = inputs::<f32>(1, d);
    let mut y = vec![0.0f32; 15];
    let mut g = c.benchmark_group("single_sample_f32_widths");
    for w in [
        [32, 128, 128],
        [64, 128, 128],
        [128, 128, 128],
        [256, 256, 256],
    ] {
        let Ok(mlp) = Mlp::<f32>::new(&MlpConfig::paper_with_widths(d, w), 0) else {
            return;
        };
        let mut ws = mlp.workspace();
        let name = format!("{}_{}_{}", w[0], w[1], w[2]);
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let r = mlp.forward_one(&mut ws, black_box(&x), &mut y);
                black_box((&r, &y));
            })
        });
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    single::<f32>(c, "f32");
    single::<f64>(c, "f64");
    batch(c);
    widths(c);
}

criterion_group!(name = group; config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3)); targets = benches);
criterion_main!(group);
