//! The sizes this crate accepts, checked when a model is loaded, so that every [`crate::Model`]
//! that exists is within them and [`crate::Data::new`] on it allocates a bounded amount.
//!
//! | limit | value | why |
//! |---|---:|---|
//! | [`MAX_URDF_BYTES`] | 16 MiB | the parsed text is held in memory several times over |
//! | [`MAX_XML_DEPTH`] | 64 | the URDF parser converts the element tree recursively; a deeper tree overflows the stack |
//! | [`MAX_LINKS`] | 65 536 | one frame per link |
//! | [`MAX_JOINTS`] | 4 096 | moving joints (bodies), the free-flyer included |
//! | [`MAX_NV`] | 4 096 | [`crate::Data`] holds the dense nv × nv mass matrix: at most 128 MiB |
//! | [`MAX_POSITION`] | 2¹⁰¹⁹ m ≈ 5.6·10³⁰⁶ m | largest world position the algorithms compute with |
//!
//! A URDF nests its elements five deep (`robot/link/visual/geometry/mesh`); robots of the field
//! have tens of joints. Beyond a size limit the loader returns [`crate::ModelError::OutOfRange`]
//! naming the quantity, its value and the limit. [`MAX_POSITION`] bounds what the algorithms
//! compute rather than what a model holds: a joint or frame placed beyond it (by a free-flyer
//! position or a prismatic coordinate near `f64::MAX`) is [`crate::ModelError::NonFiniteResult`].

use crate::error::ModelError;

/// Largest URDF text the loader reads, in bytes.
pub const MAX_URDF_BYTES: usize = 16 << 20;

/// Deepest element nesting of a URDF's XML (the `<robot>` element is at depth 1).
pub const MAX_XML_DEPTH: usize = 64;

/// Most links (and most `<joint>` elements) of a URDF.
pub const MAX_LINKS: usize = 65_536;

/// Most moving joints of a model, the free-flyer included: each carries one body.
pub const MAX_JOINTS: usize = 4_096;

/// Largest velocity dimension nv of a model; the mass matrix of [`crate::Data`] is nv × nv.
pub const MAX_NV: usize = 4_096;

/// Largest magnitude of a world position (m) that the kinematic passes compute with: 2¹⁰¹⁹.
/// Below it every entry of a joint or frame Jacobian built from the positions is at most a few
/// times the largest position (the motion axes are unit vectors), so it is finite, and the
/// positions are the only entries a pass needs to check.
pub const MAX_POSITION: f64 = 5.617_791_046_444_737e306;

/// Checks `count ≤ limit`: the error names the quantity, its value and the limit.
pub(crate) fn check_count(what: &str, count: usize, limit: usize) -> Result<(), ModelError> {
    if count <= limit {
        return Ok(());
    }
    Err(ModelError::OutOfRange {
        what: what.to_owned(),
        value: count as f64,
        valid: format!("<= {limit}"),
    })
}
