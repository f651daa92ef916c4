//! `fit circle|arcs|image` on hostile input, one test per kind of defect: every run is
//! bounded by its input (an image too large to measure is refused from its header, a
//! figure of a million points stays small), no degenerate or meaningless answer is
//! reported as a success (two distinct places, points out of order, pure noise), the
//! answer does not depend on the points' unit, and a robust fit neither calls exact points
//! outliers nor drops most of the data. Inputs are made here.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::TestEnv;
use geometry_fit::SplitMix64;
use serde_json::Value;

/// CSV text of `x,y` points.
fn csv(points: &[[f64; 2]]) -> String {
    let mut out = String::from("x,y\n");
    for p in points {
        out.push_str(&format!("{:e},{:e}\n", p[0], p[1]));
    }
    out
}

/// `n` points along 50 units straight then 50 at curvature 0.02, with seeded Gaussian
/// noise of σ `noise` on both coordinates.
fn two_sections(n: usize, noise: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|i| {
            let s = 100.0 * i as f64 / (n - 1) as f64;
            let (x, y) = if s <= 50.0 {
                (s, 0.0)
            } else {
                let a = 0.02 * (s - 50.0);
                (50.0 + a.sin() / 0.02, (1.0 - a.cos()) / 0.02)
            };
            [x + noise * rng.normal(), y + noise * rng.normal()]
        })
        .collect()
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().expect(key)
}

/// A PNG of only a signature, an IHDR chunk of `width × height` 8-bit RGB and IEND: enough
/// for a decoder to read the dimensions, nothing to decode.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0_u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let chunk = |kind: &[u8], data: &[u8]| {
        let mut body = kind.to_vec();
        body.extend_from_slice(data);
        let mut out = (data.len() as u32).to_be_bytes().to_vec();
        out.extend_from_slice(&body);
        out.extend_from_slice(&crc32(&body).to_be_bytes());
        out
    };
    let mut ihdr = width.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(chunk(b"IHDR", &ihdr));
    // an empty zlib stream: the decoder reads the header up to the first IDAT
    png.extend(chunk(
        b"IDAT",
        &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01],
    ));
    png.extend(chunk(b"IEND", &[]));
    png
}

#[test]
fn an_image_too_large_to_measure_is_refused_from_its_header() {
    let env = TestEnv::new();
    env.write("huge.png", png_header(12_000, 12_000));
    env.run(&["fit", "image", "huge.png", "--svg", "out.svg"])
        .assert_input_error(&[
            "huge.png: the image is 12000×12000 pixels (144.0 Mpx)",
            "about 11.5 GB",
            "downscale or crop",
        ]);
    assert!(!env.path("out.svg").exists());
}

#[test]
fn the_figure_of_a_million_points_is_thinned() {
    let env = TestEnv::new();
    let points: Vec<[f64; 2]> = (0..1_000_000)
        .map(|i| {
            let a = 1e-6 * i as f64;
            [10.0 * a.cos(), 10.0 * a.sin()]
        })
        .collect();
    env.write("many.csv", csv(&points));
    let json = env
        .run(&["fit", "circle", "many.csv", "--svg", "many.svg", "--json"])
        .json();
    assert!((f(&json, "radius") - 10.0).abs() < 1e-9, "{json}");
    let svg = std::fs::read_to_string(env.path("many.svg")).unwrap();
    assert!(svg.len() < 5_000_000, "{} bytes", svg.len());
    assert!(svg.contains("thinned to every k-th point"));
}

#[test]
fn points_at_two_places_determine_no_circle_and_no_arc() {
    let env = TestEnv::new();
    let points: Vec<[f64; 2]> = (0..20)
        .map(|i| if i % 2 == 0 { [0.0, 0.0] } else { [1.0, 2.0] })
        .collect();
    env.write("two.csv", csv(&points));
    for command in ["circle", "arcs"] {
        env.run(&["fit", command, "two.csv"])
            .assert_input_error(&["two.csv", "only 2 distinct places"]);
    }
    env.run(&["fit", "circle", "two.csv", "--robust"])
        .assert_input_error(&["only 2 distinct places"]);
}

#[test]
fn points_out_of_order_are_refused() {
    let env = TestEnv::new();
    let there = two_sections(40, 0.01, 3);
    let mut back_and_forth = there.clone();
    back_and_forth.extend(there.iter().rev().skip(1));
    let mut shuffled = two_sections(79, 0.05, 4);
    let mut rng = SplitMix64::new(9);
    for i in (1..shuffled.len()).rev() {
        shuffled.swap(i, rng.below(i + 1));
    }
    for (name, points) in [("back.csv", back_and_forth), ("shuffled.csv", shuffled)] {
        env.write(name, csv(&points));
        for sections in ["auto", "1", "2"] {
            env.run(&["fit", "arcs", name, "--sections", sections])
                .assert_input_error(&[name, "not in order along the curve"]);
        }
    }
    // in order, the same points fit
    env.write("there.csv", csv(&there));
    let json = env.run(&["fit", "arcs", "there.csv", "--json"]).json();
    assert_eq!(json["sections"].as_array().unwrap().len(), 2, "{json}");
}

#[test]
fn the_arcs_do_not_depend_on_the_points_unit() {
    let env = TestEnv::new();
    let points = two_sections(79, 0.05, 5);
    env.write("unit.csv", csv(&points));
    let reference = env.run(&["fit", "arcs", "unit.csv", "--json"]).json();
    for factor in [1e-200, 1e-100, 1e100, 1e200] {
        let scaled: Vec<[f64; 2]> = points
            .iter()
            .map(|p| [p[0] * factor, p[1] * factor])
            .collect();
        env.write("scaled.csv", csv(&scaled));
        let json = env.run(&["fit", "arcs", "scaled.csv", "--json"]).json();
        let (a, b) = (
            reference["sections"].as_array().unwrap(),
            json["sections"].as_array().unwrap(),
        );
        assert_eq!(a.len(), b.len(), "× {factor}: {json}");
        for (s, t) in a.iter().zip(b) {
            for (key, power) in [("curvature", -1), ("curvature_std", -1), ("length", 1)] {
                let expected = f(s, key) * factor.powi(power);
                assert!(
                    (f(t, key) - expected).abs() <= 1e-6 * expected.abs(),
                    "× {factor}: {key} {} vs {expected}",
                    f(t, key)
                );
            }
        }
    }
}

#[test]
fn a_robust_fit_keeps_exact_points_and_never_drops_most_of_them() {
    let env = TestEnv::new();
    env.write("exact.csv", csv(&two_sections(25, 0.0, 1)));
    let mut rng = SplitMix64::new(8);
    let noisy: Vec<[f64; 2]> = (0..79)
        .map(|i| [i as f64, rng.uniform(-1.0, 1.0)])
        .collect();
    env.write("noisy.csv", csv(&noisy));
    for sections in ["auto", "1", "2", "3"] {
        let args = [
            "fit",
            "arcs",
            "exact.csv",
            "--robust",
            "--sections",
            sections,
        ];
        let json = env.run(&[&args[..], &["--json"]].concat()).json();
        assert_eq!(json["outliers"].as_array().unwrap().len(), 0, "{json}");
        let args = [
            "fit",
            "arcs",
            "noisy.csv",
            "--robust",
            "--sections",
            sections,
        ];
        let out = env.run(&[&args[..], &["--json"]].concat());
        if out.status == 1 {
            // three sections on a noisy line: a poor local minimum, said as such
            out.assert_error(1, &["poor local minimum"]);
            continue;
        }
        let outliers = out.json()["outliers"].as_array().unwrap().len();
        assert!(2 * outliers < 79, "{sections}: {outliers} outliers of 79");
    }
    let json = env
        .run(&["fit", "circle", "exact.csv", "--robust", "--json"])
        .json();
    assert!(
        2 * json["outliers"].as_array().unwrap().len() < 25,
        "{json}"
    );
}

#[test]
fn distinct_points_far_from_the_origin_are_fitted() {
    let env = TestEnv::new();
    let points: Vec<[f64; 2]> = (0..30)
        .map(|i| {
            let a = 0.1 * i as f64;
            [1e9 + 1e-3 * a.cos(), -1e9 + 1e-3 * a.sin()]
        })
        .collect();
    env.write("far.csv", csv(&points));
    let json = env.run(&["fit", "circle", "far.csv", "--json"]).json();
    let (r, sigma) = (f(&json, "radius"), f(&json, "radius_std"));
    assert!((r - 1e-3).abs() < 1e-6 + 3.0 * sigma, "{json}");
    let json = env.run(&["fit", "arcs", "far.csv", "--json"]).json();
    let k = f(&json["sections"][0], "curvature");
    assert!((k.abs() - 1e3).abs() < 2.0, "{json}");
    // equal points are still called equal
    env.write("same.csv", csv(&[[1e9, -1e9]; 10]));
    env.run(&["fit", "circle", "same.csv"])
        .assert_input_error(&["all points are equal"]);
}

#[test]
fn pure_noise_holds_no_tube() {
    let env = TestEnv::new();
    for seed in 1..=3 {
        let mut rng = SplitMix64::new(seed);
        let (w, h) = (400_u32, 300_u32);
        let bytes: Vec<u8> = (0..w * h)
            .flat_map(|_| {
                let v = (128.0 + 40.0 * rng.normal()).clamp(0.0, 255.0) as u8;
                [v, v, v]
            })
            .collect();
        let path = env.path("noise.png");
        image::RgbImage::from_raw(w, h, bytes)
            .unwrap()
            .save(&path)
            .unwrap();
        let out = env.run(&["fit", "image", "noise.png", "--svg", "noise.svg"]);
        out.assert_error(1, &["noise.png", "no tube found"]);
        assert!(!out.stdout.contains("whole visible tube"), "{out:?}");
        assert!(!env.path("noise.svg").exists());
    }
}
