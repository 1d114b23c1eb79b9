//! `.npy` files of 2-D `float32` C-order arrays, the format of numpy's `numpy.save` (format
//! versions 1 to 3).
//!
//! A file is the magic `\x93NUMPY`, the version (2 bytes), the header's length (`u16` in
//! version 1, `u32` in versions 2 and 3, little-endian), the header (a Python dict literal
//! with the keys `descr`, `fortran_order` and `shape`) and the data. Files are written through
//! npyz. They are read here, every size checked before anything is allocated: the header is
//! at most [`MAX_NPY_HEADER_BYTES`] long and parsed as Python's `ast.literal_eval` does (by
//! `py_literal`, the parser npyz uses) once its brackets are known to nest at most
//! [`MAX_NPY_HEADER_NESTING`] deep, `descr` must be `'<f4'`, `fortran_order` `False`,
//! `shape` two integers whose product (with checked arithmetic) times 4 bytes equals the
//! data's length in the file exactly. A shape that overflows, announces more data than the
//! file holds or less than it holds is an error, never a silent reinterpretation.

use std::io::BufWriter;
use std::path::Path;

use centroidal_dynamics::validate::check_dimension;
use npyz::WriterBuilder;
use py_literal::Value;

use crate::error::NetError;

/// Largest `.npy` header accepted, in bytes: numpy's own default (`max_header_size` of
/// `numpy.load`). The header numpy writes for a 2-D array is 128 bytes.
pub const MAX_NPY_HEADER_BYTES: usize = 10_000;

/// Deepest nesting of brackets (`(`, `[`, `{`, counted wherever they are, inside a string or
/// not) accepted in a `.npy` header. The header numpy writes for a plain array nests 2 deep
/// (the dict and the shape's tuple), for a structured dtype of plain fields 3 (the list of
/// `(name, type)` tuples; rejected by its `descr`). The literal parser backtracks at every
/// open bracket: its time grows about 2 times per `[` and 3 times per `{` of depth, so 20
/// unclosed `[` take seconds and 100 take years. At 3, a header of [`MAX_NPY_HEADER_BYTES`]
/// parses or fails within about 0.1 s in an optimised build.
pub const MAX_NPY_HEADER_NESTING: usize = 3;

/// The only `descr` accepted: little-endian `float32`.
const F32_DESCR: &str = "<f4";

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> NetError + '_ {
    move |source| NetError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes a row-major `n × d` `float32` array as `.npy`.
pub fn write_npy(path: &Path, data: &[f32], n: usize, d: usize) -> Result<(), NetError> {
    let Some(len) = n.checked_mul(d) else {
        return Err(NetError::OutOfRange {
            what: "array shape n × d".into(),
            value: n as f64 * d as f64,
            valid: format!("<= {} (usize::MAX)", usize::MAX),
        });
    };
    check_dimension("array", len, data.len())?;
    let file = std::fs::File::create(path).map_err(io_err(path))?;
    let mut w = npyz::WriteOptions::<f32>::new()
        .default_dtype()
        .shape(&[n as u64, d as u64])
        .writer(BufWriter::new(file))
        .begin_nd()
        .map_err(io_err(path))?;
    w.extend(data.iter().copied()).map_err(io_err(path))?;
    w.finish().map_err(io_err(path))
}

/// Reads a 2-D `float32` C-order `.npy` array: `(rows, cols, data)`. See [`parse_npy`].
pub fn read_npy(path: &Path) -> Result<(usize, usize, Vec<f32>), NetError> {
    let bytes = std::fs::read(path).map_err(io_err(path))?;
    parse_npy(&bytes, &path.display().to_string())
}

/// Parses the bytes of a 2-D `float32` C-order `.npy` array: `(rows, cols, data)`; `name`
/// names the array in the errors.
///
/// Errors: `Truncated` (the file ends inside the preamble, the header or the data its shape
/// announces), `Corrupt` (no magic, an unknown version, a header longer than
/// [`MAX_NPY_HEADER_BYTES`], nested deeper than [`MAX_NPY_HEADER_NESTING`] or not a dict
/// literal, Fortran order, a shape whose size
/// overflows, bytes after the data), `DtypeMismatch` (not `'<f4'`), `ShapeMismatch` (not 2-D).
pub fn parse_npy(bytes: &[u8], name: &str) -> Result<(usize, usize, Vec<f32>), NetError> {
    let (header, data_start) = header_text(bytes, name)?;
    let [rows, cols] = check_header(header, name)?;
    let payload = bytes.get(data_start..).unwrap_or(&[]);
    check_payload(rows, cols, payload.len(), name)?;
    let data = payload
        .chunks_exact(size_of::<f32>())
        .map(|c| {
            let mut le = [0u8; 4];
            le.copy_from_slice(c);
            f32::from_le_bytes(le)
        })
        .collect();
    Ok((rows, cols, data))
}

fn corrupt(name: &str, reason: impl std::fmt::Display) -> NetError {
    NetError::Corrupt {
        reason: format!("{name}: {reason}"),
    }
}

fn truncated(name: &str, reason: impl std::fmt::Display) -> NetError {
    NetError::Truncated {
        reason: format!("{name}: {reason}"),
    }
}

/// The header's text and the offset of the data.
fn header_text<'a>(bytes: &'a [u8], name: &str) -> Result<(&'a str, usize), NetError> {
    if !bytes.starts_with(b"\x93NUMPY") {
        return Err(if b"\x93NUMPY".starts_with(bytes) {
            truncated(name, "the file ends inside the .npy magic")
        } else {
            corrupt(name, "not a .npy file (no magic)")
        });
    }
    let (length_bytes, start) = match bytes.get(6).copied() {
        None => return Err(truncated(name, "the file ends before the version")),
        Some(1) => (2, 10),
        Some(2 | 3) => (4, 12),
        Some(v) => return Err(corrupt(name, format!("unsupported .npy version {v}"))),
    };
    let Some(length) = bytes.get(8..8 + length_bytes) else {
        return Err(truncated(name, "the file ends inside the header length"));
    };
    let length = length
        .iter()
        .rev()
        .fold(0usize, |acc, &b| (acc << 8) | usize::from(b));
    if length > MAX_NPY_HEADER_BYTES {
        return Err(corrupt(
            name,
            format!("header of {length} bytes, more than the {MAX_NPY_HEADER_BYTES} accepted"),
        ));
    }
    let Some(text) = bytes.get(start..start + length) else {
        return Err(truncated(name, "the file ends inside the header"));
    };
    let text = std::str::from_utf8(text).map_err(|e| corrupt(name, e))?;
    Ok((text, start + length))
}

/// `Err(Corrupt)` if the brackets of `text` nest deeper than [`MAX_NPY_HEADER_NESTING`].
/// Brackets inside strings count too: a header numpy writes for a float array has none, and
/// a scan that does not follow Python's string syntax cannot be misled by it.
fn check_nesting(text: &str, name: &str) -> Result<(), NetError> {
    let mut depth = 0usize;
    for b in text.bytes() {
        match b {
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NPY_HEADER_NESTING {
                    return Err(corrupt(
                        name,
                        format!("header nests brackets more than {MAX_NPY_HEADER_NESTING} deep"),
                    ));
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

/// Checks `descr`, `fortran_order` and the number of axes; returns the shape.
fn check_header(text: &str, name: &str) -> Result<[usize; 2], NetError> {
    check_nesting(text, name)?;
    let header: Value = text.trim_end().parse().map_err(|e| {
        corrupt(
            name,
            format!("header is not a Python literal: {}", brief(&e)),
        )
    })?;
    let Value::Dict(entries) = header else {
        return Err(corrupt(name, "header is not a dict"));
    };
    // A repeated key takes its last value, as Python's dict literals do.
    let key = |k: &str| {
        entries
            .iter()
            .rev()
            .find(|(key, _)| matches!(key, Value::String(s) if s == k))
            .map(|(_, value)| value)
            .ok_or_else(|| corrupt(name, format!("header has no `{k}`")))
    };
    match key("descr")? {
        Value::String(d) if d == F32_DESCR => {}
        other => {
            return Err(NetError::DtypeMismatch {
                name: name.into(),
                found: match other {
                    Value::String(d) => d.clone(),
                    v => v.to_string(),
                },
                expected: F32_DESCR.into(),
            });
        }
    }
    match key("fortran_order")? {
        Value::Boolean(false) => {}
        Value::Boolean(true) => {
            return Err(corrupt(name, "Fortran-order arrays are not supported"));
        }
        _ => return Err(corrupt(name, "`fortran_order` is not a bool")),
    }
    let shape = shape(key("shape")?, name)?;
    match shape[..] {
        [rows, cols] => Ok([rows, cols]),
        _ => Err(NetError::ShapeMismatch {
            name: name.into(),
            found: shape,
            expected: vec![0, 0],
        }),
    }
}

/// The axes of a `shape` entry: a tuple or list of integers in `[0, usize::MAX]`.
fn shape(value: &Value, name: &str) -> Result<Vec<usize>, NetError> {
    let (Value::Tuple(axes) | Value::List(axes)) = value else {
        return Err(corrupt(name, "`shape` is not a tuple"));
    };
    axes.iter()
        .map(|axis| match axis {
            Value::Integer(i) => i.to_string().parse::<usize>().ok(),
            _ => None,
        })
        .collect::<Option<Vec<usize>>>()
        .ok_or_else(|| {
            corrupt(
                name,
                format!("`shape` {value} is not integers in [0, {}]", usize::MAX),
            )
        })
}

/// A parse error without the lines that quote the header (up to [`MAX_NPY_HEADER_BYTES`]):
/// where it is and why.
fn brief(e: &py_literal::ParseError) -> String {
    e.to_string()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with(|c: char| c == '|' || c.is_ascii_digit()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Checks that `rows × cols` `float32` values are exactly the `payload` bytes of the file.
fn check_payload(rows: usize, cols: usize, payload: usize, name: &str) -> Result<(), NetError> {
    let Some(expected) = rows
        .checked_mul(cols)
        .and_then(|n| n.checked_mul(size_of::<f32>()))
    else {
        return Err(corrupt(
            name,
            format!("shape ({rows}, {cols}) has more than usize::MAX bytes"),
        ));
    };
    if payload < expected {
        return Err(truncated(
            name,
            format!("shape ({rows}, {cols}) needs {expected} data bytes, the file has {payload}"),
        ));
    }
    if payload > expected {
        return Err(corrupt(
            name,
            format!(
                "{} bytes after the data of shape ({rows}, {cols})",
                payload - expected
            ),
        ));
    }
    Ok(())
}
