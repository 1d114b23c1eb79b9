//! Training on a synthetic regression at the paper's input width (1977) cuts the validation
//! L1 loss by at least 90%, and two runs with the same seed give bit-identical weights.
//!
//! Kept small for CI (2 cores, opt-level 2): 4 000 samples with two latent factors, 32 epochs, the paper's
//! architecture and batch size; the learning rate is raised to 1e-3 so that the reduction is
//! reached in few epochs, and the input noise is fixed at 0.01. The paper-size run (20 000 samples × 64 epochs) is timed in
//! `benches/training.rs`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use centroidal_net::{Dataset, FeatureLayout, MlpConfig, TrainConfig, train};

fn config() -> TrainConfig {
    let defaults = TrainConfig::default();
    TrainConfig {
        epochs: 32,
        learning_rate: 1e-3,
        show_progress: false,
        seed: 42,
        // The default noise is sized for Solo12's physical history inputs; the synthetic
        // inputs here get a fixed 0.01 on the same columns.
        noise: defaults
            .noise
            .clone()
            .map(|n| centroidal_net::InputNoise { std: 0.01, ..n }),
        ..defaults
    }
}

#[test]
fn training_cuts_validation_loss_by_ninety_percent_and_is_deterministic() {
    let d = FeatureLayout::solo12().width();
    assert_eq!(d, 1977);
    let data = Dataset::synthetic(4000, d, 15, 2, 3).unwrap();
    let arch = MlpConfig::paper(d);
    let t0 = std::time::Instant::now();
    let a = train::<f32>(&data, &arch, &config()).unwrap();
    let elapsed = t0.elapsed();
    let initial = a.initial_validation.unwrap();
    let last = a.history.last().unwrap().validation.unwrap();
    for e in &a.history {
        println!(
            "epoch {:2}: train {:.4} validation {:.4}",
            e.epoch,
            e.train,
            e.validation.unwrap()
        );
    }
    println!(
        "initial validation L1 {initial:.4}, final {last:.4}: reduction {:.1}% in {elapsed:.2?}",
        100.0 * (1.0 - last / initial)
    );
    assert!(last <= 0.1 * initial, "validation loss {initial} → {last}");

    let b = train::<f32>(&data, &arch, &config()).unwrap();
    let bits = |p: &[f32]| p.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a.net.mlp().params()), bits(b.net.mlp().params()));
    assert_eq!(a.history, b.history);
    assert_eq!(a.net, b.net);

    let c = train::<f32>(
        &data,
        &arch,
        &TrainConfig {
            seed: 43,
            epochs: 1,
            ..config()
        },
    )
    .unwrap();
    assert_ne!(bits(a.net.mlp().params()), bits(c.net.mlp().params()));
}

#[test]
fn training_noise_goes_on_the_history_of_the_robots_layout() {
    // A six-legged robot with 18 joints: nq 25, nv 24.
    let hexapod = FeatureLayout::new(25, 24, 6).unwrap();
    let noise = TrainConfig::for_layout(&hexapod).noise.unwrap();
    assert_eq!(noise.columns, vec![0..10 * (24 + 24)]);
    assert!(noise.columns[0].end < hexapod.width());
    let solo = TrainConfig::for_layout(&FeatureLayout::solo12());
    assert_eq!(solo, TrainConfig::default());
    assert_eq!(solo.noise.unwrap().columns, vec![0..10 * (18 + 18)]);
}

#[test]
fn an_appended_dataset_holds_both_sets_of_samples_in_order() {
    let mut a = Dataset::from_rows(2, 1, vec![1.0, 2.0, 3.0, 4.0], vec![5.0, 6.0]).unwrap();
    let b = Dataset::from_rows(2, 1, vec![7.0, 8.0], vec![9.0]).unwrap();
    a.append(&b).unwrap();
    assert_eq!(a.len(), 3);
    assert_eq!(a.input(2).unwrap(), &[7.0, 8.0]);
    assert_eq!(a.target(2).unwrap(), &[9.0]);
    let wide = Dataset::from_rows(3, 1, vec![0.0; 3], vec![0.0]).unwrap();
    let before = a.clone();
    assert!(matches!(
        a.append(&wide),
        Err(centroidal_net::NetError::DimensionMismatch {
            expected: 2,
            actual: 3,
            ..
        })
    ));
    assert_eq!(a, before);
}
