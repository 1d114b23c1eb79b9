//! Settings of the controller: gains of eq. (3) and (5), the allocation of eq. (4), and the
//! safety behaviour. Plain `Copy` data with documented defaults, validated once at
//! construction; [`WbcSettings::from_gains`] builds them from the plain numbers of a robot
//! file, [`WbcSettings::solo12`] is Solo12's preset.

use centroidal_dynamics::validate::{check_positive, check_range};
use nalgebra::Vector3;

use solo12_model::{ControllerGains, Robot};

use crate::error::WbcError;

/// Gains of the centroidal PD controller, eq. (3), per world axis, in a form that does not
/// depend on the robot: the controller turns them into stiffnesses with the robot's mass and
/// inertia at construction.
///
/// `W = W_ref + [Kc∘(x_ref − x) + Dc∘(l_ref − l); Kb∘(q_ref ⊟ q) + Db∘(k_ref − k)]`: the
/// derivative terms act on momenta, as in the paper (mim_control writes them on the CoM and base
/// velocities; `Dc` here is its `m·Dc` divided by `m`, so the same numbers in 1/s mean the same
/// damping ratio on any robot).
///
/// Defaults: CoM `ω_c = 20` rad/s (`Kc = m·400` N/m) and `Dc = 40` 1/s — per unit mass
/// `ẍ = 400 e + 40 ė`, critically damped; base `ω_b = (18, 20, 17)` rad/s (roll, pitch, yaw)
/// and `Db = 30` 1/s — `I θ̈ = Kb θ − Db I θ̇` at damping ratios 0.83, 0.75, 0.88. Trade-off:
/// higher stiffness tracks tighter and asks more of the allocation (slack appears earlier when a
/// foot's cone or the support polygon binds) and of the motors; higher damping filters
/// measurement noise less.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CentroidalGains {
    /// Natural frequency `ω_c` (rad/s) of the CoM position loop: `Kc = m ω_c²` (N/m), `m` the
    /// robot's total mass.
    pub com_frequency: Vector3<f64>,
    /// `Dc` (1/s) on the linear momentum error.
    pub dc: Vector3<f64>,
    /// `Kb` on the base orientation error `log(R_ref Rᵀ)`.
    pub kb: BaseStiffness,
    /// `Db` (1/s) on the angular momentum error.
    pub db: Vector3<f64>,
}

impl Default for CentroidalGains {
    fn default() -> Self {
        Self {
            com_frequency: Vector3::repeat(20.0),
            dc: Vector3::repeat(40.0),
            kb: BaseStiffness::NaturalFrequency(Vector3::new(18.0, 20.0, 17.0)),
            db: Vector3::repeat(30.0),
        }
    }
}

/// The stiffness `Kb` of the base orientation loop, eq. (3), per axis.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaseStiffness {
    /// Natural frequencies `ω_b` (rad/s, roll, pitch, yaw): `Kb = diag(I_G) ∘ ω_b²`, with
    /// `I_G` the composite rotational inertia about the CoM (all joints locked, base axes) at
    /// the controller's nominal configuration
    /// ([`WholeBodyController::with_nominal`](crate::WholeBodyController::with_nominal)).
    NaturalFrequency(Vector3<f64>),
    /// `Kb` (N·m/rad) per world axis, as given.
    Stiffness(Vector3<f64>),
}

impl BaseStiffness {
    /// `Kb` (N·m/rad) for a robot whose composite rotational inertia about the CoM has the
    /// diagonal `inertia_diagonal` (kg·m², base axes).
    #[must_use]
    pub fn resolve(&self, inertia_diagonal: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::NaturalFrequency(w) => inertia_diagonal.component_mul(&w.component_mul(w)),
            Self::Stiffness(kb) => *kb,
        }
    }

    fn values(&self) -> &Vector3<f64> {
        match self {
            Self::NaturalFrequency(v) | Self::Stiffness(v) => v,
        }
    }
}

/// Gains of the leg impedance, eq. (5), per world axis: `K` (N/m) on the foot position error,
/// `D` (N·s/m) on the foot velocity error.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpedanceGains {
    /// Stiffness `K` (N/m).
    pub stiffness: Vector3<f64>,
    /// Damping `D` (N·s/m).
    pub damping: Vector3<f64>,
}

/// The force allocation of eq. (4).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AllocationSettings {
    /// Coulomb friction coefficient `μ` of the ground. The QP uses the pyramid inscribed in the
    /// cone, `|F_x|, |F_y| <= (μ/√2) F_z`, so allocated forces never leave the real cone.
    /// Default 0.6: below the simulators' 0.8, a margin for the tangential forces the impedance
    /// adds on top of the allocated ones.
    pub friction: f64,
    /// Weight `w_f` of the force slack `η_f` (1/N²) in the relaxed problem. Default 1e6.
    pub force_slack_weight: f64,
    /// Weight `w_τ` of the moment slack `η_τ` (1/(N·m)²) in the relaxed problem. Default 1e5.
    /// With `w_f / w_τ = 10` a moment slack of 0.3 N·m (a centre-of-pressure shift of ~1 cm
    /// under Solo12's weight) costs as much as a force slack of 0.1 N: when the wrench is
    /// infeasible the allocation gives up on the moment (the base orientation) before the
    /// force (the CoM height).
    pub moment_slack_weight: f64,
}

impl Default for AllocationSettings {
    fn default() -> Self {
        Self {
            friction: 0.6,
            force_slack_weight: 1e6,
            moment_slack_weight: 1e5,
        }
    }
}

/// Every setting of the [`WholeBodyController`](crate::WholeBodyController).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WbcSettings {
    /// Centroidal PD gains, eq. (3). Default: [`CentroidalGains::default`].
    pub centroidal: CentroidalGains,
    /// Force allocation, eq. (4). Default: [`AllocationSettings::default`].
    pub allocation: AllocationSettings,
    /// Impedance of a swing leg, tracking its reference foot motion. Default `K = 300` N/m,
    /// `D = 6` N·s/m, for legs of a few hundred grams: with an effective foot mass
    /// `m_f = (J M⁻¹ Jᵀ)⁻¹` the loop's frequency is `√(K/m_f)` and `D·dt / m_f` must stay well
    /// below 2 for the 1 kHz loop to be stable, so a robot with heavier legs takes a higher
    /// `K` and `D` ([`WbcSettings::solo12`] gives Solo12's numbers).
    pub swing: ImpedanceGains,
    /// Impedance of a stance leg, added to the allocated force. Default `K = 0`, `D = 1`
    /// N·s/m: a planted foot cannot follow a position error (the ground holds it), and any
    /// stiffness there would push on the ground with a force the allocation did not plan;
    /// light damping quiets a foot that slips or bounces at touchdown.
    pub stance: ImpedanceGains,
    /// Add the joint-space gravity torques `g(q)` of the legs (RNEA at zero velocity). Not in
    /// eq. (5); default `true`. Without it each leg's own weight is carried by the position
    /// errors: the swing feet sag and, in stance, the allocated forces are not what reaches
    /// the ground, biasing the CoM.
    pub gravity_compensation: bool,
    /// Distance (m) from the foot frame to the point where the ground force acts, straight
    /// down in the world frame: the foot ball's radius. Default 0 (point feet: the foot frame
    /// touches the ground). The allocation's moment arms and the force's Jacobian use that
    /// point; the impedance uses the foot frame, as the references do.
    pub contact_offset: f64,
    /// Joint damping (N·m·s/rad) of the safe command sent when a measurement or the reference
    /// is not finite: `τ = −d q̇` (zero torque if the joint rates themselves are not finite).
    /// Default 0.05.
    pub safe_damping: f64,
}

impl Default for WbcSettings {
    fn default() -> Self {
        Self {
            centroidal: CentroidalGains::default(),
            allocation: AllocationSettings::default(),
            swing: ImpedanceGains {
                stiffness: Vector3::repeat(300.0),
                damping: Vector3::repeat(6.0),
            },
            stance: ImpedanceGains {
                stiffness: Vector3::zeros(),
                damping: Vector3::repeat(1.0),
            },
            gravity_compensation: true,
            contact_offset: 0.0,
            safe_damping: 0.05,
        }
    }
}

impl WbcSettings {
    /// Settings with a robot file's `gains` ([`Robot::controller_gains`]), the ground force
    /// acting `contact_offset` (m, the foot radius) below each foot frame, the default
    /// allocation ([`AllocationSettings::default`]) and gravity compensation on. Checked when a
    /// controller is built.
    #[must_use]
    pub fn from_gains(gains: &ControllerGains, contact_offset: f64) -> Self {
        let g = gains;
        Self {
            centroidal: CentroidalGains {
                com_frequency: Vector3::repeat(g.com_frequency),
                dc: Vector3::repeat(g.com_damping),
                kb: BaseStiffness::Stiffness(Vector3::from(g.base_stiffness)),
                db: Vector3::repeat(g.base_damping),
            },
            allocation: AllocationSettings::default(),
            swing: ImpedanceGains {
                stiffness: Vector3::repeat(g.swing_stiffness),
                damping: Vector3::repeat(g.swing_damping),
            },
            stance: ImpedanceGains {
                stiffness: Vector3::zeros(),
                damping: Vector3::repeat(g.stance_damping),
            },
            gravity_compensation: true,
            contact_offset,
            safe_damping: g.safe_damping,
        }
    }

    /// The settings of `robot`'s robot file: [`WbcSettings::from_gains`] of its
    /// `[controller]` gains, the contact point at its foot radius.
    #[must_use]
    pub fn for_robot(robot: &Robot) -> Self {
        Self::from_gains(&robot.controller_gains(), robot.foot_radius())
    }

    /// Solo12's settings, the ones of the paper's experiments: [`WbcSettings::from_gains`] of
    /// its robot file's gains (2.5 kg; composite rotational inertia about the CoM
    /// diag(0.031, 0.051, 0.070) kg·m² at the standing pose; 2.7 N·m motors): `ω_c = 20` rad/s,
    /// `Dc = 40` 1/s (critically damped); `Kb = (10, 20, 20)` N·m/rad, `Db = 30` 1/s (18, 20 and
    /// 17 rad/s at damping ratios 0.83, 0.76, 0.89); swing `K = 300` N/m, `D = 6` N·s/m (its
    /// effective foot mass `(J M⁻¹ Jᵀ)⁻¹` is 0.02–0.09 kg at the standing pose, so 58–120 rad/s
    /// at damping ratios 0.6–1.2, and `D·dt / m_f ≤ 0.3`); stance `D = 1` N·s/m; safe damping
    /// 0.05 N·m·s/rad; contact offset its foot radius 0.016 m.
    ///
    /// # Errors
    /// As [`Robot::solo12`] (never for the built-in files).
    pub fn solo12() -> Result<Self, WbcError> {
        Ok(Self::for_robot(&Robot::solo12()?))
    }

    /// Checks every field: gains finite and `>= 0`, the allocation as
    /// [`AllocationSettings::validate`], `contact_offset` and `safe_damping` finite and `>= 0`.
    ///
    /// # Errors
    /// [`WbcError::OutOfRange`] (or [`WbcError::NonFinite`]) naming the first bad field.
    pub fn validate(&self) -> Result<(), WbcError> {
        let c = &self.centroidal;
        nonneg3("centroidal.com_frequency", &c.com_frequency)?;
        nonneg3("centroidal.dc", &c.dc)?;
        nonneg3("centroidal.kb", c.kb.values())?;
        nonneg3("centroidal.db", &c.db)?;
        self.allocation.validate()?;
        nonneg3("swing.stiffness", &self.swing.stiffness)?;
        nonneg3("swing.damping", &self.swing.damping)?;
        nonneg3("stance.stiffness", &self.stance.stiffness)?;
        nonneg3("stance.damping", &self.stance.damping)?;
        nonneg("contact_offset", self.contact_offset)?;
        nonneg("safe_damping", self.safe_damping)
    }
}

/// `Err(OutOfRange)` (or `NonFinite`) unless every component is finite and `>= 0`.
fn nonneg3(name: &str, v: &Vector3<f64>) -> Result<(), WbcError> {
    for &x in v.iter() {
        nonneg(name, x)?;
    }
    Ok(())
}

fn nonneg(name: &str, x: f64) -> Result<(), WbcError> {
    Ok(check_range(name, x, 0.0, f64::INFINITY)?)
}

fn positive(name: &str, x: f64) -> Result<(), WbcError> {
    Ok(check_positive(name, x)?)
}

impl AllocationSettings {
    /// Checks every field: `friction`, the weights finite and `> 0`.
    ///
    /// # Errors
    /// [`WbcError::OutOfRange`] (or [`WbcError::NonFinite`]) naming the first bad field.
    pub fn validate(&self) -> Result<(), WbcError> {
        positive("allocation.friction", self.friction)?;
        positive("allocation.force_slack_weight", self.force_slack_weight)?;
        positive("allocation.moment_slack_weight", self.moment_slack_weight)
    }
}
