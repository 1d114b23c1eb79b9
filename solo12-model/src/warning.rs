//! What the URDF loader accepts but reports: questionable inertias that do not make the model
//! unusable. A model keeps the warnings of its loading ([`crate::Model::warnings`]); nothing in
//! the description is changed to silence them.

use std::fmt;

/// A questionable part of a URDF description that the loader accepts.
///
/// A *body* is what a moving joint carries: the joint's child link merged with every link fixed
/// to it (Pinocchio names the body after that child link). The inertia checks are those of
/// [`crate::urdf`]'s module documentation.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ModelWarning {
    /// A link's own inertia is not physical beyond the loader's tolerance (negative mass, a
    /// negative principal moment or principal moments that violate the triangle inequality),
    /// but the body it is merged into is physical, or the link is fixed to the world and does
    /// not enter the dynamics. Dummy
    /// inertias of massless frames (for instance `1e-6` in every entry, a rank-1 tensor) are
    /// reported this way.
    LinkInertiaNotPhysical {
        /// The link.
        link: String,
        /// Its mass (kg).
        mass: f64,
        /// Its principal moments about its centre of mass, ascending (kg·m²).
        principal_moments: [f64; 3],
        /// The joint whose body the link is merged into, `None` for a link fixed to the world.
        merged_into: Option<String>,
    },
    /// A body's principal moments (about its centre of mass) violate positive
    /// semi-definiteness or the triangle inequality by more than rounding but within the
    /// loader's tolerance: the body is used as written.
    BodyInertiaWithinTolerance {
        /// The joint that carries the body.
        joint: String,
        /// The body's link.
        body: String,
        /// Its principal moments about its centre of mass, ascending (kg·m²).
        principal_moments: [f64; 3],
        /// `max(−λ₁, λ₃ − λ₁ − λ₂)` (kg·m²).
        violation: f64,
    },
    /// A moving joint carries no mass (its body and every link fixed to it are massless).
    /// Kinematics, CRBA, RNEA and the centroidal map are unaffected; forward dynamics (ABA)
    /// needs the bodies below such a joint to give it inertia, and reports
    /// [`crate::ModelError::SingularArticulatedInertia`] otherwise.
    MasslessBody {
        /// The joint.
        joint: String,
        /// The body's link.
        body: String,
    },
}

fn moments(m: &[f64; 3]) -> String {
    format!("[{:e}, {:e}, {:e}]", m[0], m[1], m[2])
}

impl fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelWarning::LinkInertiaNotPhysical {
                link,
                mass,
                principal_moments,
                merged_into,
            } => {
                write!(
                    f,
                    "link `{link}` has a non-physical inertia of its own (mass {mass:e} kg, \
                     principal moments {} kg·m²); ",
                    moments(principal_moments)
                )?;
                match merged_into {
                    Some(joint) => write!(
                        f,
                        "accepted: the body of joint `{joint}` that merges it is physical"
                    ),
                    None => write!(
                        f,
                        "accepted: it is fixed to the world and does not enter the dynamics"
                    ),
                }
            }
            ModelWarning::BodyInertiaWithinTolerance {
                joint,
                body,
                principal_moments,
                violation,
            } => write!(
                f,
                "the body `{body}` of joint `{joint}` has principal moments {} kg·m² that are \
                 not physical by {violation:e} kg·m², within the loader's tolerance; used as written",
                moments(principal_moments)
            ),
            ModelWarning::MasslessBody { joint, body } => write!(
                f,
                "joint `{joint}` carries a massless body `{body}`: forward dynamics needs the \
                 bodies below it to carry inertia"
            ),
        }
    }
}
