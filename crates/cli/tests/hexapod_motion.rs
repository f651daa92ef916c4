//! End-to-end tests of `microkin hexapod check|move|reach|statics`, `--frame` and
//! `workspace --payload` on the BORA controller fixture (frames, travel, clearance, force
//! limit, leg stiffness), and their bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, f64_of as f, fixture, fixture_arg};

fn bora() -> String {
    fixture_arg("hexapod-bora-controller.ron")
}

#[test]
fn check_names_each_violated_limit_with_its_axis_or_leg() {
    let env = TestEnv::new();
    let ok = env
        .run(&[
            "hexapod",
            "check",
            &bora(),
            "--pose",
            "0,0,0,0,0,0",
            "--frame",
            "user",
            "--json",
        ])
        .json();
    assert_eq!(ok["valid"], true);
    assert_eq!(ok["violations"].as_array().unwrap().len(), 0);
    // 25 mm along x and 12° about x in the user frame: two travel limits.
    let bad = env
        .run(&[
            "hexapod",
            "check",
            &bora(),
            "--pose",
            "25,0,0,12,0,0",
            "--frame",
            "user",
            "--json",
        ])
        .json();
    assert_eq!(bad["valid"], false);
    let v = bad["violations"].as_array().unwrap();
    let find = |axis: &str| v.iter().find(|x| x["axis"] == axis).unwrap();
    assert_eq!(find("rx")["kind"], "travel_max");
    assert!((f(&find("rx")["value"]) - 12.0).abs() < 1e-9);
    assert!((f(&find("rx")["limit"]) - 10.0).abs() < 1e-12);
    // The pivot is 30 above the platform: tilting about it moves the platform in y.
    assert_eq!(find("tx")["kind"], "travel_max");
    assert!((f(&find("tx")["value"]) - 25.0).abs() < 1e-9);
    // Far down, every leg is below its stroke.
    let low = env
        .run(&[
            "hexapod",
            "check",
            &bora(),
            "--pose",
            "0,0,120,0,0,0",
            "--json",
        ])
        .json();
    let legs: Vec<_> = low["violations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["kind"] == "stroke_min")
        .map(|x| x["leg"].as_u64().unwrap())
        .collect();
    assert_eq!(legs, [1, 2, 3, 4, 5, 6]);
    // Thick legs touch.
    let thick = env
        .run(&[
            "hexapod",
            "check",
            &bora(),
            "--pose",
            "0,0,144,0,0,0",
            "--leg-diameter",
            "40",
            "--json",
        ])
        .json();
    let c = &thick["violations"][0];
    assert_eq!(c["kind"], "leg_clearance");
    assert_eq!(c["legs"].as_array().unwrap().len(), 2);
    // A batch names each row.
    let poses = env.write("p.csv", "tx,ty,tz,rx,ry,rz\n0,0,0,0,0,0\n0,0,11,0,0,0\n");
    let batch = env
        .run(&[
            "hexapod",
            "check",
            &bora(),
            "--frame",
            "user",
            "--poses",
            poses.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(batch["valid"], 1);
    assert_eq!(batch["results"][1]["violations"][0]["axis"], "tz");
    let text = env.run(&[
        "hexapod",
        "check",
        &bora(),
        "--frame",
        "user",
        "--poses",
        poses.to_str().unwrap(),
    ]);
    assert!(
        text.stdout.contains("axis tz travel_max"),
        "{}",
        text.stdout
    );
}

#[test]
fn user_frame_poses_agree_with_base_frame_poses_on_every_command() {
    let env = TestEnv::new();
    // User origin = the pivot at home, 30 above the platform frame: the user pose 0 is the
    // base pose (0, 0, 144) and a pure rz turns about the same vertical axis.
    let user = env
        .run(&[
            "hexapod",
            "ik",
            &bora(),
            "--frame",
            "user",
            "--pose",
            "1,2,3,0,0,5",
            "--json",
        ])
        .json();
    let base = env
        .run(&[
            "hexapod",
            "ik",
            &bora(),
            "--pose",
            "1,2,147,0,0,5",
            "--json",
        ])
        .json();
    for k in 0..6 {
        assert!((f(&user["legs"][k]) - f(&base["legs"][k])).abs() < 1e-9);
    }
    let q: Vec<String> = base["legs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| format!("{:.12}", f(v)))
        .collect();
    let fk = env
        .run(&[
            "hexapod",
            "fk",
            &bora(),
            "--frame",
            "user",
            "--legs",
            &q.join(","),
            "--guess",
            "0,0,0,0,0,0",
            "--json",
        ])
        .json();
    let expected = [1.0, 2.0, 3.0, 0.0, 0.0, 5.0];
    for k in 0..6 {
        assert!((f(&fk["pose"][k]) - expected[k]).abs() < 1e-7, "{fk}");
    }
    let jac = env
        .run(&[
            "hexapod",
            "jacobian",
            &bora(),
            "--frame",
            "user",
            "--pose",
            "0,0,0,0,0,0",
            "--json",
        ])
        .json();
    let jb = env
        .run(&[
            "hexapod",
            "jacobian",
            &bora(),
            "--pose",
            "0,0,144,0,0,0",
            "--json",
        ])
        .json();
    // Same translation columns; rotation columns about the pivot p: m_p = m_o + (o − p) × u,
    // o − p = (0, 0, −30).
    for i in 0..6 {
        for k in 0..3 {
            assert!((f(&jac["jacobian"][i][k]) - f(&jb["jacobian"][i][k])).abs() < 1e-12);
        }
        let u: Vec<f64> = (0..3).map(|k| f(&jb["jacobian"][i][k])).collect();
        let (mx, my) = (
            f(&jb["jacobian"][i][3]) + 30.0 * u[1],
            f(&jb["jacobian"][i][4]) - 30.0 * u[0],
        );
        assert!((f(&jac["jacobian"][i][3]) - mx).abs() < 1e-9);
        assert!((f(&jac["jacobian"][i][4]) - my).abs() < 1e-9);
    }
}

#[test]
fn move_is_refused_at_the_first_violation_and_writes_nothing() {
    let env = TestEnv::new();
    let (csv, svg) = (env.path("q.csv"), env.path("m.svg"));
    // From −15 to +15 mm in x while turning 25° about z: the ends are outside rz's travel
    // only at the end, so the path leaves the travel at rz = 15°.
    let out = env.run(&[
        "hexapod",
        "move",
        &bora(),
        "--frame",
        "user",
        "--from",
        "0,0,0,0,0,-10",
        "--to",
        "0,0,0,0,0,20",
        "--speed",
        "5,2",
        "--out",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status, 1, "{out:?}");
    assert!(
        out.stderr.starts_with("error: the move is refused"),
        "{}",
        out.stderr
    );
    let json: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(json["valid"], false);
    let first = &json["first_violation"];
    assert!(
        (f(&first["fraction"]) - 25.0 / 30.0).abs() < 1e-6,
        "{first}"
    );
    assert_eq!(first["violations"][0]["axis"], "rz");
    assert!((f(&first["pose"][5]) - 15.0).abs() < 1e-5);
    assert!(!csv.exists() && !svg.exists());
}

#[test]
fn a_valid_move_writes_its_trapezoidal_trajectory() {
    let env = TestEnv::new();
    let (csv, svg) = (env.path("q.csv"), env.path("m.svg"));
    let json = env
        .run(&[
            "hexapod",
            "move",
            &bora(),
            "--frame",
            "user",
            "--from",
            "0,0,0,0,0,0",
            "--to",
            "6,8,0,0,0,5",
            "--speed",
            "5,2",
            "--accel",
            "20,10",
            "--dt",
            "0.01",
            "--out",
            csv.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(json["valid"], true);
    assert!(json["first_violation"].is_null());
    // 5° at 2°/s with ramps of 0.2 s: 2.5 + 0.2 s.
    assert!((f(&json["duration"]) - 2.7).abs() < 1e-9, "{json}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,s,tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 271);
    let last = rows.last().unwrap();
    assert!((last[0] - 2.7).abs() < 1e-9 && (last[1] - 1.0).abs() < 1e-12);
    assert!((last[2] - 6.0).abs() < 1e-6 && (last[7] - 5.0).abs() < 1e-6);
    assert!(last[14..].iter().all(|v| v.abs() < 1e-9), "ends at rest");
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.contains("<svg") && plot.contains("leg velocities"));
}

#[test]
fn reach_along_each_axis_is_the_travel_and_the_workspace_axis_limit() {
    let env = TestEnv::new();
    let ws = env
        .run(&[
            "hexapod",
            "workspace",
            &bora(),
            "--resolution",
            "30",
            "--json",
        ])
        .json();
    let home = [0.0, 0.0, 144.0, 0.0, 0.0, 0.0];
    for (k, axis) in ["tx", "ty", "tz", "rx", "ry", "rz"].iter().enumerate() {
        for (side, sign) in [(0usize, -1.0), (1, 1.0)] {
            let mut d = [0.0; 6];
            d[k] = sign;
            let d: Vec<String> = d.iter().map(|v| v.to_string()).collect();
            let r = env
                .run(&[
                    "hexapod",
                    "reach",
                    &bora(),
                    "--pose",
                    "0,0,144,0,0,0",
                    "--direction",
                    &d.join(","),
                    "--json",
                ])
                .json();
            // The fixture's pivot is 30 above the platform: compare translations only
            // (rotations in the base frame turn about the pivot, the workspace's about the
            // platform origin).
            if k < 3 {
                let limit = sign * (f(&ws["axis_limits"][axis][side]) - home[k]);
                assert!(
                    (f(&r["step"]) - limit).abs() < 1e-6,
                    "{axis}: {r} vs {limit}"
                );
                assert_eq!(r["limiting"]["axis"], *axis);
            }
        }
    }
    let r = env
        .run(&[
            "hexapod",
            "reach",
            &bora(),
            "--frame",
            "user",
            "--pose",
            "0,0,0,0,0,0",
            "--direction",
            "0,0,0,0,0,1",
            "--json",
        ])
        .json();
    assert!((f(&r["step"]) - 15.0).abs() < 1e-6);
    assert_eq!(r["limiting"]["kind"], "travel_max");
}

#[test]
fn statics_gives_equal_forces_stiffness_and_deflection() {
    let env = TestEnv::new();
    let json = env
        .run(&[
            "hexapod",
            "statics",
            &bora(),
            "--frame",
            "user",
            "--pose",
            "0,0,0,0,0,0",
            "--payload",
            "10,0,0,0",
            "--json",
        ])
        .json();
    let forces: Vec<f64> = json["forces"].as_array().unwrap().iter().map(f).collect();
    assert!(
        forces
            .iter()
            .all(|x| (x - forces[0]).abs() < 1e-6 && *x > 16.35)
    );
    assert_eq!(json["within_limits"], true);
    // The fixture's leg stiffness gives the datasheet's 10 N/µm along z.
    assert!(
        (f(&json["stiffness"][2][2]) - 1e4).abs() < 1.0,
        "{}",
        json["stiffness"][2][2]
    );
    let dz = f(&json["deflection"][2]);
    assert!((dz + 98.1 / f(&json["stiffness"][2][2])).abs() < 1e-9);
    let heavy = env
        .run(&[
            "hexapod",
            "statics",
            &bora(),
            "--pose",
            "0,0,144,0,0,0",
            "--payload",
            "30,0,0,0",
            "--json",
        ])
        .json();
    assert_eq!(heavy["within_limits"], false);
    let ws = env
        .run(&[
            "hexapod",
            "workspace",
            &bora(),
            "--resolution",
            "30",
            "--payload",
            "10,0,0,0",
            "--json",
        ])
        .json();
    assert!(f(&ws["volume"]) > 0.0);
}

#[test]
fn bad_frames_limits_and_poses_are_named() {
    let env = TestEnv::new();
    let text = std::fs::read_to_string(fixture("hexapod-bora-controller.ron")).unwrap();
    let geometry = |name: &str, from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        env.write(name, text.replacen(from, to, 1))
    };
    let cases = [
        (
            "travel.ron",
            "tz: (-10, 10)",
            "tz: (10, -10)",
            vec!["travel.tz", "min < max"],
        ),
        (
            "home.ron",
            "rz: (-15, 15)",
            "rz: (5, 15)",
            vec!["travel.rz", "from home"],
        ),
        ("frame.ron", "tz: 174.0", "tz: inf", vec!["user_frame.tz"]),
        (
            "force.ron",
            "force_limit: 40.0",
            "force_limit: -1",
            vec!["force_limit", "> 0"],
        ),
        (
            "stiff.ron",
            "leg_stiffness: 1886.1",
            "leg_stiffness: 0",
            vec!["leg_stiffness"],
        ),
        (
            "diameter.ron",
            "leg_diameter: 12.0",
            "leg_diameter: -4.0",
            vec!["leg_diameter"],
        ),
        (
            "unknown.ron",
            "rx: (-10, 10), ry",
            "rw: (-10, 10), ry",
            vec!["rw"],
        ),
    ];
    for (name, from, to, needles) in cases {
        let path = geometry(name, from, to);
        env.run(&[
            "hexapod",
            "check",
            path.to_str().unwrap(),
            "--pose",
            "0,0,144,0,0,0",
        ])
        .assert_input_error(&[&[name][..], &needles].concat());
    }
    let g = bora();
    for args in [
        vec!["check", &g, "--pose", "0,0,1e308,0,0,0"],
        vec![
            "move",
            &g,
            "--from",
            "0,0,144,0,0,0",
            "--to",
            "1e308,0,144,0,0,0",
        ],
        vec![
            "reach",
            &g,
            "--pose",
            "0,0,144,0,0,1e308",
            "--direction",
            "1,0,0,0,0,0",
        ],
        vec!["statics", &g, "--pose", "0,1e308,144,0,0,0"],
        vec!["ik", &g, "--pose", "0,0,144,1e308,0,0"],
        vec!["jacobian", &g, "--pose", "0,0,144,0,1e308,0"],
        vec![
            "fk",
            &g,
            "--legs",
            "115,115,115,115,115,115",
            "--guess",
            "1e308,0,144,0,0,0",
        ],
    ] {
        let mut full = vec!["hexapod"];
        full.extend(args);
        env.run(&full).assert_input_error(&["1e308"]);
    }
    env.run(&[
        "hexapod",
        "check",
        &g,
        "--pose",
        "0,0,144,0,0,0",
        "--frame",
        "platform",
    ])
    .assert_input_error(&["--frame"]);
    env.run(&[
        "hexapod",
        "reach",
        &g,
        "--pose",
        "0,0,144,0,0,0",
        "--direction",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["direction", "non-zero"]);
    env.run(&[
        "hexapod",
        "move",
        &g,
        "--from",
        "0,0,144,0,0,0",
        "--to",
        "1,0,144,0,0,0",
        "--speed",
        "0,1",
    ])
    .assert_input_error(&["--speed"]);
    env.run(&[
        "hexapod",
        "move",
        &g,
        "--from",
        "0,0,144,0,0,0",
        "--to",
        "1,0,144,0,0,0",
        "--speed",
        "1,1",
        "--dt",
        "1e-12",
    ])
    .assert_input_error(&["--dt", "at most 1e7"]);
    env.run(&[
        "hexapod",
        "statics",
        &g,
        "--pose",
        "0,0,144,0,0,0",
        "--payload",
        "-2,0,0,0",
    ])
    .assert_input_error(&["payload mass"]);
    env.run(&[
        "hexapod",
        "statics",
        &g,
        "--pose",
        "0,0,144,0,0,0",
        "--wrench",
        "1,2,3",
    ])
    .assert_input_error(&["--wrench", "6"]);
    let h811 = fixture_arg("hexapod-h811.ron");
    env.run(&["hexapod", "workspace", &h811, "--payload", "1,0,0,0"])
        .assert_input_error(&["--payload", "force_limit"]);
    env.run(&["hexapod", "workspace", &h811, "--resolution", "1e308"])
        .assert_input_error(&["--resolution", "1e308"]);
}
