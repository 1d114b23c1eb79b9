//! Nominal footholds: effector names, their ground contact points in the robot's ground frame,
//! and the swing order of a static walk.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{CentroidalError, check};

/// Nominal footholds of a legged robot standing: one ground contact point per named effector,
/// in the robot's ground frame (origin on the ground under the CoM, x along the heading, z up;
/// see [`crate::gait`]), and the order in which a static walk swings them.
///
/// Contact plans built from these footholds list the effectors in this order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FootholdsData")]
pub struct Footholds {
    names: Vec<String>,
    positions: Vec<Vector3<f64>>,
    swing_order: Vec<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FootholdsData {
    names: Vec<String>,
    positions: Vec<Vector3<f64>>,
    swing_order: Vec<usize>,
}

impl TryFrom<FootholdsData> for Footholds {
    type Error = CentroidalError;
    fn try_from(d: FootholdsData) -> Result<Self, Self::Error> {
        let footholds = Self::new(d.names, d.positions)?;
        check::length(footholds.len(), d.swing_order.len(), || {
            "footholds, swing order".to_owned()
        })?;
        let mut seen = vec![false; footholds.len()];
        for &k in &d.swing_order {
            match seen.get_mut(k) {
                Some(s) if !*s => *s = true,
                _ => {
                    return Err(CentroidalError::OutOfRange {
                        what: "footholds, swing order entry".to_owned(),
                        value: k as f64,
                        valid: format!("each of 0..{} once", footholds.len()),
                    });
                }
            }
        }
        Ok(Self {
            swing_order: d.swing_order,
            ..footholds
        })
    }
}

impl Footholds {
    /// Footholds `positions[k]` (ground points, robot's ground frame, m) of effectors
    /// `names[k]`; the swing order is the order given (change it with
    /// [`Footholds::with_swing_order`]).
    ///
    /// # Errors
    /// [`CentroidalError::Empty`], [`CentroidalError::DimensionMismatch`],
    /// [`CentroidalError::NonFinite`], [`CentroidalError::DuplicateName`].
    pub fn new(names: Vec<String>, positions: Vec<Vector3<f64>>) -> Result<Self, CentroidalError> {
        if names.is_empty() {
            return Err(CentroidalError::Empty {
                what: "footholds".to_owned(),
            });
        }
        check::length(names.len(), positions.len(), || {
            "foothold positions".to_owned()
        })?;
        for (k, (n, p)) in names.iter().zip(&positions).enumerate() {
            check::finite3(p, || format!("foothold {n}"))?;
            if names[..k].contains(n) {
                return Err(CentroidalError::duplicate_effector(n.clone()));
            }
        }
        let swing_order = (0..names.len()).collect();
        Ok(Self {
            names,
            positions,
            swing_order,
        })
    }

    /// Footholds from parts the caller guarantees consistent: names unique and as many as
    /// the finite positions, `swing_order` a permutation of their indices (the presets).
    pub(super) fn from_parts_unchecked(
        names: Vec<String>,
        positions: Vec<Vector3<f64>>,
        swing_order: Vec<usize>,
    ) -> Self {
        Self {
            names,
            positions,
            swing_order,
        }
    }

    /// These footholds swinging in the order of `names` (each effector exactly once).
    ///
    /// # Errors
    /// [`CentroidalError::DimensionMismatch`], [`CentroidalError::UnknownName`],
    /// [`CentroidalError::DuplicateName`].
    pub fn with_swing_order(mut self, names: &[&str]) -> Result<Self, CentroidalError> {
        check::length(self.len(), names.len(), || "swing order".to_owned())?;
        let mut order = Vec::with_capacity(names.len());
        for (k, name) in names.iter().enumerate() {
            let e = self
                .index(name)
                .ok_or_else(|| CentroidalError::unknown_effector(*name))?;
            if names[..k].contains(name) {
                return Err(CentroidalError::duplicate_effector(*name));
            }
            order.push(e);
        }
        self.swing_order = order;
        Ok(self)
    }

    /// Number of effectors.
    #[must_use]
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Always `false`: footholds hold at least one effector.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The effector names, in plan order.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The nominal ground contact points (robot's ground frame, m), in plan order.
    #[must_use]
    pub fn positions(&self) -> &[Vector3<f64>] {
        &self.positions
    }

    /// The swing order as indices into [`Footholds::names`].
    #[must_use]
    pub fn swing_order(&self) -> &[usize] {
        &self.swing_order
    }

    /// The index of effector `name`, if present.
    #[must_use]
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The centroid of the footholds (robot's ground frame, m).
    #[must_use]
    pub fn centroid(&self) -> Vector3<f64> {
        self.positions.iter().sum::<Vector3<f64>>() / self.len() as f64
    }
}
