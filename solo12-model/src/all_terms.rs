//! The terms of the equations of motion at one state, in one sweep: for a simulator or a
//! controller that needs `M(q)`, `b(q, v) = C(q, v) v + g(q)` and the frame Jacobians together
//! (Pinocchio's `computeAllTerms`, restricted to these).
//!
//! One placement pass computes the local placements `λMi(q)` (one `sin_cos` per joint), the world
//! placements `oMi` and the world joint Jacobian; the CRBA and the RNEA (with `q̈ = 0`) then reuse
//! the local placements instead of evaluating them again. The results are those of
//! [`crate::forward_kinematics`], [`crate::crba()`] and [`crate::nonlinear_effects`].

use crate::crba::mass_matrix_pass;
use crate::data::Data;
use crate::error::ModelError;
use crate::frames::Kinematics;
use crate::input::{check_configuration, check_result, check_vector};
use crate::kinematics::{check_kinematics, placement_pass};
use crate::model::Model;
use crate::rnea::{gravity_acceleration, rnea_pass};

/// Fills the joint placements and Jacobian (read frames through the returned [`Kinematics`]),
/// the mass matrix ([`Data::mass_matrix`]) and the nonlinear effects `C(q, v) v + g(q)`
/// ([`Data::tau`]) at `(q, v)`.
pub fn compute_all_terms<'a>(
    model: &'a Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<Kinematics<'a>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    check_vector("v", v, model.nv)?;
    placement_pass(model, data, q, true);
    mass_matrix_pass(data);
    rnea_pass(
        model,
        data,
        None,
        Some(v),
        None,
        gravity_acceleration(model),
    );
    check_kinematics("compute_all_terms", data)?;
    check_result("compute_all_terms: mass matrix", data.m.as_slice())?;
    check_result("compute_all_terms: nonlinear effects", data.tau.as_slice())?;
    Ok(Kinematics::new(model, data))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use rand::SeedableRng;

    use crate::{
        Data, Solo12, compute_all_terms, crba, forward_kinematics, nonlinear_effects,
        random_configuration,
    };

    /// The fused pass gives exactly what the three separate algorithms give.
    #[test]
    fn equals_kinematics_crba_and_nonlinear_effects() {
        let model = Solo12::new().unwrap().model;
        let (mut fused, mut apart) = (Data::new(&model), Data::new(&model));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..5 {
            let q = random_configuration(&model, &mut rng);
            let v: Vec<f64> = (0..model.nv()).map(|i| (0.3 * i as f64).sin()).collect();
            compute_all_terms(&model, &mut fused, &q, &v).unwrap();
            forward_kinematics(&model, &mut apart, &q).unwrap();
            assert_eq!(fused.joint_placements(), apart.joint_placements());
            assert_eq!(fused.joint_jacobians(), apart.joint_jacobians());
            assert_eq!(fused.mass_matrix(), crba(&model, &mut apart, &q).unwrap());
            assert_eq!(
                fused.tau(),
                nonlinear_effects(&model, &mut apart, &q, &v).unwrap()
            );
        }
        assert!(compute_all_terms(&model, &mut fused, &[0.0; 3], &[0.0; 18]).is_err());
    }
}
