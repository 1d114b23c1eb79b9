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

use centroidal_dynamics::validate::{check_positive, check_range};
use faer::traits::pulp::Arch;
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
    /// standardisation. Default 0.03. The paper does not give its value; 0.03 is the one of
    /// 0.01, 0.03 and 0.1 with which the experiments' learned plans track best on two held-out
    /// seeds: at 0.01 some learned jump sequences fall (2 and 5 of 8), at 0.1 the walks track
    /// less closely (see the repository README's Results).
    pub std: f64,
    /// Input columns that receive noise: the position/velocity history block of the robot's
    /// feature layout, [`FeatureLayout::history_columns`] (as [`TrainConfig::for_layout`]
    /// sets it).
    pub columns: Vec<Range<usize>>,
}

/// Training settings: the paper's (§III-B), with the input noise on the history columns of the
/// robot's feature layout ([`TrainConfig::for_layout`]; [`Default`] is that of
/// [`FeatureLayout::solo12`]).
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
    /// Number of passes over the training split, at least 1 (0 would return the untrained
    /// network). Default 64.
    pub epochs: usize,
    /// Fraction of samples held out for validation, in `[0, 1)`. Default 0.1.
    pub validation_fraction: f64,
    /// Seed of every random draw. Default 0.
    pub seed: u64,
    /// Input noise; `None` disables it. Default: std 0.03 on the layout's
    /// [`FeatureLayout::history_columns`].
    pub noise: Option<InputNoise>,
    /// Output index ranges of the L1 groups; the loss is the sum of the groups' mean absolute
    /// errors, on standardised outputs. Default: CoM 0..3, linear momentum 3..6, angular
    /// momentum 6..9, wrench 9..15.
    pub loss_groups: Vec<Range<usize>>,
    /// Show a progress bar on stderr (hidden anyway when stderr is not a terminal). It needs
    /// the crate's `progress` feature (on by default); without it this setting has no effect.
    /// Default true.
    pub show_progress: bool,
}

impl Default for TrainConfig {
    /// [`TrainConfig::for_layout`] of [`FeatureLayout::solo12`].
    fn default() -> Self {
        Self::for_layout(&FeatureLayout::solo12())
    }
}

impl TrainConfig {
    /// The paper's settings for a network on features of `layout`: the input noise goes on
    /// that layout's position/velocity history ([`FeatureLayout::history_columns`]).
    #[must_use]
    pub fn for_layout(layout: &FeatureLayout) -> Self {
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
                columns: vec![layout.history_columns()],
            }),
            loss_groups: vec![0..3, 3..6, 6..9, 9..15],
            show_progress: true,
        }
    }

    fn validate(&self, input_dim: usize, output_dim: usize) -> Result<(), NetError> {
        check_positive("learning_rate", self.learning_rate)?;
        check_range("weight_decay", self.weight_decay, 0.0, f64::INFINITY)?;
        check_below_one("beta1", self.beta1)?;
        check_below_one("beta2", self.beta2)?;
        check_positive("epsilon", self.epsilon)?;
        check_positive("batch_size", self.batch_size as f64)?;
        if self.epochs == 0 {
            return Err(NetError::OutOfRange {
                what: "epochs".into(),
                value: 0.0,
                valid: ">= 1".into(),
            });
        }
        check_below_one("validation_fraction", self.validation_fraction)?;
        let bad = |what: &str, reason: &str| {
            Err(NetError::InvalidSetting {
                what: what.into(),
                reason: reason.into(),
            })
        };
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
            check_range("noise.std", n.std, 0.0, f64::INFINITY)?;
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

/// Checks that `value` lies in `[0, 1)`.
fn check_below_one(what: &str, value: f64) -> Result<(), NetError> {
    check_range(what, value, 0.0, 1.0)?;
    if value < 1.0 {
        Ok(())
    } else {
        Err(NetError::OutOfRange {
            what: what.into(),
            value,
            valid: "[0, 1)".into(),
        })
    }
}

/// Errors with [`NetError::Diverged`] if `loss` (the `what` of `epoch`) is not finite.
fn check_not_diverged(what: &str, epoch: usize, loss: Option<f64>) -> Result<(), NetError> {
    match loss {
        Some(value) if !value.is_finite() => Err(NetError::Diverged {
            what: what.into(),
            epoch,
            value,
        }),
        _ => Ok(()),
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

/// Trains a network of architecture `arch` on `data`: Adam on the grouped L1 loss, with
/// Gaussian input noise, the standardisations fitted on the training split, and a validation
/// split.
///
/// Errors: bad settings or shapes (`OutOfRange`, `InvalidSetting`, `Incompatible`, among them
/// `epochs: 0`), too few samples (`DatasetTooSmall`), and [`NetError::Diverged`] as soon as
/// a training or validation loss is not finite: a diverged run returns no network, so every
/// `Ok` holds finite parameters and a finite loss history.
///
/// Determinism: every random draw (initialisation, split, shuffles, noise) comes from one
/// ChaCha8 stream seeded with [`TrainConfig::seed`], consumed in a fixed order; all products
/// run single-threaded; reductions have a fixed order. Two runs with the same seed, data and
/// settings give bit-identical weights on the same machine (faer picks its SIMD kernels by
/// CPU, so another CPU may round differently).
///
/// The steps: check the settings, split the samples (validation first, from the seeded
/// stream), fit the standardisations on the training split, initialise the network, then run
/// the epochs, with the shuffles and the noise drawn ahead on a second thread.
pub fn train<T: Scalar>(
    data: &Dataset,
    arch: &MlpConfig,
    config: &TrainConfig,
) -> Result<TrainOutcome<T>, NetError> {
    check_shapes(data, arch, config)?;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let (validation, training) = split(data.len(), config.validation_fraction, &mut rng)?;
    let (d, k) = (data.input_dim(), data.output_dim());
    let input_norm = Standardization::fit(data.inputs(), d, &training)?;
    let output_norm = Standardization::fit(data.targets(), k, &training)?;
    let mlp = Mlp::<T>::new(arch, rng.random::<u64>())?;
    let batches = Batches::new(data, &input_norm, &output_norm, config);
    let mut trainer = Trainer::new(mlp, &batches, config, training.len());
    let initial_validation = trainer.validation_loss(&batches, &validation)?;
    check_not_diverged("validation loss", 0, initial_validation)?;
    let progress = Progress::new(config);
    let per_sample = batches.noise_per_sample();
    let producer = Producer::new(rng, training, trainer.bs, per_sample, config.epochs);
    let history = std::thread::scope(|scope| -> Result<Vec<EpochLoss>, NetError> {
        let mut draws = Draws::start(scope, producer);
        let mut history = Vec::with_capacity(config.epochs);
        for epoch in 1..=config.epochs {
            let train = trainer.epoch(&batches, &mut draws)?;
            check_not_diverged("training loss", epoch, Some(train))?;
            let validation = trainer.validation_loss(&batches, &validation)?;
            check_not_diverged("validation loss", epoch, validation)?;
            progress.epoch_done(train, validation);
            history.push(EpochLoss {
                epoch,
                train,
                validation,
            });
        }
        Ok(history)
    });
    progress.finish();
    let history = history?;
    let mlp = trainer.mlp;
    if let Some(index) = mlp.params().iter().position(|p| !p.is_finite_()) {
        return Err(NetError::NonFinite {
            what: "trained parameters".into(),
            index,
        });
    }
    Ok(TrainOutcome {
        net: CentroidalNet::new(mlp, input_norm, output_norm)?,
        initial_validation,
        history,
    })
}

/// Checks the architecture and the settings against the dataset's widths.
fn check_shapes(data: &Dataset, arch: &MlpConfig, config: &TrainConfig) -> Result<(), NetError> {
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
    config.validate(d, k)
}

/// Shuffles the sample indices `0..n` and splits them: `(validation, training)`, the first
/// `round(fraction · n)` for validation. Errors if no training sample is left.
fn split(
    n: usize,
    fraction: f64,
    rng: &mut ChaCha8Rng,
) -> Result<(Vec<usize>, Vec<usize>), NetError> {
    let mut order: Vec<usize> = (0..n).collect();
    order.shuffle(rng);
    let n_val = ((fraction * n as f64).round() as usize).min(n);
    let training = order.split_off(n_val);
    if training.is_empty() {
        return Err(NetError::DatasetTooSmall {
            reason: format!("{n} samples leave no training samples"),
        });
    }
    Ok((order, training))
}

/// The dataset seen through the standardisations: gathers standardised batches and adds the
/// training noise.
struct Batches<'a, T: Scalar> {
    data: &'a Dataset,
    in_mean: Vec<T>,
    in_inv: Vec<T>,
    out_mean: Vec<T>,
    out_inv: Vec<T>,
    /// The noisy input columns in ascending order, as runs of consecutive columns: (first
    /// column, the noise scale of each in standardised units).
    noisy: Vec<(usize, Vec<T>)>,
}

impl<'a, T: Scalar> Batches<'a, T> {
    fn new(
        data: &'a Dataset,
        input_norm: &Standardization,
        output_norm: &Standardization,
        config: &TrainConfig,
    ) -> Self {
        let cast = |v: &[f64], f: fn(f64) -> f64| v.iter().map(|&x| T::from_f64(f(x))).collect();
        Batches {
            data,
            in_mean: cast(&input_norm.mean, |x| x),
            in_inv: cast(&input_norm.std, |x| 1.0 / x),
            out_mean: cast(&output_norm.mean, |x| x),
            out_inv: cast(&output_norm.std, |x| 1.0 / x),
            noisy: noise_runs(config.noise.as_ref(), input_norm),
        }
    }

    /// Noise values per sample.
    fn noise_per_sample(&self) -> usize {
        self.noisy.iter().map(|(_, s)| s.len()).sum()
    }

    /// Standardised rows `rows` of the inputs and targets into `xb` and `tb`.
    fn gather(&self, rows: &[usize], xb: &mut [T], tb: &mut [T]) {
        let (d, k, nb) = (self.data.input_dim(), self.data.output_dim(), rows.len());
        let (inputs, targets) = (self.data.inputs(), self.data.targets());
        gather_rows(
            inputs,
            d,
            rows,
            &self.in_mean,
            &self.in_inv,
            &mut xb[..nb * d],
        );
        gather_rows(
            targets,
            k,
            rows,
            &self.out_mean,
            &self.out_inv,
            &mut tb[..nb * k],
        );
    }

    /// Adds `noise` (standard normal draws, [`Batches::noise_per_sample`] per row), scaled, to
    /// the noisy columns of the batch `xb`.
    fn add_noise(&self, xb: &mut [T], noise: &[f64]) {
        let per_sample = self.noise_per_sample();
        if per_sample == 0 {
            return;
        }
        let d = self.data.input_dim();
        for (col, e) in xb.chunks_exact_mut(d).zip(noise.chunks_exact(per_sample)) {
            let mut e = e.iter();
            for (start, scales) in &self.noisy {
                for ((x, &s), &e) in col[*start..].iter_mut().zip(scales).zip(&mut e) {
                    *x += T::from_f64(e) * s;
                }
            }
        }
    }
}

/// Noise in standardised units: column `c` gets `N(0, (std/σ_c)²)`; the columns in ascending
/// order, as runs of consecutive columns (first column, scale of each).
fn noise_runs<T: Scalar>(
    noise: Option<&InputNoise>,
    input_norm: &Standardization,
) -> Vec<(usize, Vec<T>)> {
    let mut noisy: Vec<(usize, Vec<T>)> = Vec::new();
    let Some(nz) = noise.filter(|nz| nz.std > 0.0) else {
        return noisy;
    };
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
    noisy
}

/// The network being trained, its optimizer, and the batch buffers.
struct Trainer<'c, T: Scalar> {
    mlp: Mlp<T>,
    ws: BatchWorkspace<T>,
    /// Batch size.
    bs: usize,
    xb: Vec<T>,
    tb: Vec<T>,
    dy: Vec<T>,
    grad: Vec<T>,
    adam: Adam<T>,
    simd: Arch,
    loss_groups: &'c [Range<usize>],
}

impl<'c, T: Scalar> Trainer<'c, T> {
    fn new(mlp: Mlp<T>, batches: &Batches<'_, T>, config: &'c TrainConfig, n_train: usize) -> Self {
        let bs = config.batch_size.min(n_train);
        let (d, k) = (batches.data.input_dim(), batches.data.output_dim());
        let np = mlp.params().len();
        Trainer {
            ws: BatchWorkspace::new(&mlp, bs),
            bs,
            xb: vec![T::zero_(); d * bs],
            tb: vec![T::zero_(); k * bs],
            dy: vec![T::zero_(); k * bs],
            grad: vec![T::zero_(); np],
            adam: Adam::new(config, np),
            simd: Arch::new(),
            loss_groups: &config.loss_groups,
            mlp,
        }
    }

    /// The grouped L1 loss of the batch in `xb`, `tb` (`nb` rows, forward pass only), its
    /// gradient with respect to the outputs in `dy`.
    fn batch_loss(&mut self, nb: usize, d: usize, k: usize) -> Result<f64, NetError> {
        self.mlp
            .forward_train(&mut self.ws, &self.xb[..nb * d], nb)?;
        let y = self.mlp.last_outputs(&self.ws, nb);
        let (t, dy) = (&self.tb[..nb * k], &mut self.dy[..nb * k]);
        Ok(l1_group_loss(y, t, k, self.loss_groups, dy).to_f64())
    }

    /// The mean loss over the `rows` of the validation split, or `None` if it is empty.
    fn validation_loss(
        &mut self,
        batches: &Batches<'_, T>,
        rows: &[usize],
    ) -> Result<Option<f64>, NetError> {
        if rows.is_empty() {
            return Ok(None);
        }
        let (d, k) = (batches.data.input_dim(), batches.data.output_dim());
        let mut sum = 0.0;
        for rows in rows.chunks(self.bs) {
            batches.gather(rows, &mut self.xb, &mut self.tb);
            sum += self.batch_loss(rows.len(), d, k)? * rows.len() as f64;
        }
        Ok(Some(sum / rows.len() as f64))
    }

    /// One pass over the training split in the order `draws` hands over, an Adam update per
    /// batch; returns the mean training loss.
    fn epoch(&mut self, batches: &Batches<'_, T>, draws: &mut Draws) -> Result<f64, NetError> {
        let Draw::Order(order) = draws.next()? else {
            return Err(out_of_order());
        };
        let (d, k) = (batches.data.input_dim(), batches.data.output_dim());
        let mut sum = 0.0;
        for rows in order.chunks(self.bs) {
            let nb = rows.len();
            let Draw::Noise(noise) = draws.next()? else {
                return Err(out_of_order());
            };
            batches.gather(rows, &mut self.xb, &mut self.tb);
            batches.add_noise(&mut self.xb[..nb * d], &noise);
            draws.recycle(noise);
            sum += self.batch_loss(nb, d, k)? * nb as f64;
            let (x, dy) = (&self.xb[..nb * d], &self.dy[..nb * k]);
            self.mlp.backward(&mut self.ws, x, nb, dy, &mut self.grad)?;
            self.adam
                .update(self.simd, self.mlp.params_mut(), &self.grad);
        }
        Ok(sum / order.len() as f64)
    }
}

/// The progress bar over the epochs (feature `progress`; hidden unless
/// [`TrainConfig::show_progress`]).
struct Progress {
    #[cfg(feature = "progress")]
    bar: indicatif::ProgressBar,
}

impl Progress {
    #[cfg(feature = "progress")]
    fn new(config: &TrainConfig) -> Self {
        use indicatif::{ProgressBar, ProgressStyle};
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
        Progress { bar }
    }

    #[cfg(not(feature = "progress"))]
    fn new(_config: &TrainConfig) -> Self {
        Progress {}
    }

    /// Shows an epoch's losses.
    #[cfg_attr(not(feature = "progress"), allow(unused_variables))]
    fn epoch_done(&self, train: f64, validation: Option<f64>) {
        #[cfg(feature = "progress")]
        {
            self.bar.set_message(format!(
                "train {train:.4} val {}",
                validation.map_or("-".into(), |v| format!("{v:.4}"))
            ));
            self.bar.inc(1);
        }
    }

    fn finish(&self) {
        #[cfg(feature = "progress")]
        self.bar.finish_and_clear();
    }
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
