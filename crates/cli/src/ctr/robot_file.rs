//! Loading a CTR configuration (SPEC.md's `tubes`, `rotations`, `translations` file):
//! validation errors name the file and the line and column of the field they are about
//! (from the RON span index, see [`crate::load::located`]).

use ctr_mechanics::{Actuation, Configuration, MechanicsError, Robot};

use crate::failure::Failure;
use crate::load;

/// What a CTR configuration file is, for messages.
pub(crate) const WHAT: &str =
    "a CTR configuration `( tubes: [...], rotations: [...], translations: [...] )`";

/// Parses and validates a configuration from RON text read from `name`.
pub(crate) fn robot_from_ron(name: &str, text: &str) -> Result<(Robot, Actuation), Failure> {
    load::ron_checked(name, text, WHAT, |config: Configuration| config.validate())
}

/// `name:LINE:COLUMN: message` at the field `err` is about (see [`load::located`]).
pub(crate) fn located(name: &str, text: &str, err: &MechanicsError) -> String {
    load::located(name, text, err)
}
