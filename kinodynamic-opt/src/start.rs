//! The contact forces of sample 0: the static equilibrium of the initial state.
//!
//! Sample 0 is the given initial state, and no update of the dynamics uses its contact forces
//! (the update to sample 1 uses step 1's, eq. (2b)–(2c)). The plan's first force sample is the
//! one a controller feeds forward at `t_0`, so it carries the contact forces that hold the
//! initial momentum constant, `ḣ_0 = 0`: for a robot at rest, gravity compensation with no net
//! horizontal force and no moment about the CoM. In scaled forces `F̂ = F/(m g)`, over the
//! contacts `e` active at `t_0`:
//!
//! ```text
//! min  Σ_e ‖F̂_e − ŝ_e‖²
//! s.t. Σ_e F̂_e = −ĝ/g = (0, 0, 1)                    (no net force with gravity)
//!      Σ_e (c_e − x_0) × F̂_e = 0                      (no moment about the CoM)
//!      ‖(R_eᵀ F̂_e)_xy‖ <= μ (R_eᵀ F̂_e)_z               (2e)
//! ```
//!
//! `ŝ_e = (0, 0, 1/n)` is the equal vertical share that the force term of the cost (2a)
//! prefers, so the distribution is the one the optimizer's regularization picks among those
//! with the same wrench; `c_e = p_e + R_e[:, x,y] z_e` with the CoP `z_e` at the centre of its
//! box (within the bounds (2d)), and the yaw torques are zero. It is a second-order-cone
//! program of `3n` variables, solved once when the problem is set up; its equalities are
//! then met to round-off by the least-squares correction `ΔF̂ = A⁺ (b − A F̂)`.
//!
//! If the start contacts cannot hold the state within their friction cones (the CoM beyond
//! their support polygon), the forces are the ones closest to it in least squares,
//! `min W ‖A F̂ − b‖² + Σ_e ‖F̂_e − ŝ_e‖²` within the cones (`W` = [`EQUILIBRIUM_WEIGHT`]).
//! A start in flight has no contact and no force.

use centroidal_dynamics::ContactForce;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SupportedConeT};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::problem::{ActiveContact, G, Problem};
use crate::{ConicStatus, KinoError};

/// Weight of the equilibrium residual against the regularization when the equilibrium cannot
/// be met exactly (scaled units).
pub const EQUILIBRIUM_WEIGHT: f64 = 1e6;

/// Conic tolerance (feasibility and gap) of the equilibrium program.
const TOLERANCE: f64 = 1e-10;

/// The contact forces of sample 0 (SI, world axes), one per contact of
/// [`Problem::start_contacts`], from the program of the [module docs](self).
///
/// # Errors
/// [`KinoError::Solver`] if the conic solver rejects the data (a bug, not a property of the
/// input).
pub(crate) fn equilibrium_forces(p: &Problem) -> Result<Vec<ContactForce>, KinoError> {
    let contacts = &p.start_contacts;
    if contacts.is_empty() {
        return Ok(Vec::new());
    }
    let (a, b) = equilibrium_rows(contacts, &p.initial.com);
    let share = shares(contacts.len());
    let mut forces = solve(contacts, &a, &b, &share, true)?;
    match forces {
        Some(ref mut f) => correct(&a, &b, f),
        None => forces = solve(contacts, &a, &b, &share, false)?,
    }
    let f = forces.unwrap_or(share);
    let fs = p.mass * G;
    Ok(contacts
        .iter()
        .enumerate()
        .map(|(e, c)| ContactForce {
            force: Vector3::new(f[3 * e], f[3 * e + 1], f[3 * e + 2]) * fs,
            cop: cop_centre(c),
            torque: 0.0,
        })
        .collect())
}

/// The CoP at the centre of the contact's box (contact frame, m).
fn cop_centre(c: &ActiveContact) -> nalgebra::Vector2<f64> {
    (c.cop.min() + c.cop.max()) * 0.5
}

/// The equal vertical shares `ŝ_e`, stacked.
fn shares(n: usize) -> DVector<f64> {
    DVector::from_fn(3 * n, |j, _| if j % 3 == 2 { 1.0 / n as f64 } else { 0.0 })
}

/// `A F̂ = b`: the net force `(0, 0, 1)` and no moment about `com` (problem coordinates).
fn equilibrium_rows(
    contacts: &[ActiveContact],
    com: &Vector3<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let n = contacts.len();
    let mut a = DMatrix::zeros(6, 3 * n);
    for (e, c) in contacts.iter().enumerate() {
        let r = c.position + c.cop_offset(&cop_centre(c)) - com;
        let skew = r.cross_matrix();
        for i in 0..3 {
            a[(i, 3 * e + i)] = 1.0;
            for j in 0..3 {
                a[(3 + i, 3 * e + j)] = skew[(i, j)];
            }
        }
    }
    let b = DVector::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    (a, b)
}

/// Solves the program with the equilibrium as equalities (`exact`) or as the least-squares
/// term; `None` if the solver does not solve it (an infeasible equilibrium).
fn solve(
    contacts: &[ActiveContact],
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    share: &DVector<f64>,
    exact: bool,
) -> Result<Option<DVector<f64>>, KinoError> {
    let n = 3 * contacts.len();
    // ½ yᵀPy + qᵀy of Σ‖F̂ − ŝ‖² (+ W‖A F̂ − b‖²), constants dropped.
    let mut p = DMatrix::identity(n, n) * 2.0;
    let mut q = -2.0 * share;
    if !exact {
        p += a.transpose() * a * (2.0 * EQUILIBRIUM_WEIGHT);
        q -= a.transpose() * b * (2.0 * EQUILIBRIUM_WEIGHT);
    }
    let mut rows = Triplets::default();
    let mut rhs = Vec::with_capacity(6 + n);
    let mut cones = Vec::with_capacity(1 + contacts.len());
    if exact {
        for i in 0..6 {
            for j in 0..n {
                rows.push(i, j, a[(i, j)]);
            }
            rhs.push(b[i]);
        }
        cones.push(SupportedConeT::ZeroConeT(6));
    }
    for (e, c) in contacts.iter().enumerate() {
        // s = (μ nᵀF̂, R_xᵀF̂, R_yᵀF̂) ∈ SOC(3).
        let row = rhs.len();
        let normal = c.normal();
        for k in 0..3 {
            rows.push(row, 3 * e + k, -c.friction * normal[k]);
            rows.push(row + 1, 3 * e + k, -c.rotation[(k, 0)]);
            rows.push(row + 2, 3 * e + k, -c.rotation[(k, 1)]);
        }
        rhs.extend([0.0; 3]);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let upper = Triplets::upper(&p);
    let p = CscMatrix::new_from_triplets(n, n, upper.rows, upper.cols, upper.values);
    let a = CscMatrix::new_from_triplets(rhs.len(), n, rows.rows, rows.cols, rows.values);
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_feas(TOLERANCE)
        .tol_gap_abs(TOLERANCE)
        .tol_gap_rel(TOLERANCE)
        .build()
        .map_err(solver_error)?;
    let mut solver =
        DefaultSolver::new(&p, q.as_slice(), &a, &rhs, &cones, settings).map_err(solver_error)?;
    solver.solve();
    let x = &solver.solution.x;
    let solved = ConicStatus::from(solver.solution.status).is_solved();
    Ok((solved && x.iter().all(|v| v.is_finite())).then(|| DVector::from_column_slice(x)))
}

/// Meets `A F̂ = b` to round-off: `F̂ += A⁺ (b − A F̂)`, the least-squares correction (of the
/// size of the conic tolerance).
fn correct(a: &DMatrix<f64>, b: &DVector<f64>, f: &mut DVector<f64>) {
    let residual = b - a * &*f;
    if let Ok(pinv) = a.clone().pseudo_inverse(1e-12) {
        *f += pinv * residual;
    }
}

fn solver_error(e: impl std::fmt::Display) -> KinoError {
    KinoError::Solver {
        message: e.to_string(),
    }
}

/// Sparse entries `(row, col, value)`.
#[derive(Default)]
struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    values: Vec<f64>,
}

impl Triplets {
    fn push(&mut self, row: usize, col: usize, value: f64) {
        self.rows.push(row);
        self.cols.push(col);
        self.values.push(value);
    }

    /// The upper triangle of a dense symmetric matrix.
    fn upper(m: &DMatrix<f64>) -> Self {
        let mut t = Self::default();
        for j in 0..m.ncols() {
            for i in 0..=j {
                t.push(i, j, m[(i, j)]);
            }
        }
        t
    }
}
