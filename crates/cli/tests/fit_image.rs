//! `microkin fit image`: synthetic tubes (geometry-fit's `TubeScene`) written as PNG,
//! agreement with `fit arcs` on the exported points, the grid as a scale bar, the tube
//! entries read back by `ctr shape`, bad input, and the five real camera images when
//! ../shared is present.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, shared_data};
use geometry_fit::{SceneGrid, SceneSection, TubeScene};
use serde_json::Value;

/// A gold 8-px section then a pink 4.5-px one over a dark background with a grey grid of
/// pitch 150 px.
fn scene(grid: bool) -> TubeScene {
    TubeScene {
        width: 560,
        height: 500,
        background: [0.2, 0.17, 0.16],
        bands: Vec::new(),
        grid: grid.then_some(SceneGrid {
            pitch: [150.0, 150.0],
            line_width: 4.0,
            colour: [0.7, 0.7, 0.7],
            origin: [100.0, 145.0],
            angle: 0.0,
        }),
        start: [40.0, 470.0],
        heading: -10_f64.to_radians(),
        sections: vec![
            SceneSection {
                curvature: -1.0 / 350.0,
                length: 220.0,
                width: 8.0,
                colour: [0.9, 0.75, 0.3],
            },
            SceneSection {
                curvature: -1.0 / 300.0,
                length: 220.0,
                width: 4.5,
                colour: [0.75, 0.55, 0.55],
            },
        ],
        occluders: Vec::new(),
        blur: 0.8,
        noise: 0.03,
        seed: 42,
    }
}

/// Writes the scene as `tube.png`.
fn write_png(env: &TestEnv, scene: &TubeScene) -> String {
    let image = scene.render();
    let bytes: Vec<u8> = image
        .data()
        .iter()
        .flat_map(|p| p.map(|v| (v * 255.0).round() as u8))
        .collect();
    let path = env.path("tube.png");
    image::RgbImage::from_raw(image.width() as u32, image.height() as u32, bytes)
        .unwrap()
        .save(&path)
        .unwrap();
    path.display().to_string()
}

fn ends(scene: &TubeScene) -> (String, String) {
    let (a, b) = (scene.point_at(0.0), scene.point_at(scene.length()));
    (format!("{},{}", a[0], a[1]), format!("{},{}", b[0], b[1]))
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().expect(key)
}

#[test]
fn two_sections_come_back_within_one_percent_and_agree_with_fit_arcs() {
    let env = TestEnv::new();
    let s = scene(true);
    let image = write_png(&env, &s);
    let (from, to) = ends(&s);
    let points = env.path("points.csv");
    let svg = env.path("tube.svg");
    let json = env
        .run(&[
            "fit",
            "image",
            &image,
            "--from",
            &from,
            "--to",
            &to,
            "--points-out",
            points.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(json["unit"], "px");
    assert_eq!(json["automatic"], false);
    let found = json["sections"].as_array().unwrap();
    assert_eq!(found.len(), 2, "{json}");
    for (section, truth) in found.iter().zip(&s.sections) {
        let error = f(section, "curvature") / truth.curvature - 1.0;
        assert!(
            error.abs() < 0.01,
            "κ error {:.2} %: {section}",
            100.0 * error
        );
        assert!(f(section, "curvature_std") < 0.01 * truth.curvature.abs());
    }
    // the junction, and the second section starting there with its σ
    let junctions = json["junctions"].as_array().unwrap();
    assert_eq!(junctions.len(), 1, "{json}");
    let p = &junctions[0]["point"];
    let truth = s.point_at(220.0);
    let off = (p[0].as_f64().unwrap() - truth[0]).hypot(p[1].as_f64().unwrap() - truth[1]);
    assert!(off < 16.0, "junction {off:.1} px off");
    assert!(f(&junctions[0], "width_before") > f(&junctions[0], "width_after"));
    assert_eq!(found[1]["start_at_junction"], true);
    assert!(f(&found[1], "start_std") > 0.0 && found[0]["start_std"].is_null());
    // the exported points through `fit arcs` with the same count and shortest section,
    // breaking where the curvature says: `fit image --break-at curvature` gives the same
    let curvature = env
        .run(&[
            "fit",
            "image",
            &image,
            "--from",
            &from,
            "--to",
            &to,
            "--break-at",
            "curvature",
            "--sections",
            "2",
            "--points-out",
            points.to_str().unwrap(),
            "--json",
        ])
        .json();
    let min_length = 5.0 * f(&curvature, "tube_width");
    let arcs = env
        .run(&[
            "fit",
            "arcs",
            points.to_str().unwrap(),
            "--sections",
            "2",
            "--min-length",
            &min_length.to_string(),
            "--json",
        ])
        .json();
    assert_eq!(arcs["points"], curvature["points"]);
    let pairs = arcs["sections"].as_array().unwrap().iter();
    for (a, b) in pairs.zip(curvature["sections"].as_array().unwrap()) {
        let (ka, kb) = (f(a, "curvature"), f(b, "curvature_px"));
        assert!(
            (ka - kb).abs() <= 1e-9 * kb.abs(),
            "fit arcs κ {ka} vs fit image κ {kb}"
        );
        assert!((f(a, "length") - f(b, "length_px")).abs() <= 1e-6 * f(b, "length_px"));
        let (sa, sb) = (f(a, "curvature_std"), f(b, "curvature_std_px"));
        assert!((sa - sb).abs() <= 1e-9 * sb, "σ {sa} vs {sb}");
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("data:image/png;base64,"),
        "SVG embeds the image"
    );
    assert!(text.contains("section 1: κ ="), "SVG labels the sections");
    assert!(text.contains("junctions (1)"), "SVG marks the junction");
}

#[test]
fn the_grid_gives_millimetres_and_the_tube_entries_round_trip_through_ctr_shape() {
    let env = TestEnv::new();
    let s = scene(true);
    let image = write_png(&env, &s);
    let (from, to) = ends(&s);
    let ron = env.path("tube.ron");
    let json = env
        .run(&[
            "fit",
            "image",
            &image,
            "--from",
            &from,
            "--to",
            &to,
            "--grid-pitch",
            "5mm",
            "--tube-ron",
            ron.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(json["unit"], "mm");
    let grid = &json["grid"];
    for k in 0..2 {
        let pitch = grid["pitch_px"][k].as_f64().unwrap();
        assert!((pitch / 150.0 - 1.0).abs() < 0.005, "pitch {pitch}");
    }
    let scale = f(&json, "scale");
    assert!((scale * 150.0 / 5.0 - 1.0).abs() < 0.005);
    assert_eq!(grid["perspective"]["corrected"], false);
    let sections = json["sections"].as_array().unwrap();
    for s in sections {
        assert!(
            (f(s, "curvature") - f(s, "curvature_px") / scale).abs()
                <= 1e-9 * f(s, "curvature").abs()
        );
        assert!(
            (f(s, "curvature_per_m") - 1e3 * f(s, "curvature")).abs()
                <= 1e-9 * f(s, "curvature_per_m").abs()
        );
        assert!((f(s, "length") - f(s, "length_px") * scale).abs() <= 1e-9 * f(s, "length"));
    }
    // `ctr shape` reads the entries and reproduces the measured sections (bending model)
    let shape = env
        .run(&[
            "ctr",
            "shape",
            ron.to_str().unwrap(),
            "--model",
            "bending",
            "--json",
        ])
        .json();
    let model = shape["sections"].as_array().unwrap();
    assert_eq!(model.len(), sections.len(), "{shape}");
    for (m, s) in model.iter().zip(sections) {
        let (km, ks) = (f(m, "curvature"), f(s, "curvature_per_m").abs());
        assert!(
            (km - ks).abs() <= 1e-6 * ks,
            "ctr shape κ {km} vs measured {ks}"
        );
        let length = f(m, "end") - f(m, "start");
        assert!((length - 1e-3 * f(s, "length")).abs() <= 1e-9, "{length} m");
    }
    let text = std::fs::read_to_string(&ron).unwrap();
    assert!(
        text.contains("± ") && text.contains("tube.png"),
        "σ and the image as comments"
    );
}

#[test]
fn reference_gives_millimetres_and_metres() {
    let env = TestEnv::new();
    let s = scene(true);
    let image = write_png(&env, &s);
    let (from, to) = ends(&s);
    let json = env
        .run(&[
            "fit",
            "image",
            &image,
            "--from",
            &from,
            "--to",
            &to,
            "--reference",
            "100,100,250,100,5",
            "--json",
        ])
        .json();
    assert_eq!(json["unit"], "mm");
    assert!((f(&json, "scale") - 5.0 / 150.0).abs() < 1e-12);
    assert!(json.get("grid").is_none());
}

#[test]
fn automatic_mode_follows_the_whole_tube_and_says_so() {
    let env = TestEnv::new();
    let s = scene(true);
    let image = write_png(&env, &s);
    let out = env.run(&["fit", "image", &image]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(out.stdout.contains("automatic"), "{}", out.stdout);
    let json = env.run(&["fit", "image", &image, "--json"]).json();
    assert_eq!(json["automatic"], true);
    let at = |key: &str| {
        [
            json[key][0].as_f64().unwrap(),
            json[key][1].as_f64().unwrap(),
        ]
    };
    for (point, truth) in [
        (at("from"), s.point_at(0.0)),
        (at("to"), s.point_at(s.length())),
    ] {
        let d = (point[0] - truth[0]).hypot(point[1] - truth[1]);
        assert!(d < 16.0, "{point:?} vs {truth:?}");
    }
    assert_eq!(json["sections"].as_array().unwrap().len(), 2, "{json}");
}

#[test]
fn bad_images_points_and_scales_are_input_errors() {
    let env = TestEnv::new();
    let image = write_png(&env, &scene(false));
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
    let tiny = env.path("tiny.png");
    image::RgbImage::from_pixel(1, 1, image::Rgb([9, 9, 9]))
        .save(&tiny)
        .unwrap();
    env.run(&["fit", "image", tiny.to_str().unwrap()])
        .assert_input_error(&["tiny.png", "1×1", "8×8"]);
    env.run(&[
        "fit", "image", &image, "--from", "600,10", "--to", "300,200",
    ])
    .assert_input_error(&["--from", "outside", "560×500"]);
    env.run(&["fit", "image", &image, "--from", "10,10", "--to", "300,nan"])
        .assert_input_error(&["--to", "finite number"]);
    env.run(&["fit", "image", &image, "--from", "10,10", "--to", "3"])
        .assert_input_error(&["--to", "2 comma-separated"]);
    env.run(&[
        "fit", "image", &image, "--from", "10,10", "--to", "300,200", "--via", "-5,3",
    ])
    .assert_input_error(&["--via", "outside"]);
    // regression: identical clicks used to say "only 0 of 1 traced points lie on a clear ridge"
    env.run(&[
        "fit", "image", &image, "--from", "120,300", "--to", "120,300",
    ])
    .assert_input_error(&["--from and --to are the same point (120, 300)"]);
    env.run(&["fit", "image", &image, "--reference", "1,1,1,1,5"])
        .assert_input_error(&["--reference", "same point"]);
    env.run(&["fit", "image", &image, "--max-width", "0"])
        .assert_input_error(&["--max-width"]);
    // no grid in the picture: exit 2 naming the alternatives
    env.run(&["fit", "image", &image, "--grid-pitch", "5mm"])
        .assert_input_error(&[
            "tube.png",
            "no background grid",
            "--reference",
            "--grid-pitch",
        ]);
    for pitch in ["5", "-5mm", "fivemm", "0mm", "infmm"] {
        env.run(&["fit", "image", &image, "--grid-pitch", pitch])
            .assert_input_error(&["--grid-pitch", "unit"]);
    }
    let ron = env.path("never.ron");
    env.run(&["fit", "image", &image, "--tube-ron", ron.to_str().unwrap()])
        .assert_input_error(&["--tube-ron", "--grid-pitch", "--reference"]);
    assert!(!ron.exists());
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

/// The grid's pitch measured by hand on the real images (pixels, along x and along y):
/// the centroids of the line profiles (luminance averaged over bands across the lines,
/// background subtracted). Vertical lines at x = 587.2–590.1 and 816.2–819.5 over the
/// height (spacing 228.9, 228.9, 229.1, 229.4 in four bands: 229.1); horizontal lines
/// at y ≈ 181.9/411.0/635.7 (x = 600–700), 180.6/409.9/634.6 (830–900),
/// 180.0/409.3/633.7 (950–1020): (y₃ − y₁)/2 = 226.9, the same in the three bands and
/// in all five images.
const HAND_PITCH: [f64; 2] = [229.1, 226.9];

/// Every section's σ ≤ 10 % of |κ|, the tip section's curvature within 3 % across the
/// five images, the grid pitch within 1 % of the hand measurement; with only --from/--to
/// and with no clicks at all.
#[test]
fn real_images_sections_are_trusted_and_the_tip_agrees_across_the_five() {
    for clicks in [true, false] {
        let mut tips = Vec::new();
        for &(file, from, to) in &REAL {
            let Some(path) = shared_data(&format!("tube-images/{file}")) else {
                eprintln!("skipped: ../shared/data/tube-images/{file} absent");
                return;
            };
            let env = TestEnv::new();
            let path = path.to_str().unwrap().to_owned();
            let mut args = vec!["fit", "image", &path, "--grid-pitch", "5mm", "--json"];
            if clicks {
                args.extend(["--from", from, "--to", to]);
            }
            let json = env.run(&args).json();
            let sections = json["sections"].as_array().unwrap();
            assert!(sections.len() >= 2, "{file}: {json}");
            for s in sections {
                let (k, sigma) = (f(s, "curvature"), f(s, "curvature_std"));
                assert!(
                    sigma <= 0.1 * k.abs(),
                    "{file} (clicks {clicks}): κ {k} ± {sigma}"
                );
            }
            assert!(json["junctions"].as_array().is_some_and(|j| !j.is_empty()));
            tips.push(f(&sections[sections.len() - 1], "curvature"));
            for (k, hand) in HAND_PITCH.iter().enumerate() {
                let pitch = json["grid"]["pitch_px"][k].as_f64().unwrap();
                assert!(
                    (pitch / hand - 1.0).abs() < 0.01,
                    "{file}: pitch {pitch} vs {hand}"
                );
            }
            if !clicks {
                assert_eq!(json["automatic"], true);
                // from the visible base (x ≈ 290 px on every image)
                let x = json["from"][0].as_f64().unwrap();
                assert!(x < 305.0, "{file}: from {}", json["from"]);
            }
        }
        let lo = tips.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = tips.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = tips.iter().sum::<f64>() / tips.len() as f64;
        let spread = (hi - lo) / mean.abs();
        assert!(
            spread < 0.03,
            "clicks {clicks}: tip curvatures {tips:?}, spread {:.2} %",
            100.0 * spread
        );
    }
}

/// With and without clicks, the tip section's curvature of each real image agrees within
/// the two measurements' combined σ (for every `--break-at`), in pixels as the course
/// reports it.
#[test]
fn real_images_tip_curvature_agrees_with_and_without_clicks() {
    for &(file, from, to) in &REAL {
        let Some(path) = shared_data(&format!("tube-images/{file}")) else {
            eprintln!("skipped: ../shared/data/tube-images/{file} absent");
            return;
        };
        let path = path.to_str().unwrap().to_owned();
        for break_at in ["both", "curvature", "junctions"] {
            let env = TestEnv::new();
            let base = ["fit", "image", &path, "--break-at", break_at, "--json"];
            let tip = |extra: &[&str]| {
                let mut args = base.to_vec();
                args.extend_from_slice(extra);
                let json = env.run(&args).json();
                let sections = json["sections"].as_array().unwrap().clone();
                let last = &sections[sections.len() - 1];
                (f(last, "curvature"), f(last, "curvature_std"))
            };
            let (auto, auto_std) = tip(&[]);
            let (clicked, clicked_std) = tip(&["--from", from, "--to", to]);
            let combined = auto_std.hypot(clicked_std);
            assert!(
                (auto - clicked).abs() <= combined,
                "{file} --break-at {break_at}: κ {auto} ± {auto_std} automatically, \
                 {clicked} ± {clicked_std} with clicks"
            );
        }
    }
}
