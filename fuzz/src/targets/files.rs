//! Robot files: the URDF loader and the SRDF's named configurations.

use solo12_model::{BaseKind, Data, Model, Solo12};

use super::{InputKind, Target, setup_error, text_of};
use crate::failure::{Failure, check_finite};
use crate::mutate::Nesting;

/// `model_from_str` with a floating and a fixed base; on a model that loads, the mass, CRBA,
/// RNEA, ABA and the frame placements at the neutral configuration must be finite.
pub(super) struct Urdf;

impl Urdf {
    pub(super) fn new() -> Self {
        Self
    }
}

impl Target for Urdf {
    fn kind(&self) -> InputKind {
        InputKind::Text(Nesting::Xml)
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let text = text_of(input);
        for base in [BaseKind::Floating, BaseKind::Fixed] {
            if let Ok(model) = solo12_model::model_from_str(&text, base) {
                check_loaded_model(&model)?;
            }
        }
        Ok(())
    }
}

/// The checks of a model that loaded: its numbers and the algorithms at the neutral
/// configuration are finite.
fn check_loaded_model(model: &Model) -> Result<(), Failure> {
    check_finite("model_from_str", "total_mass", &[model.total_mass()])?;
    let mut data = Data::new(model);
    let q = solo12_model::neutral(model);
    let zeros = vec![0.0; model.nv()];
    if let Ok(m) = solo12_model::crba(model, &mut data, &q) {
        check_finite("crba at neutral", "mass matrix", m.as_slice())?;
    }
    if let Ok(tau) = solo12_model::rnea(model, &mut data, &q, &zeros, &zeros) {
        check_finite("rnea at neutral", "tau", tau.as_slice())?;
    }
    if let Ok(ddq) = solo12_model::aba(model, &mut data, &q, &zeros, &zeros) {
        check_finite("aba at neutral", "ddq", ddq.as_slice())?;
    }
    if let Ok(kin) = solo12_model::forward_kinematics(model, &mut data, &q) {
        for id in 0..model.frames().len() {
            if let Ok(p) = kin.frame_placement(solo12_model::FrameId(id)) {
                check_finite(
                    "frame_placement at neutral",
                    "rotation",
                    p.rotation.as_slice(),
                )?;
                check_finite(
                    "frame_placement at neutral",
                    "translation",
                    p.translation.as_slice(),
                )?;
            }
        }
    }
    Ok(())
}

/// `group_state_configuration` of Solo12 for the state `standing`: a configuration that reads
/// must have `nq` finite values.
pub(super) struct Srdf {
    solo: Solo12,
}

impl Srdf {
    pub(super) fn new() -> Result<Self, String> {
        Ok(Self {
            solo: Solo12::new().map_err(|e| setup_error("Solo12", e))?,
        })
    }
}

impl Target for Srdf {
    fn kind(&self) -> InputKind {
        InputKind::Text(Nesting::Xml)
    }

    fn run(&mut self, input: &[u8]) -> Result<(), Failure> {
        let text = text_of(input);
        let model = &self.solo.model;
        if let Ok(q) = solo12_model::srdf::group_state_configuration(model, &text, "standing") {
            check_finite("group_state_configuration", "q", &q)?;
            if q.len() != model.nq() {
                return Err(Failure {
                    kind: crate::FailureKind::WrongShape,
                    place: "group_state_configuration: q length".to_owned(),
                    message: format!("returned {} values for nq = {}", q.len(), model.nq()),
                });
            }
        }
        Ok(())
    }
}
