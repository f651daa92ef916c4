//! Issue 20, costs bounded: `ctr arcs` refuses, before any work, a backbone or a mesh too
//! large to hold in memory (100 000 arcs × 10 000 samples used to allocate 88 GB and abort;
//! 20 000 arcs here), saying the limit and what to use instead. Skipped with `MICROKIN_BIN`
//! (an older build would fill the machine's memory).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::TestEnv;

fn arc_list(arcs: usize) -> String {
    let arc = "(curvature: 10.0, bending_direction: 0.5, length: 0.001),\n";
    format!("( arcs: [\n{}] )\n", arc.repeat(arcs))
}

#[test]
fn a_backbone_too_large_to_hold_is_refused() {
    if std::env::var_os("MICROKIN_BIN").is_some() {
        return;
    }
    let env = TestEnv::new();
    env.write("many.ron", arc_list(20_000));
    env.run(&[
        "ctr",
        "arcs",
        "many.ron",
        "--samples",
        "10000",
        "--svg",
        "b.svg",
    ])
    .assert_input_error(&[
        "20000 arcs × 10000 samples = 200000001 backbone points",
        "more than the 2000000",
        "use --samples 99 or fewer",
    ]);
    assert!(!env.path("b.svg").exists());
}

#[test]
fn a_mesh_too_large_to_write_is_refused() {
    let env = TestEnv::new();
    env.write("some.ron", arc_list(1_000));
    let args = [
        "ctr",
        "arcs",
        "some.ron",
        "--samples",
        "1000",
        "--mesh",
        "m.stl",
    ];
    env.run(&args).assert_input_error(&[
        "--mesh: 1000001 backbone points give a mesh of about 48000144 triangles",
        "more than the 5000000",
        "use --samples 104 or fewer",
    ]);
    assert!(!env.path("m.stl").exists());
    let out = env.run(&[
        "ctr",
        "arcs",
        "some.ron",
        "--samples",
        "104",
        "--mesh",
        "m.stl",
    ]);
    assert_eq!(out.status, 0, "{out:?}");
}
