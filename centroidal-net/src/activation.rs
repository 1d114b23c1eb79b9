//! Activation functions, with the elementwise loops of the forward and backward passes.

use faer::traits::pulp::Arch;
use serde::{Deserialize, Serialize};

use crate::scalar::Scalar;

/// Activation function of a layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Activation {
    /// Identity, `σ(z) = z` (the output layer).
    Linear,
    /// `σ(z) = max(z, 0)`; derivative taken as 0 at `z = 0` (PyTorch's convention).
    Relu,
    /// `σ(z) = z / (1 + |z|)`, derivative `1 / (1 + |z|)²`.
    Softsign,
    /// `σ(z) = tanh z`, derivative `1 − tanh² z`.
    Tanh,
}

impl Activation {
    /// The lowercase name used in files (`"linear"`, `"relu"`, `"softsign"`, `"tanh"`).
    pub fn name(self) -> &'static str {
        match self {
            Activation::Linear => "linear",
            Activation::Relu => "relu",
            Activation::Softsign => "softsign",
            Activation::Tanh => "tanh",
        }
    }

    /// Parses [`Activation::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "linear" => Some(Activation::Linear),
            "relu" => Some(Activation::Relu),
            "softsign" => Some(Activation::Softsign),
            "tanh" => Some(Activation::Tanh),
            _ => None,
        }
    }

    #[inline(always)]
    pub(crate) fn apply<T: Scalar>(self, z: T) -> T {
        match self {
            Activation::Linear => z,
            Activation::Relu => {
                if z > T::zero_() {
                    z
                } else {
                    T::zero_()
                }
            }
            Activation::Softsign => z / (T::one_() + z.abs_()),
            Activation::Tanh => z.tanh_(),
        }
    }

    /// Derivative from the pre-activation `z` and the activation `a = σ(z)`.
    #[inline(always)]
    pub(crate) fn derivative<T: Scalar>(self, z: T, a: T) -> T {
        match self {
            Activation::Linear => T::one_(),
            Activation::Relu => {
                if z > T::zero_() {
                    T::one_()
                } else {
                    T::zero_()
                }
            }
            Activation::Softsign => {
                let d = T::one_() + z.abs_();
                T::one_() / (d * d)
            }
            Activation::Tanh => T::one_() - a * a,
        }
    }

    /// `a = σ(z)` elementwise (`a` and `z` of equal length).
    pub(crate) fn apply_slice<T: Scalar>(self, arch: Arch, z: &[T], a: &mut [T]) {
        // One loop per activation, so that each vectorizes (on AVX2 when `arch` has it).
        match self {
            Activation::Linear => map_to(z, a, |z| z),
            Activation::Relu => arch.dispatch(|| map_to(z, a, |z| Activation::Relu.apply(z))),
            Activation::Softsign => {
                arch.dispatch(|| map_to(z, a, |z| Activation::Softsign.apply(z)))
            }
            Activation::Tanh => map_to(z, a, |z| Activation::Tanh.apply(z)),
        }
    }

    /// `y ← σ(y)` elementwise.
    pub(crate) fn apply_in_place<T: Scalar>(self, arch: Arch, y: &mut [T]) {
        match self {
            Activation::Linear => {}
            Activation::Relu => arch.dispatch(|| map_in_place(y, |z| Activation::Relu.apply(z))),
            Activation::Softsign => {
                arch.dispatch(|| map_in_place(y, |z| Activation::Softsign.apply(z)))
            }
            Activation::Tanh => map_in_place(y, |z| Activation::Tanh.apply(z)),
        }
    }

    /// `d ← d ⊙ σ'(z)` elementwise, from the pre-activations `z` and activations `a = σ(z)`
    /// (the backward pass through the activation).
    pub(crate) fn scale_by_derivative<T: Scalar>(self, arch: Arch, z: &[T], a: &[T], d: &mut [T]) {
        match self {
            // σ' = 1: multiplying by one changes nothing.
            Activation::Linear => {}
            Activation::Relu => {
                arch.dispatch(|| scale_by(d, z, a, |z, a| Activation::Relu.derivative(z, a)))
            }
            Activation::Softsign => {
                arch.dispatch(|| scale_by(d, z, a, |z, a| Activation::Softsign.derivative(z, a)))
            }
            Activation::Tanh => {
                arch.dispatch(|| scale_by(d, z, a, |z, a| Activation::Tanh.derivative(z, a)))
            }
        }
    }
}

#[inline(always)]
fn map_to<T: Copy>(z: &[T], a: &mut [T], f: impl Fn(T) -> T) {
    for (a, &z) in a.iter_mut().zip(z) {
        *a = f(z);
    }
}

#[inline(always)]
fn map_in_place<T: Copy>(y: &mut [T], f: impl Fn(T) -> T) {
    for y in y.iter_mut() {
        *y = f(*y);
    }
}

#[inline(always)]
fn scale_by<T: Scalar>(d: &mut [T], z: &[T], a: &[T], f: impl Fn(T, T) -> T) {
    for ((d, &z), &a) in d.iter_mut().zip(z).zip(a) {
        *d *= f(z, a);
    }
}
