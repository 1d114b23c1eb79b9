//! The built-in robots: robot file, URDF and SRDF of each, vendored under `robots/<name>/` with
//! their licences.

use crate::error::ModelError;

/// The names [`crate::Robot::builtin`] accepts.
pub const BUILTIN_ROBOTS: [&str; 3] = ["solo12", "go2", "anymal_c"];

/// The texts of one built-in robot.
pub(crate) struct BuiltinFiles {
    pub(crate) toml: &'static str,
    pub(crate) urdf: &'static str,
    pub(crate) srdf: &'static str,
}

/// The files of built-in robot `name`.
pub(crate) fn files(name: &str) -> Result<BuiltinFiles, ModelError> {
    match name {
        "solo12" => Ok(BuiltinFiles {
            toml: crate::solo12::ROBOT_FILE,
            urdf: crate::solo12::URDF,
            srdf: crate::solo12::SRDF,
        }),
        "go2" => Ok(BuiltinFiles {
            toml: include_str!("../../robots/go2/go2.toml"),
            urdf: include_str!("../../robots/go2/go2.urdf"),
            srdf: include_str!("../../robots/go2/go2.srdf"),
        }),
        "anymal_c" => Ok(BuiltinFiles {
            toml: include_str!("../../robots/anymal_c/anymal_c.toml"),
            urdf: include_str!("../../robots/anymal_c/anymal.urdf"),
            srdf: include_str!("../../robots/anymal_c/anymal.srdf"),
        }),
        other => Err(ModelError::UnknownName {
            kind: format!("built-in robot (one of {BUILTIN_ROBOTS:?})"),
            name: other.to_owned(),
        }),
    }
}
