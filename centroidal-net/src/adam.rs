//! Adam (Kingma & Ba, "Adam: A Method for Stochastic Optimization", ICLR 2015) with PyTorch's
//! coupled L2 weight decay, `torch.optim.Adam(weight_decay = λ)`:
//!
//! ```text
//! g ← ∇θ + λθ,   m ← β₁m + (1 − β₁)g,   v ← β₂v + (1 − β₂)g²,
//! θ ← θ − (α / (1 − β₁ᵗ)) · m / (√v / √(1 − β₂ᵗ) + ε)
//! ```

use faer::traits::pulp::Arch;

use crate::scalar::Scalar;
use crate::train::TrainConfig;

/// The optimizer state: first and second moment estimates and the step count.
pub(crate) struct Adam<T: Scalar> {
    learning_rate: f64,
    beta1: f64,
    beta2: f64,
    weight_decay: T,
    b1: T,
    b2: T,
    c1: T,
    c2: T,
    eps: T,
    step: i32,
    m: Vec<T>,
    v: Vec<T>,
}

impl<T: Scalar> Adam<T> {
    /// Zero moments for `n` parameters.
    pub(crate) fn new(config: &TrainConfig, n: usize) -> Self {
        Adam {
            learning_rate: config.learning_rate,
            beta1: config.beta1,
            beta2: config.beta2,
            weight_decay: T::from_f64(config.weight_decay),
            b1: T::from_f64(config.beta1),
            b2: T::from_f64(config.beta2),
            c1: T::from_f64(1.0 - config.beta1),
            c2: T::from_f64(1.0 - config.beta2),
            eps: T::from_f64(config.epsilon),
            step: 0,
            m: vec![T::zero_(); n],
            v: vec![T::zero_(); n],
        }
    }

    /// One update of `params` from the gradient `grad` (both of the length given to
    /// [`Adam::new`]). The bias corrections are computed in `f64`, the update in `T`.
    pub(crate) fn update(&mut self, arch: Arch, params: &mut [T], grad: &[T]) {
        self.step = self.step.saturating_add(1);
        let bc1 = 1.0 - self.beta1.powi(self.step);
        let bc2 = 1.0 - self.beta2.powi(self.step);
        let step_size = T::from_f64(self.learning_rate / bc1);
        let inv_sqrt_bc2 = T::from_f64(1.0 / bc2.sqrt());
        let (wd, b1, b2, c1, c2, eps) = (
            self.weight_decay,
            self.b1,
            self.b2,
            self.c1,
            self.c2,
            self.eps,
        );
        let (m, v) = (&mut self.m, &mut self.v);
        // Elementwise only, so the loop vectorizes; no fused multiply-adds are formed, so the
        // result does not depend on the vector width.
        arch.dispatch(|| {
            for (((p, &g), m), v) in params.iter_mut().zip(grad).zip(m).zip(v) {
                let g = g + wd * *p;
                *m = b1 * *m + c1 * g;
                *v = b2 * *v + c2 * g * g;
                let denom = v.sqrt_() * inv_sqrt_bc2 + eps;
                *p -= step_size * *m / denom;
            }
        });
    }
}
