//! The centroidal neural network of Viereck & Righetti, "Learning a Centroidal Motion Planner
//! for Legged Locomotion" (ICRA 2021), §III: feature encoding, MLP training and inference,
//! weights and dataset files, and the learned planner loop at 100 Hz.
//!
//! # Architecture
//!
//! A feedforward network ([`Mlp`], configurable through [`MlpConfig`]); the default,
//! [`MlpConfig::paper`], is the paper's: input (1977 for Solo12) → 32 softsign → 128
//! softsign → 128 ReLU → 15 linear. [`CentroidalNet`] wraps it with the input and output
//! standardisations fitted on the training split, so it maps physical features to physical
//! targets: `y = σ_out ⊙ f((x − μ_in) / σ_in) + μ_out`.
//!
//! The network is immutable; inference uses a workspace built once ([`CentroidalNet::workspace`])
//! and allocates nothing. Training ([`train`]) is Adam (lr 1e-4, weight decay 1e-4 applied as
//! PyTorch's `Adam(weight_decay)` does, i.e. an L2 term added to the gradient, not AdamW),
//! batch 256, 64 epochs, the L1 loss taken separately over the CoM, linear momentum, angular
//! momentum and wrench groups (sum of the group means, on standardised outputs), Gaussian
//! noise on the position/velocity inputs, a validation split, an indicatif progress bar and
//! per-epoch losses; seeded (ChaCha8) and bit-for-bit deterministic on a given machine (the
//! shuffles and the noise are drawn ahead on a second thread, in the stream's order, so the
//! products never wait for them).
//!
//! ## Why hand-written on faer, and why `f32`
//!
//! At this size (≈ 80 k parameters) the ML frameworks' per-call overhead dominates: a training
//! step at batch 256 measured 1.07 ms hand-written on faer against 1.18 ms with burn and 3.9 ms
//! with candle, without their dependency trees. Batched products are faer GEMMs
//! (`faer::linalg::matmul::matmul(…, Par::Seq)`, single-threaded for determinism) on free
//! transposed views of weights stored in PyTorch's `(out, in)` row-major layout. Single-sample
//! inference is a hand-written SIMD kernel instead (eight weight rows per pass over the input,
//! or for the 128-wide layers eight vectors of outputs per pass, runtime-dispatched AVX2/FMA
//! through `pulp`, faer's own SIMD layer), measured faster than
//! faer's GEMV at batch 1 (see the README's table). It is bound by how fast the weights
//! arrive from L2, so the [`Workspace`] keeps them packed for it (8-row panels or column
//! panels, cache-line aligned), repacking when the parameters change; the row-major form of the same kernel,
//! with the same results bit for bit, is [`Scalar::dense`]. The network runs in `f32`: it
//! halves the memory the first layer streams per inference (253 KB instead of 506 KB) and
//! doubles the SIMD width; the f64 path measured about twice as slow. Everything is generic
//! over [`Scalar`] (`f32`, `f64`), which is how the finite-difference gradient checks run in
//! `f64`.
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
//! * Weights: safetensors, tensor names `layers.{i}.weight` (`(out, in)`), `layers.{i}.bias`,
//!   `input_mean`, `input_std`, `output_mean`, `output_std`, plus metadata (architecture JSON,
//!   activations, feature-layout version, dtype); see [`CentroidalNet::save`] and the table in
//!   the `weights` module source. PyTorch and numpy read them with the `safetensors` package.
//! * Datasets: a directory with `inputs.npy` and `targets.npy` (`float32`, C order), see
//!   [`Dataset::save_npy`].
//!
//! Bad files give a typed [`NetError`]: `Truncated`, `Corrupt`, `MissingMetadata`,
//! `FeatureVersionMismatch`, `MissingTensor`, `ShapeMismatch`, `DtypeMismatch`, `NonFinite`.
//!
//! # The learned planner
//!
//! [`LearnedPlanner`] rolls out at 100 Hz: keep the last 10 states in a ring buffer, encode the
//! features in the current pattern's frame (incrementally: within a pattern a step encodes
//! only the newest state and the newest contact sample, the rest is kept from the previous
//! step), standardise them into the network input (the contact window, 1616 of the 1977 inputs
//! and mostly repeated samples, enters the first layer over runs, by prefix sums of its folded
//! weights), predict, move the prediction to world
//! axes, and call a [`centroidal_dynamics::KinematicsStep`] (differential IK) towards it; it
//! records the centroidal plan ([`centroidal_dynamics::CentroidalTrajectory`]) and the
//! whole-body plan ([`centroidal_dynamics::WholeBodyTrajectory`]). A step allocates nothing.
//! [`LearnedPlanner::new`] arranges the network for planning (its window columns as prefix
//! sums, its weights packed); [`LearnedPlanner::retarget`] points the same planner at another
//! motion without redoing that, and its clones share the arrangement.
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
mod planner;
mod recording;
mod scalar;
mod train;
mod weights;
mod windowed;

pub use dataset::{Dataset, INPUTS_FILE, TARGETS_FILE, parse_npy, read_npy, write_npy};
pub use encoder::FeatureEncoder;
pub use error::NetError;
pub use features::{FEATURE_LAYOUT_VERSION, FeatureLayout};
pub use inference::Workspace;
pub use mlp::{
    Activation, BatchWorkspace, Groups, LayerOffsets, LayerSpec, Mlp, MlpConfig, l1_group_loss,
};
pub use network::{CentroidalNet, NetWorkspace};
pub use normalization::{MIN_STD, Standardization};
pub use planner::{LearnedPlan, LearnedPlanner, RolloutStatus};
pub use recording::append_samples;
pub use scalar::Scalar;
pub use train::{EpochLoss, InputNoise, TrainConfig, TrainOutcome, train};
pub use weights::{WEIGHTS_FORMAT_NAME, WEIGHTS_FORMAT_VERSION};
