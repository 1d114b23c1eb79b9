//! Contact-force allocation, eq. (4): the smallest contact forces that produce the desired
//! centroidal wrench, inside the friction cones, with a slack when the wrench is infeasible.
//!
//! For the feet in contact `C` (forces `F_i` of the ground on the robot, world axes), with
//! moment arms `r_i = p_i − x` from the CoM to the contact points and
//! `G = [I … I; [r_1]× … [r_n]×]` (`G F = Σ_i [F_i; r_i × F_i]`):
//!
//! ```text
//! minimize    Σ_i ‖F_i‖² + α ‖η‖                    (paper, eq. 4)
//! subject to  W = G F + η
//!             |F_i,x| <= μ' F_i,z,  |F_i,y| <= μ' F_i,z   (⇒ F_i,z >= 0),  μ' = μ/√2
//! ```
//!
//! with `F_i = 0` for the feet in swing. The paper's slack penalty `α` is "a large weight"; here
//! it is taken to its limit, lexicographically: the slack is made as small as possible first,
//! then the forces.
//!
//! 1. **Exact stage** (`η = 0`): `min ‖F‖²  s.t.  G F = W,  friction`. If it is feasible, its
//!    optimum is eq. (4)'s for every large enough `α`, with a slack of exactly zero
//!    ([`AllocationStatus::Exact`]).
//! 2. **Relaxed stage**, when the wrench is infeasible: `min ‖F‖² + ηᵀ D η`, `η = W − G F`,
//!    `D = diag(w_f I₃, w_τ I₃)`, subject to friction: the quadratic slack of mim_control,
//!    with weights so large that the slack is (to `O(1/w)`) the smallest weighted one
//!    ([`AllocationStatus::Relaxed`]). It is always feasible (`F = 0`) and its slack is
//!    bounded: `ηᵀ D η <= Wᵀ D W`.
//!
//! The friction cone is the pyramid inscribed in the Coulomb cone `‖F_xy‖ <= μ F_z` (the
//! paper's form with `μ/√2`), so an allocated force never needs more friction than `μ`. Eq. (4)'s
//! friction slacks `ζ` are not needed: the friction constraints alone are always feasible.
//! The ground is flat with normal `+z` (the reference carries no contact orientation).
//!
//! Both stages are strictly convex QPs in `F` only (`3 n_c` variables, `4 n_c` inequalities, 6
//! equalities in the exact stage), solved by the dense Goldfarb–Idnani method of
//! [`crate::dense_qp`]. The exact stage first tries its closed form: when no friction row binds
//! its optimum is the minimum-norm solution `F = Gᵀ (G Gᵀ)⁻¹ W` (a 6 × 6 Cholesky), the usual
//! case in stance; the QP runs only when that solution leaves a cone (or `G Gᵀ` is singular).
//! `ClarabelAllocation` (feature `clarabel`) solves the same problems with Clarabel, for cross-checks and
//! the side-by-side bench.

use centroidal_dynamics::validate::{check_dimension, check_range};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::dense_qp::{DenseQp, QpStatus};
use crate::error::WbcError;
use crate::settings::AllocationSettings;

/// The outcome of an allocation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum AllocationStatus {
    /// The desired wrench is feasible: `G F = W` exactly (slack zero).
    Exact,
    /// The desired wrench is infeasible: the relaxed stage's forces, with a non-zero slack.
    Relaxed,
    /// No foot is in contact: every force is zero and the slack is the whole wrench.
    NoContact,
    /// The allocation did not run: the controller's tick stopped at a non-finite measurement
    /// or reference (forces zero).
    Skipped,
    /// The solver failed in both stages (iteration limit, non-finite data): the forces are the
    /// safe fallback `F_i = (0, 0, max(W_z, 0)/n_c)` (inside every cone).
    Failed(QpStatus),
}

/// Contact-force allocation with its QP workspace, for up to a fixed number of feet.
#[derive(Clone, Debug)]
pub struct ForceAllocation {
    settings: AllocationSettings,
    feet: usize,
    qp: DenseQp,
    /// Which foot each QP variable block belongs to.
    contact_feet: Vec<usize>,
    forces: Vec<Vector3<f64>>,
    slack: Vector6<f64>,
    status: AllocationStatus,
    exact_status: QpStatus,
    /// Multipliers of the last stage solved: `ν` of `G F = W` (exact stage) and `λ` of the
    /// friction rows, 4 per foot in contact (in foot order).
    nu: Vector6<f64>,
    lambda: Vec<f64>,
    /// Active-set changes of the last solve's QPs (0 when the closed form sufficed).
    qp_iterations: usize,
}

/// Checks that `levers` and `in_contact` have one entry per foot (both allocators' entry check).
/// Checks that a controller or an allocation has 1 to [`MAX_FEET`](crate::MAX_FEET) feet.
pub(crate) fn check_foot_count(feet: usize) -> Result<(), WbcError> {
    check_range("foot count", feet as f64, 1.0, crate::MAX_FEET as f64)?;
    Ok(())
}

pub(crate) fn check_foot_inputs(
    feet: usize,
    levers: &[Vector3<f64>],
    in_contact: &[bool],
) -> Result<(), WbcError> {
    check_dimension("levers", feet, levers.len())?;
    check_dimension("in_contact", feet, in_contact.len())?;
    Ok(())
}

/// Writes the 6×3 block of foot lever `r` into the row-major `6 × n` matrix `g` at column `c`.
fn write_wrench_map(g: &mut [f64], n: usize, c: usize, r: &Vector3<f64>) {
    for k in 0..3 {
        g[k * n + c + k] = 1.0;
    }
    // [r]× rows: (0, −r_z, r_y), (r_z, 0, −r_x), (−r_y, r_x, 0).
    g[3 * n + c + 1] = -r.z;
    g[3 * n + c + 2] = r.y;
    g[4 * n + c] = r.z;
    g[4 * n + c + 2] = -r.x;
    g[5 * n + c] = -r.y;
    g[5 * n + c + 1] = r.x;
}

/// The friction pyramid of one foot, 4 rows `a·F >= 0` at column `c` of the row-major matrix
/// `a` starting at row `row` (`n` columns).
fn write_pyramid(a: &mut [f64], n: usize, row: usize, c: usize, mu: f64) {
    let rows = [
        [-1.0, 0.0, mu],
        [1.0, 0.0, mu],
        [0.0, -1.0, mu],
        [0.0, 1.0, mu],
    ];
    for (k, coeffs) in rows.iter().enumerate() {
        a[(row + k) * n + c..(row + k) * n + c + 3].copy_from_slice(coeffs);
    }
}

impl ForceAllocation {
    /// An allocation for `feet` feet (1 to [`crate::MAX_FEET`]).
    ///
    /// # Errors
    /// [`WbcError::OutOfRange`] for a foot count or a setting out of its range.
    pub fn new(feet: usize, settings: AllocationSettings) -> Result<Self, WbcError> {
        check_foot_count(feet)?;
        settings.validate()?;
        Ok(Self {
            settings,
            feet,
            qp: DenseQp::new(3 * feet, 6 + 4 * feet),
            contact_feet: Vec::with_capacity(feet),
            forces: vec![Vector3::zeros(); feet],
            slack: Vector6::zeros(),
            status: AllocationStatus::NoContact,
            exact_status: QpStatus::Optimal,
            nu: Vector6::zeros(),
            lambda: vec![0.0; 4 * feet],
            qp_iterations: 0,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &AllocationSettings {
        &self.settings
    }

    /// Number of feet.
    #[must_use]
    pub fn feet(&self) -> usize {
        self.feet
    }

    /// Allocates the desired wrench `wrench = [force; moment about the CoM]` (world axes, gravity
    /// excluded) to the feet with `in_contact[i]`, whose contact points sit at `levers[i]` from
    /// the CoM (world, m). Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::DimensionMismatch`] if `levers` or `in_contact` do not have one entry per
    /// foot. Non-finite data are not an error: they give [`AllocationStatus::Failed`].
    pub fn solve(
        &mut self,
        wrench: &Vector6<f64>,
        levers: &[Vector3<f64>],
        in_contact: &[bool],
    ) -> Result<AllocationStatus, WbcError> {
        if !self.begin(wrench, levers, in_contact)? {
            return Ok(self.status);
        }
        if self.min_norm(wrench, levers) {
            self.exact_status = QpStatus::Optimal;
            self.status = AllocationStatus::Exact;
            self.slack = Vector6::zeros();
            return Ok(self.status);
        }
        // Summing the friction rows over the feet: a feasible wrench has W_z >= 0 and
        // |W_x|, |W_y| <= μ' W_z. A wrench that fails this skips the exact QP.
        let mu = self.settings.friction / std::f64::consts::SQRT_2;
        let margin = mu * wrench.z;
        let exact = if margin - wrench.x.abs() >= 0.0 && margin - wrench.y.abs() >= 0.0 {
            self.solve_exact(wrench, levers)
        } else {
            QpStatus::Infeasible
        };
        self.exact_status = exact;
        self.status = if exact == QpStatus::Optimal {
            AllocationStatus::Exact
        } else {
            match self.solve_relaxed_stage(wrench, levers) {
                QpStatus::Optimal => AllocationStatus::Relaxed,
                failed => AllocationStatus::Failed(failed),
            }
        };
        self.finish(wrench, levers);
        Ok(self.status)
    }

    /// The relaxed stage alone, whether or not the wrench is feasible: eq. (4) with
    /// mim_control's quadratic slack, `min ‖F‖² + ηᵀ D η` s.t. friction (its slack is small but
    /// not zero for a feasible wrench, `O(‖F‖/w)`). Status [`AllocationStatus::Relaxed`] (or
    /// `NoContact`, `Failed`). Allocates nothing.
    ///
    /// # Errors
    /// As [`solve`](Self::solve).
    pub fn solve_relaxed(
        &mut self,
        wrench: &Vector6<f64>,
        levers: &[Vector3<f64>],
        in_contact: &[bool],
    ) -> Result<AllocationStatus, WbcError> {
        if !self.begin(wrench, levers, in_contact)? {
            return Ok(self.status);
        }
        self.status = match self.solve_relaxed_stage(wrench, levers) {
            QpStatus::Optimal => AllocationStatus::Relaxed,
            failed => AllocationStatus::Failed(failed),
        };
        self.finish(wrench, levers);
        Ok(self.status)
    }

    /// Checks sizes, lists the feet in contact and zeroes the forces; `false` (status
    /// `NoContact`, slack = wrench) when no foot is in contact.
    fn begin(
        &mut self,
        wrench: &Vector6<f64>,
        levers: &[Vector3<f64>],
        in_contact: &[bool],
    ) -> Result<bool, WbcError> {
        check_foot_inputs(self.feet, levers, in_contact)?;
        self.contact_feet.clear();
        self.contact_feet
            .extend((0..self.feet).filter(|&i| in_contact[i]));
        self.forces.fill(Vector3::zeros());
        self.nu = Vector6::zeros();
        self.lambda.fill(0.0);
        self.qp_iterations = 0;
        if self.contact_feet.is_empty() {
            self.slack = *wrench;
            self.status = AllocationStatus::NoContact;
            return Ok(false);
        }
        Ok(true)
    }

    /// Reads the forces (or writes the fallback) and the slack after a solve.
    fn finish(&mut self, wrench: &Vector6<f64>, levers: &[Vector3<f64>]) {
        let nc = self.contact_feet.len();
        if let AllocationStatus::Failed(_) = self.status {
            let fz = if wrench.z.is_finite() {
                wrench.z.max(0.0) / nc as f64
            } else {
                0.0
            };
            for &i in &self.contact_feet {
                self.forces[i] = Vector3::new(0.0, 0.0, fz);
            }
        } else {
            let x = self.qp.solution();
            for (k, &i) in self.contact_feet.iter().enumerate() {
                self.forces[i] = Vector3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
            }
            let m = self.qp.multipliers();
            let eq = self.qp.m_eq();
            if eq == 6 {
                self.nu = Vector6::from_column_slice(&m[..6]);
            }
            self.lambda[..m.len() - eq].copy_from_slice(&m[eq..]);
        }
        if self.status == AllocationStatus::Exact {
            self.slack = Vector6::zeros();
        } else {
            self.slack = wrench - self.achieved_wrench(levers);
        }
    }

    /// Stage 1: `min ½‖F‖²  s.t.  G F = W, friction`.
    fn solve_exact(&mut self, wrench: &Vector6<f64>, levers: &[Vector3<f64>]) -> QpStatus {
        let nc = self.contact_feet.len();
        let n = 3 * nc;
        if self.qp.resize(n, 6, 4 * nc).is_err() {
            return QpStatus::NonFiniteData;
        }
        let h = self.qp.hessian_mut();
        for i in 0..n {
            h[i * n + i] = 1.0;
        }
        let mu = self.settings.friction / std::f64::consts::SQRT_2;
        let a = self.qp.normals_mut();
        for (k, &i) in self.contact_feet.iter().enumerate() {
            write_wrench_map(a, n, 3 * k, &levers[i]);
            write_pyramid(a, n, 6 + 4 * k, 3 * k, mu);
        }
        self.qp.bounds_mut()[..6].copy_from_slice(wrench.as_slice());
        let status = self.qp.solve();
        self.qp_iterations += self.qp.iterations();
        status
    }

    /// Stage 2: `min ½(‖F‖² + (G F − W)ᵀ D (G F − W))  s.t.  friction`.
    fn solve_relaxed_stage(&mut self, wrench: &Vector6<f64>, levers: &[Vector3<f64>]) -> QpStatus {
        let nc = self.contact_feet.len();
        let n = 3 * nc;
        if self.qp.resize(n, 0, 4 * nc).is_err() {
            return QpStatus::NonFiniteData;
        }
        // H = I + Gᵀ D G and g = −Gᵀ D W by 3 × 3 blocks: with G_i = [I; [r_i]×] and
        // [a]×ᵀ[b]× = (a·b) I − b aᵀ, H_ij = δ_ij I + w_f I + w_τ ((r_i·r_j) I − r_j r_iᵀ) and
        // g_i = −w_f W_f + w_τ r_i × W_τ.
        let wf = self.settings.force_slack_weight;
        let wt = self.settings.moment_slack_weight;
        let force = Vector3::new(wrench[0], wrench[1], wrench[2]);
        let moment = Vector3::new(wrench[3], wrench[4], wrench[5]);
        let h = self.qp.hessian_mut();
        for (a, &i) in self.contact_feet.iter().enumerate() {
            let ri = levers[i];
            for (b, &j) in self.contact_feet.iter().enumerate() {
                let rj = levers[j];
                let diag = wf + wt * ri.dot(&rj) + if a == b { 1.0 } else { 0.0 };
                for r in 0..3 {
                    for c in 0..3 {
                        let mut v = -wt * rj[r] * ri[c];
                        if r == c {
                            v += diag;
                        }
                        h[(3 * a + r) * n + 3 * b + c] = v;
                    }
                }
            }
        }
        let g = self.qp.gradient_mut();
        for (a, &i) in self.contact_feet.iter().enumerate() {
            let gi = -force * wf + levers[i].cross(&moment) * wt;
            g[3 * a..3 * a + 3].copy_from_slice(gi.as_slice());
        }
        let mu = self.settings.friction / std::f64::consts::SQRT_2;
        let a = self.qp.normals_mut();
        for k in 0..nc {
            write_pyramid(a, n, 4 * k, 3 * k, mu);
        }
        let status = self.qp.solve();
        self.qp_iterations += self.qp.iterations();
        status
    }

    /// The exact stage in closed form when no friction row binds: the minimum-norm solution of
    /// `G F = W`, `F = Gᵀ y` with `(G Gᵀ) y = W`. `G Gᵀ = Σ_i [I, −[r_i]×; [r_i]×, ‖r_i‖² I −
    /// r_i r_iᵀ]` (6 × 6) is assembled per foot and Cholesky-factored; `F_i = y_f − r_i × y_τ`.
    /// If every force satisfies its pyramid (no tolerance), this is the exact stage's optimum
    /// (KKT with `ν = y`, `λ = 0`) and the forces are written; otherwise, or when `G Gᵀ` is
    /// singular (fewer than three non-collinear contacts), `false` and the QP decides.
    fn min_norm(&mut self, wrench: &Vector6<f64>, levers: &[Vector3<f64>]) -> bool {
        let mut m = Matrix6::<f64>::zeros();
        let mut sum = Vector3::zeros();
        let mut inertia = Matrix3::<f64>::zeros();
        for &i in &self.contact_feet {
            let r = levers[i];
            sum += r;
            inertia += Matrix3::identity() * r.norm_squared() - r * r.transpose();
        }
        let nc = self.contact_feet.len() as f64;
        let s = sum.cross_matrix();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * nc));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
        let Some(y) = cholesky_solve6(&m, wrench) else {
            return false;
        };
        let yf = Vector3::new(y[0], y[1], y[2]);
        let yt = Vector3::new(y[3], y[4], y[5]);
        let mu = self.settings.friction / std::f64::consts::SQRT_2;
        for &i in &self.contact_feet {
            let f = yf - levers[i].cross(&yt);
            let margin = mu * f.z;
            if !(margin - f.x.abs() >= 0.0 && margin - f.y.abs() >= 0.0) {
                self.forces.fill(Vector3::zeros());
                return false;
            }
            self.forces[i] = f;
        }
        self.nu = y;
        true
    }

    /// `G F`, the wrench about the CoM of the current forces at `levers`.
    #[must_use]
    pub fn achieved_wrench(&self, levers: &[Vector3<f64>]) -> Vector6<f64> {
        let mut w = Vector6::zeros();
        for (f, r) in self.forces.iter().zip(levers) {
            let m = r.cross(f);
            w += Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
        }
        w
    }

    /// The forces of the last solve, one per foot (world axes, N; zero in swing).
    #[must_use]
    pub fn forces(&self) -> &[Vector3<f64>] {
        &self.forces
    }

    /// The slack `η = W − G F` of the last solve (exactly zero when [`AllocationStatus::Exact`]).
    #[must_use]
    pub fn slack(&self) -> &Vector6<f64> {
        &self.slack
    }

    /// The status of the last solve.
    #[must_use]
    pub fn status(&self) -> AllocationStatus {
        self.status
    }

    /// The QP status of the last exact stage ([`QpStatus::Infeasible`] when the wrench is).
    #[must_use]
    pub fn exact_stage_status(&self) -> QpStatus {
        self.exact_status
    }

    /// The QP of the last stage solved, for inspection (its data, solution and multipliers;
    /// stale when the closed form sufficed, see [`qp_iterations`](Self::qp_iterations)).
    #[must_use]
    pub fn qp(&self) -> &DenseQp {
        &self.qp
    }

    /// Multipliers `ν` of `G F = W` at the last exact-stage optimum (stationarity
    /// `F = Gᵀ ν + Cᵀ λ`); zero after a relaxed solve.
    #[must_use]
    pub fn equality_multipliers(&self) -> &Vector6<f64> {
        &self.nu
    }

    /// Multipliers `λ >= 0` of the friction rows of the last stage solved: 4 per foot in
    /// contact, in foot order, rows `(μ'F_z − F_x, μ'F_z + F_x, μ'F_z − F_y, μ'F_z + F_y)`.
    #[must_use]
    pub fn friction_multipliers(&self) -> &[f64] {
        &self.lambda[..4 * self.contact_feet.len()]
    }

    /// Active-set changes of the QPs of the last solve: 0 when the closed-form minimum-norm
    /// forces were inside every cone (the common case in stance).
    #[must_use]
    pub fn qp_iterations(&self) -> usize {
        self.qp_iterations
    }
}

/// Solves `M y = b` for a symmetric 6 × 6 `M` by Cholesky; `None` if a pivot is below 1e-10 of
/// the largest diagonal entry (singular or nearly: the QP handles those).
fn cholesky_solve6(m: &Matrix6<f64>, b: &Vector6<f64>) -> Option<Vector6<f64>> {
    let scale = (0..6).map(|i| m[(i, i)]).fold(0.0_f64, f64::max);
    let mut l = Matrix6::<f64>::zeros();
    for i in 0..6 {
        for k in 0..=i {
            let mut s = m[(i, k)];
            for p in 0..k {
                s -= l[(i, p)] * l[(k, p)];
            }
            if i == k {
                if s.is_nan() || s <= 1e-10 * scale {
                    return None;
                }
                l[(i, i)] = s.sqrt();
            } else {
                l[(i, k)] = s / l[(k, k)];
            }
        }
    }
    let mut y = *b;
    for i in 0..6 {
        for p in 0..i {
            y[i] -= l[(i, p)] * y[p];
        }
        y[i] /= l[(i, i)];
    }
    for i in (0..6).rev() {
        for p in i + 1..6 {
            y[i] -= l[(p, i)] * y[p];
        }
        y[i] /= l[(i, i)];
    }
    y.iter().all(|v| v.is_finite()).then_some(y)
}
