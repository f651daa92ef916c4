//! Error messages of the mechanics models.
#![allow(missing_docs)]

use ctr_mechanics::MechanicsError;

/// Torsion failures used to advise a looser integration tolerance, which no flag sets
/// (issue 20): they advise what a user can change.
#[test]
fn torsion_failures_advise_what_a_user_can_do() {
    for err in [
        MechanicsError::NotConverged {
            residual: 1e-3,
            iterations: 40,
        },
        MechanicsError::IntegrationFailed {
            s: 0.1,
            step: 1e-14,
        },
    ] {
        let message = err.to_string();
        assert!(!message.contains("tolerance"), "{message}");
        assert!(message.contains("--model bending"), "{message}");
        assert!(!err.is_bad_input());
    }
}
