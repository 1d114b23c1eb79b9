//! The default backend: articulated-body forward dynamics and a velocity-level contact impulse
//! solver, in pure Rust. The model, its equations and the reasons for the choices are in the crate
//! docs ([`crate`]); the parameters are the fields of [`RustSettings`].

use nalgebra::{Matrix6xX, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use solo12_model::{
    Data, FrameId, JointKind, Model, ReferenceFrame, Solo12, aba, crba, forward_kinematics,
    integrate,
};

use crate::error::Error;
use crate::simulator::{
    BaseWrench, FootContact, Simulator, StepStatus, TorqueClamp, check_state, check_torques,
    clamp_torques,
};

/// Parameters of the pure-Rust backend. Plain data; checked by [`RustSim::new`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RustSettings {
    /// Control period (s), the time one `step` advances. Default 1e-3 (1 kHz).
    pub period: f64,
    /// Sub-steps per control period. Default 1: the impulse solver is stable at 1 ms; more
    /// sub-steps shrink the first-order integration error proportionally (free-flight drift of
    /// energy and momenta, see `tests/free_flight.rs`) at proportional cost.
    pub substeps: usize,
    /// Coulomb friction coefficient μ (isotropic cone ‖F_t‖ ≤ μ F_n). Default 0.8, in the 0.5–1
    /// range used for Solo12 in simulation; the planners assume a smaller μ (0.2–0.6).
    pub friction: f64,
    /// Baumgarte factor β ∈ (0, 1]: a penetration `d` is removed at the rate `β d / h` per
    /// sub-step. Default 0.2: penetration decays by 20 % per sub-step without adding visible
    /// energy; 1 removes it in one sub-step but makes resting contact jitter.
    pub baumgarte: f64,
    /// Contacts whose gap is below this margin (m) enter the solver (speculative contacts: a foot
    /// still above the ground only receives the impulse that keeps it from crossing the plane
    /// within the sub-step). Default 0.01 m, enough for approach speeds below margin / h = 10 m/s.
    pub contact_margin: f64,
    /// Iteration cap of the projected Gauss-Seidel contact solver. Default 200.
    pub max_iterations: usize,
    /// Convergence threshold of the contact solver: the largest impulse change in a sweep,
    /// relative to the robot's weight impulse m g h. Default 1e-9.
    pub tolerance: f64,
    /// Divergence bound on every velocity coordinate (m/s or rad/s). A step that exceeds it, or
    /// yields a non-finite state, is undone and reported as [`StepStatus::Diverged`]. Default 1e3.
    pub max_speed: f64,
}

impl Default for RustSettings {
    fn default() -> Self {
        Self {
            period: 1e-3,
            substeps: 1,
            friction: 0.8,
            baumgarte: 0.2,
            contact_margin: 0.01,
            max_iterations: 200,
            tolerance: 1e-9,
            max_speed: 1e3,
        }
    }
}

impl RustSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), Error> {
        crate::simulator::validate_common(
            self.period,
            self.substeps,
            self.friction,
            self.max_speed,
        )?;
        let bad = |field, reason| Err(Error::InvalidSettings { field, reason });
        if !(self.baumgarte > 0.0 && self.baumgarte <= 1.0) {
            return bad("baumgarte", "must be in (0, 1]");
        }
        if !(self.contact_margin >= 0.0 && self.contact_margin.is_finite()) {
            return bad("contact_margin", "must be finite and ≥ 0");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "must be ≥ 1");
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return bad("tolerance", "must be finite and > 0");
        }
        Ok(())
    }
}

/// The pure-Rust simulator: ABA forward dynamics, sphere feet on the ground plane `z = 0`, a
/// velocity-level impulse contact solver, semi-implicit Euler on the configuration manifold.
///
/// Every buffer is allocated in [`RustSim::new`]; [`Simulator::step`] allocates nothing.
#[derive(Clone, Debug)]
pub struct RustSim {
    model: Model,
    data: Data,
    feet: Vec<FrameId>,
    radius: f64,
    settings: RustSettings,
    limits: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    q_prev: Vec<f64>,
    v_prev: Vec<f64>,
    joint_tau: Vec<f64>,
    wrench: BaseWrench,
    wrench_left: f64,
    time: f64,
    contacts: Vec<FootContact>,
    iterations: usize,
    ws: Workspace,
}

/// Preallocated buffers of one sub-step.
#[derive(Clone, Debug)]
struct Workspace {
    tau: Vec<f64>,
    vfree: Vec<f64>,
    dq: Vec<f64>,
    qnext: Vec<f64>,
    /// The factor `L` of `M = Lᵀ L`, row-major nv × nv (tree-sparse lower triangle).
    chol: Vec<f64>,
    jfoot: Matrix6xX<f64>,
    /// Contact-point Jacobians of every foot, row-major (3 rows per foot: x, y, z), at `q`.
    jc_all: Vec<f64>,
    /// Whether `jc_all` and the contacts' centres and gaps are those of the current `q`.
    kinematics_valid: bool,
    /// Parent of each velocity coordinate in the expanded kinematic tree (`usize::MAX`: none).
    dof_parent: Vec<usize>,
    /// `Z = L⁻ᵀ J_cᵀ` of the active contacts, one nv-column per contact row.
    y: Vec<f64>,
    /// Delassus matrix `J_c M⁻¹ J_cᵀ`, row-major.
    g: Vec<f64>,
    /// Free contact-point velocities `J_c v_free`.
    u: Vec<f64>,
    /// Per active contact: the normal-velocity bound `b` (constraint `v_n + b ≥ 0`).
    rhs: Vec<f64>,
    lambda: Vec<f64>,
    active: Vec<usize>,
    warm: Vec<Vector3<f64>>,
    impulse: Vec<Vector3<f64>>,
}

impl RustSim {
    /// A simulator of a floating-base `model` whose feet are spheres of `foot_radius` centred on
    /// the frames `feet`. The state starts at the model's neutral configuration, at rest.
    pub fn new(
        model: Model,
        feet: &[FrameId],
        foot_radius: f64,
        settings: RustSettings,
    ) -> Result<Self, Error> {
        settings.validate()?;
        if !(foot_radius >= 0.0 && foot_radius.is_finite()) {
            return Err(Error::InvalidSettings {
                field: "foot_radius",
                reason: "must be finite and ≥ 0",
            });
        }
        check_floating(&model)?;
        for &f in feet {
            model.frame(f)?;
        }
        let nq = model.nq();
        let nv = model.nv();
        let nc = 3 * feet.len();
        let limits = model.effort_limit().as_slice()[6..].to_vec();
        let mut q = solo12_model::neutral(&model);
        q[2] = 1.0;
        let data = Data::new(&model);
        let mut sim = Self {
            data,
            feet: feet.to_vec(),
            radius: foot_radius,
            settings,
            limits,
            q_prev: q.clone(),
            q,
            v: vec![0.0; nv],
            v_prev: vec![0.0; nv],
            joint_tau: vec![0.0; nv - 6],
            wrench: BaseWrench::force(Vector3::zeros(), 0.0),
            wrench_left: 0.0,
            time: 0.0,
            contacts: vec![FootContact::default(); feet.len()],
            iterations: 0,
            ws: Workspace {
                tau: vec![0.0; nv],
                vfree: vec![0.0; nv],
                dq: vec![0.0; nv],
                qnext: vec![0.0; nq],
                chol: vec![0.0; nv * nv],
                jfoot: Matrix6xX::zeros(nv),
                jc_all: vec![0.0; nc * nv],
                kinematics_valid: false,
                dof_parent: dof_parents(&model),
                y: vec![0.0; nc * nv],
                g: vec![0.0; nc * nc],
                u: vec![0.0; nc],
                rhs: vec![0.0; feet.len()],
                lambda: vec![0.0; nc],
                active: Vec::with_capacity(feet.len()),
                warm: vec![Vector3::zeros(); feet.len()],
                impulse: vec![Vector3::zeros(); feet.len()],
            },
            model,
        };
        sim.update_contact_geometry()?;
        Ok(sim)
    }

    /// Solo12 with its foot balls ([`solo12_model::solo12::FOOT_RADIUS`]), at the standing pose
    /// (feet ≈ 3 mm above the ground), at rest.
    pub fn solo12(settings: RustSettings) -> Result<Self, Error> {
        let solo = Solo12::new()?;
        let mut sim = Self::new(
            solo.model,
            &solo.feet,
            solo12_model::solo12::FOOT_RADIUS,
            settings,
        )?;
        let v = vec![0.0; sim.model.nv()];
        sim.set_state(solo.standing.as_slice(), &v)?;
        Ok(sim)
    }

    /// The simulated model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The settings.
    pub fn settings(&self) -> &RustSettings {
        &self.settings
    }

    /// The foot radius (m).
    pub fn foot_radius(&self) -> f64 {
        self.radius
    }

    /// Contact-solver sweeps used in the last sub-step of the last step (0 without contact).
    pub fn last_iterations(&self) -> usize {
        self.iterations
    }

    /// The joint torques currently applied (after clamping).
    pub fn joint_torques(&self) -> &[f64] {
        &self.joint_tau
    }

    /// Forward kinematics at the current state: foot centres, gaps, and the contact-point
    /// Jacobians of every foot (kept for the next sub-step, which starts from this state).
    fn update_contact_geometry(&mut self) -> Result<(), Error> {
        let nv = self.model.nv();
        let r = self.radius;
        let kin = forward_kinematics(&self.model, &mut self.data, &self.q)?;
        for (i, (c, &f)) in self.contacts.iter_mut().zip(&self.feet).enumerate() {
            let p = kin.frame_placement(f)?.translation;
            c.center = p;
            c.gap = p.z - r;
            kin.frame_jacobian(f, ReferenceFrame::LocalWorldAligned, &mut self.ws.jfoot)?;
            let j = &self.ws.jfoot;
            let rows = &mut self.ws.jc_all[3 * i * nv..3 * (i + 1) * nv];
            for col in 0..nv {
                // v_contact = v_centre + ω × (−r e_z) = v_centre + r (−ω_y, ω_x, 0).
                rows[col] = j[(0, col)] - r * j[(4, col)];
                rows[nv + col] = j[(1, col)] + r * j[(3, col)];
                rows[2 * nv + col] = j[(2, col)];
            }
        }
        self.ws.kinematics_valid = true;
        Ok(())
    }

    /// One sub-step of length `h`. Returns whether the contact solver converged.
    fn substep(&mut self, h: f64) -> Result<bool, Error> {
        if !self.ws.kinematics_valid {
            self.update_contact_geometry()?;
        }
        let nv = self.model.nv();
        let Self {
            model,
            data,
            settings,
            q,
            v,
            joint_tau,
            wrench,
            wrench_left,
            iterations,
            contacts,
            ws,
            ..
        } = self;
        // Generalized forces: the base wrench moved to the base frame, then the joint torques.
        ws.tau.fill(0.0);
        if *wrench_left > 0.5 * h {
            let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
            let f = rot.inverse_transform_vector(&wrench.force);
            let t = rot.inverse_transform_vector(&wrench.torque);
            ws.tau[0..3].copy_from_slice(f.as_slice());
            ws.tau[3..6].copy_from_slice(t.as_slice());
            *wrench_left -= h;
        }
        ws.tau[6..].copy_from_slice(joint_tau);
        // Active contacts (gap below the margin) and their velocity bounds.
        ws.active.clear();
        for (i, c) in contacts.iter().enumerate() {
            if c.gap < settings.contact_margin {
                let k = ws.active.len();
                ws.active.push(i);
                ws.rhs[k] = if c.gap >= 0.0 {
                    c.gap / h
                } else {
                    settings.baumgarte * c.gap / h
                };
            }
        }
        let na = ws.active.len();
        *iterations = 0;
        let mut converged = true;
        if na == 0 {
            // Free motion: v_free = v + h ABA(q, v, τ).
            let a = aba(model, data, q, v, &ws.tau)?;
            for ((vf, vi), ai) in ws.vfree.iter_mut().zip(v.iter()).zip(a.iter()) {
                *vf = vi + h * ai;
            }
        } else {
            // In contact the mass matrix is needed anyway: factor M = Lᵀ L once (tree-sparse, no
            // fill-in) and use it both for the free acceleration M⁻¹ (τ − C v − g) and for the
            // Delassus matrix J_c M⁻¹ J_cᵀ = Zᵀ Z with Z = L⁻ᵀ J_cᵀ.
            let m = 3 * na;
            crba(model, data, q)?;
            ws.chol.copy_from_slice(data.mass_matrix().as_slice());
            if !ltl_in_place(&mut ws.chol, &ws.dof_parent) {
                return Err(Error::UnsupportedModel {
                    reason: "the mass matrix is not positive definite".into(),
                });
            }
            let nle = solo12_model::nonlinear_effects(model, data, q, v)?;
            for ((x, t), b) in ws.dq.iter_mut().zip(&ws.tau).zip(nle.iter()) {
                *x = t - b;
            }
            solve_lt(&ws.chol, &ws.dof_parent, &mut ws.dq);
            solve_l(&ws.chol, &ws.dof_parent, &mut ws.dq);
            for ((vf, vi), ai) in ws.vfree.iter_mut().zip(v.iter()).zip(&ws.dq) {
                *vf = vi + h * ai;
            }
            for (k, &foot) in ws.active.iter().enumerate() {
                for row in 0..3 {
                    let r = 3 * k + row;
                    let src = &ws.jc_all[(3 * foot + row) * nv..(3 * foot + row + 1) * nv];
                    ws.u[r] = dot(src, &ws.vfree);
                    let z = &mut ws.y[r * nv..(r + 1) * nv];
                    z.copy_from_slice(src);
                    solve_lt(&ws.chol, &ws.dof_parent, z);
                }
            }
            for r in 0..m {
                for s in r..m {
                    let gij = dot(&ws.y[r * nv..(r + 1) * nv], &ws.y[s * nv..(s + 1) * nv]);
                    ws.g[r * m + s] = gij;
                    ws.g[s * m + r] = gij;
                }
            }
            for k in 0..na {
                let w = ws.warm[ws.active[k]];
                ws.lambda[3 * k..3 * k + 3].copy_from_slice(w.as_slice());
            }
            let tol = settings.tolerance * model.total_mass() * model.gravity().norm().max(1.0) * h;
            let (its, ok) = projected_gauss_seidel(
                &ws.g[..m * m],
                &ws.u[..m],
                &ws.rhs[..na],
                &mut ws.lambda[..m],
                settings.friction,
                settings.max_iterations,
                tol,
            );
            *iterations = its;
            converged = ok;
            // v⁺ = v_free + M⁻¹ J_cᵀ λ = v_free + L⁻¹ (Z λ).
            ws.dq.fill(0.0);
            for r in 0..m {
                let l = ws.lambda[r];
                for (d, z) in ws.dq.iter_mut().zip(&ws.y[r * nv..(r + 1) * nv]) {
                    *d += z * l;
                }
            }
            solve_l(&ws.chol, &ws.dof_parent, &mut ws.dq);
            for (vf, d) in ws.vfree.iter_mut().zip(&ws.dq) {
                *vf += d;
            }
        }
        for w in ws.warm.iter_mut() {
            *w = Vector3::zeros();
        }
        for k in 0..na {
            let l = Vector3::new(ws.lambda[3 * k], ws.lambda[3 * k + 1], ws.lambda[3 * k + 2]);
            ws.warm[ws.active[k]] = l;
            ws.impulse[ws.active[k]] += l;
        }
        // Semi-implicit Euler on the manifold: q ← q ⊕ h v⁺.
        v.copy_from_slice(&ws.vfree);
        for (d, vi) in ws.dq.iter_mut().zip(v.iter()) {
            *d = h * vi;
        }
        integrate(model, q, &ws.dq, &mut ws.qnext)?;
        q.copy_from_slice(&ws.qnext);
        ws.kinematics_valid = false;
        Ok(converged)
    }

    fn state_is_sane(&self) -> bool {
        self.q.iter().all(|x| x.is_finite())
            && self
                .v
                .iter()
                .all(|x| x.is_finite() && x.abs() <= self.settings.max_speed)
    }
}

pub(crate) fn check_floating(model: &Model) -> Result<(), Error> {
    let floating = model
        .joints()
        .first()
        .is_some_and(|j| j.kind == JointKind::FreeFlyer && j.parent.is_none())
        && model
            .joints()
            .iter()
            .skip(1)
            .all(|j| j.kind != JointKind::FreeFlyer);
    if !floating {
        return Err(Error::UnsupportedModel {
            reason: "the model needs a free-flyer root joint (floating base) and 1-DoF joints"
                .into(),
        });
    }
    Ok(())
}

impl Simulator for RustSim {
    fn backend(&self) -> &'static str {
        "rust"
    }

    fn period(&self) -> f64 {
        self.settings.period
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn nq(&self) -> usize {
        self.model.nq()
    }

    fn nv(&self) -> usize {
        self.model.nv()
    }

    fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), Error> {
        let norm = check_state(q, v, self.model.nq(), self.model.nv())?;
        // Check the geometry on a copy first so that a failure leaves the state untouched.
        self.q_prev.copy_from_slice(q);
        for x in &mut self.q_prev[3..7] {
            *x /= norm;
        }
        std::mem::swap(&mut self.q, &mut self.q_prev);
        if let Err(e) = self.update_contact_geometry() {
            std::mem::swap(&mut self.q, &mut self.q_prev);
            let _ = self.update_contact_geometry();
            return Err(e);
        }
        self.v.copy_from_slice(v);
        self.time = 0.0;
        for (c, (w, i)) in self
            .contacts
            .iter_mut()
            .zip(self.ws.warm.iter_mut().zip(self.ws.impulse.iter_mut()))
        {
            c.force = Vector3::zeros();
            c.in_contact = false;
            *w = Vector3::zeros();
            *i = Vector3::zeros();
        }
        Ok(())
    }

    fn set_joint_torques(&mut self, tau: &[f64]) -> Result<TorqueClamp, Error> {
        check_torques(tau, self.joint_tau.len())?;
        Ok(clamp_torques(tau, &self.limits, &mut self.joint_tau))
    }

    fn apply_base_wrench(&mut self, wrench: &BaseWrench) -> Result<(), Error> {
        wrench.check()?;
        self.wrench = *wrench;
        self.wrench_left = wrench.duration;
        Ok(())
    }

    fn step(&mut self) -> StepStatus {
        self.q_prev.copy_from_slice(&self.q);
        self.v_prev.copy_from_slice(&self.v);
        let wrench_left = self.wrench_left;
        for i in self.ws.impulse.iter_mut() {
            *i = Vector3::zeros();
        }
        let h = self.settings.period / self.settings.substeps as f64;
        let mut status = StepStatus::Ok;
        for _ in 0..self.settings.substeps {
            match self.substep(h) {
                Ok(true) => {}
                Ok(false) => status = StepStatus::ContactIterationLimit,
                Err(_) => {
                    status = StepStatus::Diverged;
                    break;
                }
            }
            if !self.state_is_sane() {
                status = StepStatus::Diverged;
                break;
            }
        }
        if status == StepStatus::Diverged {
            self.q.copy_from_slice(&self.q_prev);
            self.v.copy_from_slice(&self.v_prev);
            self.wrench_left = wrench_left;
            for w in self.ws.warm.iter_mut() {
                *w = Vector3::zeros();
            }
            // The previous state was valid, so its kinematics succeed.
            let _ = self.update_contact_geometry();
            return status;
        }
        let period = self.settings.period;
        for (c, i) in self.contacts.iter_mut().zip(&self.ws.impulse) {
            c.force = i / period;
            c.in_contact = c.force.z > 0.0;
        }
        if self.update_contact_geometry().is_err() {
            self.q.copy_from_slice(&self.q_prev);
            self.v.copy_from_slice(&self.v_prev);
            return StepStatus::Diverged;
        }
        self.time += period;
        status
    }

    fn q(&self) -> &[f64] {
        &self.q
    }

    fn v(&self) -> &[f64] {
        &self.v
    }

    fn contacts(&self) -> &[FootContact] {
        &self.contacts
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

const NONE: usize = usize::MAX;

/// The parent of each velocity coordinate in the expanded tree: the free-flyer's six coordinates
/// form a chain, a 1-DoF joint's parent is the last coordinate of its parent joint.
fn dof_parents(model: &Model) -> Vec<usize> {
    let mut parent = vec![NONE; model.nv()];
    for joint in model.joints() {
        let k = joint.idx_v;
        for c in 1..joint.kind.nv() {
            parent[k + c] = k + c - 1;
        }
        parent[k] = match joint.parent {
            Some(p) => {
                let pj = &model.joints()[p];
                pj.idx_v + pj.kind.nv() - 1
            }
            None => NONE,
        };
    }
    parent
}

/// The `LᵀL` factorisation of a joint-space inertia matrix (Featherstone 2008, §6.5, Table 6.3):
/// `M = Lᵀ L` with `L` lower triangular and `L_ij ≠ 0` only when `j` is an ancestor of `i`, so
/// that the tree's sparsity suffers no fill-in. `h` is row-major `n × n`; `L` overwrites its lower
/// triangle. Returns false if `M` is not positive definite.
fn ltl_in_place(h: &mut [f64], parent: &[usize]) -> bool {
    let n = parent.len();
    for k in (0..n).rev() {
        let d = h[k * n + k];
        if !(d.is_finite() && d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        h[k * n + k] = d;
        let mut i = parent[k];
        while i != NONE {
            h[k * n + i] /= d;
            i = parent[i];
        }
        let mut i = parent[k];
        while i != NONE {
            let hki = h[k * n + i];
            let mut j = i;
            while j != NONE {
                h[i * n + j] -= hki * h[k * n + j];
                j = parent[j];
            }
            i = parent[i];
        }
    }
    true
}

/// `x ← L⁻ᵀ x` (solves `Lᵀ y = x`), visiting only each coordinate's ancestors.
fn solve_lt(l: &[f64], parent: &[usize], x: &mut [f64]) {
    let n = parent.len();
    for i in (0..n).rev() {
        let yi = x[i] / l[i * n + i];
        x[i] = yi;
        if yi != 0.0 {
            let mut j = parent[i];
            while j != NONE {
                x[j] -= l[i * n + j] * yi;
                j = parent[j];
            }
        }
    }
}

/// `x ← L⁻¹ x` (solves `L y = x`).
fn solve_l(l: &[f64], parent: &[usize], x: &mut [f64]) {
    let n = parent.len();
    for i in 0..n {
        let mut s = x[i];
        let mut j = parent[i];
        while j != NONE {
            s -= l[i * n + j] * x[j];
            j = parent[j];
        }
        x[i] = s / l[i * n + i];
    }
}

/// Block projected Gauss-Seidel on the contact impulses `λ` (3 per contact: x, y, normal z):
/// contact velocities `w = u + G λ`; per contact the normal impulse solves
/// `0 ≤ λ_n ⟂ w_n + b ≥ 0`, the tangential impulse sticks (`w_t = 0`, exact 2×2 block step) when
/// that lies inside the disk `‖λ_t‖ ≤ μ λ_n`, and otherwise takes the isotropic projected step
/// `λ_t ← P_disk(λ_t − w_t / max(G_xx, G_yy))`, whose fixed point opposes λ_t to the slip velocity
/// (maximal dissipation). Returns (sweeps, converged).
fn projected_gauss_seidel(
    g: &[f64],
    u: &[f64],
    rhs: &[f64],
    lambda: &mut [f64],
    mu: f64,
    max_iterations: usize,
    tol: f64,
) -> (usize, bool) {
    let m = u.len();
    let row = |r: usize, lambda: &[f64]| u[r] + dot(&g[r * m..(r + 1) * m], lambda);
    for it in 1..=max_iterations {
        let mut delta: f64 = 0.0;
        for (k, b) in rhs.iter().enumerate() {
            let (ix, iy, iz) = (3 * k, 3 * k + 1, 3 * k + 2);
            // Normal.
            let wn = row(iz, lambda);
            let gnn = g[iz * m + iz];
            let ln = (lambda[iz] - (wn + b) / gnn).max(0.0);
            delta = delta.max((ln - lambda[iz]).abs());
            lambda[iz] = ln;
            // Tangential.
            let wx = row(ix, lambda);
            let wy = row(iy, lambda);
            let (a, c, d) = (g[ix * m + ix], g[ix * m + iy], g[iy * m + iy]);
            let det = a * d - c * c;
            let limit = mu * ln;
            let (mut tx, mut ty) = if det > 0.0 {
                (
                    lambda[ix] - (d * wx - c * wy) / det,
                    lambda[iy] - (a * wy - c * wx) / det,
                )
            } else {
                (f64::INFINITY, f64::INFINITY)
            };
            if (tx * tx + ty * ty).sqrt() > limit {
                let s = a.max(d);
                tx = lambda[ix] - wx / s;
                ty = lambda[iy] - wy / s;
                let norm = (tx * tx + ty * ty).sqrt();
                if norm > limit {
                    let scale = if norm > 0.0 { limit / norm } else { 0.0 };
                    tx *= scale;
                    ty *= scale;
                }
            }
            delta = delta
                .max((tx - lambda[ix]).abs())
                .max((ty - lambda[iy]).abs());
            lambda[ix] = tx;
            lambda[iy] = ty;
        }
        if delta <= tol {
            return (it, true);
        }
    }
    (max_iterations, false)
}
