//! Datasets: input/target pairs, stored as two `.npy` files numpy reads.
//!
//! A dataset directory holds `inputs.npy` (`float32`, shape `(n, input_dim)`, C order) and
//! `targets.npy` (`float32`, shape `(n, output_dim)`, C order); row `i` of each is sample `i`.
//! `numpy.load(dir + "/inputs.npy")` reads them. In memory the same row-major layout is a
//! column-major `input_dim × n` matrix, which is what the batched faer kernels consume.

use centroidal_dynamics::validate::check_dimension;
#[cfg(feature = "npy")]
use std::path::Path;

use crate::error::{NetError, check_finite_f64};
#[cfg(feature = "npy")]
use crate::npy::{read_npy, write_npy};

/// File name of the inputs inside a dataset directory.
pub const INPUTS_FILE: &str = "inputs.npy";
/// File name of the targets inside a dataset directory.
pub const TARGETS_FILE: &str = "targets.npy";

/// Samples of (input features, targets), both row-major `f32`.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    input_dim: usize,
    output_dim: usize,
    inputs: Vec<f32>,
    targets: Vec<f32>,
}

impl Dataset {
    /// An empty dataset of the given widths.
    pub fn new(input_dim: usize, output_dim: usize) -> Result<Self, NetError> {
        if input_dim == 0 || output_dim == 0 {
            return Err(NetError::InvalidSetting {
                what: "dataset widths".into(),
                reason: "input and output widths must be positive".into(),
            });
        }
        Ok(Dataset {
            input_dim,
            output_dim,
            inputs: Vec::new(),
            targets: Vec::new(),
        })
    }

    /// A dataset from row-major buffers (`n × input_dim` and `n × output_dim`). Checks sizes and
    /// finiteness.
    pub fn from_rows(
        input_dim: usize,
        output_dim: usize,
        inputs: Vec<f32>,
        targets: Vec<f32>,
    ) -> Result<Self, NetError> {
        let mut d = Dataset::new(input_dim, output_dim)?;
        if !inputs.len().is_multiple_of(input_dim) {
            return Err(NetError::DimensionMismatch {
                what: format!("inputs (a multiple of input_dim {input_dim})"),
                expected: inputs.len() / input_dim * input_dim,
                actual: inputs.len(),
            });
        }
        let n = inputs.len() / input_dim;
        check_dimension("targets", n * output_dim, targets.len())?;
        if let Some(index) = inputs.iter().position(|v| !v.is_finite()) {
            return Err(NetError::NonFinite {
                what: "inputs".into(),
                index,
            });
        }
        if let Some(index) = targets.iter().position(|v| !v.is_finite()) {
            return Err(NetError::NonFinite {
                what: "targets".into(),
                index,
            });
        }
        d.inputs = inputs;
        d.targets = targets;
        Ok(d)
    }

    /// Appends every sample of `other` (a mixed dataset from the datasets of several motion
    /// families).
    ///
    /// # Errors
    /// `DimensionMismatch` if the widths differ; the dataset is then unchanged.
    pub fn append(&mut self, other: &Dataset) -> Result<(), NetError> {
        check_dimension(
            "appended dataset, input width",
            self.input_dim,
            other.input_dim,
        )?;
        check_dimension(
            "appended dataset, target width",
            self.output_dim,
            other.output_dim,
        )?;
        self.inputs.extend_from_slice(&other.inputs);
        self.targets.extend_from_slice(&other.targets);
        Ok(())
    }

    /// Appends one sample (converted to `f32`, rounding to nearest).
    ///
    /// Errors, leaving the dataset unchanged: wrong widths (`DimensionMismatch`), a NaN or an
    /// infinity (`NonFinite`), and a finite value too large for `f32` (`OutOfRange`, naming the
    /// argument and the index: `|x|` above `f32::MAX` ≈ 3.4e38 would be stored as an infinity,
    /// which [`Dataset::save_npy`] would write and [`Dataset::load_npy`] reject). Values below
    /// `f32`'s smallest subnormal are stored as 0.
    pub fn push(&mut self, input: &[f64], target: &[f64]) -> Result<(), NetError> {
        check_dimension("input", self.input_dim, input.len())?;
        check_dimension("target", self.output_dim, target.len())?;
        check_finite_f64("input", input)?;
        check_finite_f64("target", target)?;
        check_fits_f32("input", input)?;
        check_fits_f32("target", target)?;
        self.inputs.extend(input.iter().map(|&v| v as f32));
        self.targets.extend(target.iter().map(|&v| v as f32));
        Ok(())
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.inputs.len() / self.input_dim
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }

    /// Input width.
    pub fn input_dim(&self) -> usize {
        self.input_dim
    }

    /// Output width.
    pub fn output_dim(&self) -> usize {
        self.output_dim
    }

    /// All inputs, row-major `n × input_dim`.
    pub fn inputs(&self) -> &[f32] {
        &self.inputs
    }

    /// All targets, row-major `n × output_dim`.
    pub fn targets(&self) -> &[f32] {
        &self.targets
    }

    /// Input row `i`.
    pub fn input(&self, i: usize) -> Option<&[f32]> {
        self.inputs
            .get(i * self.input_dim..(i + 1) * self.input_dim)
    }

    /// Target row `i`.
    pub fn target(&self, i: usize) -> Option<&[f32]> {
        self.targets
            .get(i * self.output_dim..(i + 1) * self.output_dim)
    }

    #[cfg(feature = "npy")]
    /// Writes `inputs.npy` and `targets.npy` into `dir` (created if missing).
    pub fn save_npy(&self, dir: impl AsRef<Path>) -> Result<(), NetError> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|source| NetError::Io {
            path: dir.display().to_string(),
            source,
        })?;
        write_npy(
            &dir.join(INPUTS_FILE),
            &self.inputs,
            self.len(),
            self.input_dim,
        )?;
        write_npy(
            &dir.join(TARGETS_FILE),
            &self.targets,
            self.len(),
            self.output_dim,
        )
    }

    #[cfg(feature = "npy")]
    /// Reads a directory written by [`Dataset::save_npy`] (or by numpy with the same layout).
    pub fn load_npy(dir: impl AsRef<Path>) -> Result<Self, NetError> {
        let dir = dir.as_ref();
        let (n_in, d_in, inputs) = read_npy(&dir.join(INPUTS_FILE))?;
        let (n_out, d_out, targets) = read_npy(&dir.join(TARGETS_FILE))?;
        check_dimension("targets.npy rows", n_in, n_out)?;
        Dataset::from_rows(d_in, d_out, inputs, targets)
    }
}

/// Errors with `OutOfRange` (naming `what` and the index) at the first value of `x` that
/// rounds to an infinity in `f32`.
fn check_fits_f32(what: &str, x: &[f64]) -> Result<(), NetError> {
    match x
        .iter()
        .enumerate()
        .find(|(_, v)| (**v as f32).is_infinite())
    {
        None => Ok(()),
        Some((index, &value)) => Err(NetError::OutOfRange {
            what: format!("{what}[{index}] (stored as f32)"),
            value,
            valid: format!("|x| <= {:e} (f32::MAX)", f32::MAX),
        }),
    }
}

impl Dataset {
    /// A synthetic regression for tests and benches: `latent` factors `z ~ U(−1, 1)`, inputs
    /// `x = M z + 0.01 ε` (low-rank, like real features, which are driven by a few
    /// quantities), targets `y = A softsign(B z) + C z` for fixed random `M, A, B, C` drawn from
    /// ChaCha8 seeded with `seed`.
    pub fn synthetic(
        n: usize,
        input_dim: usize,
        output_dim: usize,
        latent: usize,
        seed: u64,
    ) -> Result<Self, NetError> {
        use rand::{RngExt, SeedableRng};
        let mut d = Dataset::new(input_dim, output_dim)?;
        if latent == 0 {
            return Err(NetError::InvalidSetting {
                what: "latent".into(),
                reason: "must be positive".into(),
            });
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut mat = |r: usize, c: usize, s: f64| -> Vec<f64> {
            (0..r * c).map(|_| rng.random_range(-s..s)).collect()
        };
        let m = mat(input_dim, latent, 1.0);
        let a = mat(output_dim, latent, 1.0);
        let b = mat(latent, latent, 2.0);
        let c = mat(output_dim, latent, 0.5);
        d.inputs.reserve(n * input_dim);
        d.targets.reserve(n * output_dim);
        for _ in 0..n {
            let z: Vec<f64> = (0..latent).map(|_| rng.random_range(-1.0..1.0)).collect();
            for i in 0..input_dim {
                let v: f64 = (0..latent).map(|j| m[i * latent + j] * z[j]).sum::<f64>()
                    + 0.01 * rng.random_range(-1.0..1.0);
                d.inputs.push(v as f32);
            }
            let h: Vec<f64> = (0..latent)
                .map(|i| {
                    let s: f64 = (0..latent).map(|j| b[i * latent + j] * z[j]).sum();
                    s / (1.0 + s.abs())
                })
                .collect();
            for o in 0..output_dim {
                let v: f64 = (0..latent)
                    .map(|j| a[o * latent + j] * h[j] + c[o * latent + j] * z[j])
                    .sum();
                d.targets.push(v as f32);
            }
        }
        Ok(d)
    }
}
