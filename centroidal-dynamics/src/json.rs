//! JSON input and output of the validated types.
//!
//! Every type with an invariant deserializes through a private mirror struct and the same
//! validation as its constructor (`#[serde(try_from = …)]`), whatever the serde format. The
//! `from_json` loaders below do the same and keep the typed [`CentroidalError`](crate::CentroidalError)
//! (a serde deserializer can only carry its message).

/// Implements `from_json`, `from_json_bytes` and `to_json` for a validated type `$t` whose
/// mirror struct is `$data` (with `TryFrom<$data, Error = CentroidalError>`).
macro_rules! json_io {
    ($t:ty, $data:ty) => {
        impl $t {
            /// Reads a value from JSON text, validated as by the constructor.
            ///
            /// # Errors
            /// [`CentroidalError::Json`](crate::CentroidalError::Json) for malformed text, or
            /// the constructor's error for invalid content.
            pub fn from_json(text: &str) -> Result<Self, crate::CentroidalError> {
                let data: $data = serde_json::from_str(text)?;
                Self::try_from(data)
            }

            /// Reads a value from JSON bytes (UTF-8), validated as by the constructor.
            ///
            /// # Errors
            /// As `from_json`.
            pub fn from_json_bytes(bytes: &[u8]) -> Result<Self, crate::CentroidalError> {
                let data: $data = serde_json::from_slice(bytes)?;
                Self::try_from(data)
            }

            /// Writes the value as compact JSON.
            ///
            /// # Errors
            /// [`CentroidalError::Json`](crate::CentroidalError::Json) if serialization fails
            /// (it does not for values built by this crate).
            pub fn to_json(&self) -> Result<String, crate::CentroidalError> {
                Ok(serde_json::to_string(self)?)
            }
        }
    };
}

pub(crate) use json_io;
