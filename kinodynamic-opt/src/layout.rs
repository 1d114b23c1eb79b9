//! The layout of the conic problem: where each decision variable and each constraint row is.
//!
//! Variables, in step order (banded for the solver's sparse factorization), for `i = 1..=N`:
//! `x_i` (m) and `k̂_i = k_i / m` (m²/s); then for each contact active at step `i`:
//! `F̂ = F / (m g)`, the CoP `z` (m) if its box is not a point, `τ̂ = τ / (m g)` (m) if the yaw
//! torque limit is positive. Effectors not in contact have no variable.
//!
//! The CoM velocity is not a variable: the semi-implicit update `x_i = x_{i−1} + Δ l_i / m`
//! defines it, `v_i = l_i / m = (x_i − x_{i−1}) / Δ` (with `x_{−1} = x_0 − Δ v_0` from the
//! initial momentum), so the CoM update holds exactly and every linear-momentum term is a
//! finite difference of CoM positions. This removes six of the ~38 rows and columns of the
//! solver's system per step.
//!
//! Sample 0 is the given initial state, a constant. Its contact forces (row 0 of
//! [`centroidal_dynamics::ContactForces`], which drives no transition) are not decision
//! variables either: the output carries the static equilibrium of the initial state there
//! (see [`crate::start`]).
//!
//! Rows (`A y + s = b`, `s ∈ K`): the `6N` dynamics equalities (zero cone), the CoP and torque
//! bounds (non-negative cone), one friction cone `SOC(3)` per contact, and one reach cone
//! `SOC(4)` per contact of the *reach set* (see [`crate::dynamics`]: the reach cones are
//! generated where the solution comes near its limit).

use clarabel::solver::SupportedConeT;

use crate::problem::Problem;

/// Unused index marker (sample 0 has no state variables).
pub(crate) const NONE: usize = usize::MAX;

/// The variable indices of one active contact.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactVars {
    /// First of the three force components `F̂`.
    pub force: usize,
    /// First of the two CoP components, if the CoP is free.
    pub cop: Option<usize>,
    /// The yaw torque, if free.
    pub torque: Option<usize>,
    /// First row of the CoP bounds (4 rows: `z ≤ max`, `−z ≤ −min`), if the CoP is free.
    pub cop_rows: Option<usize>,
    /// First row of the torque bounds (2 rows), if the torque is free.
    pub torque_rows: Option<usize>,
    /// First row of the friction cone.
    pub friction_rows: usize,
    /// First row of the reach cone, if in the reach set.
    pub reach_rows: Option<usize>,
}

/// Where everything is.
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    /// Number of variables.
    pub n: usize,
    /// Number of rows.
    pub m: usize,
    /// Index of `x_i` per step (`k̂_i` at +3); [`NONE`] at step 0.
    pub state: Vec<usize>,
    /// Per contact of [`Problem::contacts`].
    pub vars: Vec<ContactVars>,
    /// Per step and effector (`i * n_effectors + e`), the contact index, if in contact.
    pub active: Vec<Option<usize>>,
    /// Number of effectors.
    pub effectors: usize,
    /// The cones, in row order.
    pub cones: Vec<SupportedConeT<f64>>,
}

impl Layout {
    /// The layout with the reach cones of the contacts `k` with `reach_set[k]` (and a limit).
    pub fn new(p: &Problem, reach_set: &[bool]) -> Self {
        let (n, state, mut vars) = variables(p);
        let (m, cones) = rows(p, reach_set, &mut vars);
        Self {
            n,
            m,
            state,
            vars,
            active: active_contacts(p),
            effectors: p.plan.len(),
            cones,
        }
    }

    /// The contact index of effector `e` at step `i`, if in contact.
    pub fn contact_of(&self, i: usize, e: usize) -> Option<usize> {
        self.active.get(i * self.effectors + e).copied().flatten()
    }
}

/// The variables in step order: the number of variables, the index of `x_i` per step
/// ([`NONE`] at step 0) and the variables of each contact (their rows still unset).
fn variables(p: &Problem) -> (usize, Vec<usize>, Vec<ContactVars>) {
    let torque_free = p.torque_free();
    let mut n = 0;
    let mut state = vec![NONE; p.steps + 1];
    let mut vars = Vec::with_capacity(p.contacts.len());
    for (i, s) in state.iter_mut().enumerate() {
        if i > 0 {
            *s = n;
            n += 6;
        }
        for c in p.step_contacts(i) {
            let force = n;
            n += 3;
            let cop = c.cop_free.then(|| {
                n += 2;
                n - 2
            });
            let torque = torque_free.then(|| {
                n += 1;
                n - 1
            });
            vars.push(ContactVars {
                force,
                cop,
                torque,
                cop_rows: None,
                torque_rows: None,
                friction_rows: 0,
                reach_rows: None,
            });
        }
    }
    (n, state, vars)
}

/// The rows: the dynamics equalities, then the CoP and torque bounds, then the friction
/// cones, then the reach cones of the reach set. Sets each contact's rows; returns the number
/// of rows and the cones in row order.
fn rows(
    p: &Problem,
    reach_set: &[bool],
    vars: &mut [ContactVars],
) -> (usize, Vec<SupportedConeT<f64>>) {
    let eq = 6 * p.steps;
    let mut m = eq;
    for v in vars.iter_mut() {
        if v.cop.is_some() {
            v.cop_rows = Some(m);
            m += 4;
        }
        if v.torque.is_some() {
            v.torque_rows = Some(m);
            m += 2;
        }
    }
    let nonneg = m - eq;
    for v in vars.iter_mut() {
        v.friction_rows = m;
        m += 3;
    }
    for (k, v) in vars.iter_mut().enumerate() {
        if p.contacts[k].reach.is_some() && reach_set.get(k).copied().unwrap_or(false) {
            v.reach_rows = Some(m);
            m += 4;
        }
    }
    let mut cones = Vec::new();
    if eq > 0 {
        cones.push(SupportedConeT::ZeroConeT(eq));
    }
    if nonneg > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(nonneg));
    }
    cones.extend(vars.iter().map(|_| SupportedConeT::SecondOrderConeT(3)));
    cones.extend(
        vars.iter()
            .filter(|v| v.reach_rows.is_some())
            .map(|_| SupportedConeT::SecondOrderConeT(4)),
    );
    (m, cones)
}

/// Per step and effector (`i * n_effectors + e`), the contact index, if in contact.
fn active_contacts(p: &Problem) -> Vec<Option<usize>> {
    let effectors = p.plan.len();
    let mut active = vec![None; (p.steps + 1) * effectors];
    for i in 0..=p.steps {
        for k in p.offsets[i]..p.offsets[i + 1] {
            active[i * effectors + p.contacts[k].effector] = Some(k);
        }
    }
    active
}
