//! The HTML viewer: one self-contained page (no network, opens from `file://`) with a GLB
//! embedded as base64 and a small WebGL viewer (`viewer/viewer.js`, plain WebGL 2, no
//! third-party code): it draws triangles, lines and points in their materials' colours
//! with a headlight, orbits (left drag), pans (right or shift drag) and zooms (wheel),
//! plays the first animation with a play/pause button and a time slider (TRS samplers,
//! linear, spherical-linear or step), and lists the named nodes.

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD;

/// The page's template: `{{TITLE}}`, `{{VIEWER}}` and `{{GLB}}` are replaced.
const TEMPLATE: &str = include_str!("../viewer/viewer.html");

/// The viewer's script.
const VIEWER: &str = include_str!("../viewer/viewer.js");

/// Escapes text for HTML.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The page showing `glb` under `title`: the template copied once, each placeholder
/// replaced by its value as it is reached (the values are not searched again).
pub fn page(title: &str, glb: &[u8]) -> String {
    let title = escape(title);
    let glb = STANDARD.encode(glb);
    let mut page = String::with_capacity(TEMPLATE.len() + title.len() + glb.len() + VIEWER.len());
    let mut rest = TEMPLATE;
    while let Some(at) = rest.find("{{") {
        page.push_str(&rest[..at]);
        let tail = &rest[at..];
        let (value, length) = [
            ("{{TITLE}}", title.as_str()),
            ("{{GLB}}", glb.as_str()),
            ("{{VIEWER}}", VIEWER),
        ]
        .into_iter()
        .find(|(key, _)| tail.starts_with(key))
        .map_or(("{{", 2), |(key, value)| (value, key.len()));
        page.push_str(value);
        rest = &tail[length..];
    }
    page.push_str(rest);
    page
}
