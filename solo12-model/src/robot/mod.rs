//! A legged robot from its URDF, its SRDF and one small TOML robot file ([`RobotFile`]).
//!
//! The URDF gives the rigid-body model, the SRDF the standing pose (and the feet, when it lists
//! end effectors), the robot file what neither says: the foot radius, the real torque limits and
//! joint ranges, the ground friction, the legs' reach, gait sizes and controller gains.
//! [`Robot::builtin`] holds Solo12, Unitree Go2 and ANYmal C, vendored with their licences.
//!
//! Derived quantities are computed once, at the standing pose with the lowest foot ball resting
//! on the ground plane:
//! - the **robot ground frame** has its origin on the ground under the CoM, x along the base's
//!   heading (its x axis projected on the ground), z up;
//! - [`Robot::standing_com_height`] `= c_z − (min_i p_i,z − r)` (CoM `c`, foot frames `p_i`,
//!   foot radius `r`, world frame);
//! - [`Robot::nominal_footholds`]: the ground point under each foot ball, robot ground frame;
//! - [`Robot::hip_offsets`], [`Robot::max_leg_length`]: the reach balls of [`ReachSection`].

mod builtin;
mod checks;
mod defaults;
mod derive;
mod file;
mod limits;
mod semantics;

use std::path::Path;

use centroidal_dynamics::gait::{FootPairing, TwoBeatGait, TwoBeatSettings};
use centroidal_dynamics::{
    CentroidalError, Footholds, Jump, JumpSettings, StaticWalk, WalkSettings,
};
use nalgebra::{DVector, Vector3};

pub use builtin::BUILTIN_ROBOTS;
pub use defaults::{ControllerGains, DEFAULT_COM_FREQUENCY};
pub use file::{
    BodySection, ContactSection, ControllerSection, DEFAULT_LEG_EXTENSION, DEFAULT_STANDING_MARGIN,
    FeetSection, IkSection, JumpSection, LimitsSection, ReachSection, RobotFile, TwoBeatSection,
    WalkSection,
};

use crate::error::ModelError;
use crate::model::{BaseKind, FrameId, Model};
use crate::urdf::model_from_str;

/// The swing order of a static walk: front left, hind right, front right, hind left.
const SWING_ORDER: [usize; 4] = [0, 3, 1, 2];

/// A legged robot: its model, feet, standing pose and robot file, with the quantities derived
/// from them.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The robot file's name.
    pub name: String,
    /// The floating-base model, with the robot file's torque limits and joint ranges.
    pub model: Model,
    /// The foot frames: front-left, front-right, hind-left, hind-right.
    pub feet: Vec<FrameId>,
    /// The foot frames' names, in the same order.
    pub foot_names: Vec<String>,
    /// The SRDF's standing configuration (nq).
    pub standing: DVector<f64>,
    /// The robot file, with every default filled in.
    pub file: RobotFile,
    derived: derive::Derived,
}

impl Robot {
    /// Solo12 (Open Dynamic Robot Initiative), built in.
    pub fn solo12() -> Result<Self, ModelError> {
        Self::builtin("solo12")
    }

    /// A built-in robot by name: one of [`BUILTIN_ROBOTS`] (`"solo12"`, `"go2"`, `"anymal_c"`).
    ///
    /// # Errors
    /// [`ModelError::UnknownName`] for another name; the errors of [`Robot::from_parts`].
    pub fn builtin(name: &str) -> Result<Self, ModelError> {
        let files = builtin::files(name)?;
        Self::from_parts(files.toml, files.urdf, files.srdf)
    }

    /// Loads the robot file at `path`; its `urdf` and `srdf` paths are relative to the file's
    /// directory.
    ///
    /// # Errors
    /// [`ModelError::RobotFile`] naming the file that cannot be read; the errors of
    /// [`Robot::from_parts`].
    pub fn from_file(path: &Path) -> Result<Self, ModelError> {
        let toml = read_text(path, "robot file")?;
        let file = file_from_toml(&toml)?;
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        let urdf = read_text(&dir.join(&file.urdf), "urdf")?;
        let srdf = read_text(&dir.join(&file.srdf), "srdf")?;
        Self::from_file_and_texts(file, &urdf, &srdf)
    }

    /// Builds the robot from the texts of its robot file, URDF and SRDF (the file's `urdf` and
    /// `srdf` paths are not read).
    ///
    /// # Errors
    /// [`ModelError::RobotFile`] for a TOML text that does not parse as a [`RobotFile`] (the
    /// reason names the field); [`ModelError::OutOfRange`] / [`ModelError::NonFinite`] for a
    /// number outside its valid range, `what` being the field's path
    /// (`"limits.torque_overrides.FL_calf_joint"`); [`ModelError::UnknownName`] for a joint,
    /// frame or standing state that the URDF or SRDF does not have;
    /// [`ModelError::DimensionMismatch`] for other than four feet; `[walk]` and `[jump]`
    /// settings that the gait generators refuse, as `OutOfRange { what: "walk.step_length", .. }`;
    /// every error of the URDF loader.
    pub fn from_parts(robot_toml: &str, urdf: &str, srdf: &str) -> Result<Self, ModelError> {
        Self::from_file_and_texts(file_from_toml(robot_toml)?, urdf, srdf)
    }

    fn from_file_and_texts(
        mut file: RobotFile,
        urdf: &str,
        srdf: &str,
    ) -> Result<Self, ModelError> {
        file.validate()?;
        let mut model = model_from_str(urdf, BaseKind::Floating)?;
        limits::apply(&mut model, &file.limits)?;
        let semantics = semantics::srdf_semantics(srdf)?;
        if !semantics.group_states.contains(&file.standing_state) {
            return Err(ModelError::UnknownName {
                kind: "SRDF group_state (standing_state)".to_owned(),
                name: file.standing_state.clone(),
            });
        }
        let standing = DVector::from_vec(crate::srdf::group_state_configuration(
            &model,
            srdf,
            &file.standing_state,
        )?);
        let feet = derive::feet(&model, urdf, &standing, &file.feet, &semantics)?;
        let derived = derive::Derived::new(&model, &standing, &feet, &file)?;
        derived.fill_defaults(&model, &mut file);
        let robot = Self {
            name: file.name.clone(),
            foot_names: feet
                .iter()
                .map(|&f| model.frames[f.0].name.clone())
                .collect(),
            model,
            feet,
            standing,
            file,
            derived,
        };
        robot.check_gaits()?;
        Ok(robot)
    }

    /// Checks `[walk]`, `[jump]`, `[trot]`, `[pace]` and `[bound]` with the gait generators of
    /// centroidal-dynamics.
    ///
    /// # Errors
    /// Their [`ModelError::OutOfRange`] / [`ModelError::NonFinite`], the field prefixed by its
    /// section (`walk.step_length`).
    fn check_gaits(&self) -> Result<(), ModelError> {
        let footholds = self.footholds()?;
        let in_section = |section: &'static str| {
            move |e: CentroidalError| match e {
                CentroidalError::OutOfRange { what, value, valid } => ModelError::OutOfRange {
                    what: format!("{section}.{what}"),
                    value,
                    valid,
                },
                CentroidalError::NonFinite { what, index } => ModelError::NonFinite {
                    what: format!("{section}.{what}"),
                    index,
                },
                other => ModelError::RobotFile {
                    field: section.to_owned(),
                    reason: other.to_string(),
                },
            }
        };
        StaticWalk::new(self.walk_settings(), footholds.clone()).map_err(in_section("walk"))?;
        for pairing in FootPairing::ALL {
            TwoBeatGait::new(self.two_beat_settings(pairing), footholds.clone())
                .map_err(in_section(pairing.name()))?;
        }
        Jump::new(self.jump_settings(), footholds).map_err(in_section("jump"))?;
        Ok(())
    }

    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Radius of the foot balls (m), centred on the foot frames.
    pub fn foot_radius(&self) -> f64 {
        self.file.feet.radius
    }

    /// Height of the CoM above the ground at the standing pose (m), the lowest foot ball
    /// resting on the ground: `c_z − (min_i p_i,z − r)`.
    pub fn standing_com_height(&self) -> f64 {
        self.derived.com_height
    }

    /// The ground points under the feet at the standing pose, robot ground frame (origin under
    /// the CoM, x forward, z up), in [`Robot::feet`] order.
    pub fn nominal_footholds(&self) -> Vec<Vector3<f64>> {
        self.derived.footholds.clone()
    }

    /// The centres of the legs' reach balls relative to the CoM (m, robot frame), in
    /// [`Robot::feet`] order: `(±x, ±y, 0)` from `[reach] hip_offset`, else the origin of each
    /// leg's hip flexion joint at the standing pose.
    pub fn hip_offsets(&self) -> Vec<Vector3<f64>> {
        self.derived.hip_offsets.clone()
    }

    /// The radius of the reach balls (m), which bound the ground points under the feet:
    /// `[reach] max_leg_length`, else `standing_margin` times the largest distance of a
    /// standing foothold from its ball centre, at most `leg_extension` times the shortest leg's
    /// stretched length plus the foot radius.
    pub fn max_leg_length(&self) -> f64 {
        self.derived.max_leg_length
    }

    /// The shortest leg's stretched length (m): the largest distance from the hip flexion
    /// joint's origin to the foot frame over the knee angle.
    pub fn stretched_leg_length(&self) -> f64 {
        self.derived.stretched_leg
    }

    /// The diagonal of the composite rotational inertia about the CoM at the standing pose
    /// (kg·m², base axes).
    pub fn standing_inertia(&self) -> Vector3<f64> {
        self.derived.inertia
    }

    /// The nominal footholds, named by [`Robot::foot_names`], swinging front left, hind right,
    /// front right, hind left in a static walk.
    ///
    /// # Errors
    /// [`ModelError::InvalidInput`] if centroidal-dynamics refuses them (it does not for a robot
    /// that loaded).
    pub fn footholds(&self) -> Result<Footholds, ModelError> {
        let invalid = |e: centroidal_dynamics::CentroidalError| ModelError::InvalidInput {
            message: e.to_string(),
        };
        let order: Vec<&str> = SWING_ORDER
            .iter()
            .map(|&k| self.foot_names[k].as_str())
            .collect();
        Footholds::new(self.foot_names.clone(), self.nominal_footholds())
            .and_then(|f| f.with_swing_order(&order))
            .map_err(invalid)
    }

    /// The whole-body controller's gains of `[controller]`, defaults filled in.
    pub fn controller_gains(&self) -> ControllerGains {
        ControllerGains::from_section(&self.file.controller)
    }

    /// Bound on each joint rate for the differential kinematics (rad/s): `[ik] max_joint_rate`,
    /// else the smallest URDF velocity limit; `None` if neither gives a finite one.
    pub fn max_joint_rate(&self) -> Option<f64> {
        self.file.ik.max_joint_rate
    }

    /// Radius (m) of the simulator's body-contact spheres: `[body] link_radius`, else the foot
    /// radius.
    pub fn body_link_radius(&self) -> f64 {
        self.file.body.link_radius.unwrap_or(self.file.feet.radius)
    }

    /// Coulomb friction coefficient of the simulators' ground: `[contact] friction`.
    pub fn ground_friction(&self) -> f64 {
        self.file.contact.friction
    }

    /// The static walk of `[walk]`: `WalkSettings::default()` with the file's fields, the CoM
    /// height defaulting to [`Robot::standing_com_height`].
    pub fn walk_settings(&self) -> WalkSettings {
        self.file.walk.settings(self.standing_com_height())
    }

    /// The jump of `[jump]`: `JumpSettings::default()` with the file's fields, the CoM height
    /// defaulting to [`Robot::standing_com_height`].
    pub fn jump_settings(&self) -> JumpSettings {
        self.file.jump.settings(self.standing_com_height())
    }

    /// The trot, pace or bound of `[trot]`, `[pace]` or `[bound]`: Solo12's preset of
    /// `pairing` scaled to the CoM height by dynamic similarity, with the file's fields, the CoM
    /// height defaulting to the static walk's.
    pub fn two_beat_settings(&self, pairing: FootPairing) -> TwoBeatSettings {
        self.file
            .two_beat(pairing)
            .settings(pairing, self.walk_settings().com_height)
    }
}

/// Parses a robot file's TOML text.
fn file_from_toml(text: &str) -> Result<RobotFile, ModelError> {
    toml::from_str(text).map_err(|e| ModelError::RobotFile {
        field: "text".to_owned(),
        reason: e.to_string(),
    })
}

/// Reads a text file named by `field` of the robot file.
fn read_text(path: &Path, field: &str) -> Result<String, ModelError> {
    std::fs::read_to_string(path).map_err(|e| ModelError::RobotFile {
        field: field.to_owned(),
        reason: format!("cannot read {}: {e}", path.display()),
    })
}
