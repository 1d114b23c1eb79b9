//! The robot file: one small TOML file per robot for what its URDF and SRDF do not say.
//!
//! Every section is typed and refuses unknown fields. A field left out takes the default its
//! documentation gives; a default that depends on the robot (the CoM height of a gait, the
//! reach, the base stiffness) is derived from the model when the [`crate::Robot`] is built, and
//! [`crate::Robot::file`] holds the file with every such default filled in.

use std::collections::BTreeMap;

use centroidal_dynamics::gait::{FootPairing, TwoBeatSettings, solo12};
use centroidal_dynamics::{JumpSettings, WalkSettings};
use serde::{Deserialize, Serialize};

/// A parsed robot file (the top level of the TOML text).
///
/// ```toml
/// name = "go2"
/// urdf = "go2.urdf"          # relative to the robot file
/// srdf = "go2.srdf"
/// standing_state = "standing"
///
/// [feet]
/// radius = 0.023
///
/// [limits]
/// torque = 23.7
/// torque_overrides = { FL_calf_joint = 45.43 }
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    /// The robot's name.
    pub name: String,
    /// The URDF, as a path relative to the robot file.
    pub urdf: String,
    /// The SRDF (standing pose, and the feet when it lists end effectors), relative to the
    /// robot file.
    pub srdf: String,
    /// The SRDF `group_state` of the standing pose. Default `"standing"`.
    #[serde(default = "default_standing_state")]
    pub standing_state: String,
    /// The feet.
    pub feet: FeetSection,
    /// Torque limits and joint ranges.
    #[serde(default)]
    pub limits: LimitsSection,
    /// Ground contact of the simulators.
    #[serde(default)]
    pub contact: ContactSection,
    /// The legs' reach used by the planners' kinematic constraints.
    #[serde(default)]
    pub reach: ReachSection,
    /// The static walk (centroidal_dynamics `WalkSettings`).
    #[serde(default)]
    pub walk: WalkSection,
    /// The jump (centroidal_dynamics `JumpSettings`).
    #[serde(default)]
    pub jump: JumpSection,
    /// The trot (centroidal_dynamics `TwoBeatSettings`).
    #[serde(default)]
    pub trot: TwoBeatSection,
    /// The pace (centroidal_dynamics `TwoBeatSettings`).
    #[serde(default)]
    pub pace: TwoBeatSection,
    /// The bound (centroidal_dynamics `TwoBeatSettings`).
    #[serde(default)]
    pub bound: TwoBeatSection,
    /// Gains of the whole-body controller.
    #[serde(default)]
    pub controller: ControllerSection,
    /// Differential inverse kinematics.
    #[serde(default)]
    pub ik: IkSection,
    /// Body contact of the simulator.
    #[serde(default)]
    pub body: BodySection,
}

fn default_standing_state() -> String {
    "standing".to_owned()
}

/// `[feet]`: the foot frames and the radius of the foot balls centred on them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeetSection {
    /// Four frame names, front-left, front-right, hind-left, hind-right. Optional when the SRDF
    /// lists four `<end_effector parent_link=…>`: the feet are then those links, ordered by the
    /// signs of their standing positions in the base frame (front: x > 0, left: y > 0).
    #[serde(default)]
    pub frames: Option<Vec<String>>,
    /// Radius of the foot balls (m, > 0), centred on the foot frames. Required: no default fits
    /// every robot.
    pub radius: f64,
}

/// `[limits]`: the real robot's limits where the URDF's are placeholders or missing.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Torque limit of every actuated joint (N·m, > 0). Default: the URDF's effort limits.
    #[serde(default)]
    pub torque: Option<f64>,
    /// Per-joint torque limits (N·m, > 0) that replace [`LimitsSection::torque`] for the joints
    /// named.
    #[serde(default)]
    pub torque_overrides: BTreeMap<String, f64>,
    /// Position ranges `[lower, upper]` (rad or m) of the joints whose name ends with the key
    /// (`HAA = [-0.9, 0.9]`); each key must match at least one joint.
    #[serde(default)]
    pub ranges_by_suffix: BTreeMap<String, [f64; 2]>,
    /// Position ranges `[lower, upper]` of the joints named; they take precedence over
    /// [`LimitsSection::ranges_by_suffix`]. A joint named in neither keeps the URDF's range.
    #[serde(default)]
    pub ranges: BTreeMap<String, [f64; 2]>,
}

/// `[contact]`: the ground contact of the simulators.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactSection {
    /// Coulomb friction coefficient of the ground (> 0). Default 0.8, a rubber foot on a hard
    /// floor.
    pub friction: f64,
}

impl Default for ContactSection {
    fn default() -> Self {
        Self { friction: 0.8 }
    }
}

/// Default of [`ReachSection::leg_extension`].
pub const DEFAULT_LEG_EXTENSION: f64 = 0.95;

/// Default of [`ReachSection::standing_margin`]: momentumopt's Solo12 reach (0.26 m) over the
/// distance of Solo12's standing footholds from its hip points (0.220 m).
pub const DEFAULT_STANDING_MARGIN: f64 = 1.18;

/// `[reach]`: a ball per leg that bounds the foot's position relative to the CoM.
///
/// Derived where not given (see [`crate::Robot::hip_offsets`]): the centre of a leg's ball is
/// the origin of its hip flexion joint (the second moving joint from the base on the path to the
/// foot) at the standing pose, relative to the CoM, in the robot frame; the radius bounds the
/// ground point under the foot ball: [`ReachSection::standing_margin`] times the largest
/// distance of a standing foothold from its ball centre, at most
/// [`ReachSection::leg_extension`] times the stretched leg (the largest hip-to-foot-frame
/// distance over the knee angle, the shortest of the four legs) plus the foot radius. The
/// margin is the legs' stroke for pushing off: a jump extends them from the standing length to
/// the radius. Every standing foothold must lie within its ball.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReachSection {
    /// `[|x|, |y|]` of every ball centre relative to the CoM (m, robot frame; the signs follow
    /// the foot: front +x, left +y; z = 0). Default: derived from the kinematics.
    pub hip_offset: Option<[f64; 2]>,
    /// Ball radius (m, > 0). Default: derived from the kinematics.
    pub max_leg_length: Option<f64>,
    /// Largest fraction of the stretched leg that the derived radius allows, in (0, 1].
    /// Default 0.95: a straight leg is a singularity of the differential kinematics.
    pub leg_extension: f64,
    /// The derived radius over the largest standing foothold distance, ≥ 1. Default 1.18
    /// ([`DEFAULT_STANDING_MARGIN`]).
    pub standing_margin: f64,
}

impl Default for ReachSection {
    fn default() -> Self {
        Self {
            hip_offset: None,
            max_leg_length: None,
            leg_extension: DEFAULT_LEG_EXTENSION,
            standing_margin: DEFAULT_STANDING_MARGIN,
        }
    }
}

/// `[walk]`: fields of centroidal_dynamics `WalkSettings`; a field left out takes
/// `WalkSettings::default()`'s value, except `com_height`, which defaults to
/// [`crate::Robot::standing_com_height`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct WalkSection {
    pub step_length: Option<f64>,
    pub swing_height: Option<f64>,
    pub stance_duration: Option<f64>,
    pub swing_duration: Option<f64>,
    pub final_stance: Option<f64>,
    pub com_height: Option<f64>,
    pub friction: Option<f64>,
    pub dt: Option<f64>,
}

/// `[jump]`: fields of centroidal_dynamics `JumpSettings`; a field left out takes
/// `JumpSettings::default()`'s value, except `com_height`, which defaults to
/// [`crate::Robot::standing_com_height`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct JumpSection {
    pub distance: Option<f64>,
    pub flight_duration: Option<f64>,
    pub ground_duration: Option<f64>,
    pub final_stance: Option<f64>,
    pub swing_height: Option<f64>,
    pub com_height: Option<f64>,
    pub friction: Option<f64>,
    pub dt: Option<f64>,
}

/// `[trot]`, `[pace]` and `[bound]`: fields of centroidal_dynamics `TwoBeatSettings` (the
/// pairing is the section's); a field left out takes the value of Solo12's preset scaled to
/// the robot's CoM height by dynamic similarity (`gait::solo12::scaled_two_beat_settings`),
/// `com_height` defaulting to the static walk's (`[walk]`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct TwoBeatSection {
    pub stride_length: Option<f64>,
    pub swing_height: Option<f64>,
    pub stance_duration: Option<f64>,
    pub swing_duration: Option<f64>,
    pub initial_stance: Option<f64>,
    pub final_stance: Option<f64>,
    pub com_height: Option<f64>,
    pub friction: Option<f64>,
    pub dt: Option<f64>,
}

/// `[controller]`: gains of the whole-body controller as plain numbers (the wbc crate turns
/// them into its settings). Defaults scale with the robot: `m` is its mass, `I` the diagonal of
/// its composite rotational inertia about the CoM at the standing pose (base axes), ω the
/// `com_frequency`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSection {
    /// Natural frequency ω of the CoM loop (rad/s): `Kc = m ω²`. Default 20.
    pub com_frequency: Option<f64>,
    /// `Dc` (1/s) on the linear momentum error. Default `2 ω` (critically damped).
    pub com_damping: Option<f64>,
    /// `Kb` (N·m/rad) per base axis on the orientation error. Default `I ω²`.
    pub base_stiffness: Option<[f64; 3]>,
    /// `Db` (1/s) on the angular momentum error. Default `1.5 ω` (damping ratio 0.75).
    pub base_damping: Option<f64>,
    /// Swing-leg impedance stiffness (N/m). Default `120 m` (per kg of robot).
    pub swing_stiffness: Option<f64>,
    /// Swing-leg impedance damping (N·s/m). Default `2.4 m`.
    pub swing_damping: Option<f64>,
    /// Stance-leg impedance damping (N·s/m). Default `0.4 m`.
    pub stance_damping: Option<f64>,
    /// Joint damping of the safe command (N·m·s/rad). Default `0.19 m L²`, `L` the shortest
    /// stretched hip-to-foot length (see [`ReachSection`]).
    pub safe_damping: Option<f64>,
}

/// `[ik]`: differential inverse kinematics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IkSection {
    /// Bound on each joint rate (rad/s, > 0). Default: the smallest velocity limit of the
    /// URDF's actuated joints.
    pub max_joint_rate: Option<f64>,
}

/// `[body]`: the simulator's body contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BodySection {
    /// Radius (m, > 0) of the sphere at each non-foot link frame that collides with the ground.
    /// Default: the foot radius.
    pub link_radius: Option<f64>,
}

impl WalkSection {
    /// `WalkSettings::default()` with the fields this section gives; `com_height` defaults to
    /// `standing_com_height` (m).
    pub fn settings(&self, standing_com_height: f64) -> WalkSettings {
        let d = WalkSettings::default();
        WalkSettings {
            step_length: self.step_length.unwrap_or(d.step_length),
            swing_height: self.swing_height.unwrap_or(d.swing_height),
            stance_duration: self.stance_duration.unwrap_or(d.stance_duration),
            swing_duration: self.swing_duration.unwrap_or(d.swing_duration),
            final_stance: self.final_stance.unwrap_or(d.final_stance),
            com_height: self.com_height.unwrap_or(standing_com_height),
            friction: self.friction.unwrap_or(d.friction),
            dt: self.dt.unwrap_or(d.dt),
        }
    }

    /// This section with every field given: the values of [`WalkSection::settings`].
    #[must_use]
    pub fn filled(&self, standing_com_height: f64) -> Self {
        let s = self.settings(standing_com_height);
        Self {
            step_length: Some(s.step_length),
            swing_height: Some(s.swing_height),
            stance_duration: Some(s.stance_duration),
            swing_duration: Some(s.swing_duration),
            final_stance: Some(s.final_stance),
            com_height: Some(s.com_height),
            friction: Some(s.friction),
            dt: Some(s.dt),
        }
    }

    /// The fields as `(name, value)` pairs, for validation.
    pub(crate) fn fields(&self) -> [(&'static str, Option<f64>); 8] {
        [
            ("step_length", self.step_length),
            ("swing_height", self.swing_height),
            ("stance_duration", self.stance_duration),
            ("swing_duration", self.swing_duration),
            ("final_stance", self.final_stance),
            ("com_height", self.com_height),
            ("friction", self.friction),
            ("dt", self.dt),
        ]
    }
}

impl TwoBeatSection {
    /// The scaled preset of `pairing` with the fields this section gives; `com_height`
    /// defaults to `walk_com_height` (m), and the preset is scaled to the CoM height.
    pub fn settings(&self, pairing: FootPairing, walk_com_height: f64) -> TwoBeatSettings {
        let com_height = self.com_height.unwrap_or(walk_com_height);
        let d = solo12::scaled_two_beat_settings(pairing, com_height);
        TwoBeatSettings {
            pairing,
            stride_length: self.stride_length.unwrap_or(d.stride_length),
            swing_height: self.swing_height.unwrap_or(d.swing_height),
            stance_duration: self.stance_duration.unwrap_or(d.stance_duration),
            swing_duration: self.swing_duration.unwrap_or(d.swing_duration),
            initial_stance: self.initial_stance.unwrap_or(d.initial_stance),
            final_stance: self.final_stance.unwrap_or(d.final_stance),
            com_height,
            friction: self.friction.unwrap_or(d.friction),
            dt: self.dt.unwrap_or(d.dt),
        }
    }

    /// This section with every field given: the values of [`TwoBeatSection::settings`].
    #[must_use]
    pub fn filled(&self, pairing: FootPairing, walk_com_height: f64) -> Self {
        let s = self.settings(pairing, walk_com_height);
        Self {
            stride_length: Some(s.stride_length),
            swing_height: Some(s.swing_height),
            stance_duration: Some(s.stance_duration),
            swing_duration: Some(s.swing_duration),
            initial_stance: Some(s.initial_stance),
            final_stance: Some(s.final_stance),
            com_height: Some(s.com_height),
            friction: Some(s.friction),
            dt: Some(s.dt),
        }
    }

    /// The fields as `(name, value)` pairs, for validation.
    pub(crate) fn fields(&self) -> [(&'static str, Option<f64>); 9] {
        [
            ("stride_length", self.stride_length),
            ("swing_height", self.swing_height),
            ("stance_duration", self.stance_duration),
            ("swing_duration", self.swing_duration),
            ("initial_stance", self.initial_stance),
            ("final_stance", self.final_stance),
            ("com_height", self.com_height),
            ("friction", self.friction),
            ("dt", self.dt),
        ]
    }
}

impl RobotFile {
    /// The `[trot]`, `[pace]` or `[bound]` section of `pairing`.
    pub fn two_beat(&self, pairing: FootPairing) -> &TwoBeatSection {
        match pairing {
            FootPairing::Trot => &self.trot,
            FootPairing::Pace => &self.pace,
            FootPairing::Bound => &self.bound,
        }
    }
}

impl JumpSection {
    /// `JumpSettings::default()` with the fields this section gives; `com_height` defaults to
    /// `standing_com_height` (m).
    pub fn settings(&self, standing_com_height: f64) -> JumpSettings {
        let d = JumpSettings::default();
        JumpSettings {
            distance: self.distance.unwrap_or(d.distance),
            flight_duration: self.flight_duration.unwrap_or(d.flight_duration),
            ground_duration: self.ground_duration.unwrap_or(d.ground_duration),
            final_stance: self.final_stance.unwrap_or(d.final_stance),
            swing_height: self.swing_height.unwrap_or(d.swing_height),
            com_height: self.com_height.unwrap_or(standing_com_height),
            friction: self.friction.unwrap_or(d.friction),
            dt: self.dt.unwrap_or(d.dt),
        }
    }

    /// This section with every field given: the values of [`JumpSection::settings`].
    #[must_use]
    pub fn filled(&self, standing_com_height: f64) -> Self {
        let s = self.settings(standing_com_height);
        Self {
            distance: Some(s.distance),
            flight_duration: Some(s.flight_duration),
            ground_duration: Some(s.ground_duration),
            final_stance: Some(s.final_stance),
            swing_height: Some(s.swing_height),
            com_height: Some(s.com_height),
            friction: Some(s.friction),
            dt: Some(s.dt),
        }
    }

    /// The fields as `(name, value)` pairs, for validation.
    pub(crate) fn fields(&self) -> [(&'static str, Option<f64>); 8] {
        [
            ("distance", self.distance),
            ("flight_duration", self.flight_duration),
            ("ground_duration", self.ground_duration),
            ("final_stance", self.final_stance),
            ("swing_height", self.swing_height),
            ("com_height", self.com_height),
            ("friction", self.friction),
            ("dt", self.dt),
        ]
    }
}
