//! Large inputs (issue 20): the arc chain on 10⁵ ordered points used to allocate an n²
//! table of range costs (80 GB) and abort, and took 32 s on 10³ points; Kåsa must fit
//! 10⁶ points in one streaming pass. Memory is read from the process's peak resident set
//! (`VmHWM`, Linux; skipped elsewhere), so the checks run one after another in one test.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use geometry_fit::{Method, SectionOptions, SplitMix64, fit_arcs, fit_circle, fit_sections};
use nalgebra::Point2;

/// The process's peak resident set so far (bytes), if the system reports it.
fn peak_resident() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// `n` points along 20 units straight then 40 at curvature 0.04, σ = 0.02.
fn tube(n: usize, rng: &mut SplitMix64) -> Vec<Point2<f64>> {
    (0..n)
        .map(|i| {
            let s = 60.0 * i as f64 / (n - 1) as f64;
            let (x, y) = if s <= 20.0 {
                (s, 0.0)
            } else {
                let u = s - 20.0;
                (
                    20.0 + (0.04 * u).sin() / 0.04,
                    (1.0 - (0.04 * u).cos()) / 0.04,
                )
            };
            Point2::new(x + 0.02 * rng.normal(), y + 0.02 * rng.normal())
        })
        .collect()
}

const MB: u64 = 1 << 20;

#[test]
fn large_fits_stay_in_memory_bounds() {
    let Some(start) = peak_resident() else {
        eprintln!("skipped: no /proc/self/status");
        return;
    };
    let mut rng = SplitMix64::new(20);
    // Kåsa on 10⁶ points: one pass of moments, nothing per point (the input is 16 MB)
    let million: Vec<Point2<f64>> = (0..1_000_000)
        .map(|i| {
            let a = 1.5 * i as f64 / 999_999.0;
            let r = 50.0 + 0.05 * rng.normal();
            Point2::new(3.0 + r * a.cos(), -1.0 + r * a.sin())
        })
        .collect();
    let before = peak_resident().unwrap();
    let fit = fit_circle(&million, Method::Kasa).unwrap();
    let grown = peak_resident().unwrap() - before;
    // (Kåsa shrinks the radius by ≈ σ²/R·…: 0.0075 here)
    assert!((fit.radius.unwrap() - 50.0).abs() < 0.02, "{fit:?}");
    assert!(
        grown < 4 * MB,
        "Kåsa on 10⁶ points grew the peak by {} MB",
        grown / MB
    );
    drop(million);
    // the section rule and a fixed chain on 10⁵ points, well under 100 MB in all
    let points = tube(100_000, &mut rng);
    let found = fit_sections(&points, &SectionOptions::default()).unwrap();
    let sections = &found.fit.sections;
    assert_eq!(sections.len(), 2, "{:?}", found.candidates);
    assert!((sections[1].curvature - 0.04).abs() < 3.0 * sections[1].curvature_std.unwrap());
    assert!((sections[1].start_arc_length - 20.0).abs() < 0.05);
    let three = fit_arcs(&points, 3).unwrap();
    assert_eq!(three.sections.len(), 3);
    let peak = peak_resident().unwrap();
    assert!(
        peak < 100 * MB,
        "peak resident {} MB (started at {} MB)",
        peak / MB,
        start / MB
    );
}
