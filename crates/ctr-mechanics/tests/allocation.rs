//! A workspace sample allocates nothing (issue 15): a counting global allocator around the
//! system allocator, and samples of the bending, torsion and loaded models evaluated after
//! a warm-up, on the fixture robots.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::three_tubes;
use ctr_mechanics::{
    ActuationSpace, Load, ModelKind, Options, PointSequence, Robot, Sequence, Workspace,
};
use nalgebra::Vector3;

#[global_allocator]
static ALLOCATOR: alloc_count::Counting = alloc_count::Counting;

/// Allocations made by evaluating samples 0…`count` of `model` (after sample 0 once).
fn allocations(robot: &Robot, model: &ModelKind, count: u64) -> u64 {
    let space = ActuationSpace::new(robot).unwrap();
    let sequence = PointSequence::new(Sequence::Sobol, space.dimension());
    let workspace = Workspace::new(robot, space, sequence, model, &Options::default());
    let mut tips = 0;
    let _ = workspace.evaluate(0);
    let before = alloc_count::allocations();
    for i in 0..count {
        tips += usize::from(workspace.evaluate(i).is_ok());
    }
    let after = alloc_count::allocations();
    assert!(tips > 0);
    after - before
}

#[test]
fn a_bending_sample_allocates_nothing() {
    assert_eq!(allocations(&three_tubes(), &ModelKind::Bending, 500), 0);
}

#[test]
fn a_torsion_sample_with_the_full_search_allocates_nothing() {
    assert_eq!(allocations(&three_tubes(), &ModelKind::Torsion, 20), 0);
}

#[test]
fn a_loaded_sample_allocates_nothing() {
    let mut tubes = three_tubes().tubes().to_vec();
    for tube in &mut tubes {
        tube.density = Some(6450.0);
    }
    let robot = Robot::new(tubes).unwrap();
    let load = Load {
        tip_force: Vector3::new(0.02, 0.0, 0.0),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    };
    assert_eq!(allocations(&robot, &ModelKind::Loaded(load), 8), 0);
}
