//! The default backend: articulated-body forward dynamics and a velocity-level contact impulse
//! solver, in pure Rust. The model, its equations and the reasons for the choices are in the crate
//! docs ([`crate`]); the parameters are the fields of [`RustSettings`].

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use solo12_model::{
    Data, FrameId, JointKind, Model, Solo12, aba, compute_all_terms, crba, forward_kinematics,
    integrate,
};

use centroidal_dynamics::validate::{check_positive, check_range};

use crate::body_contact::{
    BodyCollider, BodyContact, BodyGeometry, body_colliders, first_touching,
};
use crate::error::SimError;
use crate::simulator::{
    BaseWrench, FootContact, Simulator, StepStatus, TorqueClamp, check_state, check_torques,
};
use crate::tree_factor::{TreeFactor, dot};

/// Parameters of the pure-Rust backend. Plain data; checked by [`RustSim::new`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RustSettings {
    /// Control period (s), the time one `step` advances. Default 1e-3 (1 kHz).
    pub period: f64,
    /// Sub-steps per control period. Default 1: the impulse solver is stable at 1 ms; more
    /// sub-steps shrink the first-order integration error proportionally (free-flight drift of
    /// energy and momenta, see `tests/integration/free_flight.rs`) at proportional cost.
    /// In `[1, MAX_SUBSTEPS]` ([`crate::simulator::MAX_SUBSTEPS`] = 1000); outside it,
    /// validation returns [`SimError::OutOfRange`].
    pub substeps: usize,
    /// Coulomb friction coefficient μ (isotropic cone ‖F_t‖ ≤ μ F_n). Default 0.8, in the 0.5–1
    /// range of rubber feet on a floor; the planners assume a smaller μ (0.2–0.6).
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
    /// The bodies other than the feet checked for ground contact (detection only, no force):
    /// [`Simulator::body_contact`]. Default [`BodyGeometry::default`].
    pub body_geometry: BodyGeometry,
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
            body_geometry: BodyGeometry::default(),
        }
    }
}

impl RustSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), SimError> {
        crate::simulator::validate_common(
            self.period,
            self.substeps,
            self.friction,
            self.max_speed,
        )?;
        check_positive("baumgarte", self.baumgarte)?;
        check_range("baumgarte", self.baumgarte, 0.0, 1.0)?;
        check_range("contact_margin", self.contact_margin, 0.0, f64::INFINITY)?;
        check_range(
            "max_iterations",
            self.max_iterations as f64,
            1.0,
            f64::INFINITY,
        )?;
        check_positive("tolerance", self.tolerance)?;
        self.body_geometry.validate()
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
    /// The non-foot primitives checked against the ground, and the first that touches it.
    colliders: Vec<BodyCollider>,
    body_contact: Option<BodyContact>,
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
    /// The factor `L` of `M = Lᵀ L` (tree-sparse, no fill-in).
    factor: TreeFactor,
    /// Per foot, the velocity coordinates that move it (its support): the last coordinate of its
    /// joint, then that coordinate's ancestors nearest first; foot `i`'s list is
    /// `support[i * nv..i * nv + support_len[i]]`.
    support: Vec<usize>,
    support_len: Vec<usize>,
    /// Per pair of feet `(i, j)` (row-major), how many coordinates their supports share: the
    /// common tail of both lists (the coordinates that move both feet).
    shared: Vec<usize>,
    /// Contact-point Jacobians of the feet within the margin, at `q`, over each foot's support:
    /// entry `i * nv + p` is the velocity (x, y, z) of foot `i`'s contact point per unit velocity
    /// of its `p`-th support coordinate (the other columns are zero).
    jc: Vec<[f64; 3]>,
    /// Whether `jc` and the contacts' centres and gaps are those of the current `q`.
    kinematics_valid: bool,
    /// Whether the model workspace holds `M` and `C v + g` of the current state.
    terms_valid: bool,
    /// `Z = L⁻ᵀ J_cᵀ` of the active contacts, laid out as `jc` (active contact `k` at `k * nv`):
    /// `L⁻ᵀ` keeps the support of a vector.
    y: Vec<[f64; 3]>,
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

impl Workspace {
    /// The buffers of a sub-step for `model` with feet `feet`, and each foot's support.
    fn new(model: &Model, feet: &[FrameId]) -> Result<Self, SimError> {
        let (nq, nv, nf) = (model.nq(), model.nv(), feet.len());
        let nc = 3 * nf;
        let Some(factor) = TreeFactor::new(&dof_parents(model)) else {
            return Err(SimError::UnsupportedModel {
                reason: "the joints are not in depth-first order".into(),
            });
        };
        let (support, support_len) = foot_supports(model, feet, &factor)?;
        let shared = shared_tails(&support, &support_len, nv);
        Ok(Self {
            tau: vec![0.0; nv],
            vfree: vec![0.0; nv],
            dq: vec![0.0; nv],
            qnext: vec![0.0; nq],
            factor,
            support,
            support_len,
            shared,
            jc: vec![[0.0; 3]; nf * nv],
            kinematics_valid: false,
            terms_valid: false,
            y: vec![[0.0; 3]; nf * nv],
            g: vec![0.0; nc * nc],
            u: vec![0.0; nc],
            rhs: vec![0.0; nf],
            lambda: vec![0.0; nc],
            active: Vec::with_capacity(nf),
            warm: vec![Vector3::zeros(); nf],
            impulse: vec![Vector3::zeros(); nf],
        })
    }

    /// `v_free = v + h M⁻¹ (τ − C v − g)` through the factor (`nle` = `C v + g`).
    fn free_velocity_from_factor(&mut self, nle: &[f64], v: &[f64], h: f64) {
        for ((x, t), b) in self.dq.iter_mut().zip(&self.tau).zip(nle) {
            *x = t - b;
        }
        self.factor.solve_lt(&mut self.dq);
        self.factor.solve_l(&mut self.dq);
        for ((vf, vi), ai) in self.vfree.iter_mut().zip(v).zip(&self.dq) {
            *vf = vi + h * ai;
        }
    }

    /// Per active contact, over its foot's support: the free contact velocity `u = J_c v_free`
    /// and `Z = L⁻ᵀ J_cᵀ`.
    fn contact_velocities_and_z(&mut self, nv: usize) {
        for (k, &foot) in self.active.iter().enumerate() {
            let len = self.support_len[foot];
            let coords = &self.support[foot * nv..foot * nv + len];
            let src = &self.jc[foot * nv..foot * nv + len];
            let mut u = [0.0; 3];
            for (j, &i) in src.iter().zip(coords) {
                let vi = self.vfree[i];
                u[0] += j[0] * vi;
                u[1] += j[1] * vi;
                u[2] += j[2] * vi;
            }
            self.u[3 * k..3 * k + 3].copy_from_slice(&u);
            let z = &mut self.y[k * nv..k * nv + len];
            z.copy_from_slice(src);
            self.factor.solve_lt_support(coords[0], z);
        }
    }

    /// `G = Zᵀ Z` in 3 × 3 blocks: two feet share only the coordinates that move both, the
    /// common tail of their supports.
    fn assemble_delassus(&mut self, nv: usize) {
        let (na, nf) = (self.active.len(), self.support_len.len());
        let m = 3 * na;
        for k in 0..na {
            let (fa, la) = (self.active[k], self.support_len[self.active[k]]);
            for l in k..na {
                let (fb, lb) = (self.active[l], self.support_len[self.active[l]]);
                let n = self.shared[fa * nf + fb];
                let za = &self.y[k * nv + la - n..k * nv + la];
                let zb = &self.y[l * nv + lb - n..l * nv + lb];
                let block = block_product(za, zb);
                for (ra, row) in block.iter().enumerate() {
                    for (cb, gij) in row.iter().enumerate() {
                        let (r, c) = (3 * k + ra, 3 * l + cb);
                        self.g[r * m + c] = *gij;
                        self.g[c * m + r] = *gij;
                    }
                }
            }
        }
    }

    /// The contact impulses by projected Gauss-Seidel, warm-started with the previous
    /// sub-step's; `iterations` receives the sweeps used. Returns whether it converged.
    fn solve_impulses(
        &mut self,
        settings: &RustSettings,
        tol: f64,
        iterations: &mut usize,
    ) -> bool {
        let na = self.active.len();
        let m = 3 * na;
        for k in 0..na {
            let w = self.warm[self.active[k]];
            self.lambda[3 * k..3 * k + 3].copy_from_slice(w.as_slice());
        }
        let (its, converged) = projected_gauss_seidel(
            &self.g[..m * m],
            &self.u[..m],
            &self.rhs[..na],
            &mut self.lambda[..m],
            settings.friction,
            settings.max_iterations,
            tol,
        );
        *iterations = its;
        converged
    }

    /// `v⁺ = v_free + M⁻¹ J_cᵀ λ = v_free + L⁻¹ (Z λ)`, into `vfree`.
    fn apply_impulses(&mut self, nv: usize) {
        self.dq.fill(0.0);
        for (k, &foot) in self.active.iter().enumerate() {
            let l = &self.lambda[3 * k..3 * k + 3];
            let len = self.support_len[foot];
            let coords = &self.support[foot * nv..foot * nv + len];
            for (&i, z) in coords.iter().zip(&self.y[k * nv..k * nv + len]) {
                self.dq[i] += z[0] * l[0] + z[1] * l[1] + z[2] * l[2];
            }
        }
        self.factor.solve_l(&mut self.dq);
        for (vf, d) in self.vfree.iter_mut().zip(&self.dq) {
            *vf += d;
        }
    }

    /// The impulses of this sub-step: the next sub-step's warm start (zero for a foot out of
    /// contact), added to the step's total.
    fn store_impulses(&mut self) {
        for w in self.warm.iter_mut() {
            *w = Vector3::zeros();
        }
        for (k, &foot) in self.active.iter().enumerate() {
            let l = Vector3::new(
                self.lambda[3 * k],
                self.lambda[3 * k + 1],
                self.lambda[3 * k + 2],
            );
            self.warm[foot] = l;
            self.impulse[foot] += l;
        }
    }
}

/// Per foot, the velocity coordinates that move it: the last coordinate of its joint, then that
/// coordinate's ancestors, nearest first (foot `i`'s list is `support[i * nv..i * nv + len[i]]`).
fn foot_supports(
    model: &Model,
    feet: &[FrameId],
    factor: &TreeFactor,
) -> Result<(Vec<usize>, Vec<usize>), SimError> {
    let nv = model.nv();
    let mut support = vec![0; feet.len() * nv];
    let mut support_len = vec![0; feet.len()];
    for (i, &f) in feet.iter().enumerate() {
        let Some(joint) = model.frame(f)?.joint else {
            return Err(SimError::UnsupportedModel {
                reason: "a foot frame is fixed to the world".into(),
            });
        };
        let j = &model.joints()[joint];
        let c = j.idx_v + j.kind.nv() - 1;
        let list = &mut support[i * nv..(i + 1) * nv];
        list[0] = c;
        let ancestors = factor.ancestors(c);
        list[1..=ancestors.len()].copy_from_slice(ancestors);
        support_len[i] = ancestors.len() + 1;
    }
    Ok((support, support_len))
}

/// Per pair of feet `(a, b)` (row-major), how many coordinates their supports share: the common
/// tail of both lists.
fn shared_tails(support: &[usize], support_len: &[usize], nv: usize) -> Vec<usize> {
    let nf = support_len.len();
    let mut shared = vec![0; nf * nf];
    for a in 0..nf {
        for b in 0..nf {
            let la = &support[a * nv..a * nv + support_len[a]];
            let lb = &support[b * nv..b * nv + support_len[b]];
            shared[a * nf + b] = la
                .iter()
                .rev()
                .zip(lb.iter().rev())
                .take_while(|(x, y)| x == y)
                .count();
        }
    }
    shared
}

/// The 3 × 3 block `Σ_p a_pᵀ b_p` of two contacts' `Z` rows over their shared coordinates.
fn block_product(za: &[[f64; 3]], zb: &[[f64; 3]]) -> [[f64; 3]; 3] {
    let mut block = [[0.0; 3]; 3];
    for (a, b) in za.iter().zip(zb) {
        for (row, ai) in block.iter_mut().zip(a) {
            row[0] += ai * b[0];
            row[1] += ai * b[1];
            row[2] += ai * b[2];
        }
    }
    block
}

impl RustSim {
    /// A simulator of a floating-base `model` whose feet are spheres of `foot_radius` centred on
    /// the frames `feet`. The state starts at the model's neutral configuration, at rest.
    pub fn new(
        model: Model,
        feet: &[FrameId],
        foot_radius: f64,
        settings: RustSettings,
    ) -> Result<Self, SimError> {
        settings.validate()?;
        check_range("foot_radius", foot_radius, 0.0, f64::INFINITY)?;
        check_floating(&model)?;
        for &f in feet {
            model.frame(f)?;
        }
        let nv = model.nv();
        let limits = model.effort_limit().as_slice()[6..].to_vec();
        let ws = Workspace::new(&model, feet)?;
        let colliders = body_colliders(&model, feet, foot_radius, &settings.body_geometry)?;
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
            colliders,
            body_contact: None,
            iterations: 0,
            ws,
            model,
        };
        sim.update_contact_geometry()?;
        Ok(sim)
    }

    /// Solo12 with its foot balls ([`solo12_model::solo12::FOOT_RADIUS`]), at the standing pose
    /// (feet ≈ 3 mm above the ground), at rest.
    pub fn solo12(settings: RustSettings) -> Result<Self, SimError> {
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

    /// The non-foot primitives checked for ground contact ([`Simulator::body_contact`]), in the
    /// order of the model's links.
    pub fn body_colliders(&self) -> &[BodyCollider] {
        &self.colliders
    }

    /// Contact-solver sweeps used in the last sub-step of the last step (0 without contact).
    pub fn last_iterations(&self) -> usize {
        self.iterations
    }

    /// The joint torques currently applied (after clamping).
    pub fn joint_torques(&self) -> &[f64] {
        &self.joint_tau
    }

    /// Forward kinematics at the current state: foot centres and gaps, the first non-foot body
    /// on the ground, and the contact-point
    /// Jacobians of the feet within the contact margin (kept for the next sub-step, which starts
    /// from this state). Near the ground (a foot was within twice the margin) the next sub-step
    /// will need `M` and `C v + g` at this state too, and one pass computes them with the
    /// kinematics.
    fn update_contact_geometry(&mut self) -> Result<(), SimError> {
        let nv = self.model.nv();
        let r = self.radius;
        let margin = self.settings.contact_margin;
        let near = self.contacts.iter().any(|c| c.gap < 2.0 * margin);
        let kin = if near {
            compute_all_terms(&self.model, &mut self.data, &self.q, &self.v)?
        } else {
            forward_kinematics(&self.model, &mut self.data, &self.q)?
        };
        self.ws.terms_valid = near;
        for (c, &f) in self.contacts.iter_mut().zip(&self.feet) {
            let p = kin.frame_placement(f)?.translation;
            c.center = p;
            c.gap = p.z - r;
        }
        self.body_contact = first_touching(&self.colliders, &kin);
        let jac = self.data.joint_jacobians().as_slice();
        let ws = &mut self.ws;
        for (i, c) in self.contacts.iter().enumerate() {
            if c.gap >= self.settings.contact_margin {
                continue;
            }
            // The velocity of the sphere's lowest material point p = centre − r e_z:
            // v_O + ω × p from each world Jacobian column (v_O, ω).
            let p = c.center - Vector3::new(0.0, 0.0, r);
            let len = ws.support_len[i];
            let coords = &ws.support[i * nv..i * nv + len];
            for (out, &k) in ws.jc[i * nv..i * nv + len].iter_mut().zip(coords) {
                let col = &jac[6 * k..6 * k + 6];
                let (w0, w1, w2) = (col[3], col[4], col[5]);
                *out = [
                    col[0] + w1 * p.z - w2 * p.y,
                    col[1] + w2 * p.x - w0 * p.z,
                    col[2] + w0 * p.y - w1 * p.x,
                ];
            }
        }
        ws.kinematics_valid = true;
        Ok(())
    }

    /// One sub-step of length `h` (semi-implicit Euler with contact impulses, see the crate
    /// docs). Returns whether the contact solver converged.
    fn substep(&mut self, h: f64) -> Result<bool, SimError> {
        if !self.ws.kinematics_valid {
            self.update_contact_geometry()?;
        }
        self.generalized_forces(h);
        self.select_active_contacts(h);
        self.iterations = 0;
        let converged = if self.ws.active.is_empty() {
            self.free_velocity_without_contact(h)?;
            true
        } else {
            self.velocity_with_contacts(h)?
        };
        self.ws.store_impulses();
        self.integrate_positions(h)?;
        Ok(converged)
    }

    /// `ws.tau`: the base wrench moved to the base frame (while it lasts), then the joint torques.
    fn generalized_forces(&mut self, h: f64) {
        let (q, tau) = (&self.q, &mut self.ws.tau);
        tau.fill(0.0);
        if self.wrench_left > 0.5 * h {
            let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
            let f = rot.inverse_transform_vector(&self.wrench.force);
            let t = rot.inverse_transform_vector(&self.wrench.torque);
            tau[0..3].copy_from_slice(f.as_slice());
            tau[3..6].copy_from_slice(t.as_slice());
            self.wrench_left -= h;
        }
        tau[6..].copy_from_slice(&self.joint_tau);
    }

    /// The active contacts (gap below the margin) and their normal-velocity bounds `b`:
    /// speculative `φ/h` above the ground, Baumgarte `β φ/h` in penetration.
    fn select_active_contacts(&mut self, h: f64) {
        let (settings, ws) = (&self.settings, &mut self.ws);
        ws.active.clear();
        for (i, c) in self.contacts.iter().enumerate() {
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
    }

    /// Free motion: `v_free = v + h ABA(q, v, τ)`.
    fn free_velocity_without_contact(&mut self, h: f64) -> Result<(), SimError> {
        let a = aba(&self.model, &mut self.data, &self.q, &self.v, &self.ws.tau)?;
        for ((vf, vi), ai) in self.ws.vfree.iter_mut().zip(&self.v).zip(a.iter()) {
            *vf = vi + h * ai;
        }
        Ok(())
    }

    /// Motion with contacts: the mass matrix is needed anyway, so `M = Lᵀ L` is factored once
    /// (tree-sparse, no fill-in) and serves both the free velocity `v + h M⁻¹ (τ − C v − g)` and
    /// the Delassus matrix `J_c M⁻¹ J_cᵀ = Zᵀ Z`, `Z = L⁻ᵀ J_cᵀ`; the impulses `λ` then give
    /// `v⁺ = v_free + M⁻¹ J_cᵀ λ`. Returns whether the contact solver converged.
    fn velocity_with_contacts(&mut self, h: f64) -> Result<bool, SimError> {
        self.factor_mass_matrix()?;
        self.ws
            .free_velocity_from_factor(self.data.tau().as_slice(), &self.v, h);
        let nv = self.model.nv();
        self.ws.contact_velocities_and_z(nv);
        self.ws.assemble_delassus(nv);
        let model = &self.model;
        let tol =
            self.settings.tolerance * model.total_mass() * model.gravity().norm().max(1.0) * h;
        let converged = self
            .ws
            .solve_impulses(&self.settings, tol, &mut self.iterations);
        self.ws.apply_impulses(nv);
        Ok(converged)
    }

    /// `M` and `C v + g` at the current state (unless the last kinematics pass computed them),
    /// and the factor `M = Lᵀ L`.
    fn factor_mass_matrix(&mut self) -> Result<(), SimError> {
        let (model, data) = (&self.model, &mut self.data);
        if !self.ws.terms_valid {
            crba(model, data, &self.q)?;
            solo12_model::nonlinear_effects(model, data, &self.q, &self.v)?;
        }
        if !self.ws.factor.factor(data.mass_matrix()) {
            return Err(SimError::UnsupportedModel {
                reason: "the mass matrix is not positive definite".into(),
            });
        }
        Ok(())
    }

    /// Semi-implicit Euler on the manifold: `v ← v⁺`, `q ← q ⊕ h v⁺`.
    fn integrate_positions(&mut self, h: f64) -> Result<(), SimError> {
        let ws = &mut self.ws;
        self.v.copy_from_slice(&ws.vfree);
        for (d, vi) in ws.dq.iter_mut().zip(&self.v) {
            *d = h * vi;
        }
        integrate(&self.model, &self.q, &ws.dq, &mut ws.qnext)?;
        self.q.copy_from_slice(&ws.qnext);
        ws.kinematics_valid = false;
        ws.terms_valid = false;
        Ok(())
    }

    fn state_is_sane(&self) -> bool {
        self.q.iter().all(|x| x.is_finite())
            && self
                .v
                .iter()
                .all(|x| x.is_finite() && x.abs() <= self.settings.max_speed)
    }
}

pub(crate) fn check_floating(model: &Model) -> Result<(), SimError> {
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
        return Err(SimError::UnsupportedModel {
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

    fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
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
        // The geometry above was computed with the previous velocity.
        self.ws.terms_valid = false;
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

    fn set_joint_torques(&mut self, tau: &[f64]) -> Result<TorqueClamp, SimError> {
        check_torques(tau, self.joint_tau.len())?;
        self.joint_tau.copy_from_slice(tau);
        Ok(TorqueClamp::apply(&mut self.joint_tau, &self.limits))
    }

    fn apply_base_wrench(&mut self, wrench: &BaseWrench) -> Result<(), SimError> {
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

    fn body_contact(&self) -> Option<BodyContact> {
        self.body_contact
    }

    fn link_name(&self, link: usize) -> Option<&str> {
        self.model.frames().get(link).map(|f| f.name.as_str())
    }
}

/// The parent of each velocity coordinate in the expanded tree: the free-flyer's six coordinates
/// form a chain, a 1-DoF joint's parent is the last coordinate of its parent joint.
fn dof_parents(model: &Model) -> Vec<Option<usize>> {
    let mut parent = vec![None; model.nv()];
    for joint in model.joints() {
        let k = joint.idx_v;
        for c in 1..joint.kind.nv() {
            parent[k + c] = Some(k + c - 1);
        }
        parent[k] = joint.parent.map(|p| {
            let pj = &model.joints()[p];
            pj.idx_v + pj.kind.nv() - 1
        });
    }
    parent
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
