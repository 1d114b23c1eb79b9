//! Validation of a motion description into the immutable problem: the grid, the effective
//! contact plan (with the description's overrides), and every active contact of every step.

use centroidal_dynamics::{
    CentroidalModel, CentroidalState, ContactForce, ContactPhase, ContactPlan, CopBox,
    EffectorContacts, GRAVITY, GRID_TOLERANCE, HeadingProfile, ReachLimit, TimeGrid,
};
use nalgebra::{Matrix3, Vector2, Vector3};

use centroidal_dynamics::validate::{check_finite, check_positive, check_range};

use crate::limits::{MAX_EFFECTOR_STEPS, MAX_STEPS, check_size};
use crate::{CostWeights, KinoError, MotionDescription, SolverSettings};

/// Magnitude of gravity (m/s²): forces are scaled by `m·G` inside the conic problem.
pub(crate) const G: f64 = 9.81;

/// One contact active at one step: its placement, limits and reach, in problem coordinates
/// (positions relative to [`Problem::origin`]).
#[derive(Clone, Debug)]
pub(crate) struct ActiveContact {
    /// Index of the effector in the plan.
    pub effector: usize,
    /// Contact position `p_e` minus the origin (m).
    pub position: Vector3<f64>,
    /// `R_e` (world from contact frame).
    pub rotation: Matrix3<f64>,
    /// Friction coefficient `μ`.
    pub friction: f64,
    /// The CoP box; a degenerate box (`min == max` on both axes) fixes the CoP.
    pub cop: CopBox,
    /// Whether the CoP is a decision variable (the box is not a point).
    pub cop_free: bool,
    /// Reach limit `(L_e, o_e)`, if any.
    pub reach: Option<(f64, Vector3<f64>)>,
}

impl ActiveContact {
    /// The constant part of the lever arm's origin: `p_e` plus the fixed CoP when it is not a
    /// variable (`R_e[:, x,y] z`).
    pub fn lever_origin(&self) -> Vector3<f64> {
        if self.cop_free {
            self.position
        } else {
            self.position + self.cop_offset(&self.cop.min())
        }
    }

    /// `R_e[:, x,y] z` (world axes, m).
    pub fn cop_offset(&self, z: &Vector2<f64>) -> Vector3<f64> {
        self.rotation.column(0) * z.x + self.rotation.column(1) * z.y
    }

    /// The surface normal `R_e[:, z]`.
    pub fn normal(&self) -> Vector3<f64> {
        self.rotation.column(2).into_owned()
    }
}

/// A via point on the grid: step, target (relative to the origin) and weight.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GridViaPoint {
    pub step: usize,
    pub com: Vector3<f64>,
    pub weight: Vector3<f64>,
}

/// The validated, immutable problem.
#[derive(Clone, Debug)]
pub(crate) struct Problem {
    pub model: CentroidalModel,
    pub mass: f64,
    pub grid: TimeGrid,
    /// Number of steps `N` (samples `0..=N`).
    pub steps: usize,
    /// Problem coordinates are world coordinates minus this point (the initial CoM), so that
    /// the conic solver sees small numbers on long walks.
    pub origin: Vector3<f64>,
    /// The initial state in problem coordinates.
    pub initial: CentroidalState,
    pub goal: Vector3<f64>,
    pub via: Vec<GridViaPoint>,
    pub yaw_torque_limit: f64,
    /// The description's weights in SI units ([`CostWeights::to_si`]).
    pub weights: CostWeights,
    pub settings: SolverSettings,
    /// The contact plan with the description's friction and CoP overrides applied.
    pub plan: ContactPlan,
    pub reach: Vec<ReachLimit>,
    /// The heading the reach offsets turn with (see [`MotionDescription::heading`]).
    pub heading: Option<HeadingProfile>,
    /// The first dynamics pass's reference of the angular momentum's z at each step `0..=N`
    /// (kg·m²/s): `I_z (ψ(t_i) − ψ(t_{i−1}))/Δt`, zero without a heading.
    pub yaw_momentum: Vec<f64>,
    /// Active contacts of every step `1..=N`, in plan order: `contacts[offsets[i]..offsets[i+1]]`
    /// (step 0's range is empty: its forces are not decision variables, see
    /// [`crate::start`]).
    pub contacts: Vec<ActiveContact>,
    pub offsets: Vec<usize>,
    /// The contacts active at step 0.
    pub start_contacts: Vec<ActiveContact>,
    /// The contact forces of sample 0, one per contact of `start_contacts` (SI, world axes):
    /// the static equilibrium of the initial state (see [`crate::start`]).
    pub start_forces: Vec<ContactForce>,
}

impl Problem {
    /// Validates `d` (see [`KinoError`] for every check) and tabulates the contacts.
    pub fn new(d: &MotionDescription) -> Result<Self, KinoError> {
        check_positive("mass", d.mass)?;
        let model = CentroidalModel::new(d.mass)?;
        let (grid, steps) = grid_of(d)?;
        check_boundary_and_limits(d)?;
        let plan = effective_plan(&d.contact_plan, d.friction, d.cop_box)?;
        let origin = d.initial_state.com;
        let via = via_points_on_grid(d, &grid, steps, origin)?;
        check_size(
            "number of effector-steps (effectors × samples)",
            plan.len().saturating_mul(steps + 1),
            MAX_EFFECTOR_STEPS,
        )?;
        let reach_of = reach_by_effector(&plan, &d.reach)?;
        let heading = d.heading.as_ref();
        let active_at = |i| active_contacts(&plan, &reach_of, heading, grid.time(i), origin);
        let start_contacts = active_at(0);
        let (contacts, offsets) = contacts_by_step(steps, active_at);
        let initial = CentroidalState {
            com: Vector3::zeros(),
            ..d.initial_state
        };
        let mut problem = Self {
            model,
            mass: d.mass,
            grid,
            steps,
            origin,
            initial,
            goal: d.com_goal - origin,
            via,
            yaw_torque_limit: d.yaw_torque_limit,
            weights: d.weights.to_si(d.mass, d.length_scale()),
            settings: d.settings,
            plan,
            reach: d.reach.clone(),
            heading: d.heading.clone(),
            yaw_momentum: yaw_momentum(d, &grid, steps),
            contacts,
            offsets,
            start_contacts,
            start_forces: Vec::new(),
        };
        problem.check_reach()?;
        problem.check_targets()?;
        problem.check_support()?;
        problem.check_initial_motion()?;
        problem.start_forces = crate::start::equilibrium_forces(&problem)?;
        Ok(problem)
    }

    /// The contacts active at step `i`.
    pub fn step_contacts(&self, i: usize) -> &[ActiveContact] {
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.contacts[a..b],
            _ => &[],
        }
    }

    /// Whether a torque variable is created for each contact.
    pub fn torque_free(&self) -> bool {
        self.yaw_torque_limit > 0.0
    }

    /// Gravity on world axes (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        GRAVITY
    }

    /// Necessary conditions of the reach constraints (2f): the initial CoM within reach of the
    /// contacts active at the start, and, at every step, every two limited contacts close
    /// enough for one CoM to reach both (`‖(p_a − o_a) − (p_b − o_b)‖ <= L_a + L_b`).
    fn check_reach(&self) -> Result<(), KinoError> {
        let name = |e: usize| {
            self.plan
                .effector(e)
                .map_or_else(String::new, |c| c.name().to_owned())
        };
        for c in &self.start_contacts {
            if let Some((l, o)) = c.reach {
                let d = (c.position - (self.initial.com + o)).norm();
                if d > l {
                    return Err(KinoError::FootholdOutOfReach {
                        effector: name(c.effector),
                        time: self.grid.t0(),
                        reason: format!(
                            "the initial CoM's hip point is {d:.4} m from the contact, beyond the maximum length {l} m"
                        ),
                    });
                }
            }
        }
        for i in 0..=self.steps {
            let cs = if i == 0 {
                &self.start_contacts[..]
            } else {
                self.step_contacts(i)
            };
            for (k, a) in cs.iter().enumerate() {
                let Some((la, oa)) = a.reach else { continue };
                for b in &cs[k + 1..] {
                    let Some((lb, ob)) = b.reach else { continue };
                    let d = ((a.position - oa) - (b.position - ob)).norm();
                    if d > la + lb {
                        return Err(KinoError::FootholdOutOfReach {
                            effector: name(b.effector),
                            time: self.grid.time(i),
                            reason: format!(
                                "its hip ball is {d:.4} m from that of {}, beyond the sum of the maximum lengths {} m",
                                name(a.effector),
                                la + lb
                            ),
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

impl Problem {
    /// The contacts active at step `i`, sample 0's being those of the start.
    fn contacts_at(&self, i: usize) -> &[ActiveContact] {
        if i == 0 {
            &self.start_contacts
        } else {
            self.step_contacts(i)
        }
    }

    /// The CoM targets (the goal and every via point) each within the reach limits of the
    /// contacts active at its step, on the axes its weight pulls (a zero weight leaves its
    /// axis free): a target that no CoM meeting the limits can reach would only be missed.
    fn check_targets(&self) -> Result<(), KinoError> {
        let goal = (self.steps, self.goal, self.weights.com_final);
        let vias = self.via.iter().map(|v| (v.step, v.com, v.weight));
        for (index, (step, com, weight)) in std::iter::once(goal).chain(vias).enumerate() {
            for c in self.contacts_at(step) {
                let Some((length, offset)) = c.reach else {
                    continue;
                };
                let gap = (c.position - (com + offset))
                    .zip_map(&weight, |d, w| if w > 0.0 { d } else { 0.0 });
                let excess = gap.norm() - length;
                if excess > TARGET_TOLERANCE {
                    return Err(KinoError::TargetOutOfReach {
                        target: if index == 0 {
                            "CoM goal".to_owned()
                        } else {
                            format!("via point {}", index - 1)
                        },
                        effector: self.effector_name(c.effector),
                        time: self.grid.time(step),
                        excess,
                    });
                }
            }
        }
        Ok(())
    }

    /// The name of effector `e`.
    fn effector_name(&self, e: usize) -> String {
        self.plan
            .effector(e)
            .map_or_else(String::new, |c| c.name().to_owned())
    }
}

/// Excess over a reach limit (m) from which a CoM target is out of reach.
const TARGET_TOLERANCE: f64 = 1e-9;

/// The plan with every phase's friction and CoP box replaced by the overrides (if given).
fn effective_plan(
    plan: &ContactPlan,
    friction: Option<f64>,
    cop: Option<CopBox>,
) -> Result<ContactPlan, KinoError> {
    if friction.is_none() && cop.is_none() {
        return Ok(plan.clone());
    }
    let effectors = plan
        .effectors()
        .iter()
        .map(|e| {
            let phases = e
                .phases()
                .iter()
                .map(|p| {
                    ContactPhase::new(
                        p.start(),
                        p.end(),
                        p.position(),
                        p.orientation(),
                        friction.unwrap_or(p.friction()),
                        cop.unwrap_or(p.cop_box()),
                    )
                })
                .collect::<Result<Vec<_>, _>>()?;
            EffectorContacts::new(e.name(), phases)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ContactPlan::new(effectors)?)
}

/// What the number of steps is called in errors.
const STEPS: &str = "number of steps (horizon / dt)";

/// The grid of `d` and its number of steps `N = horizon / dt` (a whole number within
/// [`GRID_TOLERANCE`] of a step, at most [`MAX_STEPS`]).
fn grid_of(d: &MotionDescription) -> Result<(TimeGrid, usize), KinoError> {
    check_positive("time step", d.dt)?;
    check_finite("start time", &[d.start_time])?;
    check_finite("horizon", &[d.horizon])?;
    let grid = TimeGrid::new(d.start_time, d.dt)?;
    let ratio = d.horizon / d.dt;
    let steps = ratio.round();
    if steps > MAX_STEPS as f64 {
        // Saturating: a ratio beyond `usize::MAX` reports `usize::MAX`.
        return Err(KinoError::ProblemTooLarge {
            what: STEPS.to_owned(),
            size: steps as usize,
            limit: MAX_STEPS,
        });
    }
    if !(steps >= 1.0 && (ratio - steps).abs() <= GRID_TOLERANCE) {
        return Err(KinoError::HorizonNotWholeSteps {
            horizon: d.horizon,
            dt: d.dt,
        });
    }
    Ok((grid, steps as usize))
}

/// The initial state, the goal, the weights, the settings, the friction override, the
/// yaw-torque limit and a non-empty contact plan.
fn check_boundary_and_limits(d: &MotionDescription) -> Result<(), KinoError> {
    let s = &d.initial_state;
    for (what, v) in [
        ("initial state, CoM", &s.com),
        ("initial state, linear momentum", &s.linear_momentum),
        ("initial state, angular momentum", &s.angular_momentum),
        ("CoM goal", &d.com_goal),
    ] {
        check_finite(what, v.as_slice())?;
    }
    d.weights.validate()?;
    d.settings.validate()?;
    if let Some(mu) = d.friction {
        check_positive("friction override", mu)?;
    }
    check_range("yaw torque limit", d.yaw_torque_limit, 0.0, f64::INFINITY)?;
    check_range("yaw inertia", d.yaw_inertia, 0.0, f64::INFINITY)?;
    if d.contact_plan.is_empty() {
        return Err(KinoError::NoEffector);
    }
    Ok(())
}

/// The via points of `d` at their nearest grid steps, relative to `origin`; each must lie
/// within the horizon (to [`GRID_TOLERANCE`] of a step).
fn via_points_on_grid(
    d: &MotionDescription,
    grid: &TimeGrid,
    steps: usize,
    origin: Vector3<f64>,
) -> Result<Vec<GridViaPoint>, KinoError> {
    let end = grid.time(steps);
    let tol = GRID_TOLERANCE * d.dt;
    let mut via = Vec::with_capacity(d.via_points.len());
    for (index, v) in d.via_points.iter().enumerate() {
        check_finite(&format!("via point {index}, time"), &[v.time])?;
        check_finite(&format!("via point {index}, CoM"), v.com.as_slice())?;
        for (axis, &w) in ["x", "y", "z"].iter().zip(v.weight.iter()) {
            crate::weights::check_weight(&format!("via point {index}, weight.{axis}"), w)?;
        }
        if v.time < d.start_time - tol || v.time > end + tol {
            return Err(KinoError::OutOfRange {
                what: format!("via point {index}, time"),
                value: v.time,
                valid: format!("the horizon [{}, {end}] s", d.start_time),
            });
        }
        let step = ((v.time - d.start_time) / d.dt)
            .round()
            .clamp(0.0, steps as f64) as usize;
        via.push(GridViaPoint {
            step,
            com: v.com - origin,
            weight: v.weight,
        });
    }
    Ok(via)
}

/// Per effector of `plan`, its reach limit `(L_e, o_e)`, if any (at most one per effector).
fn reach_by_effector(
    plan: &ContactPlan,
    reach: &[ReachLimit],
) -> Result<Vec<Option<Reach>>, KinoError> {
    let mut reach_of: Vec<Option<Reach>> = vec![None; plan.len()];
    for r in reach {
        let name = || r.effector().to_owned();
        let e = plan
            .effector_index(r.effector())
            .map_err(|_| KinoError::UnknownName {
                kind: REACH_EFFECTOR.to_owned(),
                name: name(),
            })?;
        if reach_of[e].replace((r.max_length(), r.offset())).is_some() {
            return Err(KinoError::DuplicateName {
                kind: REACH_EFFECTOR.to_owned(),
                name: name(),
            });
        }
    }
    Ok(reach_of)
}

/// A reach limit `(L_e, o_e)`: maximum length (m) and hip offset (world, m).
type Reach = (f64, Vector3<f64>);

/// What a reach limit's effector name is called in errors.
const REACH_EFFECTOR: &str = "reach-limit effector";

/// The first dynamics pass's yaw-momentum reference at each step `0..=steps`:
/// `I_z (ψ(t_i) − ψ(t_{i−1}))/Δt` (kg·m²/s), the rate the kinematics' base orientation
/// reference turns at over the step to `t_i`; zero without a heading.
fn yaw_momentum(d: &MotionDescription, grid: &TimeGrid, steps: usize) -> Vec<f64> {
    let dt = grid.dt();
    (0..=steps)
        .map(|i| {
            d.heading.as_ref().map_or(0.0, |h| {
                let t = grid.time(i);
                d.yaw_inertia * (h.yaw_at(t) - h.yaw_at(t - dt)) / dt
            })
        })
        .collect()
}

/// The contacts active at `t`, in plan order, in problem coordinates, with their reach
/// offsets turned with `heading` to `t`.
fn active_contacts(
    plan: &ContactPlan,
    reach_of: &[Option<Reach>],
    heading: Option<&HeadingProfile>,
    t: f64,
    origin: Vector3<f64>,
) -> Vec<ActiveContact> {
    reach_of
        .iter()
        .enumerate()
        .filter_map(|(e, reach)| {
            plan.active_phase(e, t).map(|phase| {
                let cop = phase.cop_box();
                ActiveContact {
                    effector: e,
                    position: phase.position() - origin,
                    rotation: phase.rotation(),
                    friction: phase.friction(),
                    cop,
                    cop_free: cop.min() != cop.max(),
                    reach: reach.map(|(length, offset)| {
                        (
                            length,
                            heading.map_or(offset, |h| h.turn_vector(t, &offset)),
                        )
                    }),
                }
            })
        })
        .collect()
}

/// The active contacts of steps `1..=steps` in one list, and the offsets of each step's
/// range in it (step 0's range is empty).
fn contacts_by_step(
    steps: usize,
    active_at: impl Fn(usize) -> Vec<ActiveContact>,
) -> (Vec<ActiveContact>, Vec<usize>) {
    let mut contacts = Vec::new();
    let mut offsets = Vec::with_capacity(steps + 2);
    offsets.push(0);
    for i in 1..=steps {
        offsets.push(contacts.len());
        contacts.extend(active_at(i));
    }
    offsets.push(contacts.len());
    (contacts, offsets)
}
