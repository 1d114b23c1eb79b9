//! The centroidal neural network of Viereck & Righetti, "Learning a Centroidal Motion Planner
//! for Legged Locomotion" (ICRA 2021), §III: feature encoding, MLP training and inference,
//! weights and dataset files, and the learned planner loop at 100 Hz.
//!
//! # Architecture
//!
//! A feedforward network ([`Mlp`], configurable through [`MlpConfig`]); the default,
//! [`MlpConfig::paper`], is the paper's: input (1977 for Solo12) → 32 softsign → 128
//! softsign → 128 ReLU → 15 linear; [`MlpConfig::paper_with_widths`] keeps its layers and
//! activations with other hidden widths. [`CentroidalNet`] wraps it with the input and output
//! standardisations fitted on the training split, so it maps physical features to physical
//! targets: `y = σ_out ⊙ f((x − μ_in) / σ_in) + μ_out`.
//!
//! The network is immutable; inference uses a workspace built once ([`CentroidalNet::workspace`])
//! and allocates nothing. Training ([`train`]) is Adam (lr 1e-4, weight decay 1e-4 applied as
//! PyTorch's `Adam(weight_decay)` does, i.e. an L2 term added to the gradient, not AdamW),
//! batch 256, 64 epochs, the L1 loss taken separately over the CoM, linear momentum, angular
//! momentum and wrench groups (sum of the group means, on standardised outputs), Gaussian
//! noise on the position/velocity inputs, a validation split, a progress bar (feature
//! `progress`) and per-epoch losses; seeded (ChaCha8) and bit-for-bit deterministic on a given
//! machine (the shuffles and the noise are drawn ahead on a second thread, in the stream's
//! order, so the products never wait for them).
//!
//! ## Why hand-written on faer, and why `f32`
//!
//! At this size (≈ 80 k parameters) the ML frameworks' per-call overhead dominates a training
//! step, and their dependency trees outweigh the network. Batched products are faer GEMMs
//! (`faer::linalg::matmul::matmul(…, Par::Seq)`, single-threaded for determinism) on free
//! transposed views of weights stored in PyTorch's `(out, in)` row-major layout. Single-sample
//! inference is a hand-written SIMD kernel instead (eight weight rows per pass over the input,
//! or for the 128-wide layers eight vectors of outputs per pass, runtime-dispatched AVX2/FMA
//! through `pulp`, faer's own SIMD layer), faster than faer's GEMV at batch 1 (the README's
//! table has both). It is bound by how fast the weights arrive from L2, so the [`Workspace`]
//! keeps them packed for it (8-row panels or column panels, cache-line aligned), repacking
//! when the parameters change; the row-major form of the same kernel, with the same results
//! bit for bit, is [`Scalar::dense`]. The network runs in `f32`: it halves the memory the
//! first layer streams per inference (253 KB instead of 506 KB) and doubles the SIMD width.
//! Everything is generic over [`Scalar`] (`f32`, `f64`), which is how the finite-difference
//! gradient checks run in `f64`.
//!
//! # Feature layout
//!
//! Documented in [`features`] and versioned by [`FEATURE_LAYOUT_VERSION`]: the last 10 states
//! `(q, v)` with the base orientation as roll-pitch-yaw (Pinocchio's ZYX convention), the
//! contact window from 50 steps back to 50 ahead (per effector: location and time until next
//! contact, 0 in contact), and the last-pattern flag (10 or 0), all in the current motion
//! pattern's local frame; targets are CoM, linear and angular momentum, centroidal force and
//! moment in the same frame. [`FeatureEncoder`] produces them from a
//! [`centroidal_dynamics::ContactPlan`] and [`centroidal_dynamics::MotionPatterns`], for both
//! dataset generation ([`append_samples`]) and the planner.
//!
//! # Files
//!
//! * Weights: safetensors, written by [`CentroidalNet::save`] and read by
//!   [`CentroidalNet::load`], in the format below. PyTorch and numpy read them with the
//!   `safetensors` package.
//! * Datasets (feature `npy`): a directory with `inputs.npy` and `targets.npy` (`float32`,
//!   C order), see [`Dataset::save_npy`]; read with the checks of the section "Limits".
//!
//! ## Weights file format (format version 1)
//!
//! Tensors (all little-endian, row-major, as safetensors prescribes):
//!
//! | name | dtype | shape | meaning |
//! |---|---|---|---|
//! | `layers.{i}.weight` | `F32` (or `F64` for an `f64` network) | `(out_i, in_i)` | `W_i`, PyTorch's `nn.Linear.weight` layout |
//! | `layers.{i}.bias` | same | `(out_i,)` | `b_i` |
//! | `input_mean`, `input_std` | `F64` | `(input_dim,)` | input standardisation μ, σ |
//! | `output_mean`, `output_std` | `F64` | `(output_dim,)` | output standardisation μ, σ |
//!
//! `i` counts the dense layers from 0. Metadata (string → string):
//!
//! | key | value |
//! |---|---|
//! | `format` | `"centroidal-net"` |
//! | `format_version` | `"1"` |
//! | `feature_layout_version` | [`crate::FEATURE_LAYOUT_VERSION`] in decimal |
//! | `architecture` | JSON of [`MlpConfig`], e.g. `{"input_dim":1977,"layers":[{"width":32,"activation":"softsign"},…]}` |
//! | `activations` | comma-separated activation names, e.g. `"softsign,softsign,relu,linear"` (must agree with `architecture`) |
//! | `dtype` | `"F32"` or `"F64"`, the dtype of the layer tensors |
//!
//! In PyTorch: `from safetensors.torch import load_file; sd = load_file(path)`, then
//! `nn.Linear(in_i, out_i)` with `weight = sd[f"layers.{i}.weight"]`; in numpy:
//! `safetensors.numpy.load_file(path)`. The network evaluates
//! `y = output_std * f((x - input_mean) / input_std) + output_mean`.

//!
//! The metadata keys are written in sorted order and the tensors in the safetensors crate's
//! order (by descending dtype alignment, then by name), so equal networks give identical
//! files: two trainings with one seed on one machine write the same bytes.
//!
//! Bad files give a typed [`NetError`]: `Truncated`, `Corrupt`, `MissingMetadata`,
//! `InvalidMetadata`, `FeatureVersionMismatch`, `MissingTensor`, `ShapeMismatch`,
//! `DtypeMismatch`, `NonFinite`, `OutOfRange` (a file over the size limit). Bad arguments give
//! the workspace's shared variants (`DimensionMismatch`, `NonFinite`, `OutOfRange`,
//! `InvalidSetting`), each naming the argument and the place.
//!
//! # Limits
//!
//! Everything read from a file is checked against the file's length before it is allocated;
//! every value the crate returns as `Ok` is finite. The limits, and what happens beyond them:
//!
//! | what | limit | beyond it |
//! |---|---|---|
//! | parameters of an architecture ([`MlpConfig::validate`]: [`Mlp::new`], [`train`], the weights reader) | [`MAX_PARAMS`] = 2²⁶ = 67 108 864 (256 MiB in `f32`; the paper's network has 85 967) | `OutOfRange` (`InvalidMetadata` for `architecture` in a file) |
//! | weights file read by [`CentroidalNet::load`] | [`MAX_WEIGHTS_FILE_BYTES`] = 2 GiB, checked from the file's length before reading | `OutOfRange` |
//! | safetensors header | 100 MB (the safetensors crate's limit) | `Corrupt` |
//! | tensors the `architecture` metadata declares | their total size at most the file's length; then each tensor's shape and dtype exactly the architecture's, all before any parameter is read | `InvalidMetadata` (`architecture`), `MissingTensor`, `ShapeMismatch`, `DtypeMismatch` |
//! | values in a weights file | finite; standardisation σ > 0 | `NonFinite`, `OutOfRange` |
//! | `.npy` header ([`parse_npy`]) | [`MAX_NPY_HEADER_BYTES`] = 10 000 bytes (numpy's default); a Python literal the parser reads within its stack limit | `Corrupt` |
//! | `.npy` array | `descr` `'<f4'`, C order, 2-D; rows × cols × 4 bytes (checked products) exactly the data in the file | `DtypeMismatch`, `Corrupt`, `ShapeMismatch`, `Truncated` (less data than the shape announces), `Corrupt` (more) |
//! | dataset values ([`Dataset::push`], [`Dataset::from_rows`], [`Dataset::load_npy`]) | finite, and in absolute value at most `f32::MAX` ≈ 3.4e38 when converted from `f64` (values below `f32`'s smallest subnormal are stored as 0) | `NonFinite`, `OutOfRange` naming the argument and the index |
//! | network outputs ([`CentroidalNet::predict`], [`CentroidalNet::predict_batch`], [`Mlp::forward_one`], [`Mlp::forward_batch`], the planner's step) | finite: finite weights can still overflow the network's type (weights of ±1e30 in `f32`) | `NonFinite` with `what` = `"network output"` |
//! | training ([`TrainConfig`]) | `epochs ≥ 1`, `batch_size ≥ 1`, `learning_rate > 0`, β₁, β₂ and `validation_fraction` in `[0, 1)`, at least one training sample; every epoch's training and validation loss finite | `OutOfRange`, `DatasetTooSmall`; [`NetError::Diverged`] at the first non-finite loss, without a network |
//! | batch lengths `n × width` | no overflow of `usize` | `OutOfRange` |
//!
//! Sizes given as arguments (a dataset's widths, a batch size, a number of synthetic samples)
//! are allocated as asked, as `Vec::with_capacity` allocates; inputs given as slices are
//! checked against those sizes first.
//!
//! # Cargo features
//!
//! * `npy` (default): `.npy` dataset files ([`Dataset::save_npy`], [`Dataset::load_npy`],
//!   [`read_npy`], [`write_npy`], [`parse_npy`]).
//! * `progress` (default): the training progress bar ([`TrainConfig::show_progress`]).
//!
//! Inference and planning need neither: `default-features = false` builds without npyz and
//! indicatif.
//!
//! # The learned planner
//!
//! [`LearnedPlanner`] rolls out at 100 Hz: keep the last 10 states in a ring buffer, encode the
//! features in the current pattern's frame (incrementally: within a pattern a step encodes
//! only the newest state and the newest contact sample, the rest is kept from the previous
//! step), evaluate the network, move the prediction to world axes, and call a
//! [`centroidal_dynamics::KinematicsStep`] (differential IK) towards it; it records the
//! centroidal plan ([`centroidal_dynamics::CentroidalTrajectory`]) and the whole-body plan
//! ([`centroidal_dynamics::WholeBodyTrajectory`]). A step allocates nothing.
//!
//! The planner evaluates [`CentroidalNet::predict`] of the network it is given, restructured
//! for its sliding window: the history and the flag are standardised as `predict` does, the
//! contact window (1616 of the 1977 inputs, mostly repeated samples) enters the first layer
//! over runs of equal samples by prefix sums of the folded weights, and the layers after the
//! first are the network's own. Its predictions equal `predict` on the features
//! [`FeatureEncoder::encode`] writes, to the rounding of the network's type (the crate's test
//! `tests/integration/windowed.rs` checks this on random networks, layouts, contact plans and
//! histories). [`LearnedPlanner::new`] arranges the network for planning once (the prefix
//! sums, the packed weights); [`LearnedPlanner::retarget`] points the same planner at another
//! motion without redoing that, and its clones share the arrangement.
//!
//! Online, in a control loop, the planner plans from the measured state
//! ([`LearnedPlanner::observe`] puts it into the network's history,
//! [`LearnedPlanner::set_state`] starts the kinematics step from it), and footholds moved in
//! the contact plan ([`centroidal_dynamics::ContactPlan::move_contact`]) enter its contact
//! features through [`LearnedPlanner::update_contacts`] ([`FeatureEncoder::update_contacts`]
//! underneath). None of them allocates.
//!
//! ```
//! use centroidal_net::{CentroidalNet, Mlp, MlpConfig, Standardization};
//! let mlp = Mlp::<f32>::new(&MlpConfig::paper(1977), 0)?;
//! let net = CentroidalNet::new(mlp, Standardization::identity(1977), Standardization::identity(15))?;
//! let mut ws = net.workspace();
//! let mut y = [0.0; 15];
//! net.predict(&mut ws, &vec![0.1; 1977], &mut y)?;
//! let back = CentroidalNet::<f32>::from_safetensors_bytes(&net.to_safetensors_bytes()?)?;
//! assert_eq!(back, net);
//! # Ok::<(), centroidal_net::NetError>(())
//! ```

mod activation;
mod adam;
mod dataset;
mod dense;
mod draws;
mod encoder;
mod error;
pub mod features;
mod inference;
mod mlp;
mod network;
mod normalization;
#[cfg(feature = "npy")]
mod npy;
mod planner;
mod recording;
mod scalar;
mod train;
mod weights;
mod windowed;

/// The `nalgebra` this crate's API uses (for instance [`FeatureEncoder::pattern`]'s frames).
pub use nalgebra;

pub use dataset::{Dataset, INPUTS_FILE, TARGETS_FILE};
pub use encoder::FeatureEncoder;
pub use error::NetError;
pub use features::{FEATURE_LAYOUT_VERSION, FeatureLayout};
pub use inference::Workspace;
pub use mlp::{
    Activation, BatchWorkspace, Groups, LayerOffsets, LayerSpec, MAX_PARAMS, Mlp, MlpConfig,
    l1_group_loss,
};
pub use network::{CentroidalNet, NetWorkspace};
pub use normalization::{MIN_STD, Standardization};
#[cfg(feature = "npy")]
pub use npy::{MAX_NPY_HEADER_BYTES, MAX_NPY_HEADER_NESTING, parse_npy, read_npy, write_npy};
pub use planner::{LearnedPlan, LearnedPlanner, RolloutStatus};
pub use recording::{append_samples, append_samples_from};
pub use scalar::Scalar;
pub use train::{EpochLoss, InputNoise, TrainConfig, TrainOutcome, train};
pub use weights::{MAX_WEIGHTS_FILE_BYTES, WEIGHTS_FORMAT_NAME, WEIGHTS_FORMAT_VERSION};
