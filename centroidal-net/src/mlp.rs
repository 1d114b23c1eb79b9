//! The multilayer perceptron: an immutable network, a reusable single-sample workspace, and
//! batched forward/backward passes on faer.
//!
//! Layer `i` computes `a_i = σ_i(W_i a_{i-1} + b_i)` with `W_i ∈ R^{out×in}`. The weights of a
//! layer are stored as one contiguous slice holding `W_i` in **row-major** order (PyTorch's
//! `nn.Linear.weight` layout, shape `(out, in)`), which is the same memory as `W_iᵀ` in
//! column-major order. Hence
//!
//! * single-sample inference is `out` dot products, hand-written on `pulp` SIMD vectors
//!   (runtime-dispatched AVX2/FMA, no allocation; see [`Scalar::dense`] and the `inference`
//!   module, whose workspace keeps the weights packed for that kernel);
//! * batched products are faer GEMMs on free transposed views:
//!   `Z = (W_iᵀ)ᵀ A` forward, `∂L/∂W_iᵀ = A_{i-1} (∂L/∂Z_i)ᵀ`, `∂L/∂A_{i-1} = W_iᵀ ∂L/∂Z_i`,
//!   with batches stored column-major (features × samples), i.e. the row-major `(n, d)` layout
//!   of a numpy array.

use centroidal_dynamics::validate::check_dimension;
use faer::linalg::matmul::matmul;
use std::sync::atomic::{AtomicU64, Ordering};

use faer::traits::pulp::Arch;
use faer::{Accum, MatMut, MatRef, Par};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

pub use crate::activation::Activation;
use crate::error::NetError;
use crate::scalar::Scalar;

/// The most parameters (weights and biases) an [`MlpConfig`] may have: 2²⁶ = 67 108 864,
/// 256 MiB in `f32`, 512 MiB in `f64` (the paper's network for Solo12 has 85 967). Checked by
/// [`MlpConfig::validate`], hence by every constructor, by [`crate::train`] and by the weights
/// reader before it allocates anything.
pub const MAX_PARAMS: usize = 1 << 26;

/// One dense layer: its width (number of outputs) and activation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct LayerSpec {
    /// Number of outputs of the layer.
    pub width: usize,
    /// Activation applied to the outputs.
    pub activation: Activation,
}

/// The architecture: input width and the layers in order (the last one is the output layer).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MlpConfig {
    /// Number of inputs.
    pub input_dim: usize,
    /// The layers, first to last.
    pub layers: Vec<LayerSpec>,
}

impl MlpConfig {
    /// The paper's architecture (§III-B) for `input_dim` inputs:
    /// 32 softsign → 128 softsign → 128 ReLU → 15 linear.
    pub fn paper(input_dim: usize) -> Self {
        Self::paper_with_widths(input_dim, Self::PAPER_WIDTHS)
    }

    /// The paper's hidden widths: 32, 128, 128.
    pub const PAPER_WIDTHS: [usize; 3] = [32, 128, 128];

    /// The paper's layers and activations with other hidden widths `[w₁, w₂, w₃]`:
    /// `w₁` softsign → `w₂` softsign → `w₃` ReLU → 15 linear. A zero width is refused by
    /// [`MlpConfig::validate`].
    pub fn paper_with_widths(input_dim: usize, widths: [usize; 3]) -> Self {
        let l = |width, activation| LayerSpec { width, activation };
        MlpConfig {
            input_dim,
            layers: vec![
                l(widths[0], Activation::Softsign),
                l(widths[1], Activation::Softsign),
                l(widths[2], Activation::Relu),
                l(crate::features::OUTPUT_DIM, Activation::Linear),
            ],
        }
    }

    /// Checks that there is at least one layer, no zero width, and at most [`MAX_PARAMS`]
    /// parameters.
    pub fn validate(&self) -> Result<(), NetError> {
        if self.input_dim == 0 {
            return Err(NetError::InvalidSetting {
                what: "input_dim".into(),
                reason: "must be positive".into(),
            });
        }
        if self.layers.is_empty() {
            return Err(NetError::InvalidSetting {
                what: "layers".into(),
                reason: "at least one layer is required".into(),
            });
        }
        if self.layers.iter().any(|l| l.width == 0) {
            return Err(NetError::InvalidSetting {
                what: "layers".into(),
                reason: "layer widths must be positive".into(),
            });
        }
        let n = self.num_params();
        if n > MAX_PARAMS {
            return Err(NetError::OutOfRange {
                what: "number of parameters of the architecture".into(),
                value: n as f64,
                valid: format!("<= {MAX_PARAMS} (MAX_PARAMS)"),
            });
        }
        Ok(())
    }

    /// Number of outputs (the last layer's width).
    pub fn output_dim(&self) -> usize {
        self.layers.last().map_or(0, |l| l.width)
    }

    /// Total number of parameters (weights and biases), saturating at `usize::MAX` for an
    /// architecture too large to count.
    pub fn num_params(&self) -> usize {
        let mut n = 0usize;
        let mut fan_in = self.input_dim;
        for l in &self.layers {
            n = n.saturating_add(l.width.saturating_mul(fan_in).saturating_add(l.width));
            fan_in = l.width;
        }
        n
    }

    /// Widest layer (including the input).
    pub(crate) fn max_width(&self) -> usize {
        self.layers
            .iter()
            .map(|l| l.width)
            .fold(self.input_dim, usize::max)
    }
}

/// Where one layer's parameters live in the flat parameter vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LayerOffsets {
    /// Offset of the weights (`out × in` row-major).
    pub weight: usize,
    /// Offset of the bias (`out`).
    pub bias: usize,
    /// Fan-in.
    pub fan_in: usize,
    /// Fan-out.
    pub fan_out: usize,
    /// Activation.
    pub activation: Activation,
}

/// An immutable multilayer perceptron. All parameters live in one flat vector, layer after
/// layer, each layer's weights (`out × in`, row-major) followed by its bias.
#[derive(Clone, Debug)]
pub struct Mlp<T: Scalar> {
    config: MlpConfig,
    offsets: Vec<LayerOffsets>,
    params: Vec<T>,
    /// Identifies the current parameter values: fresh at construction and at every
    /// [`Mlp::params_mut`], shared by clones. Workspaces keep packed copies of the weights
    /// and repack when it changes.
    version: u64,
}

/// Equal architecture and parameters (the version does not count).
impl<T: Scalar> PartialEq for Mlp<T> {
    fn eq(&self, other: &Self) -> bool {
        self.config == other.config && self.offsets == other.offsets && self.params == other.params
    }
}

/// A value no other parameter state has had in this process.
fn fresh_version() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// `n · width`, the length of a batch of `n` rows; `OutOfRange` if it overflows.
fn batch_len(n: usize, width: usize) -> Result<usize, NetError> {
    n.checked_mul(width).ok_or_else(|| NetError::OutOfRange {
        what: "batch size".into(),
        value: n as f64,
        valid: format!("<= usize::MAX / {width}"),
    })
}

/// The `what` of the [`NetError::NonFinite`] an output that is not finite gives.
pub(crate) const NETWORK_OUTPUT: &str = "network output";

/// [`NetError::NonFinite`] naming [`NETWORK_OUTPUT`] at the first output of `y` that is not
/// finite. Finite weights and inputs can overflow `T` (weights of ±1e30 in `f32`), so the
/// inference paths check what they return; a pass over the outputs, without allocation.
pub(crate) fn check_finite_output<T: Scalar>(y: &[T]) -> Result<(), NetError> {
    match y.iter().position(|v| !v.is_finite_()) {
        None => Ok(()),
        Some(index) => Err(NetError::NonFinite {
            what: NETWORK_OUTPUT.into(),
            index,
        }),
    }
}

fn layer_offsets(config: &MlpConfig) -> Vec<LayerOffsets> {
    let mut out = Vec::with_capacity(config.layers.len());
    let mut at = 0;
    let mut fan_in = config.input_dim;
    for l in &config.layers {
        let weight = at;
        let bias = at + l.width * fan_in;
        at = bias + l.width;
        out.push(LayerOffsets {
            weight,
            bias,
            fan_in,
            fan_out: l.width,
            activation: l.activation,
        });
        fan_in = l.width;
    }
    out
}

impl<T: Scalar> Mlp<T> {
    /// A network with PyTorch's default `nn.Linear` initialisation: weights and biases drawn
    /// uniformly from `[−1/√fan_in, 1/√fan_in]`, from a ChaCha8 stream seeded with `seed`.
    pub fn new(config: &MlpConfig, seed: u64) -> Result<Self, NetError> {
        config.validate()?;
        let offsets = layer_offsets(config);
        let mut params = vec![T::zero_(); config.num_params()];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for o in &offsets {
            let bound = 1.0 / (o.fan_in as f64).sqrt();
            for p in &mut params[o.weight..o.bias + o.fan_out] {
                *p = T::from_f64(rng.random_range(-bound..bound));
            }
        }
        Ok(Mlp {
            config: config.clone(),
            offsets,
            params,
            version: fresh_version(),
        })
    }

    /// A network from a flat parameter vector in this type's layout (see [`Mlp`]).
    pub fn from_params(config: &MlpConfig, params: Vec<T>) -> Result<Self, NetError> {
        config.validate()?;
        check_dimension("params", config.num_params(), params.len())?;
        if let Some(index) = params.iter().position(|p| !p.is_finite_()) {
            return Err(NetError::NonFinite {
                what: "params".into(),
                index,
            });
        }
        Ok(Mlp {
            config: config.clone(),
            offsets: layer_offsets(config),
            params,
            version: fresh_version(),
        })
    }

    /// The architecture.
    pub fn config(&self) -> &MlpConfig {
        &self.config
    }

    /// Number of inputs.
    pub fn input_dim(&self) -> usize {
        self.config.input_dim
    }

    /// Number of outputs.
    pub fn output_dim(&self) -> usize {
        self.config.output_dim()
    }

    /// The flat parameter vector.
    pub fn params(&self) -> &[T] {
        &self.params
    }

    /// The flat parameter vector, mutable (the optimizer and finite-difference checks use it).
    pub fn params_mut(&mut self) -> &mut [T] {
        self.version = fresh_version();
        &mut self.params
    }

    /// See the `version` field.
    pub(crate) fn version(&self) -> u64 {
        self.version
    }

    /// Where each layer's parameters are in [`Mlp::params`].
    pub fn offsets(&self) -> &[LayerOffsets] {
        &self.offsets
    }

    /// Layer `i`'s weights, `out × in` row-major, or `None` if there is no such layer.
    pub fn weight(&self, i: usize) -> Option<&[T]> {
        let o = self.offsets.get(i)?;
        self.params.get(o.weight..o.bias)
    }

    /// Layer `i`'s bias, or `None` if there is no such layer.
    pub fn bias(&self, i: usize) -> Option<&[T]> {
        let o = self.offsets.get(i)?;
        self.params.get(o.bias..o.bias + o.fan_out)
    }

    /// Converts the parameters to another scalar type.
    pub fn cast<U: Scalar>(&self) -> Mlp<U> {
        Mlp {
            config: self.config.clone(),
            offsets: self.offsets.clone(),
            params: self
                .params
                .iter()
                .map(|p| U::from_f64(p.to_f64()))
                .collect(),
            version: fresh_version(),
        }
    }

    /// Batched inference through faer: `x` holds `n` samples row-major (`n × input_dim`, a
    /// numpy array's layout), the result `n × output_dim` row-major. Errors on wrong sizes
    /// (checked before anything is allocated) and on non-finite outputs (as
    /// [`Mlp::forward_one`]).
    pub fn forward_batch(&self, x: &[T], n: usize) -> Result<Vec<T>, NetError> {
        check_dimension("batch input", batch_len(n, self.input_dim())?, x.len())?;
        let mut ws = BatchWorkspace::new(self, n.max(1));
        let mut out = vec![T::zero_(); n * self.output_dim()];
        self.forward_batch_into(&mut ws, x, n, &mut out)?;
        Ok(out)
    }

    /// Batched inference into preallocated buffers (see [`Mlp::forward_batch`]).
    pub fn forward_batch_into(
        &self,
        ws: &mut BatchWorkspace<T>,
        x: &[T],
        n: usize,
        out: &mut [T],
    ) -> Result<(), NetError> {
        check_dimension("batch output", batch_len(n, self.output_dim())?, out.len())?;
        self.forward_train(ws, x, n)?;
        if let Some(last) = ws.a.last() {
            out.copy_from_slice(&last[..out.len()]);
        }
        check_finite_output(out)
    }

    /// Forward pass over a batch, keeping every layer's pre-activations and activations in
    /// `ws` for [`Mlp::backward`]. `x` is `n` samples row-major.
    pub fn forward_train(
        &self,
        ws: &mut BatchWorkspace<T>,
        x: &[T],
        n: usize,
    ) -> Result<(), NetError> {
        check_dimension("batch input", batch_len(n, self.config.input_dim)?, x.len())?;
        ws.check(self, n)?;
        for (li, o) in self.offsets.iter().enumerate() {
            let (prev, rest) = ws.a.split_at_mut(li);
            let input: &[T] = if li == 0 {
                x
            } else {
                &prev[li - 1][..o.fan_in * n]
            };
            let z = &mut ws.z[li][..o.fan_out * n];
            let bias = &self.params[o.bias..o.bias + o.fan_out];
            for col in z.chunks_exact_mut(o.fan_out) {
                col.copy_from_slice(bias);
            }
            let wt = MatRef::from_column_major_slice(
                &self.params[o.weight..o.bias],
                o.fan_in,
                o.fan_out,
            );
            let xin = MatRef::from_column_major_slice(input, o.fan_in, n);
            let zm = MatMut::from_column_major_slice_mut(z, o.fan_out, n);
            matmul(zm, Accum::Add, wt.transpose(), xin, T::one_(), Par::Seq);
            o.activation.apply_slice(
                ws.arch,
                &ws.z[li][..o.fan_out * n],
                &mut rest[0][..o.fan_out * n],
            );
        }
        Ok(())
    }

    /// The outputs of the last [`Mlp::forward_train`] (`n × output_dim`, row-major).
    pub fn last_outputs<'w>(&self, ws: &'w BatchWorkspace<T>, n: usize) -> &'w [T] {
        match ws.a.last() {
            Some(a) => &a[..(n * self.output_dim()).min(a.len())],
            None => &[],
        }
    }

    /// Backpropagation after [`Mlp::forward_train`] on the same `x` and `n`: given
    /// `dy = ∂L/∂y` (`n × output_dim`, row-major), writes `∂L/∂θ` into `grad` (same layout as
    /// [`Mlp::params`]), overwriting it.
    pub fn backward(
        &self,
        ws: &mut BatchWorkspace<T>,
        x: &[T],
        n: usize,
        dy: &[T],
        grad: &mut [T],
    ) -> Result<(), NetError> {
        check_dimension("batch input", n * self.config.input_dim, x.len())?;
        check_dimension("output gradient", n * self.output_dim(), dy.len())?;
        check_dimension("gradient", self.params.len(), grad.len())?;
        ws.check(self, n)?;
        let nl = self.offsets.len();
        ws.da[nl - 1][..dy.len()].copy_from_slice(dy);
        for li in (0..nl).rev() {
            let o = self.offsets[li];
            // dZ = dA ⊙ σ'(Z), in place in da[li].
            {
                let z = &ws.z[li][..o.fan_out * n];
                let a = &ws.a[li][..o.fan_out * n];
                let d = &mut ws.da[li][..o.fan_out * n];
                o.activation.scale_by_derivative(ws.arch, z, a, d);
            }
            let dz = &ws.da[li][..o.fan_out * n];
            // db = Σ_samples dZ.
            let gb = &mut grad[o.bias..o.bias + o.fan_out];
            gb.fill(T::zero_());
            for col in dz.chunks_exact(o.fan_out) {
                for (g, &d) in gb.iter_mut().zip(col) {
                    *g += d;
                }
            }
            // dWᵀ = A_prev dZᵀ.
            let input: &[T] = if li == 0 {
                x
            } else {
                &ws.a[li - 1][..o.fan_in * n]
            };
            let dzm = MatRef::from_column_major_slice(dz, o.fan_out, n);
            matmul(
                MatMut::from_column_major_slice_mut(
                    &mut grad[o.weight..o.bias],
                    o.fan_in,
                    o.fan_out,
                ),
                Accum::Replace,
                MatRef::from_column_major_slice(input, o.fan_in, n),
                dzm.transpose(),
                T::one_(),
                Par::Seq,
            );
            // dA_prev = Wᵀ dZ.
            if li > 0 {
                let (lo, hi) = ws.da.split_at_mut(li);
                let dzm = MatRef::from_column_major_slice(&hi[0][..o.fan_out * n], o.fan_out, n);
                matmul(
                    MatMut::from_column_major_slice_mut(
                        &mut lo[li - 1][..o.fan_in * n],
                        o.fan_in,
                        n,
                    ),
                    Accum::Replace,
                    MatRef::from_column_major_slice(
                        &self.params[o.weight..o.bias],
                        o.fan_in,
                        o.fan_out,
                    ),
                    dzm,
                    T::one_(),
                    Par::Seq,
                );
            }
        }
        Ok(())
    }
}

/// Reusable buffers for batched passes: per layer the pre-activations, activations and
/// activation gradients of up to `max_batch` samples.
#[derive(Clone, Debug)]
pub struct BatchWorkspace<T: Scalar> {
    max_batch: usize,
    arch: Arch,
    widths: Vec<usize>,
    z: Vec<Vec<T>>,
    a: Vec<Vec<T>>,
    da: Vec<Vec<T>>,
}

impl<T: Scalar> BatchWorkspace<T> {
    /// Buffers for `mlp` and batches of up to `max_batch` samples.
    pub fn new(mlp: &Mlp<T>, max_batch: usize) -> Self {
        let widths: Vec<usize> = mlp.config.layers.iter().map(|l| l.width).collect();
        let mk = || {
            widths
                .iter()
                .map(|&w| vec![T::zero_(); w * max_batch])
                .collect::<Vec<_>>()
        };
        BatchWorkspace {
            max_batch,
            arch: Arch::new(),
            z: mk(),
            a: mk(),
            da: mk(),
            widths,
        }
    }

    /// The largest batch these buffers hold.
    pub fn max_batch(&self) -> usize {
        self.max_batch
    }

    fn check(&self, mlp: &Mlp<T>, n: usize) -> Result<(), NetError> {
        if n > self.max_batch {
            return Err(NetError::OutOfRange {
                what: "batch size".into(),
                value: n as f64,
                valid: format!("<= {} (the workspace's capacity)", self.max_batch),
            });
        }
        if self.widths.len() != mlp.offsets.len()
            || self
                .widths
                .iter()
                .zip(&mlp.offsets)
                .any(|(&w, o)| w != o.fan_out)
        {
            return Err(NetError::Incompatible {
                reason: "batch workspace was built for another network".into(),
            });
        }
        Ok(())
    }
}

/// Output groups for [`l1_group_loss`]: index ranges of the outputs.
pub type Groups = [std::ops::Range<usize>];

/// The grouped L1 loss `L = Σ_g mean_{samples, j∈g} |y_j − t_j|` (the mean over each group's
/// entries, summed over groups), and its gradient `∂L/∂y` written into `dy` (outputs in no
/// group get zero gradient; `sign(0) = 0` as in PyTorch). `y`, `t`, `dy` are `n × d` row-major.
pub fn l1_group_loss<T: Scalar>(y: &[T], t: &[T], d: usize, groups: &Groups, dy: &mut [T]) -> T {
    dy.fill(T::zero_());
    if d == 0 {
        return T::zero_();
    }
    let n = y.len() / d;
    let mut total = 0.0f64;
    for g in groups {
        let count = (n * g.len()) as f64;
        if count == 0.0 {
            continue;
        }
        let scale = T::from_f64(1.0 / count);
        let mut s = 0.0f64;
        for ((yr, tr), dr) in y
            .chunks_exact(d)
            .zip(t.chunks_exact(d))
            .zip(dy.chunks_exact_mut(d))
        {
            for j in g.clone() {
                let e = yr[j] - tr[j];
                s += e.abs_().to_f64();
                dr[j] = if e > T::zero_() {
                    scale
                } else if e < T::zero_() {
                    -scale
                } else {
                    T::zero_()
                };
            }
        }
        total += s / count;
    }
    T::from_f64(total)
}
