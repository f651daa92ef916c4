//! CPU time per call of the mechanics hot paths on `fixtures/ctr-three-tube.ron`, from
//! `/proc/self/stat` (Linux): on a shared machine this leaves out the time spent waiting for
//! a core, which criterion's wall-clock medians include.
//! `cargo run --release -p microkin-benches --example ctr_mechanics_cpu_time`
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use ctr_mechanics::{Actuation, Robot, TorsionModel, TorsionOptions, Tube, bending_tip};
use std::hint::black_box;

/// User + system CPU time of this process (s), 0 where /proc is unavailable.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ticks = |k: usize| {
        fields
            .get(k)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}

fn measure(name: &str, mut f: impl FnMut()) {
    let mut n = 1u64;
    loop {
        let start = cpu_seconds();
        for _ in 0..n {
            f();
        }
        let spent = cpu_seconds() - start;
        if spent > 2.0 || n > 1 << 32 {
            println!("{name}: {:.3} µs CPU per call", spent / n as f64 * 1e6);
            return;
        }
        n *= 2;
    }
}

fn tube(od: f64, id: f64, straight: f64, curved: f64, curvature: f64) -> Tube {
    Tube {
        outer_diameter: od,
        inner_diameter: id,
        youngs_modulus: 60e9,
        poisson_ratio: 0.33,
        straight_length: straight,
        curved_length: curved,
        curvature,
        density: None,
    }
}

fn main() {
    let robot = Robot::new(vec![
        tube(2.2e-3, 1.9e-3, 0.10, 0.06, 8.0),
        tube(1.7e-3, 1.4e-3, 0.15, 0.05, 12.0),
        tube(1.2e-3, 0.9e-3, 0.20, 0.06, 16.0),
    ])
    .unwrap();
    let act = Actuation {
        rotations: vec![0.0, 2.0, 4.0],
        translations: vec![-0.05, -0.07, -0.09],
    };
    let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
    let eq = model.solve_zero_twist(&act.rotations).unwrap();
    let nearby = vec![-0.02, 2.0, 4.02];
    measure("bending tip", || {
        black_box(bending_tip(black_box(&robot), &act));
    });
    measure("torsion IVP", || {
        black_box(model.evaluate(black_box(&eq.tip_angles)).unwrap());
    });
    measure("torsion cold (zero twist)", || {
        black_box(model.solve_zero_twist(black_box(&act.rotations)).unwrap());
    });
    measure("torsion warm (solve_near, 0.02 rad)", || {
        black_box(model.solve_near(black_box(&nearby), &eq).unwrap());
    });
    measure("torsion search", || {
        black_box(model.solve(black_box(&act.rotations)).unwrap());
    });
}
