//! The ray-bisection workspace against brute force: a fine Monte-Carlo estimate of the
//! same feasible set, and single-axis limits against closed forms.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use hexapod_model::{Geometry, Pose, SymmetricLayout, WorkspaceOptions};
use nalgebra::{Isometry3, Translation3, Vector3};

fn monte_carlo(
    g: &Geometry,
    options: &WorkspaceOptions,
    lo: [f64; 3],
    hi: [f64; 3],
    n: usize,
) -> f64 {
    let mut state = 12345u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut inside = 0usize;
    for _ in 0..n {
        let p = Vector3::new(
            lo[0] + (hi[0] - lo[0]) * next(),
            lo[1] + (hi[1] - lo[1]) * next(),
            lo[2] + (hi[2] - lo[2]) * next(),
        );
        let pose = Isometry3::from_parts(Translation3::from(p), options.orientation);
        if g.within_limits(&pose) && options.leg_diameter.is_none_or(|d| g.legs_clear(&pose, d)) {
            inside += 1;
        }
    }
    (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) * inside as f64 / n as f64
}

#[test]
fn volume_and_extent_agree_with_monte_carlo() {
    for (g, orientation) in [
        (common::h811(), Pose::default()),
        (
            SymmetricLayout::bora_like().build().unwrap(),
            Pose::new(0.0, 0.0, 0.0, 3.0, -2.0, 5.0),
        ),
    ] {
        let options = WorkspaceOptions {
            orientation: orientation.to_isometry().rotation,
            angular_step: 3.0,
            leg_diameter: None,
            load: None,
        };
        let ws = g.workspace(&options).unwrap();
        // Sample a box 10 % larger than the extent found.
        let lo =
            std::array::from_fn(|k| ws.extent[k][0] - 0.1 * (ws.extent[k][1] - ws.extent[k][0]));
        let hi =
            std::array::from_fn(|k| ws.extent[k][1] + 0.1 * (ws.extent[k][1] - ws.extent[k][0]));
        let mc = monte_carlo(&g, &options, lo, hi, 400_000);
        let rel = (ws.volume - mc).abs() / mc;
        eprintln!("volume {} vs Monte Carlo {mc} ({rel:.4})", ws.volume);
        assert!(rel < 0.02, "volume {} vs Monte Carlo {mc}", ws.volume);
    }
}

#[test]
fn pure_z_limit_is_the_stroke_in_closed_form() {
    // At identity orientation, leg i has ρ_i(z)² = h_i² + (z + d_i)²; with the H-811's equal
    // legs, the stroke max is reached at ρ = L + 15 by every leg together.
    let g = common::h811();
    let limits = g.axis_limits_with(None).unwrap();
    let a = g.base_joints()[0];
    let b = g.platform_joints()[0];
    let h2 = (b.xy() - a.xy()).norm_squared();
    let z_max = ((93.0878873f64 + 15.0).powi(2) - h2).sqrt() + a.z;
    let z_min = ((93.0878873f64 - 15.0).powi(2) - h2).sqrt() + a.z;
    assert!(
        (limits[2][1] - z_max).abs() < 1e-6,
        "{} vs {z_max}",
        limits[2][1]
    );
    assert!(
        (limits[2][0] - z_min).abs() < 1e-6,
        "{} vs {z_min}",
        limits[2][0]
    );
}

/// Smallest distance between the leg axes, by dense sampling of both segments.
fn sampled_leg_distance(g: &Geometry, pose: &Isometry3<f64>) -> f64 {
    let legs = g.leg_vectors(pose);
    let mut best = f64::INFINITY;
    for i in 0..6 {
        for j in i + 1..6 {
            for a in 0..=300 {
                let p = g.base_joints()[i] + legs[i] * (a as f64 / 300.0);
                for b in 0..=300 {
                    let q = g.base_joints()[j] + legs[j] * (b as f64 / 300.0);
                    best = best.min((p - q).norm());
                }
            }
        }
    }
    best
}

#[test]
fn clearance_shrinks_the_workspace_and_is_checked_against_segments() {
    let g = SymmetricLayout::bora_like().build().unwrap();
    let home = g.home().to_isometry();
    let tilted = Pose::new(15.0, -10.0, 140.0, 8.0, -6.0, 12.0).to_isometry();
    for pose in [home, tilted] {
        let d = sampled_leg_distance(&g, &pose);
        // Sampling overestimates the distance by at most half a sample spacing (~0.3).
        assert!(g.legs_clear(&pose, d - 0.5), "clear at {}", d - 0.5);
        assert!(!g.legs_clear(&pose, d + 0.01), "touching at {}", d + 0.01);
    }
    let d_home = sampled_leg_distance(&g, &home);
    let options = |d| WorkspaceOptions {
        orientation: home.rotation,
        angular_step: 8.0,
        leg_diameter: d,
        load: None,
    };
    let free = g.workspace(&options(None)).unwrap().volume;
    let thick = g.workspace(&options(Some(0.98 * d_home))).unwrap().volume;
    assert!(thick < free, "{thick} vs {free}");
}
