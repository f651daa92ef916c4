//! Circles of a module graph: its strongly connected components of two or more modules
//! (Tarjan's algorithm), each with one import for every edge inside it.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::PathBuf;

use crate::{Graph, Import};

/// Modules that import each other, directly or through one another.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Circle {
    /// The crate directory.
    pub crate_dir: PathBuf,
    /// The crate root the modules belong to (`src/lib.rs` or `src/main.rs`).
    pub root: PathBuf,
    /// The modules, sorted.
    pub modules: Vec<String>,
    /// The first import of each edge between two of them, sorted by edge.
    pub imports: Vec<Import>,
}

impl fmt::Display for Circle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} ({}): {} top-level modules import each other: {}",
            self.crate_dir.display(),
            self.root.display(),
            self.modules.len(),
            self.modules.join(", ")
        )?;
        for import in &self.imports {
            writeln!(
                f,
                "  {} -> {}: {}:{} `{}`",
                import.from,
                import.to,
                import.file.display(),
                import.line,
                import.path
            )?;
        }
        Ok(())
    }
}

/// The circles of `graph`, ordered by their first module.
pub(crate) fn find(graph: &Graph) -> Vec<Circle> {
    let edges = graph.edges();
    let mut tarjan = Tarjan {
        edges: &edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        components: Vec::new(),
    };
    for module in edges.keys() {
        if !tarjan.index.contains_key(module) {
            tarjan.connect(module);
        }
    }
    let mut circles: Vec<Circle> = tarjan
        .components
        .into_iter()
        .filter(|c| c.len() > 1)
        .map(|component| {
            let members: BTreeSet<&str> = component.iter().copied().collect();
            let mut first: BTreeMap<(&str, &str), &Import> = BTreeMap::new();
            for import in &graph.imports {
                if members.contains(import.from.as_str()) && members.contains(import.to.as_str()) {
                    first
                        .entry((import.from.as_str(), import.to.as_str()))
                        .or_insert(import);
                }
            }
            Circle {
                crate_dir: graph.crate_dir.clone(),
                root: graph.root.clone(),
                modules: members.iter().map(|m| (*m).to_owned()).collect(),
                imports: first.into_values().cloned().collect(),
            }
        })
        .collect();
    circles.sort_by(|a, b| a.modules.cmp(&b.modules));
    circles
}

struct Tarjan<'a> {
    edges: &'a BTreeMap<&'a str, BTreeSet<&'a str>>,
    index: BTreeMap<&'a str, usize>,
    low: BTreeMap<&'a str, usize>,
    stack: Vec<&'a str>,
    on_stack: BTreeSet<&'a str>,
    components: Vec<Vec<&'a str>>,
}

impl<'a> Tarjan<'a> {
    /// Tarjan's recursive step from `v` (the recursion is as deep as the longest import
    /// chain, at most the number of top-level modules).
    fn connect(&mut self, v: &'a str) {
        let n = self.index.len();
        self.index.insert(v, n);
        self.low.insert(v, n);
        self.stack.push(v);
        self.on_stack.insert(v);
        for &w in self.edges.get(v).into_iter().flatten() {
            if !self.index.contains_key(w) {
                self.connect(w);
                let low = self.low[v].min(self.low[w]);
                self.low.insert(v, low);
            } else if self.on_stack.contains(w) {
                let low = self.low[v].min(self.index[w]);
                self.low.insert(v, low);
            }
        }
        if self.low[v] == self.index[v] {
            let mut component = Vec::new();
            while let Some(w) = self.stack.pop() {
                self.on_stack.remove(w);
                component.push(w);
                if w == v {
                    break;
                }
            }
            self.components.push(component);
        }
    }
}
