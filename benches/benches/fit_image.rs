//! `fit image` on one 1024×768 synthetic colour image like the camera images (a gold 8-px
//! section, a pink 4-px one, a grid of pitch 230 px, blur and noise; geometry-fit's
//! `TubeScene`): the measurement from two clicks (contrast map, 5-scale ridge, minimal
//! path, refinement, appearance and junctions, the section rule; target ≤ 200 ms), the
//! same without clicks (the tube found and followed), and the grid alone. The `_cpu` row
//! times the measurement from clicks in the CPU time of all the process's threads (Linux
//! `/proc/self/task/*/schedstat`: the contrast and ridge maps run in bands on rayon's
//! threads), which other processes sharing the cores inflate far less than wall time.
//! `RAYON_NUM_THREADS=1` gives the single-thread numbers (everything on the calling thread).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use geometry_fit::{
    GridOptions, SceneGrid, SceneSection, TubeOptions, TubeScene, detect_grid, measure_tube,
};
use std::time::{Duration, Instant};

fn scene() -> TubeScene {
    TubeScene {
        width: 1024,
        height: 768,
        background: [0.2, 0.17, 0.16],
        bands: vec![([0.0, 330.0], [0.95, 0.95, 0.95])],
        grid: Some(SceneGrid {
            pitch: [230.0, 230.0],
            line_width: 4.0,
            colour: [0.75, 0.75, 0.75],
            origin: [130.0, 180.0],
            angle: 0.003,
        }),
        start: [290.0, 690.0],
        heading: -20_f64.to_radians(),
        sections: vec![
            SceneSection {
                curvature: -1.0 / 1150.0,
                length: 420.0,
                width: 8.0,
                colour: [0.9, 0.75, 0.3],
            },
            SceneSection {
                curvature: -1.0 / 850.0,
                length: 480.0,
                width: 4.5,
                colour: [0.75, 0.55, 0.55],
            },
        ],
        occluders: Vec::new(),
        blur: 1.0,
        noise: 0.03,
        seed: 7,
    }
}

fn bench(c: &mut Criterion) {
    let scene = scene();
    let image = scene.render();
    let clicks = TubeOptions {
        waypoints: vec![scene.point_at(0.0), scene.point_at(scene.length())],
        ..TubeOptions::default()
    };
    c.bench_function("fit_image/trace_and_fit_1024x768", |b| {
        b.iter(|| measure_tube(&image, &clicks).unwrap());
    });
    c.bench_function("fit_image/trace_and_fit_1024x768_cpu", |b| {
        b.iter_custom(|iterations| {
            let (cpu, wall) = (process_cpu(), Instant::now());
            for _ in 0..iterations {
                std::hint::black_box(measure_tube(&image, &clicks).unwrap());
            }
            match (cpu, process_cpu()) {
                (Some(start), Some(end)) => end.saturating_sub(start),
                _ => wall.elapsed(),
            }
        });
    });
    c.bench_function("fit_image/automatic_1024x768", |b| {
        b.iter(|| measure_tube(&image, &TubeOptions::default()).unwrap());
    });
    c.bench_function("fit_image/grid_1024x768", |b| {
        b.iter(|| detect_grid(&image, &GridOptions::default()).unwrap());
    });
}

/// CPU time of the process's threads so far (the first field of each one's schedstat, ns;
/// rayon's threads live as long as the process, so none is missed between two readings).
fn process_cpu() -> Option<Duration> {
    let mut nanos = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        nanos += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(Duration::from_nanos(nanos))
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
