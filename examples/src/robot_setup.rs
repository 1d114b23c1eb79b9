//! One robot set up for the experiments: its model, feet and standing pose (from its URDF,
//! SRDF and robot file, [`solo12_model::Robot`]), the gait generators on its footholds, and the
//! settings every stage derives from the robot file.
//!
//! Every stage of a run builds its solver from the same [`RobotSetup`], so the optimizer, the
//! learned planner, the controller and the simulator all see one robot: the same model, the
//! same foot frames in the same order, the same foot radius.

use std::path::{Path, PathBuf};

use centroidal_dynamics::ReachLimit;
use centroidal_net::FeatureLayout;
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::SolverSettings;
use legged_sim::{BodyGeometry, RustSettings, RustSim, Simulator};
use nalgebra::Vector3;
use solo12_model::{BaseKind, Robot};
use wbc::{FallDetector, WbcSettings, WholeBodyController};

use crate::error::ExperimentError;
use crate::motions::{Generators, Motion};
use crate::pipeline::Backend;
use crate::summary::{Family, Planner};
use crate::viewer::RobotView;

/// The base height, as a fraction of the standing pose's, below which the robot has fallen:
/// a body on the ground is far lower, and a jump's crouch stays far above it.
pub const FALL_HEIGHT_FRACTION: f64 = 0.45;

/// The learned planner's IK CoM gain (1/s) on the gaits run's families ([`Family::GAITS`]),
/// in place of [`IkSettings::LEARNED_PLANNER_K_COM`]: the network's CoM predictions wander
/// more across the short beats of a trot, pace or bound, and a weaker pull towards them
/// leaves a whole-body plan the controller tracks more closely. Chosen on the held-out seed 1
/// among 12, 5, 2.5 and 1.5 /s, then on the held-out seeds 1 and 2 between 1.5 and 0.75 /s.
pub const GAITS_NETWORK_K_COM: f64 = 0.75;

/// The families on which the learned planner's kinematics takes the optimizer's end-point
/// iteration ([`RobotSetup::consensus_ik_settings`]): the pace, the bound and the gait
/// sequences, whose pairs of legs swing in 0.06 s. The trot's legs swing in 0.1 s, and its
/// explicit steps plan it as closely for about half the planning time: on the held-out
/// seeds 1 and 2, the trot's CoM ratio is 1.05 and 1.04 with explicit steps, 1.02 and 1.05
/// with the iteration.
pub const NETWORK_END_POINT_FAMILIES: [Family; 3] =
    [Family::Pace, Family::Bound, Family::Transition];

/// The robot of a run and the settings of each stage made from its robot file.
#[derive(Clone, Debug)]
pub struct RobotSetup {
    robot: Robot,
    folder: PathBuf,
    generators: Generators,
    layout: FeatureLayout,
    controller: WbcSettings,
}

impl RobotSetup {
    /// Sets up `robot`, whose robot file, URDF and meshes are in `folder`: its gait generators
    /// (the robot file's `[walk]` and `[jump]` on its nominal footholds) and its controller
    /// settings (the robot file's `[controller]`, the contact point at the foot radius).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the robot file's gait or controller settings are
    /// rejected, or the network cannot encode the robot's state (not a floating-base robot).
    pub fn new(robot: Robot, folder: PathBuf) -> Result<Self, ExperimentError> {
        let generators = Generators::for_robot(&robot)?;
        let controller = WbcSettings::for_robot(&robot);
        let model = &robot.model;
        let layout = FeatureLayout::new(model.nq(), model.nv(), robot.feet.len())
            .map_err(|e| ExperimentError::stage("encoding", robot.name.clone(), e))?;
        Ok(Self {
            robot,
            folder,
            generators,
            layout,
            controller,
        })
    }

    /// A built-in robot ([`Robot::builtin`]: `solo12`, `go2`, `anymal_c`) or, for a name that
    /// ends in `.toml`, the robot file at that path ([`Robot::from_file`]).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] for a robot that does not load, as [`RobotSetup::new`].
    pub fn load(name_or_file: &str) -> Result<Self, ExperimentError> {
        let err = |e| ExperimentError::stage("loading", name_or_file, e);
        if name_or_file.ends_with(".toml") {
            let path = Path::new(name_or_file);
            let robot = Robot::from_file(path).map_err(err)?;
            let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
            Self::new(robot, folder)
        } else {
            let robot = Robot::builtin(name_or_file).map_err(err)?;
            Self::new(robot, builtin_folder(name_or_file))
        }
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.robot.name
    }

    /// The gait generators of both families.
    pub fn generators(&self) -> &Generators {
        &self.generators
    }

    /// The network's feature layout: the robot's `nq`, `nv` and number of feet.
    pub fn feature_layout(&self) -> FeatureLayout {
        self.layout
    }

    /// `settings` with the robot file's IK bounds (`[ik]`).
    fn with_robot_bounds(&self, settings: IkSettings) -> IkSettings {
        IkSettings {
            max_joint_rate: self
                .robot
                .max_joint_rate()
                .unwrap_or(settings.max_joint_rate),
            ..settings
        }
    }

    /// The settings of the optimizer's kinematic half on `motion`:
    /// [`IkSettings::momentum_first`] with the feet at their ball centres (the gait's contact
    /// positions are ground points) and the gait's swing apex; on the gaits run's families
    /// ([`Family::GAITS`]), whose pairs of legs swing fast, one end-point iteration
    /// ([`IkSettings::end_point_iterations`]), so that the momentum the kinematics achieves
    /// where a step ends is the target (without it, the optimizer stops most bounds at its
    /// iteration limit, the linear-momentum consensus just above its tolerance).
    pub fn consensus_ik_settings(&self, motion: &Motion) -> IkSettings {
        IkSettings {
            end_point_iterations: usize::from(Family::GAITS.contains(&motion.family)),
            ..self.with_robot_bounds(IkSettings::momentum_first(
                self.robot.foot_radius(),
                motion.gait.swing_height(),
            ))
        }
    }

    /// The settings of `planner`'s kinematics step on `motion`, with the feet at their ball
    /// centres and the gait's swing apex:
    /// - [`Planner::Network`]: [`IkSettings::learned_planner`] (CoM gain 5 /s, ballistic
    ///   flight), with the end-point iterations of [`RobotSetup::consensus_ik_settings`] on
    ///   [`NETWORK_END_POINT_FAMILIES`] and, on the gaits run's families, the CoM gain
    ///   [`GAITS_NETWORK_K_COM`];
    /// - [`Planner::NetworkPaper`] (and the optimizer's own planners): the optimizer's
    ///   kinematic half, [`RobotSetup::consensus_ik_settings`] (CoM gain 20 /s, the network on
    ///   every step).
    pub fn planner_ik_settings(&self, planner: Planner, motion: &Motion) -> IkSettings {
        let consensus = self.consensus_ik_settings(motion);
        match planner {
            Planner::Network => IkSettings {
                end_point_iterations: if NETWORK_END_POINT_FAMILIES.contains(&motion.family) {
                    consensus.end_point_iterations
                } else {
                    0
                },
                k_com: if Family::GAITS.contains(&motion.family) {
                    GAITS_NETWORK_K_COM
                } else {
                    IkSettings::LEARNED_PLANNER_K_COM
                },
                ..self.with_robot_bounds(IkSettings::learned_planner(
                    self.robot.foot_radius(),
                    motion.gait.swing_height(),
                ))
            },
            Planner::NetworkPaper | Planner::Optimizer | Planner::OptimizerLocalOptimum => {
                consensus
            }
        }
    }

    /// The optimizer's settings for the robot: [`SolverSettings::for_robot`] of its mass and
    /// its reach limits' leg length (the length its cost weights are normalized by).
    pub fn solver_settings(&self) -> SolverSettings {
        SolverSettings::for_robot(self.robot.mass(), self.robot.max_leg_length())
    }

    /// The robot's differential IK with `settings`, its standing pose as the default posture.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the settings are rejected.
    pub fn ik(&self, settings: IkSettings, motion: &str) -> Result<DiffIk, ExperimentError> {
        let robot = &self.robot;
        DiffIk::new(
            robot.model.clone(),
            &robot.feet,
            robot.standing.as_slice(),
            settings,
        )
        .map_err(|e| ExperimentError::stage("kinematics", motion, e))
    }

    /// The reach limits of the feet of the robot with heading `yaw` (rad): a ball of radius
    /// [`Robot::max_leg_length`] around each hip point ([`Robot::hip_offsets`], relative to
    /// the CoM in the robot frame) rotated onto world axes ([`kinodynamic_opt::reach_limits`]).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] for a non-finite heading.
    pub fn reach_limits(
        &self,
        yaw: f64,
        motion: &Motion,
    ) -> Result<Vec<ReachLimit>, ExperimentError> {
        let feet: Vec<(&str, Vector3<f64>)> = self
            .robot
            .foot_names
            .iter()
            .map(String::as_str)
            .zip(self.robot.hip_offsets())
            .collect();
        kinodynamic_opt::reach_limits(&feet, self.robot.max_leg_length(), yaw)
            .map_err(|e| ExperimentError::stage("optimizing", motion.name.clone(), e))
    }

    /// The fall detector of the robot: [`FallDetector::default`] with the base height
    /// threshold at [`FALL_HEIGHT_FRACTION`] of the standing pose's base height.
    pub fn fall_detector(&self) -> FallDetector {
        FallDetector {
            min_base_height: FALL_HEIGHT_FRACTION * self.robot.standing[2],
            ..FallDetector::default()
        }
    }

    /// A whole-body controller of the robot with its robot file's settings.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] if the controller rejects the model or the settings.
    pub fn controller(&self, motion: &str) -> Result<WholeBodyController, ExperimentError> {
        WholeBodyController::for_robot(&self.robot, self.controller)
            .map_err(|e| ExperimentError::stage("tracking", motion, e))
    }

    /// A simulated robot on `backend` (1 ms period), standing at rest: the robot file's
    /// ground friction and body-contact radius, the foot balls of its foot radius.
    ///
    /// # Errors
    /// [`ExperimentError::InvalidOption`] for MuJoCo in a build without the `mujoco` feature;
    /// [`ExperimentError::Stage`] if the simulator cannot be built.
    pub fn simulator(
        &self,
        backend: Backend,
        motion: &str,
    ) -> Result<Box<dyn Simulator>, ExperimentError> {
        let err = |e| ExperimentError::stage("simulating", motion, e);
        let robot = &self.robot;
        let v = vec![0.0; robot.model.nv()];
        let mut sim: Box<dyn Simulator> = match backend {
            Backend::Rust => {
                let settings = RustSettings {
                    friction: robot.ground_friction(),
                    body_geometry: body_geometry(robot),
                    ..RustSettings::default()
                };
                Box::new(
                    RustSim::new(
                        robot.model.clone(),
                        &robot.feet,
                        robot.foot_radius(),
                        settings,
                    )
                    .map_err(err)?,
                )
            }
            #[cfg(feature = "mujoco")]
            Backend::Mujoco => {
                let settings = legged_sim::MujocoSettings {
                    friction: robot.ground_friction(),
                    body_geometry: body_geometry(robot),
                    ..legged_sim::MujocoSettings::default()
                };
                Box::new(
                    legged_sim::MujocoSim::new(
                        robot.model.clone(),
                        &robot.feet,
                        robot.foot_radius(),
                        settings,
                    )
                    .map_err(err)?,
                )
            }
            #[cfg(not(feature = "mujoco"))]
            Backend::Mujoco => {
                return Err(ExperimentError::InvalidOption {
                    name: "backend",
                    reason: "this build has no MuJoCo backend: build with `--features mujoco` \
                             (see tools/mujoco/)"
                        .into(),
                });
            }
        };
        sim.set_state(robot.standing.as_slice(), &v).map_err(err)?;
        Ok(sim)
    }
}

/// The body-contact check of the robot file's `[body]`.
fn body_geometry(robot: &Robot) -> BodyGeometry {
    BodyGeometry {
        link_radius: robot.body_link_radius(),
        ..BodyGeometry::default()
    }
}

impl RobotSetup {
    /// The robot as the viewer draws it: its URDF with the meshes found beside it (a link
    /// whose visual meshes are not there is drawn with its collision geometry).
    ///
    /// # Errors
    /// As [`RobotView::from_urdf`].
    pub fn viewer(&self) -> Result<RobotView, ExperimentError> {
        let path = self.folder.join(&self.robot.file.urdf);
        let urdf = std::fs::read_to_string(&path).map_err(|e| ExperimentError::io(&path, e))?;
        RobotView::from_urdf(&urdf, BaseKind::Floating, &self.folder)
    }
}

/// The folder of a built-in robot's files in this workspace (solo12-model's `robots/<name>`).
fn builtin_folder(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../solo12-model/robots")
        .join(name)
}
