//! Benchmarks of one CTR design evaluation (`ctr_mechanics::design::evaluate`): the
//! bundled two-tube, four-target task (`fixtures/ctr-design-two-tube.ron`) at a feasible
//! design (stock sizes 0 and 2, κ 8 and 10 1/m, curved 50 mm, straight 100 and 150 mm):
//! constraints (nesting, strain, snap over the stroke), then inverse kinematics for every
//! target with the task's model. Cold:
//! every target's IK from the middle of the stroke (a first generation); warm: from the
//! actuations the same design reached (the search's warm starts between generations).
//! Bending (the task's model) and torsion (the same task).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_mechanics::design::{DesignSpace, DesignTask, EvaluationOptions, TaskFile, evaluate};

fn task(model: &str) -> DesignTask {
    let text = include_str!("../../fixtures/ctr-design-two-tube.ron")
        .replace("model: \"bending\"", &format!("model: \"{model}\""));
    let file: TaskFile = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(&text)
        .unwrap();
    DesignTask::new(file, None).unwrap()
}

fn evaluation(c: &mut Criterion) {
    let mut group = c.benchmark_group("ctr_design");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for model in ["bending", "torsion"] {
        let task = task(model);
        let sizes = [0, 2];
        let space = DesignSpace::new(&task, &sizes);
        let (robot, shortfall) = space.robot(&[8.0, 0.05, 0.1, 10.0, 0.05, 0.15]).unwrap();
        let options = EvaluationOptions::default();
        let first = evaluate(&task, robot.clone(), &sizes, shortfall, &[], &options);
        // The whole evaluation: the constraints hold, so every target's IK runs.
        assert!(first.score.constraints == 0.0 && first.targets.len() == 4);
        let warm: Vec<_> = first.targets.iter().map(|t| t.actuation).collect();
        for (start, starts) in [("cold", &[][..]), ("warm", &warm[..])] {
            group.bench_function(format!("evaluate_{start}_{model}_2_tubes_4_targets"), |b| {
                b.iter(|| {
                    evaluate(
                        &task,
                        black_box(robot.clone()),
                        &sizes,
                        shortfall,
                        starts,
                        &options,
                    )
                    .score
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, evaluation);
criterion_main!(benches);
