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

/// The page showing `glb` under `title`.
pub fn page(title: &str, glb: &[u8]) -> String {
    // The script last, so that nothing in it is taken for a placeholder.
    TEMPLATE
        .replace("{{TITLE}}", &escape(title))
        .replace("{{GLB}}", &STANDARD.encode(glb))
        .replace("{{VIEWER}}", VIEWER)
}
