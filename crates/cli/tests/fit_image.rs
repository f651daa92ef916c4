//! `microkin fit image`: synthetic two-section tubes drawn over a noisy grid, agreement with
//! `fit arcs` on the exported points, errors, and the real camera images when present.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, shared_data};

/// Seeded noise for the synthetic images.
use microkin_rng::SplitMix64 as Rng;

/// A constant-curvature section in image coordinates (x right, y down).
struct Section {
    start: [f64; 2],
    heading: f64,
    curvature: f64,
    length: f64,
    width: f64,
    colour: [f64; 3],
}

impl Section {
    fn centre(&self) -> [f64; 2] {
        let r = 1.0 / self.curvature;
        [
            self.start[0] - r * self.heading.sin(),
            self.start[1] + r * self.heading.cos(),
        ]
    }
    fn point_at(&self, s: f64) -> [f64; 2] {
        let (k, t) = (self.curvature, self.heading);
        [
            self.start[0] + ((t + k * s).sin() - t.sin()) / k,
            self.start[1] + (t.cos() - (t + k * s).cos()) / k,
        ]
    }
    /// Whether p lies on the drawn band (within width/2 of the arc, foot inside it).
    fn covers(&self, p: [f64; 2]) -> bool {
        let c = self.centre();
        let r = 1.0 / self.curvature.abs();
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        if ((dx.hypot(dy)) - r).abs() > self.width / 2.0 {
            return false;
        }
        let sign = self.curvature.signum();
        let a0 = self.heading - sign * std::f64::consts::FRAC_PI_2;
        let mut da = dy.atan2(dx) - a0;
        while da > std::f64::consts::PI {
            da -= 2.0 * std::f64::consts::PI;
        }
        while da < -std::f64::consts::PI {
            da += 2.0 * std::f64::consts::PI;
        }
        let s = da / self.curvature;
        (0.0..=self.length).contains(&s)
    }
}

/// A thick gold section then a thin pinkish one, tangent-continuous, over a dark noisy
/// background with a bright grid (pitch 150 px, 4 px lines), 3×3 supersampled.
fn two_section_tube() -> (Vec<Section>, image::RgbImage) {
    let first = Section {
        start: [40.0, 470.0],
        heading: -10_f64.to_radians(),
        curvature: -1.0 / 350.0,
        length: 220.0,
        width: 8.0,
        colour: [0.9, 0.75, 0.3],
    };
    let second = Section {
        start: first.point_at(first.length),
        heading: first.heading + first.curvature * first.length,
        curvature: -1.0 / 300.0,
        length: 220.0,
        width: 4.0,
        colour: [0.75, 0.62, 0.62],
    };
    let sections = vec![first, second];
    let (w, h) = (512_u32, 512_u32);
    let mut rng = Rng::new(42);
    let img = image::RgbImage::from_fn(w, h, |x, y| {
        let mut acc = [0.0; 3];
        for sy in 0..3 {
            for sx in 0..3 {
                let p = [
                    f64::from(x) + (f64::from(sx) - 1.0) / 3.0,
                    f64::from(y) + (f64::from(sy) - 1.0) / 3.0,
                ];
                let on_grid = |v: f64| {
                    let m = (v - 100.0).rem_euclid(150.0);
                    m.min(150.0 - m) <= 2.0
                };
                let colour = if let Some(s) = sections.iter().find(|s| s.covers(p)) {
                    s.colour
                } else if on_grid(p[0]) || on_grid(p[1] - 145.0) {
                    [0.7, 0.7, 0.7]
                } else {
                    [0.2, 0.17, 0.16]
                };
                for c in 0..3 {
                    acc[c] += colour[c] / 9.0;
                }
            }
        }
        let noise = 0.03 * rng.normal();
        image::Rgb(acc.map(|v| ((v + noise).clamp(0.0, 1.0) * 255.0).round() as u8))
    });
    (sections, img)
}

fn write_tube(env: &TestEnv) -> (Vec<Section>, String) {
    let (sections, img) = two_section_tube();
    let path = env.path("tube.png");
    img.save(&path).unwrap();
    (sections, path.display().to_string())
}

fn ends(sections: &[Section]) -> (String, String) {
    let a = sections[0].start;
    let last = &sections[sections.len() - 1];
    let b = last.point_at(last.length);
    (format!("{},{}", a[0], a[1]), format!("{},{}", b[0], b[1]))
}

#[test]
fn two_sections_come_back_within_one_percent_and_agree_with_fit_arcs() {
    let env = TestEnv::new();
    let (sections, image) = write_tube(&env);
    let (from, to) = ends(&sections);
    let points = env.path("points.csv");
    let svg = env.path("tube.svg");
    let out = env.run(&[
        "fit",
        "image",
        &image,
        "--from",
        &from,
        "--to",
        &to,
        "--sections",
        "2",
        "--points-out",
        points.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]);
    let json = out.json();
    assert_eq!(json["unit"], "px");
    assert_eq!(json["automatic"], false);
    let found = json["sections"].as_array().unwrap();
    assert_eq!(found.len(), 2);
    for (s, truth) in found.iter().zip(&sections) {
        let kappa = s["curvature"].as_f64().unwrap();
        let sigma = s["curvature_std"].as_f64().unwrap();
        let err = kappa / truth.curvature - 1.0;
        assert!(
            err.abs() < 0.01,
            "κ = {kappa} ± {sigma}, truth {}: error {:.2} %",
            truth.curvature,
            100.0 * err
        );
        assert!(sigma > 0.0 && sigma < 0.01 * truth.curvature.abs());
    }
    // the exported points through `fit arcs` give the same sections (σ there lacks the
    // correlation inflation, which `fit image` reports)
    let arcs = env
        .run(&[
            "fit",
            "arcs",
            points.to_str().unwrap(),
            "--sections",
            "2",
            "--json",
        ])
        .json();
    assert_eq!(arcs["points"], json["points"]);
    let inflation = json["sigma_inflation"].as_f64().unwrap();
    for (a, b) in arcs["sections"].as_array().unwrap().iter().zip(found) {
        let (ka, kb) = (
            a["curvature"].as_f64().unwrap(),
            b["curvature_px"].as_f64().unwrap(),
        );
        assert!(
            (ka - kb).abs() <= 1e-9 * kb.abs(),
            "fit arcs κ {ka} vs fit image κ {kb}"
        );
        let (la, lb) = (
            a["length"].as_f64().unwrap(),
            b["length_px"].as_f64().unwrap(),
        );
        assert!((la - lb).abs() <= 1e-6 * lb);
        let (sa, sb) = (
            a["curvature_std"].as_f64().unwrap(),
            b["curvature_std_px"].as_f64().unwrap(),
        );
        assert!((sa * inflation - sb).abs() <= 1e-9 * sb);
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("data:image/png;base64,"),
        "SVG embeds the image"
    );
    assert!(text.contains("section 1: κ ="), "SVG labels the sections");
}

#[test]
fn reference_gives_millimetres_and_metres() {
    let env = TestEnv::new();
    let (sections, image) = write_tube(&env);
    let (from, to) = ends(&sections);
    // 150 px grid pitch = 5 mm
    let json = env
        .run(&[
            "fit",
            "image",
            &image,
            "--from",
            &from,
            "--to",
            &to,
            "--sections",
            "2",
            "--reference",
            "100,100,250,100,5",
            "--json",
        ])
        .json();
    assert_eq!(json["unit"], "mm");
    let scale = json["scale"].as_f64().unwrap();
    assert!((scale - 5.0 / 150.0).abs() < 1e-12);
    for s in json["sections"].as_array().unwrap() {
        let (k, kpx, km) = (
            s["curvature"].as_f64().unwrap(),
            s["curvature_px"].as_f64().unwrap(),
            s["curvature_per_m"].as_f64().unwrap(),
        );
        assert!((k - kpx / scale).abs() <= 1e-12 * k.abs());
        assert!((km - 1e3 * k).abs() <= 1e-9 * km.abs());
        let (l, lpx) = (
            s["length"].as_f64().unwrap(),
            s["length_px"].as_f64().unwrap(),
        );
        assert!((l - lpx * scale).abs() <= 1e-9 * l);
    }
}

#[test]
fn automatic_mode_finds_the_tube_and_says_so() {
    let env = TestEnv::new();
    let (sections, image) = write_tube(&env);
    let out = env.run(&["fit", "image", &image, "--sections", "2"]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(out.stdout.contains("automatic"), "{}", out.stdout);
    let json = env
        .run(&["fit", "image", &image, "--sections", "2", "--json"])
        .json();
    assert_eq!(json["automatic"], true);
    let a = sections[0].start;
    let last = &sections[1];
    let b = last.point_at(last.length);
    let from: Vec<f64> = json["from"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let to: Vec<f64> = json["to"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    // thick end first
    assert!(
        (from[0] - a[0]).hypot(from[1] - a[1]) < 15.0,
        "from {from:?} vs {a:?}"
    );
    assert!(
        (to[0] - b[0]).hypot(to[1] - b[1]) < 15.0,
        "to {to:?} vs {b:?}"
    );
}

#[test]
fn bad_images_and_points_are_input_errors() {
    let env = TestEnv::new();
    let (_, image) = write_tube(&env);
    env.run(&["fit", "image", "missing.png"])
        .assert_input_error(&["missing.png", "cannot read"]);
    let garbage = env.write(
        "garbage.png",
        [0x13_u8, 0x37, 0xff, 0x00, 0x42, 0x99, 0x01, 0x02],
    );
    env.run(&["fit", "image", garbage.to_str().unwrap()])
        .assert_input_error(&["garbage.png", "PNG, JPEG or BMP"]);
    let truncated = env.write("truncated.png", {
        let mut bytes = std::fs::read(&image).unwrap();
        bytes.truncate(200);
        bytes
    });
    env.run(&["fit", "image", truncated.to_str().unwrap()])
        .assert_input_error(&["truncated.png", "cannot decode"]);
    env.run(&[
        "fit", "image", &image, "--from", "600,10", "--to", "300,200",
    ])
    .assert_input_error(&["--from", "outside", "512×512"]);
    env.run(&["fit", "image", &image, "--from", "10,10", "--to", "300,nan"])
        .assert_input_error(&["--to", "finite number"]);
    env.run(&["fit", "image", &image, "--from", "10,10", "--to", "3"])
        .assert_input_error(&["--to", "2 comma-separated"]);
    env.run(&[
        "fit", "image", &image, "--from", "10,10", "--to", "300,200", "--via", "-5,3",
    ])
    .assert_input_error(&["--via", "outside"]);
    env.run(&["fit", "image", &image, "--reference", "1,1,1,1,5"])
        .assert_input_error(&["--reference", "same point"]);
    env.run(&["fit", "image", &image, "--max-width", "0"])
        .assert_input_error(&["--max-width"]);
    // --to without --from is refused by the argument parser (exit 2)
    let out = env.run(&["fit", "image", &image, "--to", "3,3"]);
    assert_eq!(out.status, 2, "{out:?}");
}

#[test]
fn a_blank_image_is_a_numerical_failure_and_writes_nothing() {
    let env = TestEnv::new();
    let path = env.path("blank.png");
    image::RgbImage::from_pixel(64, 48, image::Rgb([30, 30, 30]))
        .save(&path)
        .unwrap();
    let svg = env.path("never.svg");
    env.run(&[
        "fit",
        "image",
        path.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ])
    .assert_error(1, &["blank.png", "--from"]);
    env.run(&[
        "fit",
        "image",
        path.to_str().unwrap(),
        "--from",
        "5,5",
        "--to",
        "60,40",
    ])
    .assert_error(1, &["blank.png", "clear ridge"]);
    assert!(!svg.exists());
}

/// The tube's base and tip clicked on each real image (pixels).
const REAL: [(&str, &str, &str); 5] = [
    ("tube1.png", "292,696", "927,60"),
    ("tube2.png", "294,686", "903,31"),
    ("tube3.png", "294,668", "861,58"),
    ("tube4.png", "294,666", "867,0"),
    ("tube5.png", "298,641", "816,0"),
];

#[test]
fn real_images_trace_on_the_tube_and_give_two_sections() {
    check_real(&REAL, true);
}

/// Regression: on tube5 the two-section fit used to collapse its first section onto one
/// point (0.001 px long), because the breakpoint search split off a three-point sliver
/// that a circle fits exactly. It must give two supported, distinct sections.
#[test]
fn tube5_two_section_fit_is_not_degenerate() {
    check_real(&REAL[4..], true);
}

/// Every kept point on a high ridge response; with `sections`, two distinct sections.
fn check_real(cases: &[(&str, &str, &str)], sections: bool) {
    use geometry_fit::{ColorImage, Polarity, contrast_map, ridge_map, ridge_scales};
    for &(file, from, to) in cases {
        let Some(path) = shared_data(&format!("tube-images/{file}")) else {
            eprintln!("skipped: ../shared/data/tube-images/{file} absent");
            return;
        };
        let env = TestEnv::new();
        let points = env.path("points.csv");
        let json = env
            .run(&[
                "fit",
                "image",
                path.to_str().unwrap(),
                "--from",
                from,
                "--to",
                to,
                "--sections",
                "2",
                "--points-out",
                points.to_str().unwrap(),
                "--json",
            ])
            .json();
        let found = json["sections"].as_array().unwrap();
        assert_eq!(found.len(), 2, "{file}");
        for s in found.iter().filter(|_| sections) {
            assert!(
                s["last"].as_u64().unwrap() >= s["first"].as_u64().unwrap() + 5,
                "{file}: a section on fewer than 6 points: {s}"
            );
        }
        // and the two sections differ: the gold outer tube bends less than the inner one
        let k = |j: usize, key: &str| found[j][key].as_f64().unwrap();
        let gap = (k(0, "curvature") - k(1, "curvature")).abs();
        let sigma = k(0, "curvature_std") + k(1, "curvature_std");
        assert!(
            !sections || gap > 3.0 * sigma,
            "{file}: sections not distinct: {found:?}"
        );
        // every kept point on a high ridge response (the same ridge map, recomputed here)
        let rgb = image::open(&path).unwrap().to_rgb8();
        let (w, h) = (rgb.width() as usize, rgb.height() as usize);
        let color = ColorImage::from_rgb8(w, h, rgb.as_raw()).unwrap();
        let ridge = ridge_map(
            &contrast_map(&color, Polarity::Bright, 12.0),
            &ridge_scales(3.0, 12.0),
        );
        let mut sorted = ridge.response().to_vec();
        sorted.sort_by(f32::total_cmp);
        let p999 = f64::from(sorted[sorted.len() * 999 / 1000]);
        let csv = std::fs::read_to_string(&points).unwrap();
        let mut kept = 0;
        for line in csv.lines().skip(1) {
            let v: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
            let r = ridge.sample(v[0], v[1]).unwrap().response;
            assert!(
                r > 0.2 * p999,
                "{file}: kept point ({}, {}) has response {r:.3} < 0.2 × {p999:.3}",
                v[0],
                v[1]
            );
            kept += 1;
        }
        assert_eq!(kept, json["points"].as_u64().unwrap());
    }
}
