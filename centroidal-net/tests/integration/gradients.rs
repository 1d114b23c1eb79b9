//! Backpropagation equals central finite differences (relative error ≤ 1e-4) for every
//! parameter of random small networks, for every activation, in f64.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use centroidal_net::{Activation, BatchWorkspace, LayerSpec, Mlp, MlpConfig, l1_group_loss};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ACTS: [Activation; 4] = [
    Activation::Linear,
    Activation::Relu,
    Activation::Softsign,
    Activation::Tanh,
];

fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-6)
}

/// L = Σ c ⊙ f(x): a smooth functional of the outputs.
fn linear_functional(mlp: &Mlp<f64>, x: &[f64], n: usize, c: &[f64]) -> f64 {
    let y = mlp.forward_batch(x, n).unwrap();
    y.iter().zip(c).map(|(a, b)| a * b).sum()
}

fn check(config: &MlpConfig, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut mlp = Mlp::<f64>::new(config, seed).unwrap();
    let n = 5;
    let x: Vec<f64> = (0..n * config.input_dim)
        .map(|_| rng.random_range(-2.0..2.0))
        .collect();
    let k = config.output_dim();
    let c: Vec<f64> = (0..n * k).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut ws = BatchWorkspace::new(&mlp, n);
    mlp.forward_train(&mut ws, &x, n).unwrap();
    let mut grad = vec![0.0; mlp.params().len()];
    mlp.backward(&mut ws, &x, n, &c, &mut grad).unwrap();

    // Grouped L1 loss against targets far from the outputs (no kinks nearby).
    let y = mlp.last_outputs(&ws, n).to_vec();
    let t: Vec<f64> = y
        .iter()
        .map(|v| v + if rng.random::<bool>() { 3.0 } else { -3.0 })
        .collect();
    let groups = vec![0..1, 1..k];
    let mut dy = vec![0.0; n * k];
    l1_group_loss(&y, &t, k, &groups, &mut dy);
    let mut grad_l1 = vec![0.0; mlp.params().len()];
    mlp.backward(&mut ws, &x, n, &dy, &mut grad_l1).unwrap();
    let l1 = |m: &Mlp<f64>| {
        let y = m.forward_batch(&x, n).unwrap();
        let mut d = vec![0.0; n * k];
        l1_group_loss(&y, &t, k, &groups, &mut d)
    };

    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for i in 0..mlp.params().len() {
        let p0 = mlp.params()[i];
        mlp.params_mut()[i] = p0 + h;
        let (fp, lp) = (linear_functional(&mlp, &x, n, &c), l1(&mlp));
        mlp.params_mut()[i] = p0 - h;
        let (fm, lm) = (linear_functional(&mlp, &x, n, &c), l1(&mlp));
        mlp.params_mut()[i] = p0;
        let fd = (fp - fm) / (2.0 * h);
        let fd_l1 = (lp - lm) / (2.0 * h);
        let e = rel_err(fd, grad[i]).max(rel_err(fd_l1, grad_l1[i]));
        worst = worst.max(e);
        assert!(
            e <= 1e-4,
            "param {i} of {:?}: backprop {} / {} vs finite differences {} / {}",
            config.layers,
            grad[i],
            grad_l1[i],
            fd,
            fd_l1
        );
    }
    println!(
        "{:?}: {} params, worst relative error {worst:.2e}",
        config
            .layers
            .iter()
            .map(|l| l.activation)
            .collect::<Vec<_>>(),
        mlp.params().len()
    );
}

#[test]
fn backprop_matches_finite_differences_for_every_activation() {
    let mut seed = 0;
    for &a in &ACTS {
        for &b in &ACTS {
            seed += 1;
            let config = MlpConfig {
                input_dim: 6,
                layers: vec![
                    LayerSpec {
                        width: 5,
                        activation: a,
                    },
                    LayerSpec {
                        width: 7,
                        activation: b,
                    },
                    LayerSpec {
                        width: 4,
                        activation: Activation::Linear,
                    },
                ],
            };
            check(&config, seed);
        }
        // A single layer with this activation as the output.
        let config = MlpConfig {
            input_dim: 3,
            layers: vec![LayerSpec {
                width: 2,
                activation: a,
            }],
        };
        check(&config, 100 + seed);
    }
}

#[test]
fn backprop_matches_finite_differences_for_the_paper_shape_in_miniature() {
    // Same activations as the paper (softsign, softsign, relu, linear), narrow widths.
    let mut config = MlpConfig::paper(9);
    config.layers[0].width = 4;
    config.layers[1].width = 6;
    config.layers[2].width = 5;
    check(&config, 7);
}
