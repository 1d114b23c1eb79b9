//! Training: Adam on the grouped L1 loss, with Gaussian input noise, standardisation fitted on
//! the training split, a validation split, a progress bar, and bit-for-bit reproducible runs.
//!
//! Determinism: every random draw (initialisation, split, shuffles, noise) comes from one
//! ChaCha8 stream seeded with [`TrainConfig::seed`], consumed in a fixed order; all products
//! run single-threaded ([`faer::Par::Seq`]); reductions have a fixed order. Two runs with the
//! same seed, data and settings give bit-identical weights on the same machine (faer picks
//! its SIMD kernels by CPU, so another CPU may round differently).

use std::ops::Range;

use indicatif::{ProgressBar, ProgressStyle};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::NetError;
use crate::features::FeatureLayout;
use crate::mlp::{BatchWorkspace, Mlp, MlpConfig, l1_group_loss};
use crate::network::CentroidalNet;
use crate::normalization::Standardization;
use crate::scalar::Scalar;

/// Gaussian noise added to some input columns of every training batch (not to validation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputNoise {
    /// Standard deviation in the inputs' physical units (rad, m, rad/s, m/s), before
    /// standardisation. Default 0.01 (our choice; the paper does not give its value).
    pub std: f64,
    /// Input columns that receive noise. Default: the position/velocity history block of the
    /// Solo12 feature layout, [`FeatureLayout::history_columns`].
    pub columns: Vec<Range<usize>>,
}

/// Training settings. [`Default`] is the paper's (§III-B).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Adam learning rate. Default 1e-4.
    pub learning_rate: f64,
    /// Weight decay, applied as PyTorch's `Adam(weight_decay=…)` does: an L2 term `λθ` added
    /// to the gradient before the moment estimates (coupled, not AdamW's decoupled decay),
    /// so that the paper's setting means what it meant there. Applies to weights and biases.
    /// Default 1e-4.
    pub weight_decay: f64,
    /// Adam β₁. Default 0.9.
    pub beta1: f64,
    /// Adam β₂. Default 0.999.
    pub beta2: f64,
    /// Adam ε (added to `√v̂`). Default 1e-8.
    pub epsilon: f64,
    /// Mini-batch size. Default 256. The last batch of an epoch may be smaller.
    pub batch_size: usize,
    /// Number of passes over the training split. Default 64.
    pub epochs: usize,
    /// Fraction of samples held out for validation, in `[0, 1)`. Default 0.1.
    pub validation_fraction: f64,
    /// Seed of every random draw. Default 0.
    pub seed: u64,
    /// Input noise; `None` disables it. Default: std 0.01 on [`FeatureLayout::history_columns`]
    /// of [`FeatureLayout::solo12`].
    pub noise: Option<InputNoise>,
    /// Output index ranges of the L1 groups; the loss is the sum of the groups' mean absolute
    /// errors, on standardised outputs. Default: CoM 0..3, linear momentum 3..6, angular
    /// momentum 6..9, wrench 9..15.
    pub loss_groups: Vec<Range<usize>>,
    /// Show an indicatif progress bar on stderr (hidden anyway when stderr is not a terminal).
    /// Default true.
    pub show_progress: bool,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            learning_rate: 1e-4,
            weight_decay: 1e-4,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
            batch_size: 256,
            epochs: 64,
            validation_fraction: 0.1,
            seed: 0,
            noise: Some(InputNoise {
                std: 0.01,
                columns: vec![FeatureLayout::solo12().history_columns()],
            }),
            loss_groups: vec![0..3, 3..6, 6..9, 9..15],
            show_progress: true,
        }
    }
}

impl TrainConfig {
    fn validate(&self, input_dim: usize, output_dim: usize) -> Result<(), NetError> {
        let bad = |name, reason: &str| {
            Err(NetError::InvalidSetting {
                name,
                reason: reason.into(),
            })
        };
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0) {
            return bad("learning_rate", "must be positive and finite");
        }
        if !(self.weight_decay.is_finite() && self.weight_decay >= 0.0) {
            return bad("weight_decay", "must be non-negative and finite");
        }
        if !(0.0..1.0).contains(&self.beta1) || !(0.0..1.0).contains(&self.beta2) {
            return bad("beta1/beta2", "must be in [0, 1)");
        }
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return bad("epsilon", "must be positive");
        }
        if self.batch_size == 0 {
            return bad("batch_size", "must be positive");
        }
        if !(0.0..1.0).contains(&self.validation_fraction) {
            return bad("validation_fraction", "must be in [0, 1)");
        }
        if self.loss_groups.is_empty()
            || self
                .loss_groups
                .iter()
                .any(|g| g.start >= g.end || g.end > output_dim)
        {
            return bad(
                "loss_groups",
                "must be non-empty ranges within the output width",
            );
        }
        if let Some(n) = &self.noise {
            if !(n.std.is_finite() && n.std >= 0.0) {
                return bad("noise.std", "must be non-negative and finite");
            }
            if n.columns
                .iter()
                .any(|c| c.start > c.end || c.end > input_dim)
            {
                return bad("noise.columns", "must be ranges within the input width");
            }
        }
        Ok(())
    }
}

/// Losses of one epoch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochLoss {
    /// Epoch number, from 1.
    pub epoch: usize,
    /// Mean grouped L1 loss over the epoch's training batches (with noise), standardised units.
    pub train: f64,
    /// Grouped L1 loss on the validation split after the epoch (no noise), or `None` without a
    /// validation split.
    pub validation: Option<f64>,
}

/// What training returns.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainOutcome<T: Scalar = f32> {
    /// The trained network with its standardisations.
    pub net: CentroidalNet<T>,
    /// Validation loss of the initial network, before the first update.
    pub initial_validation: Option<f64>,
    /// One entry per epoch.
    pub history: Vec<EpochLoss>,
}

/// Trains a network of architecture `arch` on `data` (see the module docs).
pub fn train<T: Scalar>(
    data: &Dataset,
    arch: &MlpConfig,
    config: &TrainConfig,
) -> Result<TrainOutcome<T>, NetError> {
    arch.validate()?;
    let (d, k) = (data.input_dim(), data.output_dim());
    if arch.input_dim != d || arch.output_dim() != k {
        return Err(NetError::Incompatible {
            reason: format!(
                "architecture {}→{} but dataset {}→{}",
                arch.input_dim,
                arch.output_dim(),
                d,
                k
            ),
        });
    }
    config.validate(d, k)?;
    let n = data.len();
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(&mut rng);
    let n_val = (config.validation_fraction * n as f64).round() as usize;
    let (val, train_rows) = order.split_at(n_val.min(n));
    let mut train_rows = train_rows.to_vec();
    if train_rows.is_empty() {
        return Err(NetError::DatasetTooSmall {
            reason: format!("{n} samples leave no training samples"),
        });
    }
    let input_norm = Standardization::fit(data.inputs(), d, &train_rows)?;
    let output_norm = Standardization::fit(data.targets(), k, &train_rows)?;
    let init_seed = rng.random::<u64>();
    let mut mlp = Mlp::<T>::new(arch, init_seed)?;

    let in_mean: Vec<T> = input_norm.mean.iter().map(|&v| T::from_f64(v)).collect();
    let in_inv: Vec<T> = input_norm
        .std
        .iter()
        .map(|&v| T::from_f64(1.0 / v))
        .collect();
    let out_mean: Vec<T> = output_norm.mean.iter().map(|&v| T::from_f64(v)).collect();
    let out_inv: Vec<T> = output_norm
        .std
        .iter()
        .map(|&v| T::from_f64(1.0 / v))
        .collect();
    // Noise in standardised units: column c gets N(0, (std/σ_c)²).
    let mut noisy: Vec<(usize, T)> = Vec::new();
    if let Some(nz) = config.noise.as_ref().filter(|nz| nz.std > 0.0) {
        let mut cols: Vec<usize> = nz.columns.iter().flat_map(|r| r.clone()).collect();
        cols.sort_unstable();
        cols.dedup();
        noisy = cols
            .into_iter()
            .map(|c| (c, T::from_f64(nz.std / input_norm.std[c])))
            .collect();
    }

    let bs = config.batch_size.min(train_rows.len());
    let mut ws = BatchWorkspace::new(&mlp, bs);
    let mut xb = vec![T::zero_(); d * bs];
    let mut tb = vec![T::zero_(); k * bs];
    let mut dy = vec![T::zero_(); k * bs];
    let np = mlp.params().len();
    let mut grad = vec![T::zero_(); np];
    let mut m1 = vec![T::zero_(); np];
    let mut m2 = vec![T::zero_(); np];
    let gather = |rows: &[usize], xb: &mut [T], tb: &mut [T]| {
        for (j, &r) in rows.iter().enumerate() {
            let src = &data.inputs()[r * d..(r + 1) * d];
            for (((x, &s), &m), &iv) in xb[j * d..(j + 1) * d]
                .iter_mut()
                .zip(src)
                .zip(&in_mean)
                .zip(&in_inv)
            {
                *x = (T::from_f64(f64::from(s)) - m) * iv;
            }
            let src = &data.targets()[r * k..(r + 1) * k];
            for (((t, &s), &m), &iv) in tb[j * k..(j + 1) * k]
                .iter_mut()
                .zip(src)
                .zip(&out_mean)
                .zip(&out_inv)
            {
                *t = (T::from_f64(f64::from(s)) - m) * iv;
            }
        }
    };

    let validate = |mlp: &Mlp<T>,
                    ws: &mut BatchWorkspace<T>,
                    xb: &mut [T],
                    tb: &mut [T],
                    dy: &mut [T]|
     -> Result<Option<f64>, NetError> {
        if val.is_empty() {
            return Ok(None);
        }
        let mut sum = 0.0;
        for rows in val.chunks(bs) {
            let nb = rows.len();
            gather(rows, xb, tb);
            mlp.forward_train(ws, &xb[..nb * d], nb)?;
            let y = mlp.last_outputs(ws, nb);
            let l = l1_group_loss(y, &tb[..nb * k], k, &config.loss_groups, &mut dy[..nb * k]);
            sum += l.to_f64() * nb as f64;
        }
        Ok(Some(sum / val.len() as f64))
    };

    let initial_validation = validate(&mlp, &mut ws, &mut xb, &mut tb, &mut dy)?;
    let bar = if config.show_progress {
        ProgressBar::new(config.epochs as u64)
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix} [{elapsed_precise}] {bar:30} {pos}/{len} epochs {msg}",
    ) {
        bar.set_style(style);
    }
    bar.set_prefix("training");

    let (lr, wd) = (config.learning_rate, T::from_f64(config.weight_decay));
    let (b1, b2) = (T::from_f64(config.beta1), T::from_f64(config.beta2));
    let (c1, c2) = (
        T::from_f64(1.0 - config.beta1),
        T::from_f64(1.0 - config.beta2),
    );
    let eps = T::from_f64(config.epsilon);
    let mut step: i32 = 0;
    let mut history = Vec::with_capacity(config.epochs);
    for epoch in 1..=config.epochs {
        train_rows.shuffle(&mut rng);
        let mut sum = 0.0;
        for rows in train_rows.chunks(bs) {
            let nb = rows.len();
            gather(rows, &mut xb, &mut tb);
            for j in 0..nb {
                let col = &mut xb[j * d..(j + 1) * d];
                for &(c, s) in &noisy {
                    let e: f64 = rng.sample(StandardNormal);
                    col[c] += T::from_f64(e) * s;
                }
            }
            mlp.forward_train(&mut ws, &xb[..nb * d], nb)?;
            let y = mlp.last_outputs(&ws, nb);
            let l = l1_group_loss(y, &tb[..nb * k], k, &config.loss_groups, &mut dy[..nb * k]);
            sum += l.to_f64() * nb as f64;
            mlp.backward(&mut ws, &xb[..nb * d], nb, &dy[..nb * k], &mut grad)?;
            // Adam with PyTorch's coupled L2 weight decay.
            step = step.saturating_add(1);
            let bc1 = 1.0 - config.beta1.powi(step);
            let bc2 = 1.0 - config.beta2.powi(step);
            let step_size = T::from_f64(lr / bc1);
            let inv_sqrt_bc2 = T::from_f64(1.0 / bc2.sqrt());
            for (((p, &g), m), v) in mlp
                .params_mut()
                .iter_mut()
                .zip(&grad)
                .zip(m1.iter_mut())
                .zip(m2.iter_mut())
            {
                let g = g + wd * *p;
                *m = b1 * *m + c1 * g;
                *v = b2 * *v + c2 * g * g;
                let denom = v.sqrt_() * inv_sqrt_bc2 + eps;
                *p -= step_size * *m / denom;
            }
        }
        let train_loss = sum / train_rows.len() as f64;
        let validation = validate(&mlp, &mut ws, &mut xb, &mut tb, &mut dy)?;
        bar.set_message(format!(
            "train {train_loss:.4} val {}",
            validation.map_or("-".into(), |v| format!("{v:.4}"))
        ));
        bar.inc(1);
        history.push(EpochLoss {
            epoch,
            train: train_loss,
            validation,
        });
    }
    bar.finish_and_clear();
    if let Some(index) = mlp.params().iter().position(|p| !p.is_finite_()) {
        return Err(NetError::NonFinite {
            what: "trained parameters",
            index,
        });
    }
    Ok(TrainOutcome {
        net: CentroidalNet::new(mlp, input_norm, output_norm)?,
        initial_validation,
        history,
    })
}
