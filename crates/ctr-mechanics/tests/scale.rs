//! Issue 19: the fast path returns the full search's equilibrium. On random actuations
//! (uniform over each robot's actuation space, seeded) of every fixture robot and of the
//! Khadem set, each solved as a batch row warm-started from the row before (so both the
//! certified solve from a neighbour's predictor and from zero twist are exercised) and as
//! a workspace sample, the tip is the one of the reference search (the search before issue 19,
//! at one integration tolerance and without a budget per start) within 1e-9 m; where the fast path
//! searches, it finds every equilibrium the reference finds. The `--ignored` run takes
//! 2 000 actuations per robot and also searches every tenth on a 4× denser grid of
//! starts, to report any sample where the reference search itself missed the least-energy
//! stable equilibrium.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    missing_docs
)]

mod common;

use common::{Rng, fixture_robots, khadem, three_tubes};
use ctr_mechanics::{
    Actuation, ActuationSpace, BatchSolver, ModelKind, Options, PointSequence, Robot, Rule,
    RuleCounts, Sequence, TorsionModel, TorsionOptions, TorsionSolution, UniquenessTest, Workspace,
};

/// The `--ignored` run searches every this many samples on the denser grid too.
const DENSE_EVERY: usize = 10;

/// The search as it was before issue 19: every pass at the model's tolerance, no budget
/// of evaluations per start.
fn reference() -> TorsionOptions {
    TorsionOptions {
        search_tolerance: 0.0,
        search_evaluations: 0,
        ..TorsionOptions::default()
    }
}

/// `samples` seeded uniform actuations of `robot`.
fn actuations(robot: &Robot, samples: usize, seed: u64) -> Vec<Actuation> {
    let space = ActuationSpace::new(robot).unwrap();
    let mut rng = Rng::new(seed);
    (0..samples)
        .map(|_| {
            let unit: Vec<f64> = (0..space.dimension()).map(|_| rng.next_f64()).collect();
            space.actuation(&unit)
        })
        .collect()
}

/// Whether every equilibrium of `reference` is in `found` (tip angles within 1e-6 rad) and
/// the counts agree.
fn same_equilibria(reference: &TorsionSolution, found: &TorsionSolution) -> bool {
    reference.equilibria.len() == found.equilibria.len()
        && reference.equilibria.iter().all(|e| {
            found
                .equilibria
                .iter()
                .any(|f| (f.tip_angles - e.tip_angles).amax() < 1e-6)
        })
}

/// What one robot's run counted.
#[derive(Debug, Default)]
struct Tally {
    rules: RuleCounts,
    /// Samples where the reference search found more than one equilibrium.
    multiple: usize,
    /// Samples where the denser search found a stable equilibrium of lower energy than
    /// the reference's answer.
    reference_wrong: Vec<usize>,
}

/// The comparison on `samples` actuations of `robot` (module docs); `dense`: also the 4×
/// denser search.
fn compare(name: &str, robot: &Robot, samples: usize, dense: bool) -> Tally {
    let rows = actuations(robot, samples, 2019);
    let batch = BatchSolver::new(robot, &ModelKind::Torsion, &Options::default()).unwrap();
    let fast = batch.solve(&rows, &|| {});
    let space = ActuationSpace::new(robot).unwrap();
    let sequence = PointSequence::new(Sequence::Sobol, space.dimension());
    let workspace = Workspace::new(
        robot,
        space,
        sequence,
        &ModelKind::Torsion,
        &Options::default(),
    );
    let mut tally = Tally::default();
    for (k, (act, row)) in rows.iter().zip(&fast).enumerate() {
        let old = TorsionModel::new(robot, act, reference()).solve(act.rotations());
        let sample = workspace.evaluate_actuation(k as u64, *act);
        match (&old, row) {
            (Ok(old), Ok(row)) => {
                let rule = row.rule.unwrap();
                tally.rules.add(rule);
                tally.multiple += usize::from(old.equilibria.len() > 1);
                let tip = old.equilibrium.tip.translation.vector;
                let error = (row.tip.translation.vector - tip).norm();
                assert!(
                    error < 1e-9,
                    "{name} #{k} ({rule:?}): tip off by {error:.2e} m"
                );
                let sample = sample.unwrap_or_else(|e| panic!("{name} #{k}: {e:?}"));
                let error = (sample.tip.coords - tip).norm();
                assert!(
                    error < 1e-9,
                    "{name} #{k} workspace: tip off by {error:.2e} m"
                );
                if rule == Rule::Certified {
                    assert_eq!(old.equilibria.len(), 1, "{name} #{k}: certified");
                } else {
                    let new = TorsionModel::new(robot, act, TorsionOptions::default())
                        .solve(act.rotations())
                        .unwrap();
                    assert!(
                        same_equilibria(old, &new),
                        "{name} #{k}: the search found {} equilibria, the reference {}",
                        new.equilibria.len(),
                        old.equilibria.len()
                    );
                }
                if dense && k % DENSE_EVERY == 0 {
                    let denser = TorsionOptions {
                        starts_per_tube: if robot.len() == 2 { 64 } else { 16 },
                        ..reference()
                    };
                    let best = TorsionModel::new(robot, act, denser)
                        .solve(act.rotations())
                        .unwrap()
                        .equilibrium;
                    let apart = (best.tip.translation.vector - tip).norm() > 1e-9;
                    let lower =
                        best.energy < old.equilibrium.energy - 1e-9 * old.equilibrium.energy.abs();
                    if apart && lower {
                        println!(
                            "{name} #{k}: the reference search returned energy {:.9e} J, a \
                             denser search {:.9e} J: {act:?}",
                            old.equilibrium.energy, best.energy
                        );
                        tally.reference_wrong.push(k);
                    }
                }
            }
            (Err(a), Err(b)) => assert_eq!(a.is_bad_input(), b.is_bad_input(), "{name} #{k}"),
            (old, row) => panic!("{name} #{k}: reference {old:?}, fast {row:?}"),
        }
        // A sample is certified only where the certificate holds (where it holds but Newton
        // fails from zero twist, the search decides).
        if let Ok(s) = workspace.evaluate_actuation(k as u64, *act) {
            if s.rule == Some(Rule::Certified) {
                assert!(
                    UniquenessTest::new(robot, act).at(act.rotations()),
                    "{name} #{k}"
                );
            }
        }
    }
    let r = tally.rules;
    println!(
        "{name}: {samples} actuations; certified {} ({:.1} %), continued {}, searched {} \
         ({:.1} %); the reference found several equilibria in {}; reference wrong at {:?}",
        r.certified,
        100.0 * r.certified as f64 / samples as f64,
        r.continued,
        r.searched,
        100.0 * r.searched as f64 / samples as f64,
        tally.multiple,
        tally.reference_wrong
    );
    tally
}

fn every_robot(samples: usize, dense: bool) {
    let mut robots = fixture_robots();
    robots.push(("khadem".into(), khadem()));
    for (name, robot) in &robots {
        let tally = compare(name, robot, samples, dense);
        assert_eq!(
            tally.rules.continued, 0,
            "{name}: the torsion model never continues"
        );
    }
}

#[test]
fn fast_path_returns_the_full_search_equilibrium() {
    // 40 actuations per robot by default (the full 2 000 are `--ignored` below).
    every_robot(40, false);
}

#[test]
#[ignore = "the acceptance run: 2 000 actuations per robot, each searched three ways (minutes)"]
fn fast_path_returns_the_full_search_equilibrium_on_2000_actuations_of_each_robot() {
    every_robot(2000, true);
}

#[test]
fn batch_rows_and_summaries_say_which_rule_decided() {
    let robot = three_tubes();
    let rows: Vec<Actuation> = (0..24)
        .map(|k| {
            let t = f64::from(k) / 23.0;
            Actuation::new(&[0.0, 2.0 * t, 4.0 * t], &[-0.05, -0.07, -0.09]).unwrap()
        })
        .collect();
    let batch = BatchSolver::new(&robot, &ModelKind::Torsion, &Options::default()).unwrap();
    let results = batch.solve(&rows, &|| {});
    let mut counts = RuleCounts::default();
    for (act, result) in rows.iter().zip(&results) {
        let result = result.as_ref().unwrap();
        let certified = UniquenessTest::new(&robot, act).at(act.rotations());
        let rule = result.rule.unwrap();
        assert!(rule != Rule::Certified || certified && result.equilibria == Some(1));
        assert_ne!(rule, Rule::Continued);
        counts.add(rule);
    }
    assert_eq!(counts.total(), rows.len());
    assert_eq!(
        counts,
        RuleCounts::of(results.iter().map(|r| r.as_ref().unwrap().rule))
    );
    // The bending model has no rule; its workspace summary counts nothing.
    let bending = BatchSolver::new(&robot, &ModelKind::Bending, &Options::default()).unwrap();
    assert!(
        bending
            .solve(&rows, &|| {})
            .iter()
            .all(|r| r.as_ref().unwrap().rule.is_none())
    );
    let space = ActuationSpace::new(&robot).unwrap();
    let dim = space.dimension();
    for (kind, expected) in [(ModelKind::Bending, 0), (ModelKind::Torsion, 64)] {
        let workspace = Workspace::new(
            &robot,
            space.clone(),
            PointSequence::new(Sequence::Sobol, dim),
            &kind,
            &Options::default(),
        );
        let summary = workspace.compute(64, None, &|| {}).unwrap();
        let counted = summary.rules.total();
        assert_eq!(counted, expected.min(summary.cloud.len()), "{kind:?}");
        assert_eq!(
            summary.rules,
            RuleCounts::of(summary.cloud.iter().map(|s| s.rule))
        );
    }
    assert_eq!(Rule::Certified.name(), "certified");
}
