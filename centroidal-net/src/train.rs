//! Training: Adam on the grouped L1 loss, with Gaussian input noise, standardisation fitted on
//! the training split, a validation split, a progress bar, and bit-for-bit reproducible runs.
//!
//! Determinism: every random draw (initialisation, split, shuffles, noise) comes from one
//! ChaCha8 stream seeded with [`TrainConfig::seed`], consumed in a fixed order; all products
//! run single-threaded ([`faer::Par::Seq`]); reductions have a fixed order. Two runs with the
//! same seed, data and settings give bit-identical weights on the same machine (faer picks
//! its SIMD kernels by CPU, so another CPU may round differently).
//!
//! Cost: per step, the products (faer GEMMs), then the draws of the noise (a quarter of the
//! time on one core), then gathering the shuffled rows from the dataset (bound by memory
//! latency). The shuffles and the noise are therefore drawn ahead on a second thread, in the
//! stream's order (module `draws`: the same values as drawn inline); the rows are gathered
//! four at a time; elementwise loops (activations, Adam) are vectorized.

use std::ops::Range;

use faer::traits::pulp::Arch;
use indicatif::{ProgressBar, ProgressStyle};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::adam::Adam;
use crate::dataset::Dataset;
use crate::draws::{Draw, Draws, Producer};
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
    /// standardisation. Default 0.03. The paper does not give its value; this one was chosen
    /// by the experiments' tracking of learned plans on two held-out seeds (1 and 2), among
    /// 0.01, 0.03, 0.1 (and 0.2, 0.4 on seed 1). At 0.01, 2 and 5 of 8 learned jump sequences
    /// fell; at 0.03 and 0.1 none did, and 0.03 tracked the walks best (see the repository
    /// README's Results).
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
    /// Input noise; `None` disables it. Default: std 0.03 on [`FeatureLayout::history_columns`]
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
                std: 0.03,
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
    let train_rows = train_rows.to_vec();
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
    // Noise in standardised units: column c gets N(0, (std/σ_c)²). Columns in ascending
    // order, as runs of consecutive columns: (first column, scale of each).
    let mut noisy: Vec<(usize, Vec<T>)> = Vec::new();
    if let Some(nz) = config.noise.as_ref().filter(|nz| nz.std > 0.0) {
        let mut cols: Vec<usize> = nz.columns.iter().flat_map(|r| r.clone()).collect();
        cols.sort_unstable();
        cols.dedup();
        for c in cols {
            let scale = T::from_f64(nz.std / input_norm.std[c]);
            match noisy.last_mut() {
                Some((start, scales)) if *start + scales.len() == c => scales.push(scale),
                _ => noisy.push((c, vec![scale])),
            }
        }
    }

    let per_sample: usize = noisy.iter().map(|(_, s)| s.len()).sum();

    let bs = config.batch_size.min(train_rows.len());
    let mut ws = BatchWorkspace::new(&mlp, bs);
    let mut xb = vec![T::zero_(); d * bs];
    let mut tb = vec![T::zero_(); k * bs];
    let mut dy = vec![T::zero_(); k * bs];
    let np = mlp.params().len();
    let mut grad = vec![T::zero_(); np];
    let mut adam = Adam::new(config, np);
    let simd = Arch::new();
    let gather = |rows: &[usize], xb: &mut [T], tb: &mut [T]| {
        let nb = rows.len();
        gather_rows(data.inputs(), d, rows, &in_mean, &in_inv, &mut xb[..nb * d]);
        gather_rows(
            data.targets(),
            k,
            rows,
            &out_mean,
            &out_inv,
            &mut tb[..nb * k],
        );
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

    let producer = Producer::new(rng, train_rows, bs, per_sample, config.epochs);
    let history = std::thread::scope(|scope| -> Result<Vec<EpochLoss>, NetError> {
        let mut draws = Draws::start(scope, producer);
        let mut history = Vec::with_capacity(config.epochs);
        for epoch in 1..=config.epochs {
            let Draw::Order(order) = draws.next()? else {
                return Err(out_of_order());
            };
            let mut sum = 0.0;
            for rows in order.chunks(bs) {
                let nb = rows.len();
                let Draw::Noise(noise) = draws.next()? else {
                    return Err(out_of_order());
                };
                gather(rows, &mut xb, &mut tb);
                if per_sample > 0 {
                    for (col, e) in xb[..nb * d]
                        .chunks_exact_mut(d)
                        .zip(noise.chunks_exact(per_sample))
                    {
                        let mut e = e.iter();
                        for (start, scales) in &noisy {
                            for ((x, &s), &e) in col[*start..].iter_mut().zip(scales).zip(&mut e) {
                                *x += T::from_f64(e) * s;
                            }
                        }
                    }
                }
                draws.recycle(noise);
                mlp.forward_train(&mut ws, &xb[..nb * d], nb)?;
                let y = mlp.last_outputs(&ws, nb);
                let l = l1_group_loss(y, &tb[..nb * k], k, &config.loss_groups, &mut dy[..nb * k]);
                sum += l.to_f64() * nb as f64;
                mlp.backward(&mut ws, &xb[..nb * d], nb, &dy[..nb * k], &mut grad)?;
                adam.update(simd, mlp.params_mut(), &grad);
            }
            let train_loss = sum / order.len() as f64;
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
        Ok(history)
    })?;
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

fn out_of_order() -> NetError {
    NetError::Internal {
        reason: "training draws out of order".into(),
    }
}

/// Copies rows `rows` of the row-major matrix `src` (width `w`) into consecutive rows of
/// `out`, standardised as in training: `out_j = (T(src_r) − μ) ⊙ σ⁻¹` in `T`.
///
/// The dataset is large and the rows come in random order, so this is bound by memory
/// latency; four rows are read side by side to keep four streams in flight.
fn gather_rows<T: Scalar>(
    src: &[f32],
    w: usize,
    rows: &[usize],
    mean: &[T],
    inv_std: &[T],
    out: &mut [T],
) {
    let (mean, inv_std) = (&mean[..w], &inv_std[..w]);
    let x = |s: f32, i: usize| (T::from_f64(f64::from(s)) - mean[i]) * inv_std[i];
    let row = |r: usize| &src[r * w..(r + 1) * w];
    for (o, q) in out.chunks_mut(4 * w).zip(rows.chunks(4)) {
        if let [r0, r1, r2, r3] = *q {
            let (s0, s1, s2, s3) = (row(r0), row(r1), row(r2), row(r3));
            let (o01, o23) = o.split_at_mut(2 * w);
            let (o0, o1) = o01.split_at_mut(w);
            let (o2, o3) = o23.split_at_mut(w);
            for i in 0..w {
                o0[i] = x(s0[i], i);
                o1[i] = x(s1[i], i);
                o2[i] = x(s2[i], i);
                o3[i] = x(s3[i], i);
            }
        } else {
            for (oj, &r) in o.chunks_exact_mut(w).zip(q) {
                for (i, (o, &s)) in oj.iter_mut().zip(row(r)).enumerate() {
                    *o = x(s, i);
                }
            }
        }
    }
}
