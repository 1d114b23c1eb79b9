//! Assembly of the conic subproblem `min ½ yᵀPy + qᵀy  s.t.  A y + s = b, s ∈ K` around a
//! linearization point `ȳ` (scaled variables, see [`crate::layout`]).
//!
//! Dynamics rows of step `i >= 1` (`g = 9.81`, `ĝ = (0, 0, −9.81)`, contacts `e` of step `i`,
//! `v_i = (x_i − x_{i−1})/Δ`, `c_e` the constant part of the lever arm
//! `r_e = c_e + R_e[:, x,y] z_e − x_i`):
//!
//! ```text
//! v_i − v_{i−1} − Δ g Σ_e F̂_e                                   = Δ ĝ
//! k̂_i − k̂_{i−1} − Δ g Σ_e ( [r̄_e]ₓ F̂_e − [F̄_e]ₓ R_xy z_e + [F̄_e]ₓ x_i + n_e τ̂_e )
//!                                                               = Δ g Σ_e (c_e − r̄_e) × F̄_e
//! ```
//!
//! The second is the first-order expansion of `r × F` around `(r̄, F̄)`:
//! `r × F = r̄ × F + r × F̄ − r̄ × F̄ + (r − r̄) × (F − F̄)`, the last term dropped. Terms of the
//! initial state (a constant) move to `b`.

use nalgebra::{Matrix3, Vector3};

use crate::layout::{Layout, NONE};
use crate::problem::{G, Problem};
use crate::sparse::Emit;
use centroidal_dynamics::CentroidalState;

/// `[a]ₓ`, with `[a]ₓ b = a × b`.
fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Off-diagonal positions of a 3×3 skew matrix (its diagonal is structurally zero).
const OFF_DIAGONAL: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];

pub(crate) fn v3(y: &[f64], at: usize) -> Vector3<f64> {
    match y.get(at..at + 3) {
        Some(s) => Vector3::new(s[0], s[1], s[2]),
        None => Vector3::zeros(),
    }
}

/// An affine expression `Σ c_j y_j + constant` of at most three variables. Which variables
/// appear depends on the structure only (never on values).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Expr {
    vars: [(usize, f64); 3],
    len: usize,
    constant: f64,
}

impl Expr {
    fn constant(c: f64) -> Self {
        Self {
            vars: [(0, 0.0); 3],
            len: 0,
            constant: c,
        }
    }

    fn var(index: usize, coeff: f64) -> Self {
        let mut e = Self::constant(0.0);
        e.vars[0] = (index, coeff);
        e.len = 1;
        e
    }

    fn scaled(mut self, s: f64) -> Self {
        for v in &mut self.vars[..self.len] {
            v.1 *= s;
        }
        self.constant *= s;
        self
    }

    /// `self + s·other` (variables merged by index).
    fn plus(mut self, other: &Self, s: f64) -> Self {
        for &(index, c) in &other.vars[..other.len] {
            match self.vars[..self.len].iter_mut().find(|v| v.0 == index) {
                Some(v) => v.1 += s * c,
                None if self.len < 3 => {
                    self.vars[self.len] = (index, s * c);
                    self.len += 1;
                }
                // Never reached: the expressions built here have at most three variables.
                None => {}
            }
        }
        self.constant += s * other.constant;
        self
    }

    pub fn terms(&self) -> &[(usize, f64)] {
        &self.vars[..self.len]
    }

    /// Its value at the point `y`.
    pub fn value(&self, y: &[f64]) -> f64 {
        self.terms()
            .iter()
            .map(|&(j, c)| c * y.get(j).copied().unwrap_or(0.0))
            .sum::<f64>()
            + self.constant
    }
}

/// Component `a` of the CoM `x_i` (problem coordinates; a constant at step 0).
pub(crate) fn com(p: &Problem, l: &Layout, i: usize, a: usize) -> Expr {
    match l.state.get(i) {
        Some(&s) if s != NONE => Expr::var(s + a, 1.0),
        _ => Expr::constant(p.initial.com[a]),
    }
}

/// Component `a` of `k̂_i` (a constant at step 0).
pub(crate) fn amom(p: &Problem, l: &Layout, i: usize, a: usize) -> Expr {
    match l.state.get(i) {
        Some(&s) if s != NONE => Expr::var(s + 3 + a, 1.0),
        _ => Expr::constant(p.initial.angular_momentum[a] / p.mass),
    }
}

/// Component `a` of the CoM velocity `v_i = (x_i − x_{i−1})/Δ` (`v_0` from the initial state).
pub(crate) fn vel(p: &Problem, l: &Layout, i: usize, a: usize) -> Expr {
    if i == 0 {
        return Expr::constant(p.initial.linear_momentum[a] / p.mass);
    }
    com(p, l, i, a)
        .plus(&com(p, l, i - 1, a), -1.0)
        .scaled(1.0 / p.grid.dt())
}

/// The lever arm `r̄ = c + R_xy z̄ − x̄` of contact `k` at step `i`, from the point `y`.
pub(crate) fn lever_arm(p: &Problem, l: &Layout, y: &[f64], i: usize, k: usize) -> Vector3<f64> {
    let c = &p.contacts[k];
    let mut r = c.lever_origin() - v3(y, l.state[i]);
    if let Some(z) = l.vars[k].cop {
        r += c.cop_offset(&nalgebra::Vector2::new(y[z], y[z + 1]));
    }
    r
}

/// Emits the entries of `A` around the linearization point `lin`.
pub(crate) fn emit_a<E: Emit>(p: &Problem, l: &Layout, lin: &[f64], e: &mut E) {
    let dg = p.grid.dt() * G;
    for i in 1..=p.steps {
        let r0 = 6 * (i - 1);
        let s = l.state[i];
        for a in 0..3 {
            let dv = vel(p, l, i, a).plus(&vel(p, l, i - 1, a), -1.0);
            for &(j, c) in dv.terms() {
                e.add(r0 + a, j, c);
            }
            for &(j, c) in amom(p, l, i, a).plus(&amom(p, l, i - 1, a), -1.0).terms() {
                e.add(r0 + 3 + a, j, c);
            }
        }
        for k in p.offsets[i]..p.offsets[i + 1] {
            let c = &p.contacts[k];
            let vars = &l.vars[k];
            let f = vars.force;
            let fbar = v3(lin, f);
            let rbar = lever_arm(p, l, lin, i, k);
            let sr = skew(&rbar);
            let sf = skew(&fbar);
            for a in 0..3 {
                e.add(r0 + a, f + a, -dg);
            }
            for &(a, b) in &OFF_DIAGONAL {
                e.add(r0 + 3 + a, f + b, -dg * sr[(a, b)]);
                e.add(r0 + 3 + a, s + b, -dg * sf[(a, b)]);
            }
            if let Some(z) = vars.cop {
                let rxy = c.rotation.fixed_columns::<2>(0);
                let m = sf * rxy;
                for a in 0..3 {
                    for b in 0..2 {
                        e.add(r0 + 3 + a, z + b, dg * m[(a, b)]);
                    }
                }
            }
            if let Some(t) = vars.torque {
                let n = c.normal();
                for a in 0..3 {
                    e.add(r0 + 3 + a, t, -dg * n[a]);
                }
            }
        }
    }
    for (k, c) in p.contacts.iter().enumerate() {
        let vars = &l.vars[k];
        let f = vars.force;
        let fr = vars.friction_rows;
        let n = c.normal();
        for b in 0..3 {
            e.add(fr, f + b, -c.friction * n[b]);
            e.add(fr + 1, f + b, -c.rotation[(b, 0)]);
            e.add(fr + 2, f + b, -c.rotation[(b, 1)]);
        }
        if let (Some(z), Some(cr)) = (vars.cop, vars.cop_rows) {
            e.add(cr, z, 1.0);
            e.add(cr + 1, z + 1, 1.0);
            e.add(cr + 2, z, -1.0);
            e.add(cr + 3, z + 1, -1.0);
        }
        if let (Some(t), Some(tr)) = (vars.torque, vars.torque_rows) {
            e.add(tr, t, 1.0);
            e.add(tr + 1, t, -1.0);
        }
    }
    for i in 1..=p.steps {
        let s = l.state[i];
        for k in p.offsets[i]..p.offsets[i + 1] {
            if let Some(rr) = l.vars[k].reach_rows {
                for a in 0..3 {
                    e.add(rr + 1 + a, s + a, 1.0);
                }
            }
        }
    }
}

/// Fills `b` around the linearization point `lin`.
pub(crate) fn fill_b(p: &Problem, l: &Layout, lin: &[f64], b: &mut [f64]) {
    b.fill(0.0);
    let dt = p.grid.dt();
    let dg = dt * G;
    let gravity = p.gravity();
    for i in 1..=p.steps {
        let r0 = 6 * (i - 1);
        let mut kb = Vector3::zeros();
        for k in p.offsets[i]..p.offsets[i + 1] {
            let fbar = v3(lin, l.vars[k].force);
            let rbar = lever_arm(p, l, lin, i, k);
            kb += (p.contacts[k].lever_origin() - rbar).cross(&fbar);
        }
        for a in 0..3 {
            let dv = vel(p, l, i, a).plus(&vel(p, l, i - 1, a), -1.0);
            let dk = amom(p, l, i, a).plus(&amom(p, l, i - 1, a), -1.0);
            b[r0 + a] = dt * gravity[a] - dv.constant;
            b[r0 + 3 + a] = dg * kb[a] - dk.constant;
        }
    }
    let force_scale = p.mass * G;
    for (k, c) in p.contacts.iter().enumerate() {
        let vars = &l.vars[k];
        if let Some(cr) = vars.cop_rows {
            b[cr] = c.cop.max().x;
            b[cr + 1] = c.cop.max().y;
            b[cr + 2] = -c.cop.min().x;
            b[cr + 3] = -c.cop.min().y;
        }
        if let Some(tr) = vars.torque_rows {
            b[tr] = p.yaw_torque_limit / force_scale;
            b[tr + 1] = p.yaw_torque_limit / force_scale;
        }
        if let (Some(rr), Some((length, offset))) = (vars.reach_rows, c.reach) {
            b[rr] = length;
            let centre = c.position - offset;
            for a in 0..3 {
                b[rr + 1 + a] = centre[a];
            }
        }
    }
}

/// A cost term `w (e(y) − target)²` of an affine expression `e`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Term {
    pub expr: Expr,
    pub weight: f64,
    pub target: f64,
}

/// What changes the cost between subproblems.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CostInputs<'a> {
    /// Proximal weight `ρ` on `‖x_t − x̄_t‖²` (and on the free CoPs).
    pub rho: f64,
    /// The linearization point `ȳ`.
    pub center: &'a [f64],
    /// The kinematics' achieved states (world axes, one per sample) on consensus passes.
    pub tracking: Option<&'a [CentroidalState]>,
}

/// Calls `f` with every cost term, in an order that depends on the structure only (weights
/// that are zero still emit their terms, so the pattern of `P` never changes).
pub(crate) fn for_each_term(
    p: &Problem,
    l: &Layout,
    inputs: &CostInputs<'_>,
    mut f: impl FnMut(Term),
) {
    let mut term = |expr: Expr, weight: f64, target: f64| {
        f(Term {
            expr,
            weight,
            target,
        });
    };
    state_terms(p, l, inputs, &mut term);
    force_terms(p, l, &mut term);
    cop_and_torque_terms(p, l, inputs, &mut term);
    force_rate_terms(p, l, &mut term);
    via_point_terms(p, l, &mut term);
}

/// The terms of the CoM and the momenta at every step: consensus tracking, the proximal term,
/// the running momenta, their rates, and the final terms at step `N`.
fn state_terms(
    p: &Problem,
    l: &Layout,
    inputs: &CostInputs<'_>,
    term: &mut impl FnMut(Expr, f64, f64),
) {
    let w = &p.weights;
    let m = p.mass;
    let m2 = m * m;
    let dt2 = p.grid.dt() * p.grid.dt();
    let zero = Vector3::zeros();
    let (wx_track, wl_track, wk_track) = if inputs.tracking.is_some() {
        (
            w.com_tracking,
            w.linear_momentum_tracking,
            w.angular_momentum_tracking,
        )
    } else {
        (zero, zero, zero)
    };
    for i in 1..=p.steps {
        let s = l.state[i];
        let target = inputs.tracking.and_then(|t| t.get(i));
        let x_ref = target.map_or(zero, |t| t.com - p.origin);
        let v_ref = target.map_or(zero, |t| t.linear_momentum / m);
        let first_pass_k = Vector3::new(0.0, 0.0, p.yaw_momentum[i] / m);
        let k_ref = target.map_or(first_pass_k, |t| t.angular_momentum / m);
        let xbar = v3(inputs.center, s);
        let last = i == p.steps;
        for a in 0..3 {
            let x = com(p, l, i, a);
            let v = vel(p, l, i, a);
            let k = amom(p, l, i, a);
            term(x, wx_track[a], x_ref[a]);
            term(x, inputs.rho, xbar[a]);
            term(v, m2 * (w.linear_momentum[a] + wl_track[a]), v_ref[a]);
            term(k, m2 * (w.angular_momentum[a] + wk_track[a]), k_ref[a]);
            let dv = v.plus(&vel(p, l, i - 1, a), -1.0);
            let dk = k.plus(&amom(p, l, i - 1, a), -1.0);
            term(dv, m2 * w.linear_momentum_rate[a] / dt2, 0.0);
            term(dk, m2 * w.angular_momentum_rate[a] / dt2, 0.0);
            if last {
                term(x, w.com_final[a], p.goal[a]);
                term(v, m2 * w.linear_momentum_final[a], 0.0);
                term(k, m2 * w.angular_momentum_final[a], 0.0);
            }
        }
    }
}

/// Each contact force towards an equal share of the weight: no pull on the total force, so
/// standing still is exactly static.
fn force_terms(p: &Problem, l: &Layout, term: &mut impl FnMut(Expr, f64, f64)) {
    let fs2 = (p.mass * G) * (p.mass * G);
    for i in 1..=p.steps {
        let share = 1.0 / (p.offsets[i + 1] - p.offsets[i]).max(1) as f64;
        for vars in &l.vars[p.offsets[i]..p.offsets[i + 1]] {
            for a in 0..3 {
                let target = if a == 2 { share } else { 0.0 };
                term(
                    Expr::var(vars.force + a, 1.0),
                    fs2 * p.weights.force,
                    target,
                );
            }
        }
    }
}

/// The free CoPs (their weight and the proximal term) and the yaw torques.
fn cop_and_torque_terms(
    p: &Problem,
    l: &Layout,
    inputs: &CostInputs<'_>,
    term: &mut impl FnMut(Expr, f64, f64),
) {
    let w = &p.weights;
    let fs2 = (p.mass * G) * (p.mass * G);
    for vars in &l.vars {
        if let Some(z) = vars.cop {
            for a in 0..2 {
                let center = inputs.center.get(z + a).copied().unwrap_or(0.0);
                term(Expr::var(z + a, 1.0), w.cop, 0.0);
                term(Expr::var(z + a, 1.0), inputs.rho, center);
            }
        }
        if let Some(t) = vars.torque {
            term(Expr::var(t, 1.0), fs2 * w.yaw_torque, 0.0);
        }
    }
}

/// Each effector's force change per step (zero force out of contact), from step 2: step 0's
/// forces are not variables (see `crate::layout`). None when the weight is zero on every axis.
fn force_rate_terms(p: &Problem, l: &Layout, term: &mut impl FnMut(Expr, f64, f64)) {
    let w = &p.weights;
    let fs2 = (p.mass * G) * (p.mass * G);
    let force_rate = w.force_rate.iter().any(|&v| v > 0.0);
    for i in (2..=p.steps).filter(|_| force_rate) {
        for e in 0..l.effectors {
            let cur = l.contact_of(i, e).map(|k| l.vars[k].force);
            let before = l.contact_of(i - 1, e).map(|k| l.vars[k].force);
            for ax in 0..3 {
                let at =
                    |f: Option<usize>| f.map_or(Expr::constant(0.0), |f| Expr::var(f + ax, 1.0));
                if cur.is_some() || before.is_some() {
                    term(at(cur).plus(&at(before), -1.0), fs2 * w.force_rate[ax], 0.0);
                }
            }
        }
    }
}

/// The CoM via points (a via point at step 0 is the given initial CoM, a constant).
fn via_point_terms(p: &Problem, l: &Layout, term: &mut impl FnMut(Expr, f64, f64)) {
    for via in p.via.iter().filter(|v| v.step > 0) {
        for a in 0..3 {
            term(com(p, l, via.step, a), via.weight[a], via.com[a]);
        }
    }
}

/// Emits the upper triangle of `P` (`½ yᵀPy` carries `2w cᵢcⱼ` for each pair of a term).
pub(crate) fn emit_p<E: Emit>(p: &Problem, l: &Layout, inputs: &CostInputs<'_>, e: &mut E) {
    for_each_term(p, l, inputs, |t| {
        let terms = t.expr.terms();
        for (u, &(a, ca)) in terms.iter().enumerate() {
            for &(b, cb) in &terms[u..] {
                // Off-diagonal pairs appear once in the upper triangle, with the full 2w·ca·cb.
                e.add(a.min(b), a.max(b), 2.0 * t.weight * ca * cb);
            }
        }
    });
}

/// Fills the linear cost `q`: `2w (constant − target) cᵢ` for each variable of a term.
pub(crate) fn fill_q(p: &Problem, l: &Layout, inputs: &CostInputs<'_>, q: &mut [f64]) {
    q.fill(0.0);
    for_each_term(p, l, inputs, |t| {
        let g = 2.0 * t.weight * (t.expr.constant - t.target);
        for &(a, ca) in t.expr.terms() {
            if let Some(qa) = q.get_mut(a) {
                *qa += g * ca;
            }
        }
    });
}
