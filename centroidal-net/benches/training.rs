//! Training benches for the paper's architecture at the paper's input width (1977): one
//! training step (forward, grouped L1, backward, Adam) at batch 256, and the paper's full
//! schedule, 64 epochs over 20 000 synthetic samples (criterion's minimum of 10 samples, so
//! this bench takes a few minutes).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use std::hint::black_box;
use std::time::Duration;

use centroidal_net::{
    BatchWorkspace, Dataset, FeatureLayout, Mlp, MlpConfig, TrainConfig, l1_group_loss, train,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn step(c: &mut Criterion) {
    let d = FeatureLayout::solo12().width();
    let n = 256;
    let data = Dataset::synthetic(n, d, 15, 4, 1).unwrap_or_else(|e| panic!("{e}"));
    let Ok(mut mlp) = Mlp::<f32>::new(&MlpConfig::paper(d), 0) else {
        return;
    };
    let mut ws = BatchWorkspace::new(&mlp, n);
    let x = data.inputs().to_vec();
    let t = data.targets().to_vec();
    let mut dy = vec![0.0f32; 15 * n];
    let mut grad = vec![0.0f32; mlp.params().len()];
    let mut m = vec![0.0f32; grad.len()];
    let mut v = vec![0.0f32; grad.len()];
    let groups = [0..3, 3..6, 6..9, 9..15];
    c.bench_function("train_step_batch256", |b| {
        b.iter(|| {
            let _ = mlp.forward_train(&mut ws, black_box(&x), n);
            let y = mlp.last_outputs(&ws, n);
            let l = l1_group_loss(y, &t, 15, &groups, &mut dy);
            let _ = mlp.backward(&mut ws, &x, n, &dy, &mut grad);
            for (((p, &g), m), v) in mlp
                .params_mut()
                .iter_mut()
                .zip(&grad)
                .zip(&mut m)
                .zip(&mut v)
            {
                let g = g + 1e-4 * *p;
                *m = 0.9 * *m + 0.1 * g;
                *v = 0.999 * *v + 0.001 * g * g;
                *p -= 1e-4 * *m / (v.sqrt() + 1e-8);
            }
            black_box(l)
        })
    });
}

fn full(c: &mut Criterion) {
    let d = FeatureLayout::solo12().width();
    let data = Dataset::synthetic(20_000, d, 15, 4, 1).unwrap_or_else(|e| panic!("{e}"));
    let arch = MlpConfig::paper(d);
    let cfg = TrainConfig {
        show_progress: false,
        ..TrainConfig::default()
    };
    let mut g = c.benchmark_group("paper_schedule");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(1));
    g.bench_function("train_64_epochs_20000_samples", |b| {
        b.iter(|| black_box(train::<f32>(&data, &arch, &cfg).map(|o| o.history.len())))
    });
    g.finish();
}

criterion_group!(name = steps; config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(4)); targets = step);
criterion_group!(paper, full);
criterion_main!(steps, paper);
