//! Weights files, npy arrays and extreme inputs into the centroidal network.

use centroidal_net::{
    Activation, CentroidalNet, Dataset, LayerSpec, Mlp, MlpConfig, NetWorkspace, Scalar,
    Standardization,
};

use super::{InputKind, Target, setup_error};
use crate::failure::{Failure, check_finite, check_finite_f32};
use crate::states::decode;

/// Inputs of the small networks of the seed corpus and of the `predict` target.
pub const SMALL_INPUTS: usize = 12;

/// The small network of the seed corpus and of the `predict` target: 12 inputs, 16 softsign,
/// 8 ReLU, 15 linear outputs (the paper's output width), with a non-trivial standardisation.
///
/// # Errors
/// A message if the network cannot be built.
pub fn small_network<T: Scalar>(seed: u64) -> Result<CentroidalNet<T>, String> {
    let l = |width, activation| LayerSpec { width, activation };
    let config = MlpConfig {
        input_dim: SMALL_INPUTS,
        layers: vec![
            l(16, Activation::Softsign),
            l(8, Activation::Relu),
            l(15, Activation::Linear),
        ],
    };
    let mlp = Mlp::new(&config, seed).map_err(|e| setup_error("MLP", e))?;
    let input = Standardization {
        mean: (0..SMALL_INPUTS).map(|i| 0.1 * i as f64).collect(),
        std: (0..SMALL_INPUTS).map(|i| 0.5 + i as f64).collect(),
    };
    let output = Standardization {
        mean: vec![0.2; 15],
        std: vec![3.0; 15],
    };
    CentroidalNet::new(mlp, input, output).map_err(|e| setup_error("network", e))
}

/// Predicts with `net` at zeros and at ones: outputs of a network that loaded are finite.
fn check_loaded<T: Scalar>(net: &CentroidalNet<T>) -> Result<(), Failure> {
    let mut ws = net.workspace();
    let mut out = vec![0.0; net.output_dim()];
    for x in [0.0, 1.0] {
        let input = vec![x; net.input_dim()];
        if net.predict(&mut ws, &input, &mut out).is_ok() {
            check_finite("predict after loading", "output", &out)?;
        }
    }
    Ok(())
}

/// `CentroidalNet::from_safetensors_bytes` in `f32` and `f64` (and the any-version reader):
/// a network that loads predicts finite outputs.
pub(super) struct Weights;

impl Target for Weights {
    fn kind(&self) -> InputKind {
        InputKind::Binary
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        if let Ok(net) = CentroidalNet::<f32>::from_safetensors_bytes(input) {
            check_loaded(&net)?;
        }
        if let Ok(net) = CentroidalNet::<f64>::from_safetensors_bytes(input) {
            check_loaded(&net)?;
        }
        if let Ok(net) = CentroidalNet::<f32>::from_safetensors_bytes_any_version(input) {
            check_loaded(&net)?;
        }
        Ok(())
    }
}

/// `parse_npy`, then `Dataset::from_rows` on what parses: shapes agree, data is finite.
pub(super) struct Npy;

impl Target for Npy {
    fn kind(&self) -> InputKind {
        InputKind::Binary
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let Ok((rows, cols, data)) = centroidal_net::parse_npy(input, "input.npy") else {
            return Ok(());
        };
        if rows.checked_mul(cols) != Some(data.len()) {
            return Err(Failure {
                kind: crate::FailureKind::WrongShape,
                place: "parse_npy: data length".to_owned(),
                message: format!("{rows} × {cols} array with {} values", data.len()),
            });
        }
        if let Ok(d) = Dataset::from_rows(cols, cols, data.clone(), data) {
            check_finite_f32("Dataset::from_rows", "inputs", d.inputs())?;
            check_finite_f32("Dataset::from_rows", "targets", d.targets())?;
        }
        Ok(())
    }
}

/// `predict` and `predict_batch` of the small network, in `f32` and `f64`, at random inputs.
pub(super) struct Predict {
    f32_net: CentroidalNet<f32>,
    f64_net: CentroidalNet<f64>,
    f32_ws: NetWorkspace<f32>,
    f64_ws: NetWorkspace<f64>,
}

impl Predict {
    pub(super) fn new() -> Result<Self, String> {
        let f32_net = small_network::<f32>(1)?;
        let f64_net = small_network::<f64>(2)?;
        Ok(Self {
            f32_ws: f32_net.workspace(),
            f64_ws: f64_net.workspace(),
            f32_net,
            f64_net,
        })
    }
}

fn check_predictions<T: Scalar>(
    net: &CentroidalNet<T>,
    ws: &mut NetWorkspace<T>,
    input: &[f64],
) -> Result<(), Failure> {
    let mut out = vec![0.0; net.output_dim()];
    if net.predict(ws, input, &mut out).is_ok() {
        check_finite("predict", "output", &out)?;
    }
    let batch: Vec<f64> = input.iter().chain(input).copied().collect();
    if let Ok(y) = net.predict_batch(&batch, 2) {
        check_finite("predict_batch", "output", &y)?;
    }
    Ok(())
}

impl Target for Predict {
    fn kind(&self) -> InputKind {
        InputKind::State(vec![0.0; SMALL_INPUTS])
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let x = decode(input, SMALL_INPUTS);
        check_predictions(&self.f32_net, &mut self.f32_ws, &x)?;
        check_predictions(&self.f64_net, &mut self.f64_ws, &x)
    }
}
