//! The scene of `ctr workspace`: the tip cloud as points (metres, base frame) coloured by
//! the stability S of each sample's equilibrium in 8 viridis bins from the least to the
//! largest S of the cloud (by insertion depth for the bending model, which has no S), as
//! the SVG's depth bins; samples whose every equilibrium is unstable are not in the cloud
//! (the summary counts them). Obstacles are drawn grey when given.

use ctr_mechanics::{Obstacles, TipSample, WorkspaceSummary};
use microkin_report::ctr::DEPTH_COLOURS;
use nalgebra::Point3;

use crate::ctr::{base_axes, obstacles_parts, scale_of};
use crate::{LengthUnit, Scene, SceneError, Trs, linear_rgb};

/// The value a sample is coloured by: S, or the insertion depth without S.
fn value(sample: &TipSample) -> f64 {
    sample.stability.unwrap_or(sample.depth)
}

/// The colour bin (0…7) of `x` on [lo, hi].
fn bin(x: f64, lo: f64, hi: f64) -> usize {
    let bins = DEPTH_COLOURS.len();
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    (((x - lo) / span * bins as f64).max(0.0) as usize).min(bins - 1)
}

/// The workspace scene of `summary` (module docs).
pub fn workspace_scene(
    summary: &WorkspaceSummary,
    obstacles: Option<&Obstacles>,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(LengthUnit::Metre);
    let extent = summary.extent;
    let size = [extent.x, extent.y, extent.z]
        .iter()
        .map(|[lo, hi]| hi - lo)
        .fold(0.0, f64::max);
    base_axes(&mut scene, 0.2 * scale_of(size))?;
    let (lo, hi) = summary
        .cloud
        .iter()
        .map(value)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let palette: Vec<[f32; 3]> = DEPTH_COLOURS.iter().map(|h| linear_rgb(h)).collect();
    let positions: Vec<Point3<f64>> = summary.cloud.iter().map(|s| s.tip).collect();
    let colours: Vec<[f32; 3]> = summary
        .cloud
        .iter()
        .map(|s| palette[bin(value(s), lo, hi)])
        .collect();
    let by = if summary.cloud.iter().any(|s| s.stability.is_some()) {
        "tips by stability"
    } else {
        "tips by depth"
    };
    let white = scene.material("vertex colours", "#FFFFFF");
    let cloud = scene.points(by, &positions, Some(&colours), white)?;
    scene.node(Some("tip cloud"), None, &Trs::identity(), Some(cloud))?;
    if let Some(obstacles) = obstacles {
        obstacles_parts(&mut scene, obstacles, None, 0.0)?;
    }
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::bin;

    #[test]
    fn bins_cover_the_range_in_eight_steps() {
        assert_eq!(bin(0.0, 0.0, 8.0), 0);
        assert_eq!(bin(7.99, 0.0, 8.0), 7);
        assert_eq!(bin(8.0, 0.0, 8.0), 7);
        assert_eq!(bin(4.0, 0.0, 8.0), 4);
        assert_eq!(bin(3.0, 3.0, 3.0), 0);
    }
}
