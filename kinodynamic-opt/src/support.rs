//! A feasibility pre-check of the contact forces: contacts whose friction cones cannot hold the
//! robot's weight (ground tilted beyond its friction angle), for long enough that the CoM must
//! leave the reach of the feet.
//!
//! Over a run of steps whose contacts all have surfaces from the same set (orientation and
//! friction), the CoM acceleration is `a = g + Σ_e F_e / m` with `Σ_e F_e` in the sum `K` of the
//! friction cones (2e) of those surfaces. If the weight is not in `K`, let `w = ẑ − Π_K(ẑ)`
//! (`ẑ = −g/|g|`, `Π_K` the projection on `K`, `|w| = dist(ẑ, K)`): `w` is in the polar cone
//! of `K` and orthogonal to `Π_K(ẑ)`, so along `v = −w/|w|` every step accelerates the CoM by
//! at least `c = |g| · |w|`. The coordinate `s_i = v·x_i` then has second differences of at
//! least `h = c Δ²`, and for any steps `i < j < k` of the run
//! `s_j <= ((k − j) s_i + (j − i) s_k)/(k − i) − h (j − i)(k − j)/2`. The reach cones (2f)
//! bound `s` at each step, `lo_i <= s_i <= hi_i` with `lo_i = max_e (v·(p_e − o_e) − L_e)` and
//! `hi_i = min_e (v·(p_e − o_e) + L_e)`; the check takes `i` and `k` at the ends of the run and
//! reports the first `j` where `lo_j` exceeds the bound. It is a necessary condition only: it
//! never rejects a feasible description.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::Vector3;

use crate::KinoError;
use crate::problem::{ActiveContact, G, Problem};

/// `dist(ẑ, K)` below which the contacts hold the weight (a fraction of `m g`).
const SUPPORT_TOLERANCE: f64 = 1e-6;

/// The surfaces of a step: each contact's orientation and friction.
type Surface = (nalgebra::Matrix3<f64>, f64);

impl Problem {
    /// `Err(UnsupportedStance)` for the first run of steps on the same surfaces (see the
    /// [module docs](self)) whose CoM must leave the reach of its contacts.
    pub(crate) fn check_support(&self) -> Result<(), KinoError> {
        let mut start = 1;
        while start <= self.steps {
            let surfaces = surfaces_of(self.step_contacts(start));
            let mut end = start;
            while end < self.steps && surfaces_of(self.step_contacts(end + 1)) == surfaces {
                end += 1;
            }
            if !surfaces.is_empty() {
                self.check_run(&surfaces, start, end)?;
            }
            start = end + 1;
        }
        Ok(())
    }

    /// `Err(InitialMotionOutOfReach)` if the initial vertical momentum carries the CoM above
    /// the reach of a contact even when braked by gravity alone: while every contact surface
    /// pushes with no downward component (each cone within the upper half-space, as on flat
    /// ground; flight phases push nothing), `z_i >= z_0 + iΔ v_0z − |g| Δ² i(i+1)/2` (the
    /// semi-implicit update), and each reach cone (2f) bounds
    /// `z_i <= (p_e − o_e)_z + L_e`.
    pub(crate) fn check_initial_motion(&self) -> Result<(), KinoError> {
        let dt = self.grid.dt();
        let v0 = self.initial.linear_momentum.z / self.mass;
        for i in 1..=self.steps {
            let contacts = self.step_contacts(i);
            if contacts.iter().any(|c| !pushes_up_only(c)) {
                return Ok(());
            }
            let n = i as f64;
            let lowest = self.initial.com.z + n * dt * v0 - G * dt * dt * n * (n + 1.0) / 2.0;
            for c in contacts {
                let Some((length, offset)) = c.reach else {
                    continue;
                };
                let excess = lowest - ((c.position - offset).z + length);
                if excess > 0.0 {
                    return Err(KinoError::InitialMotionOutOfReach {
                        effector: self
                            .plan
                            .effector(c.effector)
                            .map_or_else(String::new, |e| e.name().to_owned()),
                        time: self.grid.time(i),
                        excess,
                    });
                }
            }
            // Past the apex of the braked motion the bound only falls.
            if v0 - G * dt * n < 0.0 {
                return Ok(());
            }
        }
        Ok(())
    }

    /// The check of the module docs for the steps `start..=end`, on `surfaces`.
    fn check_run(&self, surfaces: &[Surface], start: usize, end: usize) -> Result<(), KinoError> {
        let dt = self.grid.dt();
        let span = (end - start) as f64;
        let (distance, w) = vertical_distance_to_cones(surfaces)?;
        if distance <= SUPPORT_TOLERANCE {
            return Ok(());
        }
        let v = -w / distance;
        let h = G * distance * dt * dt;
        let (_, hi_start) = self.tube(start, &v);
        let (_, hi_end) = self.tube(end, &v);
        for j in start + 1..end {
            let (lo, _) = self.tube(j, &v);
            let (a, b) = ((j - start) as f64, (end - j) as f64);
            let bound = (b * hi_start + a * hi_end) / span - h * a * b / 2.0;
            if lo > bound {
                return Err(self.unsupported(start, end, G * distance));
            }
        }
        Ok(())
    }

    /// `(lo_i, hi_i)` of step `i` along `v` (infinite without a reach limit).
    fn tube(&self, i: usize, v: &Vector3<f64>) -> (f64, f64) {
        let mut bounds = (f64::NEG_INFINITY, f64::INFINITY);
        for c in self.step_contacts(i) {
            if let Some((length, offset)) = c.reach {
                let centre = v.dot(&(c.position - offset));
                bounds.0 = bounds.0.max(centre - length);
                bounds.1 = bounds.1.min(centre + length);
            }
        }
        bounds
    }

    fn unsupported(&self, start: usize, end: usize, acceleration: f64) -> KinoError {
        let mut names: Vec<String> = Vec::new();
        for i in start..=end {
            for c in self.step_contacts(i) {
                let name = self
                    .plan
                    .effector(c.effector)
                    .map_or_else(String::new, |e| e.name().to_owned());
                if !names.contains(&name) {
                    names.push(name);
                }
            }
        }
        KinoError::UnsupportedStance {
            effectors: names.join(", "),
            start: self.grid.time(start),
            end: self.grid.time(end),
            acceleration,
        }
    }
}

/// Whether every force of `c`'s friction cone has a non-negative vertical component: the
/// normal's angle from the vertical plus the cone's half-angle `atan μ` is at most 90°.
fn pushes_up_only(c: &ActiveContact) -> bool {
    let cos = c.normal().z.clamp(-1.0, 1.0);
    cos.acos() + c.friction.atan() <= std::f64::consts::FRAC_PI_2
}

/// The distinct surfaces of `contacts`, in a canonical order.
fn surfaces_of(contacts: &[ActiveContact]) -> Vec<Surface> {
    let mut out: Vec<Surface> = Vec::new();
    for c in contacts {
        if !out
            .iter()
            .any(|(r, mu)| *r == c.rotation && *mu == c.friction)
        {
            out.push((c.rotation, c.friction));
        }
    }
    out.sort_by(|a, b| {
        a.0.as_slice()
            .iter()
            .chain(std::iter::once(&a.1))
            .partial_cmp(b.0.as_slice().iter().chain(std::iter::once(&b.1)))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}

/// `(dist(ẑ, K), ẑ − Π_K(ẑ))` for the sum `K` of the surfaces' friction cones, a small
/// second-order-cone program: minimize `t` subject to `‖ẑ − Σ_e R_e f_e‖ <= t` and
/// `‖f_e,xy‖ <= μ_e f_e,z` (each `f_e` in its surface frame). An undecided solve counts as
/// supported (distance 0): the check stays a necessary condition.
fn vertical_distance_to_cones(surfaces: &[Surface]) -> Result<(f64, Vector3<f64>), KinoError> {
    let contacts = surfaces;
    let n = 1 + 3 * contacts.len();
    let m = 4 + 3 * contacts.len();
    let (mut rows, mut cols, mut values) = (Vec::new(), Vec::new(), Vec::new());
    let mut add = |r: usize, c: usize, v: f64| {
        rows.push(r);
        cols.push(c);
        values.push(v);
    };
    add(0, 0, -1.0);
    let mut b = vec![0.0; m];
    b[1..4].copy_from_slice(Vector3::z().as_slice());
    let mut cones = vec![SupportedConeT::SecondOrderConeT(4)];
    for (k, c) in contacts.iter().enumerate() {
        let f = 1 + 3 * k;
        for r in 0..3 {
            for j in 0..3 {
                add(1 + r, f + j, c.0[(r, j)]);
            }
        }
        let row = 4 + 3 * k;
        add(row, f + 2, -c.1);
        add(row + 1, f, -1.0);
        add(row + 2, f + 1, -1.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let a = CscMatrix::new_from_triplets(m, n, rows, cols, values);
    let p = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    q[0] = 1.0;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .map_err(solver_error)?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(solver_error)?;
    solver.solve();
    let x = &solver.solution.x;
    let solved = matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    );
    if !solved || x.len() != n || !x.iter().all(|v| v.is_finite()) {
        return Ok((0.0, Vector3::zeros()));
    }
    let mut w = Vector3::z();
    for (k, c) in contacts.iter().enumerate() {
        w -= c.0 * Vector3::new(x[1 + 3 * k], x[2 + 3 * k], x[3 + 3 * k]);
    }
    Ok((w.norm(), w))
}

fn solver_error(e: impl std::fmt::Display) -> KinoError {
    KinoError::Solver {
        message: e.to_string(),
    }
}
