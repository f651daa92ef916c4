//! Benchmarks of hexapod motion on the BORA controller fixture (travel, frames, leg
//! diameter): the limit check of one pose without and with leg–leg clearance, the
//! validation of a typical 10 mm / 5° move (valid, and one refused in its middle), and the
//! reach along a direction from home.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

#[macro_use]
mod common;

use std::hint::black_box;

use criterion::Criterion;
use criterion::measurement::Measurement as Clock;
use hexapod_model::{Frame, Geometry, Pose};
use microkin_benches::SplitMix64;
use nalgebra::{Isometry3, Vector3};

fn bora() -> Geometry {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(include_str!("../../fixtures/hexapod-bora-controller.ron"))
        .unwrap()
}

fn motion<M: Clock + 'static>(c: &mut Criterion<M>) {
    let g = bora();
    let no_clearance = g.clone().with_leg_diameter(None).unwrap();
    let mut rng = SplitMix64::new(17);
    let poses: Vec<Isometry3<f64>> = (0..256)
        .map(|_| {
            g.from_home([
                rng.uniform(-22.0, 22.0),
                rng.uniform(-22.0, 22.0),
                rng.uniform(-11.0, 11.0),
                rng.uniform(-11.0, 11.0),
                rng.uniform(-11.0, 11.0),
                rng.uniform(-16.0, 16.0),
            ])
        })
        .collect();
    let mut k = 0;
    c.bench_function("hexapod_motion/check_one_pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            no_clearance.check(black_box(&poses[k]))
        })
    });
    let mut k = 0;
    c.bench_function("hexapod_motion/check_one_pose_with_clearance", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            g.check(black_box(&poses[k]))
        })
    });
    let home = g.home().to_isometry();
    let axis = Vector3::new(1.0, 1.0, 1.0).normalize();
    let typical = Isometry3::new(
        home.translation.vector + Vector3::new(6.0, 8.0, 0.0),
        axis * 5f64.to_radians(),
    );
    let path = no_clearance.straight_move(Frame::Base, &home, &typical);
    c.bench_function("hexapod_motion/validate_typical_move", |b| {
        b.iter(|| no_clearance.validate_move(black_box(&path)))
    });
    let with_legs = g.straight_move(Frame::Base, &home, &typical);
    c.bench_function("hexapod_motion/validate_typical_move_with_clearance", |b| {
        b.iter(|| g.validate_move(black_box(&with_legs)))
    });
    // Through the rz travel: refused at 15° of 20.
    let refused = g.straight_move(
        Frame::User,
        &Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, -5.0).to_isometry(),
        &Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 20.0).to_isometry(),
    );
    c.bench_function("hexapod_motion/validate_refused_move", |b| {
        b.iter(|| no_clearance.validate_move(black_box(&refused)))
    });
    let direction = [1.0, 0.5, 0.2, 0.0, 0.0, 1.0];
    c.bench_function("hexapod_motion/reach", |b| {
        b.iter(|| no_clearance.reach(Frame::User, &Isometry3::identity(), black_box(&direction)))
    });
}

bench_main!(motion);
