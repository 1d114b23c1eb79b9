//! Iterates in the solver's scaled variables: the initial guess, the exact dynamics residual
//! (cross products evaluated exactly), and the conversion to a [`CentroidalTrajectory`].

use centroidal_dynamics::validate::check_dimension;
use centroidal_dynamics::{
    AppliedForce, CentroidalState, CentroidalTrajectory, ContactForce, ContactForces,
    contact_wrench,
};
use nalgebra::{Vector2, Vector3};

use crate::KinoError;
use crate::assemble::{CostInputs, for_each_term, lever_arm, v3};
use crate::layout::{Layout, NONE};
use crate::problem::{G, Problem};

/// The state of sample `i` in problem coordinates and scaled units `(x, v, k̂)`, with
/// `v_i = (x_i − x_{i−1})/Δ`.
fn state(
    p: &Problem,
    l: &Layout,
    y: &[f64],
    i: usize,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let m = p.mass;
    let at = |i: usize| match l.state.get(i) {
        Some(&s) if s != NONE => (v3(y, s), v3(y, s + 3)),
        _ => (p.initial.com, p.initial.angular_momentum / m),
    };
    let (x, k) = at(i);
    let v = if i == 0 {
        p.initial.linear_momentum / m
    } else {
        (x - at(i - 1).0) / p.grid.dt()
    };
    (x, v, k)
}

/// The initial guess: the CoM's horizontal position piecewise linear from the initial CoM
/// through the via points to the goal, its height linear from the initial to the goal height
/// plus a ballistic arc over each flight phase; zero angular momentum; gravity shared evenly by
/// the contacts (vertical forces), CoPs at the box centres, zero torques.
pub(crate) fn initial_guess(p: &Problem, l: &Layout) -> Vec<f64> {
    let mut y = vec![0.0; l.n];
    let mut knots: Vec<(usize, Vector3<f64>)> = Vec::with_capacity(p.via.len() + 2);
    knots.push((0, p.initial.com));
    let mut via = p.via.clone();
    via.sort_by_key(|v| v.step);
    knots.extend(
        via.iter()
            .filter(|v| v.step > 0 && v.step < p.steps)
            .map(|v| (v.step, v.com)),
    );
    knots.push((p.steps, p.goal));
    let com_at = |i: usize| {
        let k = knots
            .partition_point(|(s, _)| *s <= i)
            .clamp(1, knots.len() - 1);
        let (s0, x0) = knots[k - 1];
        let (s1, x1) = knots[k];
        if s1 > s0 {
            x0 + (x1 - x0) * ((i - s0) as f64 / (s1 - s0) as f64)
        } else {
            x1
        }
    };
    // Height: from the initial to the goal height, plus a ballistic arc over each flight phase
    // (a run of steps without contact, between the contact steps a and b):
    // ½ g (t − t_a)(t_b − t), which peaks g T²/8 above the chord.
    let z0 = p.initial.com.z;
    let zn = p.goal.z;
    let mut bump = vec![0.0; p.steps + 1];
    let in_flight = |i: usize| i > 0 && p.offsets[i] == p.offsets[i + 1];
    let mut i = 1;
    while i <= p.steps {
        if in_flight(i) {
            let a = i - 1;
            let mut b = i;
            while b <= p.steps && in_flight(b) {
                b += 1;
            }
            let dt = p.grid.dt();
            for (j, z) in bump.iter_mut().enumerate().take(b.min(p.steps + 1)).skip(i) {
                *z = 0.5 * G * (j - a) as f64 * dt * (b - j) as f64 * dt;
            }
            i = b;
        } else {
            i += 1;
        }
    }
    for (i, arc) in bump.iter().enumerate().skip(1) {
        let s = l.state[i];
        let mut x = com_at(i);
        x.z = z0 + (zn - z0) * (i as f64 / p.steps as f64) + arc;
        y[s..s + 3].copy_from_slice(x.as_slice());
    }
    for i in 0..=p.steps {
        let cs = p.offsets[i]..p.offsets[i + 1];
        let share = 1.0 / cs.len().max(1) as f64;
        for k in cs {
            let vars = &l.vars[k];
            y[vars.force + 2] = share;
            if let Some(z) = vars.cop {
                let c = &p.contacts[k].cop;
                let mid = (c.min() + c.max()) * 0.5;
                y[z] = mid.x;
                y[z + 1] = mid.y;
            }
        }
    }
    y
}

/// The objective of eq. (2a) at `y` (SI): every cost term of [`for_each_term`], with the
/// consensus terms towards `tracking` if given, the proximal term excluded (its weight zero).
/// It is the objective of the non-convex problem where `y` meets the exact dynamics.
pub(crate) fn objective(
    p: &Problem,
    l: &Layout,
    y: &[f64],
    tracking: Option<&[CentroidalState]>,
) -> f64 {
    let inputs = CostInputs {
        rho: 0.0,
        center: y,
        tracking,
    };
    let mut sum = 0.0;
    for_each_term(p, l, &inputs, |t| {
        let r = t.expr.value(y) - t.target;
        sum += t.weight * r * r;
    });
    sum
}

/// The largest exact dynamics residual of `y` (SI max-norm, mixed units: m for the CoM,
/// kg·m/s and kg·m²/s for the momenta), the cross products evaluated exactly.
pub(crate) fn dynamics_residual(p: &Problem, l: &Layout, y: &[f64]) -> f64 {
    let dt = p.grid.dt();
    let m = p.mass;
    let gravity = p.gravity();
    let mut worst = 0.0_f64;
    for i in 1..=p.steps {
        let (x, v, k) = state(p, l, y, i);
        let (xp, vp, kp) = state(p, l, y, i - 1);
        let mut sum_f = Vector3::zeros();
        let mut sum_m = Vector3::zeros();
        for c in p.offsets[i]..p.offsets[i + 1] {
            let vars = &l.vars[c];
            let f = v3(y, vars.force);
            sum_f += f;
            sum_m += lever_arm(p, l, y, i, c).cross(&f);
            if let Some(t) = vars.torque {
                sum_m += p.contacts[c].normal() * y[t];
            }
        }
        let rx = x - xp - dt * v;
        let rv = (v - vp - dt * (gravity + G * sum_f)) * m;
        let rk = (k - kp - dt * G * sum_m) * m;
        let r = rx.amax().max(rv.amax()).max(rk.amax());
        // NaN propagates as the worst value.
        if r.is_nan() || worst.is_nan() {
            worst = f64::NAN;
        } else {
            worst = worst.max(r);
        }
    }
    worst
}

/// The centroidal trajectory of `y` in world coordinates and SI units, with its contact forces
/// and, at each sample, the contact wrench sum about the CoM (gravity excluded).
pub(crate) fn to_trajectory(
    p: &Problem,
    l: &Layout,
    y: &[f64],
) -> Result<CentroidalTrajectory, KinoError> {
    let m = p.mass;
    let fs = m * G;
    let names: Vec<String> = p.plan.names().map(str::to_owned).collect();
    let mut states = Vec::with_capacity(p.steps + 1);
    let mut wrenches = Vec::with_capacity(p.steps + 1);
    let mut rows = Vec::with_capacity(p.steps + 1);
    for i in 0..=p.steps {
        let (x, v, k) = state(p, l, y, i);
        let com = x + p.origin;
        states.push(CentroidalState {
            com,
            linear_momentum: v * m,
            angular_momentum: k * m,
        });
        let mut row: Vec<Option<ContactForce>> = vec![None; names.len()];
        let mut applied: Vec<AppliedForce> = Vec::with_capacity(4);
        let t = p.grid.time(i);
        let force_of = |c: usize| {
            let contact = &p.contacts[c];
            let vars = &l.vars[c];
            let cop = match vars.cop {
                Some(z) => Vector2::new(y[z], y[z + 1]),
                None => contact.cop.min(),
            };
            ContactForce {
                force: v3(y, vars.force) * fs,
                cop,
                torque: vars.torque.map_or(0.0, |t| y[t] * fs),
            }
        };
        if i == 0 {
            // Sample 0's forces: the static equilibrium of the initial state (`crate::start`).
            for (contact, &force) in p.start_contacts.iter().zip(&p.start_forces) {
                let e = contact.effector;
                row[e] = Some(force);
                if let Some(phase) = p.plan.active_phase(e, t) {
                    applied.push(AppliedForce::at(phase, force));
                }
            }
        }
        for c in p.offsets[i]..p.offsets[i + 1] {
            let e = p.contacts[c].effector;
            let force = force_of(c);
            row[e] = Some(force);
            if let Some(phase) = p.plan.active_phase(e, t) {
                applied.push(AppliedForce::at(phase, force));
            }
        }
        wrenches.push(contact_wrench(&com, applied.iter().copied()));
        rows.push(row);
    }
    let forces = ContactForces::new(names, rows)?;
    Ok(CentroidalTrajectory::new(
        p.grid.t0(),
        p.grid.dt(),
        states,
        wrenches,
        Some(forces),
    )?)
}

/// The iterate of `plan` (world coordinates, SI, with contact forces), a guess to linearize
/// the first subproblem around: the default guess ([`initial_guess`]) with the CoM, the
/// angular momentum and each contact's force, CoP and torque replaced by the plan's: a plan
/// continued from a later start (a replan after a push, over the rest of the same horizon)
/// starts from the plan it continues instead of the heuristic guess. `plan` must be on the
/// problem's grid (its `t0`, `dt` and `N + 1` samples) with a force row of every effector of
/// the contact plan in its order; an effector in contact with no force in the row keeps the
/// default guess.
pub(crate) fn guess_from(
    p: &Problem,
    l: &Layout,
    plan: &CentroidalTrajectory,
) -> Result<Vec<f64>, KinoError> {
    let grid = p.grid;
    let tol = 1e-9 * grid.dt().max(1.0);
    if (plan.t0() - grid.t0()).abs() > tol || (plan.dt() - grid.dt()).abs() > tol {
        return Err(KinoError::OutOfRange {
            what: "warm start's grid start".to_owned(),
            value: plan.t0(),
            valid: format!("the problem's grid: t0 {} s, dt {} s", grid.t0(), grid.dt()),
        });
    }
    check_dimension("warm start's samples", p.steps + 1, plan.len())?;
    let Some(forces) = plan.forces() else {
        return Err(KinoError::DimensionMismatch {
            what: "warm start's contact force rows".to_owned(),
            expected: p.steps + 1,
            actual: 0,
        });
    };
    let names: Vec<&str> = p.plan.names().collect();
    if forces
        .effectors()
        .iter()
        .map(String::as_str)
        .ne(names.iter().copied())
    {
        return Err(KinoError::UnknownName {
            kind: "warm start's effectors".to_owned(),
            name: forces.effectors().join(", "),
        });
    }
    let mut y = initial_guess(p, l);
    let m = p.mass;
    let fs = m * G;
    for (i, s) in plan.states().iter().enumerate().skip(1) {
        let at = l.state[i];
        y[at..at + 3].copy_from_slice((s.com - p.origin).as_slice());
        y[at + 3..at + 6].copy_from_slice((s.angular_momentum / m).as_slice());
    }
    for i in 0..=p.steps {
        for c in p.offsets[i]..p.offsets[i + 1] {
            let Some(force) = forces.get(i, p.contacts[c].effector) else {
                continue;
            };
            let vars = &l.vars[c];
            y[vars.force..vars.force + 3].copy_from_slice((force.force / fs).as_slice());
            if let Some(z) = vars.cop {
                y[z] = force.cop.x;
                y[z + 1] = force.cop.y;
            }
            if let Some(t) = vars.torque {
                y[t] = force.torque / fs;
            }
        }
    }
    Ok(y)
}
