//! The centroidal network: an [`Mlp`] wrapped in the input and output standardisations it was
//! trained with, and tagged with the feature-layout version of its inputs.

use centroidal_dynamics::validate::check_dimension;
use faer::traits::pulp::Arch;

use crate::error::{NetError, check_finite_f64};
use crate::features::FEATURE_LAYOUT_VERSION;
use crate::inference::Workspace;
use crate::mlp::{Mlp, NETWORK_OUTPUT};
use crate::normalization::Standardization;
use crate::scalar::Scalar;

/// A trained network: `y = σ_out ⊙ f((x − μ_in) / σ_in) + μ_out`, inputs and outputs in `f64`,
/// the MLP itself in `T` (`f32` by default).
#[derive(Clone, Debug, PartialEq)]
pub struct CentroidalNet<T: Scalar = f32> {
    mlp: Mlp<T>,
    input_norm: Standardization,
    output_norm: Standardization,
    /// `1/σ_in`, so that standardising an input is a multiplication (derived from
    /// `input_norm`).
    input_inv_std: Vec<f64>,
    feature_layout_version: u32,
}

impl<T: Scalar> CentroidalNet<T> {
    /// Assembles a network; checks the standardisations against the MLP's widths. The
    /// feature-layout version is [`FEATURE_LAYOUT_VERSION`].
    pub fn new(
        mlp: Mlp<T>,
        input_norm: Standardization,
        output_norm: Standardization,
    ) -> Result<Self, NetError> {
        input_norm.validate("input standardisation")?;
        output_norm.validate("output standardisation")?;
        check_dimension("input standardisation", mlp.input_dim(), input_norm.dim())?;
        check_dimension(
            "output standardisation",
            mlp.output_dim(),
            output_norm.dim(),
        )?;
        Ok(CentroidalNet::from_parts_unchecked_version(
            mlp,
            input_norm,
            output_norm,
            FEATURE_LAYOUT_VERSION,
        ))
    }

    /// The MLP (operating on standardised values).
    pub fn mlp(&self) -> &Mlp<T> {
        &self.mlp
    }

    /// The input standardisation.
    pub fn input_norm(&self) -> &Standardization {
        &self.input_norm
    }

    /// The output standardisation.
    pub fn output_norm(&self) -> &Standardization {
        &self.output_norm
    }

    /// The feature-layout version the inputs follow.
    pub fn feature_layout_version(&self) -> u32 {
        self.feature_layout_version
    }

    /// Number of inputs.
    pub fn input_dim(&self) -> usize {
        self.mlp.input_dim()
    }

    /// Number of outputs.
    pub fn output_dim(&self) -> usize {
        self.mlp.output_dim()
    }

    /// A single-sample workspace for [`CentroidalNet::predict`].
    pub fn workspace(&self) -> NetWorkspace<T> {
        NetWorkspace {
            mlp: self.mlp.workspace(),
            x: vec![T::zero_(); self.input_dim()],
            y: vec![T::zero_(); self.output_dim()],
        }
    }

    /// Single-sample prediction in physical units; allocation-free. Errors on wrong sizes, on
    /// non-finite inputs, and on non-finite outputs ([`NetError::NonFinite`] with `what` =
    /// `"network output"`: finite weights and inputs can still overflow the network's type,
    /// e.g. weights of ±1e30 in `f32`). On an error `output` holds no prediction.
    ///
    /// The input is standardised in `f64` as `x̂ = T((x − μ) · σ⁻¹)` (with `σ⁻¹` computed once,
    /// when the network is built), the MLP runs in `T`, and the output is mapped back as
    /// `y = f64(ŷ) · σ_out + μ_out`.
    pub fn predict(
        &self,
        ws: &mut NetWorkspace<T>,
        input: &[f64],
        output: &mut [f64],
    ) -> Result<(), NetError> {
        check_dimension("input", self.input_dim(), input.len())?;
        check_finite_f64("input", input)?;
        self.standardize_input(ws.mlp.arch(), 0, input, &mut ws.x)?;
        self.predict_standardized(ws, output)
    }

    /// Writes the standardised values of input columns `start..start + src.len()` into
    /// `dst` (same length as `src`), as [`CentroidalNet::predict`] does.
    pub(crate) fn standardize_input(
        &self,
        simd: Arch,
        start: usize,
        src: &[f64],
        dst: &mut [T],
    ) -> Result<(), NetError> {
        check_dimension("standardised input", src.len(), dst.len())?;
        let end = start + src.len();
        let (Some(mean), Some(inv)) = (
            self.input_norm.mean.get(start..end),
            self.input_inv_std.get(start..end),
        ) else {
            return Err(NetError::OutOfRange {
                what: "end of the input columns to standardise".into(),
                value: end as f64,
                valid: format!("<= {} (the network's inputs)", self.input_dim()),
            });
        };
        simd.dispatch(|| {
            for (((x, &v), &m), &iv) in dst.iter_mut().zip(src).zip(mean).zip(inv) {
                *x = T::from_f64((v - m) * iv);
            }
        });
        Ok(())
    }

    /// The prediction for the standardised input already in `ws` (see
    /// [`NetWorkspace::input_mut`]), in physical units.
    pub(crate) fn predict_standardized(
        &self,
        ws: &mut NetWorkspace<T>,
        output: &mut [f64],
    ) -> Result<(), NetError> {
        check_dimension("output", self.output_dim(), output.len())?;
        check_dimension("workspace input", self.input_dim(), ws.x.len())?;
        check_dimension("workspace output", self.output_dim(), ws.y.len())?;
        self.mlp.forward_one(&mut ws.mlp, &ws.x, &mut ws.y)?;
        self.destandardize_output(&ws.y, output)
    }

    /// Maps standardised outputs `ŷ` back to physical units, `y = f64(ŷ) · σ_out + μ_out`,
    /// and checks them: a NaN or an infinity (finite weights whose products overflow `T`, an
    /// input far outside the training data) is [`NetError::NonFinite`] naming
    /// [`NETWORK_OUTPUT`], never an `Ok`. The check is one pass over the outputs, without
    /// allocation.
    pub(crate) fn destandardize_output(&self, y: &[T], output: &mut [f64]) -> Result<(), NetError> {
        check_dimension("standardised output", self.output_dim(), y.len())?;
        check_dimension("output", self.output_dim(), output.len())?;
        let o = &self.output_norm;
        for (((out, &y), &m), &s) in output.iter_mut().zip(y).zip(&o.mean).zip(&o.std) {
            *out = y.to_f64() * s + m;
        }
        check_finite_f64(NETWORK_OUTPUT, output)
    }

    /// `1/σ_in` of every input column.
    pub(crate) fn input_inv_std(&self) -> &[f64] {
        &self.input_inv_std
    }

    /// Batched prediction through faer: `input` is `n × input_dim` row-major, the result
    /// `n × output_dim` row-major.
    ///
    /// Errors on wrong sizes, on non-finite inputs and on non-finite outputs (as
    /// [`CentroidalNet::predict`]; the index is the flat index in the result).
    pub fn predict_batch(&self, input: &[f64], n: usize) -> Result<Vec<f64>, NetError> {
        let Some(len) = n.checked_mul(self.input_dim()) else {
            return Err(NetError::OutOfRange {
                what: "batch size n".into(),
                value: n as f64,
                valid: format!("<= usize::MAX / {} (the input width)", self.input_dim()),
            });
        };
        check_dimension("batch input", len, input.len())?;
        check_finite_f64("batch input", input)?;
        let d = self.input_dim();
        let mut x = vec![T::zero_(); input.len()];
        for (dst, row) in x.chunks_exact_mut(d).zip(input.chunks_exact(d)) {
            self.standardize_input(Arch::new(), 0, row, dst)?;
        }
        let y = self.mlp.forward_batch(&x, n)?;
        let o = &self.output_norm;
        let k = self.output_dim();
        let mut out = Vec::with_capacity(n * k);
        for row in y.chunks_exact(k) {
            for ((&y, &m), &s) in row.iter().zip(&o.mean).zip(&o.std) {
                out.push(y.to_f64() * s + m);
            }
        }
        check_finite_f64(NETWORK_OUTPUT, &out)?;
        Ok(out)
    }

    pub(crate) fn from_parts_unchecked_version(
        mlp: Mlp<T>,
        input_norm: Standardization,
        output_norm: Standardization,
        feature_layout_version: u32,
    ) -> Self {
        CentroidalNet {
            input_inv_std: input_norm.std.iter().map(|s| 1.0 / s).collect(),
            mlp,
            input_norm,
            output_norm,
            feature_layout_version,
        }
    }
}

/// Reusable buffers for [`CentroidalNet::predict`].
#[derive(Clone, Debug)]
pub struct NetWorkspace<T: Scalar = f32> {
    mlp: Workspace<T>,
    x: Vec<T>,
    y: Vec<T>,
}
