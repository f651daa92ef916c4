//! The import graph of a crate's top-level modules, and the circles in it.
//!
//! A top-level module (`src/x.rs` or `src/x/mod.rs`, declared in `lib.rs` or `main.rs`)
//! stands for its whole subtree. Module `x` imports module `y` when a file of `x` names a
//! path that resolves into `y`: `use crate::y::…`, `crate::y::f()`, `super::y` from the top
//! of `x`, the same paths inside macro invocations and in string-valued attributes
//! (`#[serde(with = "crate::y::…")]`), or a name the crate root re-exports from `y`
//! (`crate::Name` with `pub use crate::y::…::Name` in `lib.rs`). Doc-comment links are not
//! imports. A circle is a strongly connected component of two or more modules.
//!
//! A glob of the crate root (`use super::*` at the top of a module) imports every module
//! the root re-exports from. Whatever the reader cannot resolve is an error rather than a
//! skipped import: a path through `crate` that names nothing at the root, a `#[path]`
//! attribute, a `super` above the root.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("module-graph-doc-{}", std::process::id()));
//! std::fs::create_dir_all(dir.join("src")).unwrap();
//! std::fs::write(dir.join("src/lib.rs"), "mod a;\nmod b;\npub use crate::b::B;\n").unwrap();
//! std::fs::write(dir.join("src/a.rs"), "pub struct A(crate::B);\n").unwrap();
//! std::fs::write(dir.join("src/b.rs"), "pub struct B;\nfn f(_: super::a::A) {}\n").unwrap();
//! let graphs = module_graph::Graph::of_crate(&dir).unwrap();
//! let circles = graphs[0].circles();
//! assert_eq!(circles.len(), 1);
//! assert_eq!(circles[0].modules, ["a", "b"]);
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

mod circles;
mod error;
mod resolve;
mod visit;

pub use circles::Circle;
pub use error::GraphError;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One import of a top-level module by another.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Import {
    /// The importing top-level module.
    pub from: String,
    /// The imported top-level module.
    pub to: String,
    /// The file that names the path, relative to the crate directory.
    pub file: PathBuf,
    /// Its 1-based line.
    pub line: usize,
    /// The path as written (`crate::y::Z`).
    pub path: String,
}

/// The top-level modules of one crate root and every import between two of them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Graph {
    /// The crate directory (holding `src/`).
    pub crate_dir: PathBuf,
    /// The crate root, relative to the crate directory (`src/lib.rs` or `src/main.rs`).
    pub root: PathBuf,
    /// The top-level modules, by name.
    pub modules: BTreeSet<String>,
    /// Every import between two different top-level modules, in file order.
    pub imports: Vec<Import>,
}

impl Graph {
    /// The graph of each crate root in `crate_dir` (`src/lib.rs`, then `src/main.rs`: a
    /// binary beside a library is a crate of its own), reading every module file the root
    /// declares.
    pub fn of_crate(crate_dir: &Path) -> Result<Vec<Self>, GraphError> {
        let roots: Vec<&str> = ["lib.rs", "main.rs"]
            .into_iter()
            .filter(|root| crate_dir.join("src").join(root).is_file())
            .collect();
        if roots.is_empty() {
            return Err(GraphError::NoRoot {
                dir: crate_dir.to_owned(),
            });
        }
        roots
            .into_iter()
            .map(|root| Self::of_root(crate_dir, root))
            .collect()
    }

    /// The graph of the crate root `src/<root>` of `crate_dir`.
    pub fn of_root(crate_dir: &Path, root: &str) -> Result<Self, GraphError> {
        let crate_root = resolve::CrateRoot::read(crate_dir, root)?;
        let mut imports = Vec::new();
        for module in crate_root.modules.values() {
            for file in &module.files {
                for found in visit::paths_in(&file.syntax, &file.module_path, &file.relative)? {
                    for target in crate_root.targets(&found, file)? {
                        if target != module.name {
                            imports.push(Import {
                                from: module.name.clone(),
                                to: target,
                                file: file.relative.clone(),
                                line: found.line,
                                path: found.text.clone(),
                            });
                        }
                    }
                }
            }
        }
        Ok(Self {
            crate_dir: crate_dir.to_owned(),
            root: crate_root.relative,
            modules: crate_root.modules.keys().cloned().collect(),
            imports,
        })
    }

    /// The modules each module imports.
    pub fn edges(&self) -> BTreeMap<&str, BTreeSet<&str>> {
        let mut edges: BTreeMap<&str, BTreeSet<&str>> = self
            .modules
            .iter()
            .map(|m| (m.as_str(), BTreeSet::new()))
            .collect();
        for import in &self.imports {
            edges
                .entry(import.from.as_str())
                .or_default()
                .insert(import.to.as_str());
        }
        edges
    }

    /// Every circle: each strongly connected component of two or more modules, with one
    /// import for every edge inside it.
    pub fn circles(&self) -> Vec<Circle> {
        circles::find(self)
    }
}
