#![doc = include_str!("../README.md")]

pub mod aba;
pub mod all_terms;
mod axis;
mod body_inertia;
pub mod centroidal;
pub mod com;
pub mod configuration;
pub mod crba;
mod data;
mod error;
mod frame;
pub mod frames;
mod inertia;
mod input;
mod joint;
pub mod kinematics;
mod lane;
pub mod limits;
mod model;
mod plan;
pub mod rnea;
pub mod robot;
pub mod solo12;
pub mod spatial;
pub mod srdf;
mod symmetric;
mod trig;
pub mod urdf;
mod vector;
mod warning;
mod xml_scan;

pub use aba::aba;
pub use all_terms::compute_all_terms;
pub use centroidal::{ccrba, centroidal_drift, centroidal_momentum_rate};
pub use com::{center_of_mass, jacobian_center_of_mass};
pub use configuration::{
    difference, integrate, neutral, normalize, quaternion_to_rpy, random_configuration,
    rpy_to_quaternion,
};
pub use crba::crba;
pub use data::Data;
pub use error::ModelError;
pub use frames::{Kinematics, ReferenceFrame};
pub use kinematics::forward_kinematics;
pub use model::{BaseKind, Frame, FrameId, Joint, JointKind, Model};
pub use rnea::{generalized_gravity, nonlinear_effects, rnea};
pub use robot::{BUILTIN_ROBOTS, ControllerGains, Robot, RobotFile};
pub use solo12::Solo12;
pub use spatial::{Force, Inertia, Motion, Placement};
pub use urdf::{model_from_file, model_from_str};
pub use warning::ModelWarning;

/// The linear-algebra crate of this crate's public types.
pub use nalgebra;
