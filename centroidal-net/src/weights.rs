//! Weights files: safetensors with this crate's metadata, in the format the crate docs
//! describe (section "Weights file format").

use std::collections::HashMap;
use std::path::Path;

use safetensors::tensor::{Dtype, SafeTensorError, SafeTensors, TensorView};

use crate::error::NetError;
use crate::features::FEATURE_LAYOUT_VERSION;
use crate::mlp::{Activation, Mlp, MlpConfig};
use crate::network::CentroidalNet;
use crate::normalization::Standardization;
use crate::scalar::Scalar;

/// The weights format version written by this crate (metadata key `format_version`).
pub const WEIGHTS_FORMAT_VERSION: u32 = 1;

/// The value of the `format` metadata key.
pub const WEIGHTS_FORMAT_NAME: &str = "centroidal-net";

fn map_st(e: SafeTensorError) -> NetError {
    match e {
        SafeTensorError::HeaderTooSmall
        | SafeTensorError::InvalidHeaderLength
        | SafeTensorError::MetadataIncompleteBuffer => NetError::Truncated {
            reason: e.to_string(),
        },
        other => NetError::Corrupt {
            reason: other.to_string(),
        },
    }
}

fn dtype_of<T: Scalar>() -> Dtype {
    if T::BYTES == 4 {
        Dtype::F32
    } else {
        Dtype::F64
    }
}

fn to_bytes<T: Scalar>(x: &[T]) -> Vec<u8> {
    let mut out = Vec::with_capacity(x.len() * T::BYTES);
    for &v in x {
        v.write_le(&mut out);
    }
    out
}

impl<T: Scalar> CentroidalNet<T> {
    /// Serialises the network to safetensors bytes, in the format of the crate docs (section
    /// "Weights file format").
    pub fn to_safetensors_bytes(&self) -> Result<Vec<u8>, NetError> {
        let mlp = self.mlp();
        let mut owned: Vec<(String, Dtype, Vec<usize>, Vec<u8>)> = Vec::new();
        for (i, o) in mlp.offsets().iter().enumerate() {
            let w = mlp.weight(i).unwrap_or(&[]);
            let b = mlp.bias(i).unwrap_or(&[]);
            owned.push((
                format!("layers.{i}.weight"),
                dtype_of::<T>(),
                vec![o.fan_out, o.fan_in],
                to_bytes(w),
            ));
            owned.push((
                format!("layers.{i}.bias"),
                dtype_of::<T>(),
                vec![o.fan_out],
                to_bytes(b),
            ));
        }
        for (name, v) in [
            ("input_mean", &self.input_norm().mean),
            ("input_std", &self.input_norm().std),
            ("output_mean", &self.output_norm().mean),
            ("output_std", &self.output_norm().std),
        ] {
            owned.push((name.to_string(), Dtype::F64, vec![v.len()], to_bytes(v)));
        }
        let mut views = Vec::with_capacity(owned.len());
        for (name, dtype, shape, data) in &owned {
            views.push((
                name.clone(),
                TensorView::new(*dtype, shape.clone(), data).map_err(map_st)?,
            ));
        }
        let cfg = mlp.config();
        let arch = serde_json::to_string(cfg).map_err(|e| NetError::Corrupt {
            reason: e.to_string(),
        })?;
        let acts: Vec<&str> = cfg.layers.iter().map(|l| l.activation.name()).collect();
        let mut meta = HashMap::new();
        meta.insert("format".to_string(), WEIGHTS_FORMAT_NAME.to_string());
        meta.insert(
            "format_version".to_string(),
            WEIGHTS_FORMAT_VERSION.to_string(),
        );
        meta.insert(
            "feature_layout_version".to_string(),
            self.feature_layout_version().to_string(),
        );
        meta.insert("architecture".to_string(), arch);
        meta.insert("activations".to_string(), acts.join(","));
        meta.insert("dtype".to_string(), T::DTYPE_NAME.to_string());
        safetensors::tensor::serialize(views, Some(meta)).map_err(map_st)
    }

    /// Writes [`CentroidalNet::to_safetensors_bytes`] to `path`.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), NetError> {
        let bytes = self.to_safetensors_bytes()?;
        std::fs::write(path.as_ref(), bytes).map_err(|source| NetError::Io {
            path: path.as_ref().display().to_string(),
            source,
        })
    }

    /// Reads a weights file written by [`CentroidalNet::save`] (or by any tool following the
    /// format of the crate docs, section "Weights file format"). The feature-layout version must equal [`FEATURE_LAYOUT_VERSION`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, NetError> {
        let bytes = std::fs::read(path.as_ref()).map_err(|source| NetError::Io {
            path: path.as_ref().display().to_string(),
            source,
        })?;
        Self::from_safetensors_bytes(&bytes)
    }

    /// Parses safetensors bytes; the feature-layout version must equal
    /// [`FEATURE_LAYOUT_VERSION`].
    pub fn from_safetensors_bytes(bytes: &[u8]) -> Result<Self, NetError> {
        let net = Self::from_safetensors_bytes_any_version(bytes)?;
        if net.feature_layout_version() != FEATURE_LAYOUT_VERSION {
            return Err(NetError::FeatureVersionMismatch {
                found: net.feature_layout_version(),
                expected: FEATURE_LAYOUT_VERSION,
            });
        }
        Ok(net)
    }

    /// Parses safetensors bytes without checking the feature-layout version (for inspection
    /// and conversion tools).
    pub fn from_safetensors_bytes_any_version(bytes: &[u8]) -> Result<Self, NetError> {
        let (_, header) = SafeTensors::read_metadata(bytes).map_err(map_st)?;
        let st = SafeTensors::deserialize(bytes).map_err(map_st)?;
        let meta = header.metadata().clone().unwrap_or_default();
        let Metadata { config, version } = Metadata::parse::<T>(&meta)?;
        let mut params = Vec::with_capacity(config.num_params());
        let mut fan_in = config.input_dim;
        for (i, l) in config.layers.iter().enumerate() {
            read_tensor::<T>(
                &st,
                &format!("layers.{i}.weight"),
                &[l.width, fan_in],
                &mut params,
            )?;
            read_tensor::<T>(&st, &format!("layers.{i}.bias"), &[l.width], &mut params)?;
            fan_in = l.width;
        }
        let mlp = Mlp::from_params(&config, params)?;
        let vec64 = |name: &str, len: usize| -> Result<Vec<f64>, NetError> {
            let mut v = Vec::with_capacity(len);
            read_tensor::<f64>(&st, name, &[len], &mut v)?;
            Ok(v)
        };
        let input_norm = Standardization {
            mean: vec64("input_mean", config.input_dim)?,
            std: vec64("input_std", config.input_dim)?,
        };
        let output_norm = Standardization {
            mean: vec64("output_mean", config.output_dim())?,
            std: vec64("output_std", config.output_dim())?,
        };
        input_norm.validate("input standardisation")?;
        output_norm.validate("output standardisation")?;
        Ok(CentroidalNet::from_parts_unchecked_version(
            mlp,
            input_norm,
            output_norm,
            version,
        ))
    }
}

/// What the metadata of a weights file says: the architecture and the feature-layout version.
struct Metadata {
    config: MlpConfig,
    version: u32,
}

impl Metadata {
    /// Reads and checks the metadata entries of the format (see the module docs) for a
    /// network in `T`.
    fn parse<T: Scalar>(meta: &HashMap<String, String>) -> Result<Self, NetError> {
        let get = |key: &'static str| -> Result<&String, NetError> {
            meta.get(key).ok_or(NetError::MissingMetadata { key })
        };
        let number = |key: &'static str| -> Result<u32, NetError> {
            get(key)?
                .parse()
                .map_err(|e: std::num::ParseIntError| NetError::InvalidMetadata {
                    key,
                    reason: e.to_string(),
                })
        };
        let format = get("format")?;
        if format != WEIGHTS_FORMAT_NAME {
            return Err(NetError::InvalidMetadata {
                key: "format",
                reason: format!("expected `{WEIGHTS_FORMAT_NAME}`, found `{format}`"),
            });
        }
        let fv = number("format_version")?;
        if fv != WEIGHTS_FORMAT_VERSION {
            return Err(NetError::InvalidMetadata {
                key: "format_version",
                reason: format!("unsupported version {fv}"),
            });
        }
        let version = number("feature_layout_version")?;
        let invalid_architecture = |reason: String| NetError::InvalidMetadata {
            key: "architecture",
            reason,
        };
        let config: MlpConfig = serde_json::from_str(get("architecture")?)
            .map_err(|e| invalid_architecture(e.to_string()))?;
        config
            .validate()
            .map_err(|e| invalid_architecture(e.to_string()))?;
        let acts = get("activations")?;
        let parsed: Option<Vec<Activation>> = acts.split(',').map(Activation::from_name).collect();
        let arch_acts: Vec<Activation> = config.layers.iter().map(|l| l.activation).collect();
        if parsed.as_deref() != Some(&arch_acts[..]) {
            return Err(NetError::InvalidMetadata {
                key: "activations",
                reason: format!("`{acts}` does not match the architecture"),
            });
        }
        let dtype = get("dtype")?;
        if dtype != T::DTYPE_NAME {
            return Err(NetError::DtypeMismatch {
                name: "metadata `dtype`".into(),
                found: dtype.clone(),
                expected: T::DTYPE_NAME.into(),
            });
        }
        Ok(Metadata { config, version })
    }
}

fn read_tensor<U: Scalar>(
    st: &SafeTensors<'_>,
    name: &str,
    shape: &[usize],
    out: &mut Vec<U>,
) -> Result<(), NetError> {
    let t = st.tensor(name).map_err(|e| match e {
        SafeTensorError::TensorNotFound(_) => NetError::MissingTensor { name: name.into() },
        other => map_st(other),
    })?;
    if t.shape() != shape {
        return Err(NetError::ShapeMismatch {
            name: name.into(),
            found: t.shape().to_vec(),
            expected: shape.to_vec(),
        });
    }
    if t.dtype() != dtype_of::<U>() {
        return Err(NetError::DtypeMismatch {
            name: name.into(),
            found: t.dtype().to_string(),
            expected: U::DTYPE_NAME.into(),
        });
    }
    let start = out.len();
    out.extend(t.data().chunks_exact(U::BYTES).map(U::read_le));
    if let Some(i) = out[start..].iter().position(|v| !v.is_finite_()) {
        return Err(NetError::NonFinite {
            what: format!("tensor `{name}`"),
            index: i,
        });
    }
    Ok(())
}
