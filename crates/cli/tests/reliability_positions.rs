//! Issues 20 and 15, positions: every RON error names the field's own line and column (from
//! the span index, not a text search), type errors name the field, and CSV lines are counted
//! as a text editor counts them (CRLF, comment lines, blank lines).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture};

const TWO_TUBES: &str = "(
  tubes: [
    (outer_diameter: 1.07e-3, inner_diameter: 0.77e-3, youngs_modulus: 80e9, poisson_ratio: 0.3,
     straight_length: 0.10, curved_length: 0.064, curvature: 14.4),
    (outer_diameter: 0.65e-3, inner_diameter: 0.42e-3, youngs_modulus: 80e9, poisson_ratio: 0.3,
     straight_length: 0.15, curved_length: 0.05, curvature: 11.02),
  ],
  rotations: [1.5708, 1.5708],
  translations: [-0.02, -0.025],
)
";

fn robot_error(text: &str, needles: &[&str]) {
    let env = TestEnv::new();
    env.write("r.ron", text);
    env.run(&["ctr", "shape", "r.ron"])
        .assert_input_error(needles);
}

#[test]
fn tube_value_errors_carry_line_and_column() {
    let text = TWO_TUBES.replace("inner_diameter: 0.42e-3", "inner_diameter: 0.72e-3");
    robot_error(&text, &["r.ron:5:31: tubes[1].inner_diameter: expected"]);
    let text = TWO_TUBES.replace("[-0.02, -0.025]", "[-0.02, 0.025]");
    robot_error(&text, &["r.ron:9:25: translations[1]"]);
}

#[test]
fn an_earlier_tube_without_density_does_not_shift_a_later_tubes_line() {
    // Tube 0 has no `density`, tube 1 a negative one, tube 2 a good one: a search for the
    // second `density:` names tube 2's line.
    let text = "(
  tubes: [
    (outer_diameter: 1.6e-3, inner_diameter: 1.2e-3, youngs_modulus: 80e9, poisson_ratio: 0.3,
     straight_length: 0.10, curved_length: 0.06, curvature: 10.0),
    (outer_diameter: 1.0e-3, inner_diameter: 0.8e-3, youngs_modulus: 80e9, poisson_ratio: 0.3,
     straight_length: 0.15, curved_length: 0.05, curvature: 12.0, density: -6450),
    (outer_diameter: 0.6e-3, inner_diameter: 0.4e-3, youngs_modulus: 80e9, poisson_ratio: 0.3,
     straight_length: 0.20, curved_length: 0.05, curvature: 14.0, density: 6450),
  ],
  rotations: [0, 0, 0],
  translations: [-0.02, -0.03, -0.04],
)
";
    robot_error(text, &["r.ron:6:67: tubes[1].density"]);
}

#[test]
fn type_errors_name_the_field() {
    let text = TWO_TUBES.replace("curvature: 11.02", "curvature: \"x\"");
    robot_error(&text, &["r.ron:6:50: tubes[1].curvature: Expected float"]);
    let text = TWO_TUBES.replace(" curvature: 11.02", "");
    robot_error(
        &text,
        &["r.ron:5:5: tubes[1]: Unexpected missing field named `curvature`"],
    );
    let text = TWO_TUBES.replace("curvature: 11.02", "curvatur: 11.02");
    robot_error(
        &text,
        &["r.ron:6:50: tubes[1].curvatur: Unexpected field named `curvatur`"],
    );
}

#[test]
fn arc_list_errors_carry_line_and_column() {
    let env = TestEnv::new();
    let arcs = |length: &str| {
        format!(
            "( arcs: [\n  (curvature: 10.0, bending_direction: 0.0, length: 0.02),\n  \
             (curvature: 0.0, bending_direction: 1.0, length: {length}),\n] )\n"
        )
    };
    env.write("a.ron", arcs("-0.01"));
    env.run(&["ctr", "arcs", "a.ron"])
        .assert_input_error(&["a.ron:3:44: arcs[1].length: expected a finite length"]);
    env.write("b.ron", arcs("true"));
    env.run(&["ctr", "arcs", "b.ron"])
        .assert_input_error(&["b.ron:3:44: arcs[1].length: Expected float"]);
    env.write("c.ron", "(\n  arcs: [],\n)");
    env.run(&["ctr", "arcs", "c.ron"])
        .assert_input_error(&["c.ron:2:3: arcs: expected at least one arc"]);
}

#[test]
fn hexapod_geometry_value_errors_name_the_fields_line() {
    // fixtures/hexapod-h811.ron: leg_offsets on line 14, stroke on 15, home on 16.
    let nominal = std::fs::read_to_string(fixture("hexapod-h811.ron")).expect("fixture");
    let env = TestEnv::new();
    let cases = [
        (
            "leg_offsets: [93.0878873, 93.0878873, 93.0878873, 93.0878873, 93.0878873, 93.0878873]",
            "leg_offsets: [0, 0, 0, 0, 0]",
            "g.ron:14:3: leg_offsets: expected exactly 6 entries",
        ),
        (
            "stroke: (min: -15.0, max: 15.0)",
            "stroke: (min: 15.0, max: -15.0)",
            "g.ron:15:3: stroke: expected min < max",
        ),
        (
            "home: (tx: 0, ty: 0, tz: 0,",
            "home: (tx: 0, ty: \"a\", tz: 0,",
            "g.ron:16:17: home.ty: Expected float",
        ),
        (
            "(-16.800381, -54.702383, -88.326097)",
            "(55.773843, 12.801635, -88.326097)",
            "g.ron:8:5: base_joints[0] and base_joints[4] (legs 1 and 5) coincide",
        ),
    ];
    for (from, to, needle) in cases {
        assert!(nominal.contains(from), "{from}");
        env.write("g.ron", nominal.replace(from, to));
        env.run(&["hexapod", "ik", "g.ron", "--pose", "0,0,0,0,0,0"])
            .assert_input_error(&[needle]);
    }
}

#[test]
fn csv_lines_are_counted_as_an_editor_counts_them() {
    let env = TestEnv::new();
    // CRLF line endings, a comment line and a blank line before the bad cell on line 6.
    env.write(
        "p.csv",
        "x,y\r\n1,0\r\n# a comment\r\n\r\n0,1\r\n-1,oops\r\n0,-1\r\n",
    );
    env.run(&["fit", "circle", "p.csv"])
        .assert_input_error(&["p.csv:6: column `y`: expected a finite number, got `oops`"]);
    env.write("q.csv", "# points\n\nx,y\n1,0\n0,1,2\n");
    env.run(&["fit", "circle", "q.csv"])
        .assert_input_error(&["q.csv:5: expected 2 fields as in the header, found 3"]);
}
