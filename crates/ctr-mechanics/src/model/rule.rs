//! Which rule decided an equilibrium of a twisting model: where the uniqueness
//! certificate holds one Newton solve is the answer ([`Rule::Certified`]); a warm start
//! from a nearby equilibrium may be accepted where a rule says it is the one the search
//! would return ([`Rule::Continued`]); everywhere else the full multi-start search runs
//! ([`Rule::Searched`]).
//!
//! The rules, in the order they are tried at one actuation (torsion model):
//!
//! 1. **certified** — [`crate::UniquenessTest::at`] proves the equilibrium unique (over
//!    every winding) and stable, so any converged Newton root is the least-energy stable
//!    equilibrium the search returns: Newton from the neighbour's first-order predictor
//!    where there is a solved neighbour, else from zero twist (and from zero twist again
//!    if the predictor's Newton fails).
//! 2. **searched** — otherwise the multi-start search ([`crate::TorsionModel::solve`]).
//!
//! The loaded model has no certificate: a batch row whose translations pass the pairwise
//! design test (λ < λ* for every overlapping pair, [`crate::pair_stability`]) is warm-started
//! from the row before and kept if stable (**continued**, the batch's rule:
//! a heuristic, as the design test ignores the load); every other loaded solve is
//! **searched**. A continued torsion equilibrium is never returned as the answer where the
//! certificate does not hold: nothing cheap shows that no other, lower-energy, stable
//! branch exists there (a new pair of equilibria appears at a fold of a branch the
//! continuation does not follow).

use serde::Serialize;

/// Which rule decided an equilibrium (module docs); serialised as its [`Rule::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Rule {
    /// The uniqueness certificate holds: one Newton solve.
    Certified,
    /// A warm start from a nearby equilibrium, accepted by the batch's design-test rule
    /// (loaded model).
    Continued,
    /// The full multi-start equilibrium search.
    Searched,
}

impl Rule {
    /// The rule's name in reports: `certified`, `continued` or `searched`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Certified => "certified",
            Self::Continued => "continued",
            Self::Searched => "searched",
        }
    }
}

/// How many equilibria each rule decided (serialised with the rules' names as keys).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct RuleCounts {
    /// Decided by the certificate.
    pub certified: usize,
    /// Decided by a warm start.
    pub continued: usize,
    /// Decided by the full search.
    pub searched: usize,
}

impl RuleCounts {
    /// Counts one equilibrium decided by `rule`.
    pub fn add(&mut self, rule: Rule) {
        match rule {
            Rule::Certified => self.certified += 1,
            Rule::Continued => self.continued += 1,
            Rule::Searched => self.searched += 1,
        }
    }

    /// The counts of `rules` (None, for the bending model, counts nowhere).
    pub fn of(rules: impl IntoIterator<Item = Option<Rule>>) -> Self {
        let mut counts = Self::default();
        for rule in rules.into_iter().flatten() {
            counts.add(rule);
        }
        counts
    }

    /// Equilibria counted.
    pub fn total(&self) -> usize {
        self.certified + self.continued + self.searched
    }
}
