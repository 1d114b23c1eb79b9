//! Motion descriptions in TOML and JSON: parsing, the optimizer's setup, and solves of tiny
//! horizons.

use kinodynamic_opt::{
    DynamicsOptimizer, DynamicsSolution, KinodynamicOptimizer, MotionDescription,
};

use super::{InputKind, Target, text_of};
use crate::failure::{Failure, check_finite};
use crate::mutate::Nesting;

/// Descriptions of more grid steps than this are parsed but not set up, so that one input
/// cannot take minutes (a finite horizon that long is valid, only slow).
pub const MAX_SETUP_STEPS: f64 = 400.0;

/// Descriptions of at most this many grid steps are also solved.
pub const MAX_SOLVE_STEPS: f64 = 12.0;

/// The text format of a [`Motion`] target.
#[derive(Clone, Copy, Debug)]
enum Format {
    Toml,
    Json,
}

/// `MotionDescription::from_toml` / `from_json`; on a description that parses, writing it
/// back in both formats, `KinodynamicOptimizer::new` (bounded horizons), and for tiny
/// horizons a dynamics solve whose trajectory must be finite.
pub(super) struct Motion {
    format: Format,
}

impl Motion {
    pub(super) fn toml() -> Self {
        Self {
            format: Format::Toml,
        }
    }

    pub(super) fn json() -> Self {
        Self {
            format: Format::Json,
        }
    }
}

impl Target for Motion {
    fn kind(&self) -> InputKind {
        InputKind::Text(Nesting::Array)
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let text = text_of(input);
        let parsed = match self.format {
            Format::Toml => MotionDescription::from_toml(&text),
            Format::Json => MotionDescription::from_json(&text),
        };
        let Ok(description) = parsed else {
            return Ok(());
        };
        let _ = description.to_toml();
        let _ = description.to_json();
        let steps = description.horizon / description.dt;
        if steps.is_finite() && steps.abs() > MAX_SETUP_STEPS {
            return Ok(());
        }
        if KinodynamicOptimizer::new(&description).is_err() || steps > MAX_SOLVE_STEPS {
            return Ok(());
        }
        match DynamicsOptimizer::new(&description).map(|mut o| o.solve()) {
            Ok(Ok(solution)) => check_solution(&solution),
            _ => Ok(()),
        }
    }
}

fn check_solution(solution: &DynamicsSolution) -> Result<(), Failure> {
    let call = "DynamicsOptimizer::solve";
    let t = &solution.trajectory;
    for s in t.states() {
        check_finite(call, "com", s.com.as_slice())?;
        check_finite(call, "linear momentum", s.linear_momentum.as_slice())?;
        check_finite(call, "angular momentum", s.angular_momentum.as_slice())?;
    }
    for w in t.wrenches() {
        check_finite(call, "wrench force", w.force.as_slice())?;
        check_finite(call, "wrench moment", w.moment.as_slice())?;
    }
    if let Some(forces) = t.forces() {
        for f in forces.samples().iter().flatten().flatten() {
            check_finite(call, "contact force", f.force.as_slice())?;
            check_finite(call, "centre of pressure", f.cop.as_slice())?;
            check_finite(call, "yaw torque", &[f.torque])?;
        }
    }
    Ok(())
}
