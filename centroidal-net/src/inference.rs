//! Single-sample inference: the reusable workspace and [`Mlp::forward_one`].
//!
//! The workspace holds, besides two activation buffers, the network's weights in the packed
//! layout of the dense kernel (see `dense`): 8-row or column panels, 64-byte aligned, for the
//! SIMD width of the CPU. Like the packing buffers of a GEMM, but kept between calls: it is
//! rebuilt (without allocating) only when the network's parameter version differs from the
//! one packed, i.e. after [`Mlp::params_mut`], or when the workspace is used with another
//! network of the same shape. The results are the same bits as the row-major kernel
//! [`crate::Scalar::dense`] gives.

use centroidal_dynamics::validate::check_dimension;
use faer::traits::pulp::Arch;

use crate::dense::{LINE_BYTES, pack, packed_len};
use crate::error::NetError;
use crate::mlp::{Mlp, check_finite_output};
use crate::scalar::Scalar;

/// Reusable buffers for single-sample inference ([`Mlp::forward_one`]).
#[derive(Debug)]
pub struct Workspace<T: Scalar> {
    input_dim: usize,
    max_width: usize,
    arch: Arch,
    /// SIMD lanes of `T` on `arch`, the width the weights are packed for.
    lanes: usize,
    a: Vec<T>,
    b: Vec<T>,
    /// Packed weights, with one line of slack for the alignment of their start.
    packed: Vec<T>,
    /// Start of each layer in `packed`.
    layer_start: Vec<usize>,
    /// Parameter version `packed` holds, if any.
    packed_version: Option<u64>,
}

/// Number of `T` in a cache line.
fn line<T>() -> usize {
    (LINE_BYTES / size_of::<T>()).max(1)
}

/// Offset of the first cache-line-aligned element of `v`.
fn aligned_start<T>(v: &[T]) -> usize {
    v.as_ptr().align_offset(LINE_BYTES).min(line::<T>() - 1)
}

/// A copy whose packed weights are moved to the alignment of the new buffer, so that the
/// copy is ready to use without repacking.
impl<T: Scalar> Clone for Workspace<T> {
    fn clone(&self) -> Self {
        let mut packed = vec![T::zero_(); self.packed.len()];
        let (from, to) = (
            self.layer_start.first().copied().unwrap_or(0),
            aligned_start(&packed),
        );
        let used = self.packed.len() - line::<T>();
        packed[to..to + used].copy_from_slice(&self.packed[from..from + used]);
        Workspace {
            input_dim: self.input_dim,
            max_width: self.max_width,
            arch: self.arch,
            lanes: self.lanes,
            a: self.a.clone(),
            b: self.b.clone(),
            packed,
            layer_start: self.layer_start.iter().map(|s| s - from + to).collect(),
            packed_version: self.packed_version,
        }
    }
}

impl<T: Scalar> Workspace<T> {
    /// The instruction set detected when the workspace was built.
    pub(crate) fn arch(&self) -> Arch {
        self.arch
    }

    /// Packs `mlp`'s weights, 64-byte aligned, unless they already are. Allocation-free;
    /// errors if the buffers were sized for another shape.
    fn ensure_packed(&mut self, mlp: &Mlp<T>) -> Result<(), NetError> {
        let start = aligned_start(&self.packed);
        let aligned = self.layer_start.first() == Some(&start);
        if aligned && self.packed_version == Some(mlp.version()) {
            return Ok(());
        }
        let offsets = mlp.offsets();
        let needed: usize = offsets
            .iter()
            .map(|o| packed_len::<T>(o.fan_out, o.fan_in, self.lanes))
            .sum();
        if start + needed > self.packed.len() || self.layer_start.capacity() < offsets.len() {
            return Err(NetError::Incompatible {
                reason: "workspace was built for another network".into(),
            });
        }
        self.packed_version = None;
        self.layer_start.clear();
        let (params, mut at) = (mlp.params(), start);
        for o in offsets {
            let len = packed_len::<T>(o.fan_out, o.fan_in, self.lanes);
            self.layer_start.push(at);
            pack(
                &params[o.weight..o.bias],
                o.fan_out,
                o.fan_in,
                self.lanes,
                &mut self.packed[at..at + len],
            );
            at += len;
        }
        self.packed_version = Some(mlp.version());
        Ok(())
    }
}

impl<T: Scalar> Mlp<T> {
    /// A single-sample workspace sized for this network, with its weights packed.
    pub fn workspace(&self) -> Workspace<T> {
        let w = self.config().max_width();
        let arch = Arch::new();
        let lanes = T::lanes(arch);
        let packed: usize = self
            .offsets()
            .iter()
            .map(|o| packed_len::<T>(o.fan_out, o.fan_in, lanes))
            .sum();
        let mut ws = Workspace {
            input_dim: self.input_dim(),
            max_width: w,
            arch,
            lanes,
            a: vec![T::zero_(); w],
            b: vec![T::zero_(); w],
            packed: vec![T::zero_(); packed + line::<T>()],
            layer_start: Vec::with_capacity(self.offsets().len()),
            packed_version: None,
        };
        // Sized from this network just above, so packing cannot fail; `forward_one` retries.
        let _ = ws.ensure_packed(self);
        ws
    }

    /// Single-sample inference, allocation-free: `y = f(x)`.
    ///
    /// Errors if `x`, `y` or the workspace do not match the network's sizes, and if an output
    /// is not finite ([`NetError::NonFinite`] with `what` = `"network output"`; on an error
    /// `y` holds no prediction). Non-finite inputs are not checked here (the caller,
    /// [`crate::CentroidalNet`], checks them once).
    pub fn forward_one(&self, ws: &mut Workspace<T>, x: &[T], y: &mut [T]) -> Result<(), NetError> {
        check_dimension("input", self.input_dim(), x.len())?;
        self.forward_layers(ws, FirstLayer::Input(x), y)
    }

    /// [`Mlp::forward_one`] from the first layer's pre-activation `z₁ = W₁ x + b₁`, computed
    /// by the caller: `y = f_L(… f₂(W₂ f₁(z₁) + b₂) …)`. The planner takes the first layer's
    /// product in its own form (module `windowed`) and the network's layers do the rest.
    pub(crate) fn forward_one_from_preactivation(
        &self,
        ws: &mut Workspace<T>,
        z1: &[T],
        y: &mut [T],
    ) -> Result<(), NetError> {
        let fan_out = self.offsets().first().map_or(0, |o| o.fan_out);
        check_dimension("first-layer pre-activation", fan_out, z1.len())?;
        self.forward_layers(ws, FirstLayer::PreActivation(z1), y)
    }

    /// The layers in order, the first from `first`, each through the packed dense kernel and
    /// its activation, ping-ponging between the workspace's two buffers.
    fn forward_layers(
        &self,
        ws: &mut Workspace<T>,
        first: FirstLayer<'_, T>,
        y: &mut [T],
    ) -> Result<(), NetError> {
        check_dimension("output", self.output_dim(), y.len())?;
        if ws.input_dim != self.input_dim() || ws.max_width < self.config().max_width() {
            return Err(NetError::Incompatible {
                reason: "workspace was built for another network".into(),
            });
        }
        ws.ensure_packed(self)?;
        let n = self.offsets().len();
        check_dimension("packed layers", n, ws.layer_start.len())?;
        let Workspace {
            arch,
            lanes,
            a,
            b,
            packed,
            layer_start,
            ..
        } = ws;
        let params = self.params();
        for ((li, o), &start) in self.offsets().iter().enumerate().zip(layer_start.iter()) {
            let out: &mut [T] = if li + 1 == n {
                &mut *y
            } else {
                &mut b[..o.fan_out]
            };
            let dense = |input: &[T], out: &mut [T]| {
                let w = &packed[start..start + packed_len::<T>(o.fan_out, o.fan_in, *lanes)];
                let bias = &params[o.bias..o.bias + o.fan_out];
                if T::dense_packed(*arch, *lanes, w, bias, input, out) {
                    Ok(())
                } else {
                    Err(NetError::Incompatible {
                        reason: "workspace was packed for another SIMD width".into(),
                    })
                }
            };
            match (li, first) {
                (0, FirstLayer::PreActivation(z1)) => out.copy_from_slice(z1),
                (0, FirstLayer::Input(x)) => dense(x, out)?,
                _ => dense(&a[..o.fan_in], out)?,
            }
            o.activation.apply_in_place(*arch, out);
            if li + 1 < n {
                std::mem::swap(a, b);
            }
        }
        check_finite_output(y)
    }
}

/// Where the first layer of [`Mlp::forward_layers`] starts.
#[derive(Clone, Copy)]
enum FirstLayer<'a, T> {
    /// From the network's input `x`: `z₁ = W₁ x + b₁`.
    Input(&'a [T]),
    /// From `z₁` itself.
    PreActivation(&'a [T]),
}

/// One dense layer's weights in the packed layout of the single-sample kernel, starting on a
/// cache line, for a weight matrix that is not a whole layer of an [`Mlp`] (the planner's
/// first-layer columns, module `windowed`).
#[derive(Debug)]
pub(crate) struct PackedLayer<T: Scalar> {
    arch: Arch,
    lanes: usize,
    out: usize,
    fan_in: usize,
    /// The packed weights from `start`, with one line of slack for the alignment.
    packed: Vec<T>,
    start: usize,
}

impl<T: Scalar> PackedLayer<T> {
    /// Packs the row-major `out × fan_in` matrix `w` for this CPU's SIMD width.
    pub(crate) fn new(w: &[T], out: usize, fan_in: usize) -> Result<Self, NetError> {
        check_dimension("layer weights", out * fan_in, w.len())?;
        let arch = Arch::new();
        let lanes = T::lanes(arch);
        let len = packed_len::<T>(out, fan_in, lanes);
        let mut packed = vec![T::zero_(); len + line::<T>()];
        let start = aligned_start(&packed);
        pack(w, out, fan_in, lanes, &mut packed[start..start + len]);
        Ok(PackedLayer {
            arch,
            lanes,
            out,
            fan_in,
            packed,
            start,
        })
    }

    /// The instruction set the kernel dispatches to.
    pub(crate) fn arch(&self) -> Arch {
        self.arch
    }

    /// `y = W x + b`, the bits [`Scalar::dense`] gives on the row-major `W`.
    pub(crate) fn apply(&self, b: &[T], x: &[T], y: &mut [T]) -> Result<(), NetError> {
        check_dimension("layer input", self.fan_in, x.len())?;
        check_dimension("layer bias", self.out, b.len())?;
        check_dimension("layer output", self.out, y.len())?;
        let len = packed_len::<T>(self.out, self.fan_in, self.lanes);
        let w = &self.packed[self.start..self.start + len];
        if T::dense_packed(self.arch, self.lanes, w, b, x, y) {
            Ok(())
        } else {
            Err(NetError::Incompatible {
                reason: "layer was packed for another SIMD width".into(),
            })
        }
    }
}
