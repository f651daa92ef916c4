//! Tubes measured in synthetic camera images (issue 14's acceptance): a two-section tube
//! with a colour and width step at the junction, rendered with blur, noise and a grid of
//! known pitch; one-section tubes; a split that the curvature does not support; the whole
//! tube followed across a plate and through an occlusion without clicks; bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use geometry_fit::{
    BreakAt, FitError, GridOptions, SceneGrid, SceneSection, SectionCount, TubeOptions, TubeScene,
    measure_tube,
};

const GOLD: [f32; 3] = [0.9, 0.75, 0.3];
const PINK: [f32; 3] = [0.75, 0.5, 0.5];
const PITCH: f64 = 97.3;

/// A gold 8-px section then a pink 4.5-px one over a dark background with a grey grid.
fn scene(sections: Vec<SceneSection>, seed: u64) -> TubeScene {
    TubeScene {
        width: 620,
        height: 460,
        background: [0.2, 0.16, 0.15],
        bands: Vec::new(),
        grid: Some(SceneGrid {
            pitch: [PITCH, PITCH],
            line_width: 3.0,
            colour: [0.6, 0.58, 0.57],
            origin: [41.7, 23.2],
            angle: 0.004,
        }),
        start: [40.0, 420.0],
        heading: -12_f64.to_radians(),
        sections,
        occluders: Vec::new(),
        blur: 1.0,
        noise: 0.03,
        seed,
    }
}

fn two_sections() -> Vec<SceneSection> {
    vec![
        SceneSection {
            curvature: -1.0 / 700.0,
            length: 280.0,
            width: 8.0,
            colour: GOLD,
        },
        SceneSection {
            curvature: -1.0 / 420.0,
            length: 280.0,
            width: 4.5,
            colour: PINK,
        },
    ]
}

fn with_ends(scene: &TubeScene) -> TubeOptions {
    TubeOptions {
        waypoints: vec![scene.point_at(0.0), scene.point_at(scene.length())],
        ..TubeOptions::default()
    }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

#[test]
fn two_sections_junction_curvatures_and_grid_pitch_come_back() {
    for seed in [1, 2, 3] {
        let s = scene(two_sections(), seed);
        let options = TubeOptions {
            grid: Some(GridOptions::default()),
            ..with_ends(&s)
        };
        let tube = measure_tube(&s.render(), &options).unwrap();
        // the junction within two tube widths of the truth, and a section breaks there
        let truth = s.point_at(s.junctions()[0]);
        assert_eq!(tube.junctions.len(), 1, "seed {seed}: {:?}", tube.junctions);
        let j = &tube.junctions[0];
        let off = distance(j.point, truth);
        assert!(off < 2.0 * 8.0, "seed {seed}: junction {off:.1} px off");
        assert!(j.width_before > j.width_after, "seed {seed}: {j:?}");
        assert_eq!(tube.junction_breaks, vec![true]);
        // both curvatures within 1 %
        let sections = &tube.sections.fit.sections;
        assert_eq!(sections.len(), 2, "seed {seed}: {sections:?}");
        for (found, drawn) in sections.iter().zip(&s.sections) {
            let error = found.curvature / drawn.curvature - 1.0;
            assert!(
                error.abs() < 0.01,
                "seed {seed}: κ error {:.2} %",
                100.0 * error
            );
        }
        let start = s.sections[0].length;
        let traced_start = sections[1].start_arc_length;
        assert!(sections[1].fixed_start && sections[1].start_std.unwrap() < 2.0);
        // the break's arc length is measured from the first kept point
        assert!(
            (traced_start - start).abs() < 2.0 * 8.0 + 20.0,
            "{traced_start} vs {start}"
        );
        // the pitch within 0.5 % on both axes
        let grid = tube.grid.clone().unwrap();
        for (axis, pitch) in [(&grid.x, PITCH), (&grid.y, PITCH)] {
            let error = axis.pitch / pitch - 1.0;
            assert!(
                error.abs() < 0.005,
                "seed {seed}: pitch {} vs {pitch}",
                axis.pitch
            );
            assert!(axis.pitch_std > 0.0 && axis.pitch_std < 0.01 * pitch);
        }
        let scale = tube.scale(5.0).unwrap();
        assert!((scale * PITCH / 5.0 - 1.0).abs() < 0.005);
    }
}

#[test]
fn a_one_section_tube_is_one_section() {
    for seed in [4, 5, 6] {
        let one = vec![SceneSection {
            curvature: -1.0 / 600.0,
            length: 560.0,
            width: 6.0,
            colour: GOLD,
        }];
        let s = scene(one, seed);
        let tube = measure_tube(&s.render(), &with_ends(&s)).unwrap();
        let sections = &tube.sections.fit.sections;
        assert_eq!(
            sections.len(),
            1,
            "seed {seed}: {:?}",
            tube.sections.candidates
        );
        assert!(
            tube.junctions.is_empty(),
            "seed {seed}: {:?}",
            tube.junctions
        );
        let error = sections[0].curvature * 600.0 + 1.0;
        assert!(
            error.abs() < 0.01,
            "seed {seed}: κ error {:.2} %",
            100.0 * error
        );
    }
}

#[test]
fn an_insignificant_split_is_never_reported() {
    // the colour and width step at the junction is there, the curvature is the same on
    // both sides: the junction is reported, the sections are not split
    for seed in [7, 8, 9] {
        let mut sections = two_sections();
        sections[1].curvature = sections[0].curvature;
        let s = scene(sections, seed);
        for break_at in [BreakAt::Both, BreakAt::Junctions, BreakAt::Curvature] {
            let options = TubeOptions {
                break_at,
                ..with_ends(&s)
            };
            let tube = measure_tube(&s.render(), &options).unwrap();
            assert_eq!(tube.junctions.len(), 1, "seed {seed}: {:?}", tube.junctions);
            assert_eq!(
                tube.sections.fit.sections.len(),
                1,
                "seed {seed}, {break_at:?}: {:?}",
                tube.sections.candidates
            );
            assert_eq!(tube.junction_breaks, vec![false]);
        }
    }
}

#[test]
fn a_fixed_count_breaks_at_the_junction() {
    let s = scene(two_sections(), 11);
    let options = TubeOptions {
        sections: SectionCount::Fixed(2),
        ..with_ends(&s)
    };
    let tube = measure_tube(&s.render(), &options).unwrap();
    let second = &tube.sections.fit.sections[1];
    assert!(second.fixed_start);
    assert!(distance([second.start.x, second.start.y], s.point_at(280.0)) < 16.0);
}

#[test]
fn without_clicks_the_whole_tube_is_followed_across_a_plate_and_an_occlusion() {
    let mut s = scene(two_sections(), 12);
    // a white plate behind the base and a bar of background colour, 1.5 widths wide,
    // across the middle of the gold section
    s.bands = vec![([0.0, 110.0], [0.95, 0.95, 0.95])];
    let mid = s.point_at(200.0);
    s.occluders = vec![geometry_fit::Occluder {
        from: [mid[0] - 30.0, mid[1] - 60.0],
        to: [mid[0] + 30.0, mid[1] + 60.0],
        width: 12.0,
        colour: [0.2, 0.16, 0.15],
    }];
    let tube = measure_tube(&s.render(), &TubeOptions::default()).unwrap();
    let (base, tip) = (s.point_at(0.0), s.point_at(s.length()));
    let (from, to) = (tube.waypoints[0], tube.waypoints[1]);
    assert!(
        distance(from, base) < 2.0 * 8.0,
        "from {from:?} vs base {base:?}"
    );
    assert!(distance(to, tip) < 2.0 * 8.0, "to {to:?} vs tip {tip:?}");
    assert_eq!(tube.sections.fit.sections.len(), 2);
    for (found, drawn) in tube.sections.fit.sections.iter().zip(&s.sections) {
        let error = found.curvature / drawn.curvature - 1.0;
        assert!(error.abs() < 0.02, "κ error {:.2} %", 100.0 * error);
    }
}

#[test]
fn no_grid_and_identical_clicks_are_bad_input() {
    let mut s = scene(two_sections(), 13);
    s.grid = None;
    let image = s.render();
    let options = TubeOptions {
        grid: Some(GridOptions::default()),
        ..with_ends(&s)
    };
    let err = measure_tube(&image, &options).unwrap_err();
    assert!(matches!(err, FitError::NoGrid { .. }), "{err}");
    assert!(err.is_bad_input() && err.to_string().contains("--reference"));
    let here = s.point_at(100.0);
    let options = TubeOptions {
        waypoints: vec![here, here],
        ..TubeOptions::default()
    };
    let err = measure_tube(&image, &options).unwrap_err();
    assert!(
        matches!(err, FitError::CoincidentWaypoints { index: 1, .. }),
        "{err}"
    );
    assert!(err.is_bad_input() && err.to_string().contains("same point"));
}
