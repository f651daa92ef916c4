//! The paths one file names into its crate: `use` trees, paths in code and types, and
//! paths inside macro invocations and string-valued attributes, each made absolute (from
//! the crate root) by resolving `crate`, `self` and `super` against the module it is
//! written in. Doc comments and `pub(in …)` visibilities are not imports.

use std::path::Path;

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};
use syn::visit::{self, Visit};
use syn::{Item, UseTree};

use crate::GraphError;

/// One path into the crate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct FoundPath {
    /// Its segments from the crate root (empty for a glob of the root).
    pub(crate) absolute: Vec<String>,
    /// The 1-based line it is written on.
    pub(crate) line: usize,
    /// The path as written.
    pub(crate) text: String,
}

/// Every path `items` (of module `module_path`, in `file`) name through `crate`, `self` or
/// `super`.
pub(crate) fn paths_in(
    items: &[Item],
    module_path: &[String],
    file: &Path,
) -> Result<Vec<FoundPath>, GraphError> {
    let mut collector = Collector {
        file,
        module: module_path.to_vec(),
        found: Vec::new(),
        error: None,
    };
    for item in items {
        collector.visit_item(item);
    }
    match collector.error {
        Some(err) => Err(err),
        None => Ok(collector.found),
    }
}

/// The `#[macro_export]` macros defined among `items`: they live at the crate root.
pub(crate) fn exported_macros(items: &[Item]) -> Vec<String> {
    let mut names = Vec::new();
    for item in items {
        match item {
            Item::Macro(m) if m.attrs.iter().any(|a| a.path().is_ident("macro_export")) => {
                names.extend(m.ident.as_ref().map(ToString::to_string));
            }
            Item::Mod(m) => {
                if let Some((_, inner)) = &m.content {
                    names.extend(exported_macros(inner));
                }
            }
            _ => {}
        }
    }
    names
}

struct Collector<'a> {
    file: &'a Path,
    /// The module the visitor is in (inline modules included).
    module: Vec<String>,
    found: Vec<FoundPath>,
    error: Option<GraphError>,
}

impl Collector<'_> {
    /// Records `segments` (as written) if it starts at `crate`, `self` or `super`.
    fn record(&mut self, segments: &[String], glob: bool, line: usize) {
        let mut text = segments.join("::");
        if glob {
            text.push_str("::*");
        }
        let absolute = match segments.first().map(String::as_str) {
            Some("crate") => segments[1..].to_vec(),
            // `self` alone is a receiver or `use x::{self}`; only `self::…` is a path here.
            Some("self") if segments.len() > 1 || glob => {
                let mut path = self.module.clone();
                path.extend_from_slice(&segments[1..]);
                path
            }
            Some("super") => {
                let up = segments.iter().take_while(|s| *s == "super").count();
                let Some(kept) = self.module.len().checked_sub(up) else {
                    self.error.get_or_insert(GraphError::Unresolved {
                        file: self.file.to_owned(),
                        line,
                        path: text,
                        problem: "`super` above the crate root",
                    });
                    return;
                };
                let mut path = self.module[..kept].to_vec();
                path.extend_from_slice(&segments[up..]);
                path
            }
            _ => return,
        };
        if absolute.is_empty() && !glob {
            return; // the crate root itself (`use super::{self}` at the top)
        }
        self.found.push(FoundPath {
            absolute,
            line,
            text,
        });
    }

    /// Records every leaf of a `use` tree below `prefix`.
    fn use_tree(&mut self, tree: &UseTree, prefix: &mut Vec<String>) {
        match tree {
            UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                self.use_tree(&p.tree, prefix);
                prefix.pop();
            }
            UseTree::Name(n) => {
                let line = n.ident.span().start().line;
                if n.ident == "self" {
                    self.record(prefix, false, line);
                } else {
                    prefix.push(n.ident.to_string());
                    self.record(prefix, false, line);
                    prefix.pop();
                }
            }
            UseTree::Rename(r) => {
                prefix.push(r.ident.to_string());
                self.record(prefix, false, r.ident.span().start().line);
                prefix.pop();
            }
            UseTree::Glob(g) => self.record(prefix, true, g.star_token.span.start().line),
            UseTree::Group(g) => {
                for tree in &g.items {
                    self.use_tree(tree, prefix);
                }
            }
        }
    }

    /// Records the paths in raw tokens (a macro's input, an attribute's arguments): each
    /// `crate`/`self`/`super` followed by `::` (not `$crate`), and with `strings` each
    /// string literal that is such a path.
    fn tokens(&mut self, stream: TokenStream, strings: bool) {
        let trees: Vec<TokenTree> = stream.into_iter().collect();
        let mut i = 0;
        while i < trees.len() {
            match &trees[i] {
                TokenTree::Group(g) => self.tokens(g.stream(), strings),
                TokenTree::Literal(lit) if strings => {
                    let value = syn::parse_str::<syn::LitStr>(&lit.to_string())
                        .map(|s| s.value())
                        .ok();
                    if let Some(path) = value.and_then(|v| syn::parse_str::<syn::Path>(&v).ok()) {
                        let segments: Vec<String> =
                            path.segments.iter().map(|s| s.ident.to_string()).collect();
                        self.record(&segments, false, lit.span().start().line);
                    }
                }
                TokenTree::Ident(ident)
                    if (ident == "crate" || ident == "self" || ident == "super")
                        && !matches!(i.checked_sub(1).map(|j| &trees[j]),
                            Some(TokenTree::Punct(p)) if p.as_char() == '$') =>
                {
                    let line = ident.span().start().line;
                    let mut segments = vec![ident.to_string()];
                    let mut j = i + 1;
                    while is_path_separator(&trees[j.min(trees.len())..]) {
                        match trees.get(j + 2) {
                            Some(TokenTree::Ident(next)) => {
                                segments.push(next.to_string());
                                j += 3;
                            }
                            Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => {
                                // `crate::{a, b::c}`: a use tree's group.
                                let text = format!("{}::{}", segments.join("::"), g);
                                if let Ok(tree) = syn::parse_str::<UseTree>(&text) {
                                    self.use_tree(&tree, &mut Vec::new());
                                }
                                segments.clear();
                                j += 3;
                                break;
                            }
                            _ => break,
                        }
                    }
                    if segments.len() > 1 {
                        self.record(&segments, false, line);
                    }
                    i = j;
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
    }
}

/// Whether `trees` starts with `::`.
fn is_path_separator(trees: &[TokenTree]) -> bool {
    matches!(trees, [TokenTree::Punct(a), TokenTree::Punct(b), ..]
        if a.as_char() == ':' && a.spacing() == Spacing::Joint && b.as_char() == ':')
}

impl<'ast> Visit<'ast> for Collector<'_> {
    fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
        for attr in &m.attrs {
            self.visit_attribute(attr);
        }
        if let Some((_, items)) = &m.content {
            self.module.push(m.ident.to_string());
            for item in items {
                self.visit_item(item);
            }
            self.module.pop();
        }
    }

    fn visit_item_use(&mut self, u: &'ast syn::ItemUse) {
        for attr in &u.attrs {
            self.visit_attribute(attr);
        }
        self.use_tree(&u.tree, &mut Vec::new());
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        if path.leading_colon.is_none() {
            let segments: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
            let line = path
                .segments
                .first()
                .map_or(0, |s| s.ident.span().start().line);
            self.record(&segments, false, line);
        }
        visit::visit_path(self, path);
    }

    fn visit_vis_restricted(&mut self, _: &'ast syn::VisRestricted) {}

    fn visit_attribute(&mut self, attr: &'ast syn::Attribute) {
        if attr.path().is_ident("doc") {
            return;
        }
        if let syn::Meta::List(list) = &attr.meta {
            self.tokens(list.tokens.clone(), true);
        } else if let syn::Meta::NameValue(nv) = &attr.meta {
            visit::visit_expr(self, &nv.value);
            if let syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
                && let Ok(path) = syn::parse_str::<syn::Path>(&s.value())
            {
                let segments: Vec<String> =
                    path.segments.iter().map(|s| s.ident.to_string()).collect();
                self.record(&segments, false, s.span().start().line);
            }
        }
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        self.visit_path(&mac.path);
        self.tokens(mac.tokens.clone(), false);
    }
}
