//! The reader on small crates written for the test: which imports it sees (through
//! re-exports, `super`, macros, attributes, nested files and inline modules), which it must
//! not (doc links, own-module paths, `$crate`), and what it refuses.

#![allow(clippy::unwrap_used, clippy::panic, missing_docs)]

use std::path::PathBuf;

use module_graph::{Graph, GraphError};

/// Writes `files` (path, text) as a crate in a fresh directory named `name`.
fn write_crate(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("module-graph")
        .join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    for (path, text) in files {
        let file = dir.join(path);
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(file, text).unwrap();
    }
    dir
}

fn graph(name: &str, files: &[(&str, &str)]) -> Graph {
    let mut graphs = Graph::of_crate(&write_crate(name, files)).unwrap();
    assert_eq!(graphs.len(), 1);
    graphs.remove(0)
}

fn edges(graph: &Graph) -> Vec<(String, String)> {
    let mut edges: Vec<(String, String)> = graph
        .edges()
        .into_iter()
        .flat_map(|(from, to)| to.into_iter().map(move |t| (from.to_owned(), t.to_owned())))
        .collect();
    edges.sort();
    edges
}

fn pair(a: &str, b: &str) -> (String, String) {
    (a.to_owned(), b.to_owned())
}

#[test]
fn every_kind_of_path_is_an_import() {
    let g = graph(
        "kinds",
        &[
            (
                "src/lib.rs",
                "mod a; mod b; mod c; mod d; mod e; mod f; mod g;\n\
                 pub use crate::b::Bee; pub use self::c::{inner::Sea as See};\n",
            ),
            // a: a root re-export (b), a renamed one in a group (c), code paths (d), a
            // macro's tokens (e), a string attribute (f), a nested `use` group in a macro (g).
            (
                "src/a/mod.rs",
                "mod deep;\nuse crate::Bee;\nfn f() { let _ = crate::d::D; }\n\
                 #[cfg(test)] mod tests { use super::*; #[test] fn t() { assert!(crate::e::E); } }\n",
            ),
            (
                "src/a/deep.rs",
                "use super::super::See;\n#[serde(with = \"crate::f::with\")] struct S;\nm!(crate::{g::G});\n",
            ),
            ("src/b.rs", "pub struct Bee;\n"),
            ("src/c/mod.rs", "pub mod inner;\n"),
            ("src/c/inner.rs", "pub struct Sea;\n"),
            ("src/d.rs", "pub struct D;\n"),
            ("src/e.rs", "pub const E: bool = true;\n"),
            ("src/f.rs", "pub mod with {}\n"),
            ("src/g.rs", "pub struct G;\n"),
        ],
    );
    assert_eq!(
        edges(&g),
        [
            pair("a", "b"),
            pair("a", "c"),
            pair("a", "d"),
            pair("a", "e"),
            pair("a", "f"),
            pair("a", "g")
        ]
    );
    let line_of = |to: &str| {
        g.imports
            .iter()
            .find(|i| i.to == to)
            .map(|i| (i.file.clone(), i.line))
    };
    assert_eq!(line_of("c"), Some(("src/a/deep.rs".into(), 1)));
    assert_eq!(line_of("e"), Some(("src/a/mod.rs".into(), 4)));
    assert!(g.circles().is_empty());
}

#[test]
fn what_is_not_an_import() {
    let g = graph(
        "not",
        &[
            (
                "src/lib.rs",
                "mod a; mod b;\npub const ROOT: usize = 1;\npub use nalgebra::Vector3;\n",
            ),
            (
                "src/a.rs",
                "//! See [`crate::b::B`].\n/// Also [`crate::b`].\npub(in crate::a) struct A;\n\
                 mod x { use super::A; fn f() -> usize { crate::ROOT } }\n\
                 use crate::Vector3;\nmacro_rules! m { () => { $crate::b::B } }\nuse self::x as _;\n",
            ),
            (
                "src/b.rs",
                "pub struct B;\nfn f() { let _ = crate::b::B; let s = \"crate::a::A\"; }\n",
            ),
        ],
    );
    assert_eq!(edges(&g), []);
}

#[test]
fn a_circle_through_a_re_export_is_found_with_its_imports() {
    let g = graph(
        "circle",
        &[
            (
                "src/lib.rs",
                "mod error; mod solver; mod leaf;\npub use error::Error;\n",
            ),
            (
                "src/error.rs",
                "pub enum Error { Solver(crate::solver::Reason) }\n",
            ),
            (
                "src/solver.rs",
                "pub struct Reason;\nfn f() -> Result<(), crate::Error> { crate::leaf::go() }\n",
            ),
            (
                "src/leaf.rs",
                "pub fn go() -> Result<(), crate::Error> { Ok(()) }\n",
            ),
        ],
    );
    let circles = g.circles();
    assert_eq!(circles.len(), 1);
    assert_eq!(circles[0].modules, ["error", "leaf", "solver"]);
    let text = circles[0].to_string();
    assert!(
        text.contains("error -> solver: src/error.rs:1 `crate::solver::Reason`"),
        "{text}"
    );
    assert!(
        text.contains("leaf -> error: src/leaf.rs:1 `crate::Error`"),
        "{text}"
    );
    assert!(
        text.contains("solver -> leaf: src/solver.rs:2 `crate::leaf::go`"),
        "{text}"
    );
}

#[test]
fn a_binary_beside_a_library_is_its_own_crate() {
    let dir = write_crate(
        "bin",
        &[
            ("src/lib.rs", "mod a;\n"),
            ("src/a.rs", "pub struct A;\n"),
            ("src/main.rs", "mod x; mod y;\nfn main() {}\n"),
            ("src/x.rs", "use crate::y::Y; pub struct X;\n"),
            ("src/y.rs", "pub struct Y(crate::x::X);\n"),
        ],
    );
    let graphs = Graph::of_crate(&dir).unwrap();
    assert_eq!(graphs.len(), 2);
    assert!(graphs[0].circles().is_empty());
    assert_eq!(graphs[1].circles()[0].modules, ["x", "y"]);
}

#[test]
fn unresolvable_paths_are_errors() {
    let unresolved =
        |name: &str, files: &[(&str, &str)]| match Graph::of_crate(&write_crate(name, files)) {
            Err(GraphError::Unresolved { problem, .. }) => problem,
            other => panic!("{name}: expected Unresolved, got {other:?}"),
        };
    let nothing = unresolved(
        "nothing",
        &[
            ("src/lib.rs", "mod a;\n"),
            ("src/a.rs", "use crate::Missing;\n"),
        ],
    );
    assert!(nothing.contains("names nothing"), "{nothing}");
    let above = unresolved(
        "above",
        &[
            ("src/lib.rs", "mod a;\n"),
            ("src/a.rs", "use super::super::X;\n"),
        ],
    );
    assert!(above.contains("above the crate root"), "{above}");
    let path = unresolved(
        "path",
        &[
            ("src/lib.rs", "#[path = \"x.rs\"] mod a;\n"),
            ("src/x.rs", ""),
        ],
    );
    assert!(path.contains("#[path]"), "{path}");
    assert!(matches!(
        Graph::of_crate(&write_crate("missing", &[("src/lib.rs", "mod gone;\n")])),
        Err(GraphError::MissingModule { .. })
    ));
    assert!(matches!(
        Graph::of_crate(&write_crate(
            "bad",
            &[("src/lib.rs", "mod a;\n"), ("src/a.rs", "fn (\n")]
        )),
        Err(GraphError::Parse { .. })
    ));
}

#[test]
fn a_glob_re_export_is_followed_to_its_module() {
    let g = graph(
        "globs",
        &[
            (
                "src/lib.rs",
                "mod a; mod b; mod c;\npub use crate::b::*;\npub use c::*;\n",
            ),
            ("src/a.rs", "use crate::{Bee, Sea};\n"),
            ("src/b.rs", "pub struct Bee;\nstruct Private;\n"),
            ("src/c/mod.rs", "mod inner;\npub use inner::Sea;\n"),
            ("src/c/inner.rs", "pub struct Sea;\n"),
        ],
    );
    assert_eq!(edges(&g), [pair("a", "b"), pair("a", "c")]);
}

#[test]
fn a_glob_of_the_root_imports_every_re_exporting_module() {
    let g = graph(
        "root-glob",
        &[
            (
                "src/lib.rs",
                "mod a; mod b;\npub use b::B;\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n",
            ),
            ("src/a.rs", "pub struct A;\n"),
            ("src/b.rs", "pub struct B;\n"),
        ],
    );
    assert_eq!(edges(&g), [pair("tests", "a"), pair("tests", "b")]);
    assert_eq!(g.imports[0].line, 5);
}
