//! Weights files: safetensors with this crate's metadata, in the format the crate docs
//! describe (section "Weights file format").

use std::collections::{BTreeMap, HashMap};
use std::io::Read;
use std::path::Path;

use safetensors::tensor::{Dtype, SafeTensorError, SafeTensors, TensorInfo};
use serde::ser::{Serialize, SerializeMap, Serializer};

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

/// The largest weights file [`CentroidalNet::load`] reads, in bytes: 2 GiB. A file over it is
/// rejected from its length, before it is read. Every network within [`crate::MAX_PARAMS`]
/// fits: its parameters take at most 512 MiB, its standardisations at most 1 GiB, the
/// safetensors header at most 100 MB (the safetensors crate's own limit).
pub const MAX_WEIGHTS_FILE_BYTES: u64 = 1 << 31;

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

/// The safetensors header: the metadata (in key order), then each tensor's entry (in data
/// order).
struct Header<'a> {
    metadata: &'a BTreeMap<String, String>,
    tensors: &'a [(String, TensorInfo)],
}

impl Serialize for Header<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.tensors.len() + 1))?;
        map.serialize_entry("__metadata__", self.metadata)?;
        for (name, info) in self.tensors {
            map.serialize_entry(name, info)?;
        }
        map.end()
    }
}

/// The safetensors file of `tensors` (name, dtype, shape, little-endian data) and `metadata`,
/// laid out as `safetensors::serialize` lays it out (the tensors by descending dtype
/// alignment, then by name; the header padded with spaces to a multiple of 8 bytes) but with
/// the metadata in key order: `serialize` takes it as a `HashMap`, whose order changes from
/// one map to the next, so the same network would give different bytes.
fn serialize_sorted(
    mut tensors: Vec<(String, Dtype, Vec<usize>, Vec<u8>)>,
    metadata: &BTreeMap<String, String>,
) -> Result<Vec<u8>, NetError> {
    tensors.sort_by(|(a, da, ..), (b, db, ..)| db.cmp(da).then_with(|| a.cmp(b)));
    let mut at = 0;
    let infos: Vec<(String, TensorInfo)> = tensors
        .iter()
        .map(|(name, dtype, shape, data)| {
            let info = TensorInfo {
                dtype: *dtype,
                shape: shape.clone(),
                data_offsets: (at, at + data.len()),
            };
            at += data.len();
            (name.clone(), info)
        })
        .collect();
    let header = Header {
        metadata,
        tensors: &infos,
    };
    let mut json = serde_json::to_vec(&header).map_err(|e| NetError::Internal {
        reason: format!("serialising the safetensors header: {e}"),
    })?;
    json.resize(json.len().next_multiple_of(8), b' ');
    let mut out = Vec::with_capacity(8 + json.len() + at);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    for (.., data) in &tensors {
        out.extend_from_slice(data);
    }
    Ok(out)
}

impl<T: Scalar> CentroidalNet<T> {
    /// Serialises the network to safetensors bytes, in the format of the crate docs (section
    /// "Weights file format"). The bytes are a function of the network alone: equal networks
    /// give identical files (the metadata keys in sorted order, the tensors in the
    /// safetensors crate's order).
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
        let cfg = mlp.config();
        let arch = serde_json::to_string(cfg).map_err(|e| NetError::Corrupt {
            reason: e.to_string(),
        })?;
        let acts: Vec<&str> = cfg.layers.iter().map(|l| l.activation.name()).collect();
        let meta = BTreeMap::from([
            ("format".to_string(), WEIGHTS_FORMAT_NAME.to_string()),
            (
                "format_version".to_string(),
                WEIGHTS_FORMAT_VERSION.to_string(),
            ),
            (
                "feature_layout_version".to_string(),
                self.feature_layout_version().to_string(),
            ),
            ("architecture".to_string(), arch),
            ("activations".to_string(), acts.join(",")),
            ("dtype".to_string(), T::DTYPE_NAME.to_string()),
        ]);
        serialize_sorted(owned, &meta)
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
    ///
    /// A file longer than [`MAX_WEIGHTS_FILE_BYTES`] is rejected (`OutOfRange`) before it is
    /// read.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, NetError> {
        let path = path.as_ref();
        let io = |source| NetError::Io {
            path: path.display().to_string(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let len = file.metadata().map_err(io)?.len();
        if len > MAX_WEIGHTS_FILE_BYTES {
            return Err(NetError::OutOfRange {
                what: format!("size in bytes of the weights file {}", path.display()),
                value: len as f64,
                valid: format!("<= {MAX_WEIGHTS_FILE_BYTES} (MAX_WEIGHTS_FILE_BYTES)"),
            });
        }
        let mut bytes = Vec::new();
        bytes
            .try_reserve_exact(usize::try_from(len).unwrap_or(0))
            .map_err(|_| io(std::io::ErrorKind::OutOfMemory.into()))?;
        // The length read stays within the limit even if the file grows meanwhile.
        file.take(MAX_WEIGHTS_FILE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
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
        let expected = expected_tensors::<T>(&config);
        check_tensors(&st, &expected, bytes.len())?;
        // Checked above: every tensor has its shape, so these hold exactly what they reserve.
        let (layers, norms) = expected.split_at(2 * config.layers.len());
        let mut params = Vec::with_capacity(config.num_params());
        for t in layers {
            read_tensor::<T>(&st, &t.name, &mut params)?;
        }
        let mlp = Mlp::from_params(&config, params)?;
        let mut vectors = Vec::with_capacity(norms.len());
        for t in norms {
            let mut v = Vec::with_capacity(t.len());
            read_tensor::<f64>(&st, &t.name, &mut v)?;
            vectors.push(v);
        }
        let [input_mean, input_std, output_mean, output_std]: [Vec<f64>; 4] =
            vectors.try_into().map_err(|_| NetError::Internal {
                reason: "the weights format has four standardisation tensors".into(),
            })?;
        let input_norm = Standardization {
            mean: input_mean,
            std: input_std,
        };
        let output_norm = Standardization {
            mean: output_mean,
            std: output_std,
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

/// A tensor a weights file must hold.
struct ExpectedTensor {
    name: String,
    shape: Vec<usize>,
    dtype: Dtype,
    /// Bytes per element.
    bytes: usize,
}

impl ExpectedTensor {
    /// Number of elements.
    fn len(&self) -> usize {
        self.shape.iter().product()
    }
}

/// The tensors of a weights file of architecture `config` (validated, so within
/// [`crate::MAX_PARAMS`]) for a network in `T`: each layer's weight and bias, then the input
/// and output standardisations.
fn expected_tensors<T: Scalar>(config: &MlpConfig) -> Vec<ExpectedTensor> {
    let mut out = Vec::with_capacity(2 * config.layers.len() + 4);
    let tensor = |name: String, shape: Vec<usize>, dtype, bytes| ExpectedTensor {
        name,
        shape,
        dtype,
        bytes,
    };
    let mut fan_in = config.input_dim;
    for (i, l) in config.layers.iter().enumerate() {
        let (dtype, bytes) = (dtype_of::<T>(), T::BYTES);
        out.push(tensor(
            format!("layers.{i}.weight"),
            vec![l.width, fan_in],
            dtype,
            bytes,
        ));
        out.push(tensor(
            format!("layers.{i}.bias"),
            vec![l.width],
            dtype,
            bytes,
        ));
        fan_in = l.width;
    }
    for (name, len) in [
        ("input_mean", config.input_dim),
        ("input_std", config.input_dim),
        ("output_mean", config.output_dim()),
        ("output_std", config.output_dim()),
    ] {
        out.push(tensor(name.into(), vec![len], Dtype::F64, 8));
    }
    out
}

/// Checks the tensors the architecture declares against the file before anything is read:
/// their total size against the file's length (`InvalidMetadata` for `architecture`), then
/// each tensor's presence, shape and dtype (`MissingTensor`, `ShapeMismatch`,
/// `DtypeMismatch`).
fn check_tensors(
    st: &SafeTensors<'_>,
    expected: &[ExpectedTensor],
    file_len: usize,
) -> Result<(), NetError> {
    let declared = expected
        .iter()
        .map(|t| t.len().saturating_mul(t.bytes))
        .fold(0usize, usize::saturating_add);
    if declared > file_len {
        return Err(NetError::InvalidMetadata {
            key: "architecture",
            reason: format!(
                "its tensors take {declared} bytes, more than the file's {file_len} bytes"
            ),
        });
    }
    for t in expected {
        let found = st.tensor(&t.name).map_err(|e| match e {
            SafeTensorError::TensorNotFound(_) => NetError::MissingTensor {
                name: t.name.clone(),
            },
            other => map_st(other),
        })?;
        if found.shape() != t.shape {
            return Err(NetError::ShapeMismatch {
                name: t.name.clone(),
                found: found.shape().to_vec(),
                expected: t.shape.clone(),
            });
        }
        if found.dtype() != t.dtype {
            return Err(NetError::DtypeMismatch {
                name: t.name.clone(),
                found: found.dtype().to_string(),
                expected: t.dtype.to_string(),
            });
        }
    }
    Ok(())
}

/// Appends the values of tensor `name` (checked by [`check_tensors`]) to `out`; errors if one
/// is not finite.
fn read_tensor<U: Scalar>(
    st: &SafeTensors<'_>,
    name: &str,
    out: &mut Vec<U>,
) -> Result<(), NetError> {
    let t = st.tensor(name).map_err(map_st)?;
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
