//! Contact plans: per effector, a time-ordered list of contact phases.
//!
//! A contact phase holds an effector (a foot) on a surface during `[start, end)`: at a fixed
//! contact position `p_e` (world, m) with a contact orientation `R_e` (world from contact frame;
//! its z column is the surface normal, pointing out of the surface), a friction coefficient `μ`
//! and a centre-of-pressure box in the contact frame's x, y (a zero box is a point foot).
//!
//! # Activity rule
//! A phase is active at `t` iff `start - TIME_TOLERANCE <= t < end - TIME_TOLERANCE` (see
//! [`crate::time`]). An effector is in contact at `t` iff one of its phases is active. On the
//! planning grid, step `i` is at `t_i = t0 + i·dt` ([`TimeGrid::time`](crate::TimeGrid::time)), and
//! the contact state of step `i` is the contact state at `t_i`. Phases of one effector must not
//! overlap; phases that touch (`end` of one = `start` of the next) are allowed.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::time::interval_contains;
use crate::{CentroidalError, TIME_TOLERANCE, check};

/// A centre-of-pressure box `[min.x, max.x] × [min.y, max.y]` in the contact frame (m).
///
/// The CoP `z` of a contact is a point of the contact surface, in the contact frame's x, y.
/// [`CopBox::point`] (all zeros) models a point foot: the CoP must be at the contact position.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CopBoxData")]
pub struct CopBox {
    min: Vector2<f64>,
    max: Vector2<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CopBoxData {
    min: Vector2<f64>,
    max: Vector2<f64>,
}

impl TryFrom<CopBoxData> for CopBox {
    type Error = CentroidalError;
    fn try_from(d: CopBoxData) -> Result<Self, Self::Error> {
        Self::checked(d.min, d.max, &|| "CoP box".to_owned())
    }
}

impl CopBox {
    /// A box with bounds `min <= max` on both axes (m, contact frame).
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], or [`CentroidalError::InvalidCopBox`] if `min > max` on
    /// an axis.
    pub fn new(min: Vector2<f64>, max: Vector2<f64>) -> Result<Self, CentroidalError> {
        Self::checked(min, max, &|| "CoP box".to_owned())
    }

    fn checked(
        min: Vector2<f64>,
        max: Vector2<f64>,
        what: &dyn Fn() -> String,
    ) -> Result<Self, CentroidalError> {
        check::finite2(&min, || format!("{}, min", what()))?;
        check::finite2(&max, || format!("{}, max", what()))?;
        for axis in 0..2 {
            if min[axis] > max[axis] {
                return Err(CentroidalError::InvalidCopBox {
                    what: what(),
                    axis,
                    min: min[axis],
                    max: max[axis],
                });
            }
        }
        Ok(Self { min, max })
    }

    /// The zero box of a point foot.
    #[must_use]
    pub fn point() -> Self {
        Self {
            min: Vector2::zeros(),
            max: Vector2::zeros(),
        }
    }

    /// A box centred on the contact position with half extents `half` (m, non-negative).
    ///
    /// # Errors
    /// As [`CopBox::new`] (a negative half extent gives `min > max`).
    pub fn centered(half: Vector2<f64>) -> Result<Self, CentroidalError> {
        Self::new(-half, half)
    }

    /// Lower bounds (m, contact frame x, y).
    #[must_use]
    pub fn min(&self) -> Vector2<f64> {
        self.min
    }

    /// Upper bounds (m, contact frame x, y).
    #[must_use]
    pub fn max(&self) -> Vector2<f64> {
        self.max
    }

    /// How far `z` lies outside the box, max-norm (m): 0 inside or on the boundary.
    #[must_use]
    pub fn violation(&self, z: &Vector2<f64>) -> f64 {
        (0..2)
            .map(|a| (z[a] - self.max[a]).max(self.min[a] - z[a]).max(0.0))
            .fold(0.0, f64::max)
    }
}

/// One contact of one effector: a time interval, a placement, friction and a CoP box.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ContactPhaseData")]
pub struct ContactPhase {
    start: f64,
    end: f64,
    position: Vector3<f64>,
    orientation: UnitQuaternion<f64>,
    friction: f64,
    cop: CopBox,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactPhaseData {
    start: f64,
    end: f64,
    position: Vector3<f64>,
    orientation: Quaternion<f64>,
    friction: f64,
    cop: CopBoxData,
}

impl TryFrom<ContactPhaseData> for ContactPhase {
    type Error = CentroidalError;
    fn try_from(d: ContactPhaseData) -> Result<Self, Self::Error> {
        Self::from_data(d, &|| "contact phase".to_owned())
    }
}

impl ContactPhase {
    /// A contact phase.
    ///
    /// - `start`, `end`: the interval `[start, end)` (s), finite, `end > start`;
    /// - `position`: contact position `p_e` (world, m): the origin of the contact frame, the
    ///   point the CoP is measured from;
    /// - `orientation`: `R_e`, world from contact frame; its z axis is the surface normal;
    /// - `friction`: Coulomb coefficient `μ > 0`;
    /// - `cop`: the CoP box in the contact frame's x, y.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::InvalidInterval`],
    /// [`CentroidalError::OutOfRange`].
    pub fn new(
        start: f64,
        end: f64,
        position: Vector3<f64>,
        orientation: UnitQuaternion<f64>,
        friction: f64,
        cop: CopBox,
    ) -> Result<Self, CentroidalError> {
        Self::from_data(
            ContactPhaseData {
                start,
                end,
                position,
                orientation: orientation.into_inner(),
                friction,
                cop: CopBoxData {
                    min: cop.min,
                    max: cop.max,
                },
            },
            &|| "contact phase".to_owned(),
        )
    }

    /// A point-foot contact on a horizontal surface (identity orientation, zero CoP box).
    ///
    /// # Errors
    /// As [`ContactPhase::new`].
    pub fn flat(
        start: f64,
        end: f64,
        position: Vector3<f64>,
        friction: f64,
    ) -> Result<Self, CentroidalError> {
        Self::new(
            start,
            end,
            position,
            UnitQuaternion::identity(),
            friction,
            CopBox::point(),
        )
    }

    pub(crate) fn from_data(
        d: ContactPhaseData,
        what: &dyn Fn() -> String,
    ) -> Result<Self, CentroidalError> {
        check::interval(d.start, d.end, what)?;
        check::finite3(&d.position, || format!("{}, position", what()))?;
        let orientation =
            check::unit_quaternion(d.orientation, || format!("{}, orientation", what()))?;
        check::positive(d.friction, || format!("{}, friction", what()))?;
        let cop = CopBox::checked(d.cop.min, d.cop.max, &|| format!("{}, CoP box", what()))?;
        Ok(Self {
            start: d.start,
            end: d.end,
            position: d.position,
            orientation,
            friction: d.friction,
            cop,
        })
    }

    /// Start of the phase: touchdown time (s).
    #[must_use]
    pub fn start(&self) -> f64 {
        self.start
    }

    /// End of the phase: lift-off time (s), excluded.
    #[must_use]
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Duration `end - start` (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// Whether the phase is active at `t`: `start - TIME_TOLERANCE <= t < end - TIME_TOLERANCE`.
    #[must_use]
    pub fn contains(&self, t: f64) -> bool {
        interval_contains(self.start, self.end, t)
    }

    /// Contact position `p_e` (world, m).
    #[must_use]
    pub fn position(&self) -> Vector3<f64> {
        self.position
    }

    /// Contact orientation `R_e` as a unit quaternion (world from contact frame).
    #[must_use]
    pub fn orientation(&self) -> UnitQuaternion<f64> {
        self.orientation
    }

    /// Contact orientation `R_e` as a rotation matrix (world from contact frame).
    #[must_use]
    pub fn rotation(&self) -> Matrix3<f64> {
        self.orientation.to_rotation_matrix().into_inner()
    }

    /// Surface normal `R_e[:, z]` (world, unit).
    #[must_use]
    pub fn normal(&self) -> Vector3<f64> {
        self.orientation * Vector3::z()
    }

    /// Friction coefficient `μ`.
    #[must_use]
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// The CoP box (contact frame x, y; m).
    #[must_use]
    pub fn cop_box(&self) -> CopBox {
        self.cop
    }

    /// The world point of a CoP `z` (contact frame x, y): `p_e + R_e[:, x,y] z` (m).
    #[must_use]
    pub fn cop_point(&self, z: &Vector2<f64>) -> Vector3<f64> {
        self.position + self.orientation * Vector3::new(z.x, z.y, 0.0)
    }
}

/// The contact phases of one named effector, sorted by start time, non-overlapping.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "EffectorContactsData")]
pub struct EffectorContacts {
    name: String,
    phases: Vec<ContactPhase>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct EffectorContactsData {
    name: String,
    phases: Vec<ContactPhaseData>,
}

impl TryFrom<EffectorContactsData> for EffectorContacts {
    type Error = CentroidalError;
    fn try_from(d: EffectorContactsData) -> Result<Self, Self::Error> {
        let name = d.name;
        let phases = d
            .phases
            .into_iter()
            .enumerate()
            .map(|(k, p)| ContactPhase::from_data(p, &|| format!("effector {name}, phase {k}")))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(name, phases)
    }
}

impl EffectorContacts {
    /// The phases of effector `name` (for Solo12 a foot frame name such as `FL_FOOT`). The
    /// phases are sorted by start time (stable), then checked for overlap.
    ///
    /// # Errors
    /// [`CentroidalError::OverlappingPhases`] if a phase starts before the previous one ends
    /// (beyond [`TIME_TOLERANCE`]).
    pub fn new(
        name: impl Into<String>,
        mut phases: Vec<ContactPhase>,
    ) -> Result<Self, CentroidalError> {
        let name = name.into();
        phases.sort_by(|a, b| a.start.total_cmp(&b.start));
        for k in 1..phases.len() {
            let (prev, next) = (&phases[k - 1], &phases[k]);
            if next.start < prev.end - TIME_TOLERANCE {
                return Err(CentroidalError::OverlappingPhases {
                    effector: name,
                    first: k - 1,
                    second: k,
                    first_end: prev.end,
                    second_start: next.start,
                });
            }
        }
        Ok(Self { name, phases })
    }

    /// The effector's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The phases, sorted by start time.
    #[must_use]
    pub fn phases(&self) -> &[ContactPhase] {
        &self.phases
    }

    /// Moves phase `phase` to `position` (world, m): the foothold of that contact changes, and
    /// its timing, orientation, friction and CoP box stay, so the phases stay sorted and
    /// disjoint. This is how a foothold of the plan is moved online (after a push, say) while
    /// everything that depends on the plan's timing stays valid. Allocates nothing.
    ///
    /// # Errors
    /// [`CentroidalError::OutOfRange`] if the effector has no phase `phase`;
    /// [`CentroidalError::NonFinite`] if `position` is not finite. The phases are unchanged on
    /// error.
    pub fn move_contact(
        &mut self,
        phase: usize,
        position: Vector3<f64>,
    ) -> Result<(), CentroidalError> {
        let count = self.phases.len();
        let name = &self.name;
        let Some(p) = self.phases.get_mut(phase) else {
            return Err(CentroidalError::OutOfRange {
                what: format!("effector {name}, phase index"),
                value: phase as f64,
                valid: format!("< {count} (the effector's phases)"),
            });
        };
        check::finite3(&position, || {
            format!("effector {name}, phase {phase}, moved position")
        })?;
        p.position = position;
        Ok(())
    }

    /// Index of the first phase that has not ended at `t` (`t < end - TIME_TOLERANCE`).
    fn first_unfinished(&self, t: f64) -> usize {
        self.phases.partition_point(|p| t >= p.end - TIME_TOLERANCE)
    }

    /// Index of the phase active at `t`, if any.
    #[must_use]
    pub fn active_phase_index(&self, t: f64) -> Option<usize> {
        let k = self.first_unfinished(t);
        self.phases.get(k).filter(|p| p.contains(t)).map(|_| k)
    }

    /// The phase active at `t`, if any.
    #[must_use]
    pub fn active_phase(&self, t: f64) -> Option<&ContactPhase> {
        self.active_phase_index(t).and_then(|k| self.phases.get(k))
    }

    /// Whether the effector is in contact at `t`.
    #[must_use]
    pub fn is_in_contact(&self, t: f64) -> bool {
        self.active_phase_index(t).is_some()
    }

    /// The current or next contact at `t`: the active phase (time until contact 0), else the
    /// first phase that starts after `t` (time until contact `start - t`, clamped at 0). `None`
    /// after the last lift-off.
    #[must_use]
    pub fn next_contact(&self, t: f64) -> Option<NextContact> {
        self.next_from(self.first_unfinished(t), t)
    }

    /// [`EffectorContacts::next_contact`] at `t`, given the first phase `k` unfinished at `t`.
    fn next_from(&self, k: usize, t: f64) -> Option<NextContact> {
        let p = self.phases.get(k)?;
        let time_until = if p.contains(t) {
            0.0
        } else {
            (p.start - t).max(0.0)
        };
        Some(NextContact {
            phase: k,
            time_until,
            position: p.position,
            orientation: p.orientation,
        })
    }

    /// [`EffectorContacts::previous_phase`], [`EffectorContacts::active_phase`] and
    /// [`EffectorContacts::next_contact`] at `t`, from one search of the phases.
    #[must_use]
    pub fn around(&self, t: f64) -> PhasesAround<'_> {
        self.around_index(self.first_unfinished(t), t)
    }

    /// [`EffectorContacts::around`], searching forward from `cursor`, which it leaves at the
    /// first phase unfinished at `t`: for times that move forward, as a planner's steps do,
    /// the search is a step or none. Any `cursor` gives the same answer (one past `t`, or
    /// out of range, falls back to the binary search).
    #[must_use]
    pub fn around_from(&self, t: f64, cursor: &mut usize) -> PhasesAround<'_> {
        let finished = |k: usize| t >= self.phases[k].end - TIME_TOLERANCE;
        let mut k = *cursor;
        if k > self.phases.len() || (k > 0 && !finished(k - 1)) {
            k = self.first_unfinished(t);
        } else {
            while k < self.phases.len() && finished(k) {
                k += 1;
            }
        }
        *cursor = k;
        self.around_index(k, t)
    }

    /// The phases around `t`, given the first phase `k` unfinished at `t`.
    fn around_index(&self, k: usize, t: f64) -> PhasesAround<'_> {
        PhasesAround {
            previous: k.checked_sub(1).and_then(|p| self.phases.get(p)),
            active: self.phases.get(k).filter(|p| p.contains(t)),
            next: self.next_from(k, t),
        }
    }

    /// The last phase that ended at or before `t`, if any.
    #[must_use]
    pub fn previous_phase(&self, t: f64) -> Option<&ContactPhase> {
        self.first_unfinished(t)
            .checked_sub(1)
            .and_then(|k| self.phases.get(k))
    }
}

/// An effector's phases around some time `t` (see [`EffectorContacts::around`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhasesAround<'a> {
    /// The last phase that ended at or before `t`.
    pub previous: Option<&'a ContactPhase>,
    /// The phase active at `t`.
    pub active: Option<&'a ContactPhase>,
    /// The current or next contact at `t`.
    pub next: Option<NextContact>,
}

/// The current or next contact of an effector at some time.
///
/// This is what the learned planner encodes per effector and time step: the contact duration
/// feature is [`time_until`](Self::time_until) (zero while in contact) and the contact location
/// is [`position`](Self::position). (Deserialization checks finiteness and the unit norm of the
/// orientation.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "NextContactData")]
pub struct NextContact {
    /// Index of the phase in the effector's phase list.
    pub phase: usize,
    /// Time until touchdown (s); 0 while in contact.
    pub time_until: f64,
    /// Contact position `p_e` (world, m).
    pub position: Vector3<f64>,
    /// Contact orientation `R_e` (world from contact frame).
    pub orientation: UnitQuaternion<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NextContactData {
    phase: usize,
    time_until: f64,
    position: Vector3<f64>,
    orientation: Quaternion<f64>,
}

impl TryFrom<NextContactData> for NextContact {
    type Error = CentroidalError;
    fn try_from(d: NextContactData) -> Result<Self, Self::Error> {
        check::finite(d.time_until, || "next contact, time until".to_owned())?;
        check::finite3(&d.position, || "next contact, position".to_owned())?;
        Ok(Self {
            phase: d.phase,
            time_until: d.time_until,
            position: d.position,
            orientation: check::unit_quaternion(d.orientation, || {
                "next contact, orientation".to_owned()
            })?,
        })
    }
}

/// A contact plan: the contact phases of every effector.
///
/// Effectors are addressed by their index in this plan (the order given at construction) or by
/// name through [`ContactPlan::effector_index`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ContactPlanData")]
pub struct ContactPlan {
    effectors: Vec<EffectorContacts>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactPlanData {
    effectors: Vec<EffectorContactsData>,
}

impl TryFrom<ContactPlanData> for ContactPlan {
    type Error = CentroidalError;
    fn try_from(d: ContactPlanData) -> Result<Self, Self::Error> {
        let effectors = d
            .effectors
            .into_iter()
            .map(EffectorContacts::try_from)
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(effectors)
    }
}

crate::json::json_io!(ContactPlan, ContactPlanData);

impl ContactPlan {
    /// A plan from the effectors' phase lists, in the effector order to use everywhere.
    ///
    /// # Errors
    /// [`CentroidalError::DuplicateName`] if two effectors have the same name.
    pub fn new(effectors: Vec<EffectorContacts>) -> Result<Self, CentroidalError> {
        for (k, e) in effectors.iter().enumerate() {
            if effectors[..k].iter().any(|o| o.name == e.name) {
                return Err(CentroidalError::duplicate_effector(e.name.clone()));
            }
        }
        Ok(Self { effectors })
    }

    /// The effectors, in plan order.
    #[must_use]
    pub fn effectors(&self) -> &[EffectorContacts] {
        &self.effectors
    }

    /// Effector `e`, if it exists.
    #[must_use]
    pub fn effector(&self, e: usize) -> Option<&EffectorContacts> {
        self.effectors.get(e)
    }

    /// Moves phase `phase` of effector `effector` to `position` (world, m), as
    /// [`EffectorContacts::move_contact`]: timing, orientation, friction and CoP box stay.
    /// Allocates nothing.
    ///
    /// # Errors
    /// [`CentroidalError::OutOfRange`] for an effector or phase index out of range,
    /// [`CentroidalError::NonFinite`] for a position that is not finite. The plan is unchanged
    /// on error.
    pub fn move_contact(
        &mut self,
        effector: usize,
        phase: usize,
        position: Vector3<f64>,
    ) -> Result<(), CentroidalError> {
        let count = self.effectors.len();
        let Some(contacts) = self.effectors.get_mut(effector) else {
            return Err(CentroidalError::OutOfRange {
                what: "effector index of the contact plan".to_owned(),
                value: effector as f64,
                valid: format!("< {count} (the plan's effectors)"),
            });
        };
        contacts.move_contact(phase, position)
    }

    /// Number of effectors.
    #[must_use]
    pub fn len(&self) -> usize {
        self.effectors.len()
    }

    /// Whether the plan has no effector.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.effectors.is_empty()
    }

    /// The effectors' names, in plan order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.effectors.iter().map(EffectorContacts::name)
    }

    /// The index of effector `name`.
    ///
    /// # Errors
    /// [`CentroidalError::UnknownName`].
    pub fn effector_index(&self, name: &str) -> Result<usize, CentroidalError> {
        self.effectors
            .iter()
            .position(|e| e.name == name)
            .ok_or_else(|| CentroidalError::unknown_effector(name))
    }

    /// The phase of effector `e` active at `t` (`None` in swing, or if `e` is out of range).
    #[must_use]
    pub fn active_phase(&self, e: usize, t: f64) -> Option<&ContactPhase> {
        self.effectors.get(e).and_then(|c| c.active_phase(t))
    }

    /// Whether effector `e` is in contact at `t` (`false` if `e` is out of range).
    #[must_use]
    pub fn is_in_contact(&self, e: usize, t: f64) -> bool {
        self.active_phase(e, t).is_some()
    }

    /// The contact flags of every effector at `t`, in plan order.
    #[must_use]
    pub fn contact_flags(&self, t: f64) -> Vec<bool> {
        self.effectors.iter().map(|e| e.is_in_contact(t)).collect()
    }

    /// Writes the contact flags at `t` into `flags` without allocating.
    ///
    /// # Errors
    /// [`CentroidalError::DimensionMismatch`] if `flags.len()` is not the number of effectors.
    pub fn contact_flags_into(&self, t: f64, flags: &mut [bool]) -> Result<(), CentroidalError> {
        check::length(self.effectors.len(), flags.len(), || {
            "contact flags".to_owned()
        })?;
        for (f, e) in flags.iter_mut().zip(&self.effectors) {
            *f = e.is_in_contact(t);
        }
        Ok(())
    }

    /// Number of effectors in contact at `t`.
    #[must_use]
    pub fn contact_count(&self, t: f64) -> usize {
        self.effectors.iter().filter(|e| e.is_in_contact(t)).count()
    }

    /// The current or next contact of effector `e` at `t` (see
    /// [`EffectorContacts::next_contact`]).
    #[must_use]
    pub fn next_contact(&self, e: usize, t: f64) -> Option<NextContact> {
        self.effectors.get(e).and_then(|c| c.next_contact(t))
    }

    /// The latest end of any phase (s), `None` if the plan has no phase.
    #[must_use]
    pub fn end_time(&self) -> Option<f64> {
        self.effectors
            .iter()
            .flat_map(|e| e.phases.iter().map(|p| p.end))
            .reduce(f64::max)
    }
}
