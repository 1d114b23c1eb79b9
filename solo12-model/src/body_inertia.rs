//! Merging links into bodies and checking that an inertia is physical.
//!
//! A rigid body's rotational inertia about its centre of mass has principal moments
//! `λ₁ ≤ λ₂ ≤ λ₃` that are non-negative and obey the triangle inequality `λ₁ + λ₂ ≥ λ₃`
//! (each is an integral of `ρ (r² − r_k²)`). The check measures how far an inertia is from that:
//! the violation `v = max(−λ₁, λ₃ − λ₁ − λ₂, 0)` in kg·m², against the largest moment `λ₃`:
//!
//! - `v ≤ ROUNDING_RELATIVE · λ₃ + ROUNDING_ABSOLUTE` (1e-9 relative, 1e-12 kg·m²): physical,
//!   up to the rounding of the description's numbers and of the merge;
//! - `v ≤ TOLERANCE_RELATIVE · λ₃ + TOLERANCE_ABSOLUTE` (1e-3 relative, 1e-9 kg·m², about a
//!   gram at a millimetre): within tolerance, accepted with a warning;
//! - beyond: not physical.

use nalgebra::{Matrix3, SymmetricEigen};

use crate::error::ModelError;
use crate::model::Joint;
use crate::spatial::{Inertia, Placement};
use crate::warning::ModelWarning;

/// Relative part of the rounding bound on the violation.
pub(crate) const ROUNDING_RELATIVE: f64 = 1e-9;
/// Absolute part of the rounding bound on the violation (kg·m²).
pub(crate) const ROUNDING_ABSOLUTE: f64 = 1e-12;
/// Relative part of the tolerance on the violation.
pub(crate) const TOLERANCE_RELATIVE: f64 = 1e-3;
/// Absolute part of the tolerance on the violation (kg·m²).
pub(crate) const TOLERANCE_ABSOLUTE: f64 = 1e-9;

/// How physical a rotational inertia is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Physicality {
    /// Physical up to rounding.
    Physical,
    /// Not physical by `violation` kg·m², within the tolerance.
    WithinTolerance { violation: f64 },
    /// Not physical beyond the tolerance.
    NotPhysical,
}

/// The principal moments of a symmetric 3×3 tensor, ascending.
pub(crate) fn principal_moments(rotational: &Matrix3<f64>) -> [f64; 3] {
    let eig = SymmetricEigen::new(*rotational).eigenvalues;
    let mut e = [eig[0], eig[1], eig[2]];
    e.sort_by(f64::total_cmp);
    e
}

/// Classifies principal moments (ascending) by the rule of the module documentation.
pub(crate) fn physicality(moments: &[f64; 3]) -> Physicality {
    let [l1, l2, l3] = *moments;
    let violation = (-l1).max(l3 - l1 - l2).max(0.0);
    let scale = l3.abs();
    if violation <= ROUNDING_RELATIVE * scale + ROUNDING_ABSOLUTE {
        Physicality::Physical
    } else if violation <= TOLERANCE_RELATIVE * scale + TOLERANCE_ABSOLUTE {
        Physicality::WithinTolerance { violation }
    } else {
        Physicality::NotPhysical
    }
}

/// The inertia of a union of links in a joint frame: mass, centre of mass and rotational
/// inertia about it, summed part by part with [`Inertia::combined`] (masses of any sign; a
/// negative mass is what [`Bodies::merge`] reports).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BodySum {
    inertia: Inertia,
}

impl BodySum {
    /// Adds a link whose inertia `link` is expressed in its own frame, placed at `placement`
    /// in the joint frame.
    pub(crate) fn add(&mut self, link: &Inertia, placement: &Placement) {
        self.inertia = self.inertia.combined(&link.transformed(placement));
    }

    /// Total mass (kg).
    pub(crate) fn mass(&self) -> f64 {
        self.inertia.mass
    }

    /// The union as an inertia in the joint frame.
    pub(crate) fn inertia(&self) -> Inertia {
        self.inertia
    }

    fn is_finite(&self) -> bool {
        let i = &self.inertia;
        i.mass.is_finite()
            && i.lever.iter().all(|x| x.is_finite())
            && i.rotational.iter().all(|x| x.is_finite())
    }
}

/// The bodies of the moving joints as links are merged into them, in joint order, with the
/// robot's total mass and the warnings about single links.
#[derive(Debug, Default)]
pub(crate) struct Bodies {
    sums: Vec<BodySum>,
    /// Per joint, the link that the joint carries (the body's name).
    links: Vec<String>,
    total_mass: f64,
    warnings: Vec<ModelWarning>,
}

impl Bodies {
    /// Merges link `name` with `inertia` (in its own frame) into the body of `joint`
    /// (its index and name; `None` for the world), placed at `placement` in the joint frame.
    /// The first link merged into a joint's body names the body.
    pub(crate) fn merge(
        &mut self,
        name: &str,
        inertia: &Inertia,
        joint: Option<(usize, &str)>,
        placement: &Placement,
    ) -> Result<(), ModelError> {
        let overflow = |quantity| ModelError::Overflow {
            link: name.to_owned(),
            quantity,
        };
        self.total_mass += inertia.mass;
        if !self.total_mass.is_finite() {
            return Err(overflow("total mass"));
        }
        let principal_moments = principal_moments(&inertia.rotational);
        if inertia.mass < 0.0 || physicality(&principal_moments) == Physicality::NotPhysical {
            self.warnings.push(ModelWarning::LinkInertiaNotPhysical {
                link: name.to_owned(),
                mass: inertia.mass,
                principal_moments,
                merged_into: joint.map(|(_, joint)| joint.to_owned()),
            });
        }
        let Some((j, _)) = joint else {
            return Ok(());
        };
        while self.sums.len() <= j {
            self.sums.push(BodySum::default());
            self.links.push(name.to_owned());
        }
        self.sums[j].add(inertia, placement);
        if !self.sums[j].is_finite() {
            return Err(overflow("body inertia"));
        }
        Ok(())
    }

    /// Checks every body by the rule of the module documentation and stores its inertia in its
    /// joint. A body with negative mass or beyond the tolerance is an error naming it; the
    /// warnings (single links, bodies within the tolerance, massless bodies) are returned.
    pub(crate) fn check_into(self, joints: &mut [Joint]) -> Result<Vec<ModelWarning>, ModelError> {
        let mut warnings = self.warnings;
        for ((joint, sum), body) in joints.iter_mut().zip(&self.sums).zip(self.links) {
            if sum.mass() < 0.0 {
                return Err(ModelError::NegativeMass {
                    link: body,
                    mass: sum.mass(),
                });
            }
            let inertia = sum.inertia();
            let principal_moments = principal_moments(&inertia.rotational);
            match physicality(&principal_moments) {
                Physicality::Physical => {}
                Physicality::WithinTolerance { violation } => {
                    warnings.push(ModelWarning::BodyInertiaWithinTolerance {
                        joint: joint.name.clone(),
                        body: body.clone(),
                        principal_moments,
                        violation,
                    });
                }
                Physicality::NotPhysical => {
                    return Err(ModelError::InvalidInertia {
                        link: body,
                        eigenvalues: principal_moments,
                    });
                }
            }
            if sum.mass() == 0.0 {
                warnings.push(ModelWarning::MasslessBody {
                    joint: joint.name.clone(),
                    body,
                });
            }
            joint.inertia = inertia;
        }
        Ok(warnings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn the_classes_of_principal_moments() {
        assert_eq!(physicality(&[1.0, 2.0, 3.0]), Physicality::Physical);
        assert_eq!(physicality(&[0.0, 0.0, 0.0]), Physicality::Physical);
        // A thin rod: λ₁ = 0, λ₂ = λ₃.
        assert_eq!(physicality(&[0.0, 0.5, 0.5]), Physicality::Physical);
        assert_eq!(physicality(&[-1e-13, 1.0, 1.0]), Physicality::Physical);
        assert_eq!(
            physicality(&[-1e-6, 1.0, 1.0]),
            Physicality::WithinTolerance { violation: 1e-6 }
        );
        assert_eq!(physicality(&[-0.1, 1.0, 1.0]), Physicality::NotPhysical);
        // The dummy inertia with 1e-6 in every entry: rank 1, λ = (0, 0, 3e-6).
        assert_eq!(physicality(&[0.0, 0.0, 3e-6]), Physicality::NotPhysical);
        assert_eq!(physicality(&[1.0, 1.0, 2.5]), Physicality::NotPhysical);
    }

    #[test]
    fn the_dummy_inertia_is_rank_one() {
        let moments = principal_moments(&Matrix3::repeat(1e-6));
        assert!(moments[0].abs() < 1e-20 && moments[1].abs() < 1e-20);
        assert!((moments[2] - 3e-6).abs() < 1e-20);
    }

    #[test]
    fn the_sum_is_the_parallel_axis_theorem() {
        let point = |m: f64, c: [f64; 3]| Inertia::new(m, Vector3::from(c), Matrix3::zeros());
        let mut sum = BodySum::default();
        sum.add(&point(1.0, [0.5, 0.0, 0.0]), &Placement::identity());
        sum.add(&point(1.0, [-0.5, 0.0, 0.0]), &Placement::identity());
        let i = sum.inertia();
        assert_eq!(i.mass, 2.0);
        assert_eq!(i.lever, Vector3::zeros());
        // Two unit masses at ±0.5 on x: I = diag(0, 0.5, 0.5) about their centre.
        assert!(
            (i.rotational - Matrix3::from_diagonal(&Vector3::new(0.0, 0.5, 0.5))).norm() < 1e-15
        );
    }

    #[test]
    fn a_massless_union_keeps_its_rotational_inertia_and_a_negative_mass_stays() {
        let placed = Placement::from_xyz_rpy([0.1, 0.2, 0.3], [0.0, 0.0, 0.0]);
        let mut sum = BodySum::default();
        sum.add(
            &Inertia::new(0.0, Vector3::new(1.0, 0.0, 0.0), Matrix3::identity()),
            &placed,
        );
        assert_eq!(sum.inertia().rotational, Matrix3::identity());
        assert_eq!(sum.inertia().mass, 0.0);
        sum.add(
            &Inertia::new(-1.0, Vector3::zeros(), Matrix3::identity()),
            &placed,
        );
        assert_eq!(sum.mass(), -1.0);
        assert_eq!(sum.inertia().mass, -1.0);
    }
}
