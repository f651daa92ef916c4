//! A crate root read: its top-level modules with every file of their subtrees, and what
//! each name at the root stands for (a top-level module it is re-exported from, or
//! something else: an item of the root itself or of another crate).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use syn::{Item, UseTree};

use crate::GraphError;
use crate::visit::{self, FoundPath};

/// The items of one module held in one file (a file module, or an inline module of the
/// root file).
pub(crate) struct ModuleFile {
    /// The file, relative to the crate directory.
    pub(crate) relative: PathBuf,
    /// The module path of these items (`["x", "y"]` for `crate::x::y`).
    pub(crate) module_path: Vec<String>,
    /// The items.
    pub(crate) syntax: Vec<Item>,
}

/// A top-level module and every file of its subtree.
pub(crate) struct Module {
    pub(crate) name: String,
    pub(crate) files: Vec<ModuleFile>,
}

/// What a name at the crate root stands for.
#[derive(Debug, Clone, PartialEq, Eq)]
enum RootName {
    /// Re-exported from (or defined in, for `#[macro_export]` macros) this top-level module.
    Module(String),
    /// An item of the root itself or of another crate: no edge.
    Elsewhere,
}

/// One crate root (`lib.rs` or `main.rs`), read.
pub(crate) struct CrateRoot {
    pub(crate) relative: PathBuf,
    pub(crate) modules: BTreeMap<String, Module>,
    names: BTreeMap<String, RootName>,
}

impl CrateRoot {
    /// Reads `src/<root>` of `crate_dir` and every module file it declares.
    pub(crate) fn read(crate_dir: &Path, root: &str) -> Result<Self, GraphError> {
        let relative = Path::new("src").join(root);
        let items = parse(crate_dir, &relative)?;
        let mut modules = BTreeMap::new();
        let mut names = BTreeMap::new();
        let mut root_uses = Vec::new();
        for item in &items {
            match item {
                Item::Mod(m) => {
                    let name = m.ident.to_string();
                    let mut files = Vec::new();
                    load_module(
                        crate_dir,
                        &relative,
                        &Path::new("src").join(&name),
                        vec![name.clone()],
                        m,
                        &mut files,
                    )?;
                    names.insert(name.clone(), RootName::Module(name.clone()));
                    modules.insert(name.clone(), Module { name, files });
                }
                Item::Use(u) => root_uses.push(&u.tree),
                other => {
                    if let Some(name) = item_name(other) {
                        names.insert(name, RootName::Elsewhere);
                    }
                }
            }
        }
        let module_names: Vec<String> = modules.keys().cloned().collect();
        let mut globs = Vec::new();
        for tree in root_uses {
            root_use(tree, &[], &module_names, &relative, &mut names, &mut globs)?;
        }
        // A glob brings in the names the module's own file makes visible (explicit names
        // at the root shadow it).
        for module in &globs {
            let mut visited = Vec::new();
            let path = [module.clone()];
            for name in visible_names(&modules[module].files, &path, &mut visited) {
                names
                    .entry(name)
                    .or_insert_with(|| RootName::Module(module.clone()));
            }
        }
        for module in modules.values() {
            for file in &module.files {
                for name in visit::exported_macros(&file.syntax) {
                    names.insert(name, RootName::Module(module.name.clone()));
                }
            }
        }
        Ok(Self {
            relative,
            modules,
            names,
        })
    }

    /// The top-level modules `found` (named in `file`) resolves into: none for a path into
    /// the root itself or another crate, one for a path into a module, and for a glob of
    /// the crate root every module the root re-exports from.
    pub(crate) fn targets(
        &self,
        found: &FoundPath,
        file: &ModuleFile,
    ) -> Result<Vec<String>, GraphError> {
        let Some(first) = found.absolute.first() else {
            let mut all: Vec<String> = self
                .names
                .values()
                .filter_map(|n| match n {
                    RootName::Module(m) => Some(m.clone()),
                    RootName::Elsewhere => None,
                })
                .collect();
            all.sort();
            all.dedup();
            return Ok(all);
        };
        match self.names.get(first) {
            Some(RootName::Module(module)) => Ok(vec![module.clone()]),
            Some(RootName::Elsewhere) => Ok(Vec::new()),
            None => Err(GraphError::Unresolved {
                file: file.relative.clone(),
                line: found.line,
                path: found.text.clone(),
                problem: "names nothing at the crate root",
            }),
        }
    }
}

/// Parses one file.
fn parse(crate_dir: &Path, relative: &Path) -> Result<Vec<Item>, GraphError> {
    let path = crate_dir.join(relative);
    let text = std::fs::read_to_string(&path).map_err(|source| GraphError::Read {
        file: relative.to_owned(),
        source,
    })?;
    syn::parse_file(&text)
        .map(|file| file.items)
        .map_err(|err| GraphError::Parse {
            file: relative.to_owned(),
            line: err.span().start().line,
            message: err.to_string(),
        })
}

/// Collects the files of module `m` (declared in `declared_in`) at `module_path`, whose
/// child modules live in `dir`.
fn load_module(
    crate_dir: &Path,
    declared_in: &Path,
    dir: &Path,
    module_path: Vec<String>,
    m: &syn::ItemMod,
    files: &mut Vec<ModuleFile>,
) -> Result<(), GraphError> {
    let line = m.ident.span().start().line;
    if m.attrs.iter().any(|a| a.path().is_ident("path")) {
        return Err(GraphError::Unresolved {
            file: declared_in.to_owned(),
            line,
            path: m.ident.to_string(),
            problem: "a #[path] attribute: the reader follows the default layout only",
        });
    }
    let (relative, items, child_dir) = match &m.content {
        // An inline module: its items are in the declaring file; its children beside it.
        Some((_, items)) => (declared_in.to_owned(), items.clone(), dir.to_owned()),
        None => {
            let flat = dir.with_extension("rs");
            let nested = dir.join("mod.rs");
            if crate_dir.join(&flat).is_file() {
                (flat.clone(), parse(crate_dir, &flat)?, dir.to_owned())
            } else if crate_dir.join(&nested).is_file() {
                (nested.clone(), parse(crate_dir, &nested)?, dir.to_owned())
            } else {
                return Err(GraphError::MissingModule {
                    file: declared_in.to_owned(),
                    line,
                    module: module_path.join("::"),
                    expected: flat,
                });
            }
        }
    };
    let mut children = Vec::new();
    collect_children(
        crate_dir,
        &relative,
        &child_dir,
        &module_path,
        &items,
        &mut children,
    )?;
    files.push(ModuleFile {
        relative,
        module_path,
        syntax: items,
    });
    files.append(&mut children);
    Ok(())
}

/// Loads the file modules declared among `items` (inline modules are visited with the
/// file that holds them).
fn collect_children(
    crate_dir: &Path,
    file: &Path,
    dir: &Path,
    module_path: &[String],
    items: &[Item],
    files: &mut Vec<ModuleFile>,
) -> Result<(), GraphError> {
    for item in items {
        let Item::Mod(child) = item else { continue };
        let name = child.ident.to_string();
        let mut path = module_path.to_vec();
        path.push(name.clone());
        match &child.content {
            None => load_module(crate_dir, file, &dir.join(&name), path, child, files)?,
            Some((_, inner)) => {
                collect_children(crate_dir, file, &dir.join(&name), &path, inner, files)?;
            }
        }
    }
    Ok(())
}

/// Records the names one `use` tree of the root brings in.
fn root_use(
    tree: &UseTree,
    prefix: &[String],
    modules: &[String],
    file: &Path,
    names: &mut BTreeMap<String, RootName>,
    globs: &mut Vec<String>,
) -> Result<(), GraphError> {
    // The module a path from the root lands in: after `crate`/`self`, or bare.
    let source = |prefix: &[String]| -> Option<String> {
        let rest = match prefix.first().map(String::as_str) {
            Some("crate" | "self") => &prefix[1..],
            _ => prefix,
        };
        rest.first().filter(|m| modules.contains(m)).cloned()
    };
    match tree {
        UseTree::Path(p) => {
            let mut prefix = prefix.to_vec();
            prefix.push(p.ident.to_string());
            root_use(&p.tree, &prefix, modules, file, names, globs)?;
        }
        UseTree::Name(n) => {
            let mut full = prefix.to_vec();
            full.push(n.ident.to_string());
            insert(names, n.ident.to_string(), source(&full));
        }
        UseTree::Rename(r) => {
            let mut full = prefix.to_vec();
            full.push(r.ident.to_string());
            insert(names, r.rename.to_string(), source(&full));
        }
        UseTree::Glob(g) => match source(prefix) {
            Some(module) => globs.push(module),
            None if prefix.is_empty() || prefix == ["crate"] || prefix == ["self"] => {
                return Err(GraphError::Unresolved {
                    file: file.to_owned(),
                    line: g.star_token.span.start().line,
                    path: "crate::*".to_owned(),
                    problem: "a glob of the crate root into itself",
                });
            }
            None => {}
        },
        UseTree::Group(g) => {
            for tree in &g.items {
                root_use(tree, prefix, modules, file, names, globs)?;
            }
        }
    }
    Ok(())
}

fn insert(names: &mut BTreeMap<String, RootName>, name: String, module: Option<String>) {
    if name == "self" || name == "_" {
        return;
    }
    names.insert(name, module.map_or(RootName::Elsewhere, RootName::Module));
}

/// The name an item defines at the root, if any.
fn item_name(item: &Item) -> Option<String> {
    let ident = match item {
        Item::Const(i) => &i.ident,
        Item::Enum(i) => &i.ident,
        Item::ExternCrate(i) => i.rename.as_ref().map_or(&i.ident, |(_, r)| r),
        Item::Fn(i) => &i.sig.ident,
        Item::Macro(i) => i.ident.as_ref()?,
        Item::Static(i) => &i.ident,
        Item::Struct(i) => &i.ident,
        Item::Trait(i) => &i.ident,
        Item::TraitAlias(i) => &i.ident,
        Item::Type(i) => &i.ident,
        Item::Union(i) => &i.ident,
        _ => return None,
    };
    Some(ident.to_string())
}

/// The names module `path` makes visible to a glob import: its items with a `pub`
/// visibility of any kind, the leaves of its `pub use` trees, and what its own `pub use`
/// globs of its submodules bring in (`files` are the files of its top-level module).
fn visible_names(
    files: &[ModuleFile],
    path: &[String],
    visited: &mut Vec<Vec<String>>,
) -> Vec<String> {
    fn leaves(
        tree: &UseTree,
        prefix: &mut Vec<String>,
        out: &mut Vec<String>,
        globs: &mut Vec<Vec<String>>,
    ) {
        match tree {
            UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                leaves(&p.tree, prefix, out, globs);
                prefix.pop();
            }
            UseTree::Name(n) => out.push(n.ident.to_string()),
            UseTree::Rename(r) => out.push(r.rename.to_string()),
            UseTree::Glob(_) => globs.push(prefix.clone()),
            UseTree::Group(g) => g.items.iter().for_each(|t| leaves(t, prefix, out, globs)),
        }
    }
    if visited.iter().any(|v| v == path) {
        return Vec::new();
    }
    visited.push(path.to_vec());
    let visible = |vis: &syn::Visibility| !matches!(vis, syn::Visibility::Inherited);
    let mut names = Vec::new();
    let mut globs = Vec::new();
    for file in files.iter().filter(|f| f.module_path == path) {
        for item in &file.syntax {
            let vis = match item {
                Item::Const(i) => &i.vis,
                Item::Enum(i) => &i.vis,
                Item::Fn(i) => &i.vis,
                Item::Mod(i) => &i.vis,
                Item::Static(i) => &i.vis,
                Item::Struct(i) => &i.vis,
                Item::Trait(i) => &i.vis,
                Item::TraitAlias(i) => &i.vis,
                Item::Type(i) => &i.vis,
                Item::Union(i) => &i.vis,
                Item::Use(u) => {
                    if visible(&u.vis) {
                        leaves(&u.tree, &mut Vec::new(), &mut names, &mut globs);
                    }
                    continue;
                }
                _ => continue,
            };
            if visible(vis) {
                names.extend(item_name(item).or_else(|| match item {
                    Item::Mod(m) => Some(m.ident.to_string()),
                    _ => None,
                }));
            }
        }
    }
    for glob in globs {
        // Only globs of the module's own submodules (`x::*`, `self::x::*`) stay inside it.
        let rest = match glob.first().map(String::as_str) {
            Some("self") => &glob[1..],
            Some("crate" | "super") | None => continue,
            Some(_) => &glob[..],
        };
        let mut sub = path.to_vec();
        sub.extend_from_slice(rest);
        names.extend(visible_names(files, &sub, visited));
    }
    names
}
