//! Writing a [`Figure`] as SVG: the figure's layout, each panel's frame (data to pixels,
//! with padding and equal aspect), axes with round ticks, the items and the legend. Long
//! series are drawn thinned (at most 5000 markers or 20000 line vertices each), with a
//! caption line saying so.

use svg::Document;
use svg::node::element::{
    Circle, Group, Image as SvgImage, Line, Polyline, Rectangle, Text as TextElement, Title,
};

use super::{Figure, Item, Panel, Shape};

const MARGIN_LEFT: f64 = 70.0;
const MARGIN_RIGHT: f64 = 20.0;
const MARGIN_TOP: f64 = 34.0;
const MARGIN_BOTTOM: f64 = 48.0;
const TITLE_HEIGHT: f64 = 36.0;
const CAPTION_LINE: f64 = 18.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

impl Figure {
    /// The SVG document as text.
    pub fn render(&self) -> String {
        let rows = self.panels.len().div_ceil(self.columns).max(1);
        let cell_w = MARGIN_LEFT + self.panel_width + MARGIN_RIGHT;
        let cell_h = MARGIN_TOP + self.panel_height + MARGIN_BOTTOM;
        let width = cell_w * self.columns.min(self.panels.len().max(1)) as f64;
        let height =
            TITLE_HEIGHT + cell_h * rows as f64 + CAPTION_LINE * self.caption.len() as f64 + 10.0;
        let mut doc = Document::new()
            .set("xmlns", "http://www.w3.org/2000/svg")
            .set("width", width)
            .set("height", height)
            .set("viewBox", (0.0, 0.0, width, height))
            .set("font-family", FONT)
            .add(
                Rectangle::new()
                    .set("width", "100%")
                    .set("height", "100%")
                    .set("fill", "white"),
            )
            .add(text(width / 2.0, 24.0, &self.title, 16.0, "middle").set("font-weight", "bold"));
        let mut thinned = false;
        for (i, panel) in self.panels.iter().enumerate() {
            let x0 = cell_w * (i % self.columns) as f64 + MARGIN_LEFT;
            let y0 = TITLE_HEIGHT + cell_h * (i / self.columns) as f64 + MARGIN_TOP;
            let (group, thin) = render_panel(panel, x0, y0, self.panel_width, self.panel_height);
            doc = doc.add(group);
            thinned |= thin;
        }
        let note = format!(
            "(series of more than {MAX_MARKERS} markers or {MAX_VERTICES} line vertices are \
             drawn thinned to every k-th point; the numbers above are of every point)"
        );
        let caption: Vec<&String> = self
            .caption
            .iter()
            .chain(thinned.then_some(&note))
            .collect();
        let height = height + if thinned { CAPTION_LINE } else { 0.0 };
        doc = doc
            .set("height", height)
            .set("viewBox", (0.0, 0.0, width, height));
        let caption_top = TITLE_HEIGHT + cell_h * rows as f64;
        for (k, line) in caption.into_iter().enumerate() {
            doc = doc.add(text(
                12.0,
                caption_top + CAPTION_LINE * (k as f64 + 0.5),
                line,
                12.0,
                "start",
            ));
        }
        doc.to_string()
    }
}

/// Maps data coordinates to pixels inside one panel.
struct Frame {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    lo: [f64; 2],
    hi: [f64; 2],
    y_down: bool,
}

impl Frame {
    fn new(panel: &Panel, x0: f64, y0: f64, w: f64, h: f64) -> Self {
        let (mut lo, mut hi) = panel.bounds().unwrap_or(([-1.0, -1.0], [1.0, 1.0]));
        for k in 0..2 {
            let span = hi[k] - lo[k];
            let pad = if span > 0.0 {
                0.06 * span
            } else {
                0.5 * lo[k].abs().max(1e-3)
            };
            lo[k] -= pad;
            hi[k] += pad;
        }
        if panel.equal_aspect {
            let scale = ((hi[0] - lo[0]) / w).max((hi[1] - lo[1]) / h);
            for (k, size) in [(0, w), (1, h)] {
                let centre = 0.5 * (lo[k] + hi[k]);
                lo[k] = centre - 0.5 * scale * size;
                hi[k] = centre + 0.5 * scale * size;
            }
        }
        Self {
            x0,
            y0,
            w,
            h,
            lo,
            hi,
            y_down: panel.y_down,
        }
    }

    fn px(&self, p: [f64; 2]) -> (f64, f64) {
        let fy = (p[1] - self.lo[1]) / (self.hi[1] - self.lo[1]) * self.h;
        (
            self.x0 + (p[0] - self.lo[0]) / (self.hi[0] - self.lo[0]) * self.w,
            if self.y_down {
                self.y0 + fy
            } else {
                self.y0 + self.h - fy
            },
        )
    }
}

/// Most markers drawn per series, and most vertices per polyline: beyond them a series is
/// drawn thinned to every k-th point (the last vertex of a line kept), so that a figure's
/// size is bounded whatever the number of points (a 400-px panel shows no more).
const MAX_MARKERS: usize = 5000;
const MAX_VERTICES: usize = 20000;

/// Every k-th of `points` (and the last), at most about `most` of them; whether any was
/// left out.
fn thin(points: &[[f64; 2]], most: usize) -> (Vec<[f64; 2]>, bool) {
    if points.len() <= most {
        return (points.to_vec(), false);
    }
    let stride = points.len().div_ceil(most);
    let mut kept: Vec<[f64; 2]> = points.iter().step_by(stride).copied().collect();
    if (points.len() - 1) % stride != 0 {
        kept.extend(points.last());
    }
    (kept, true)
}

/// The panel's SVG group, and whether a series was thinned.
fn render_panel(panel: &Panel, x0: f64, y0: f64, w: f64, h: f64) -> (Group, bool) {
    let frame = Frame::new(panel, x0, y0, w, h);
    let mut thinned = false;
    let mut group = Group::new()
        .add(
            Rectangle::new()
                .set("x", x0)
                .set("y", y0)
                .set("width", w)
                .set("height", h)
                .set("fill", "none")
                .set("stroke", "#444"),
        )
        .add(text(x0 + w / 2.0, y0 - 10.0, &panel.title, 13.0, "middle"))
        .add(text(
            x0 + w / 2.0,
            y0 + h + 38.0,
            &panel.x_label,
            12.0,
            "middle",
        ))
        .add(
            text(x0 - 52.0, y0 + h / 2.0, &panel.y_label, 12.0, "middle").set(
                "transform",
                format!("rotate(-90 {} {})", x0 - 52.0, y0 + h / 2.0),
            ),
        );
    for (axis, (lo, hi)) in [
        (0, (frame.lo[0], frame.hi[0])),
        (1, (frame.lo[1], frame.hi[1])),
    ] {
        if axis == 0 && panel.hide_x_ticks {
            continue;
        }
        let (positions, step) = ticks(lo, hi);
        for tick in positions {
            let (px, py) = if axis == 0 {
                frame.px([tick, frame.lo[1]])
            } else {
                frame.px([frame.lo[0], tick])
            };
            let label = tick_label(tick, step);
            group = if axis == 0 {
                group.add(grid_line(px, y0, px, y0 + h)).add(text(
                    px,
                    y0 + h + 16.0,
                    &label,
                    11.0,
                    "middle",
                ))
            } else {
                group.add(grid_line(x0, py, x0 + w, py)).add(text(
                    x0 - 6.0,
                    py + 4.0,
                    &label,
                    11.0,
                    "end",
                ))
            };
        }
    }
    let mut legend = Vec::new();
    for item in &panel.items {
        match item {
            Item::Polyline {
                points,
                stroke,
                label,
            } => {
                let (points, thin) = thin(points, MAX_VERTICES);
                thinned |= thin;
                let coords: Vec<String> = points
                    .iter()
                    .filter(|p| p[0].is_finite() && p[1].is_finite())
                    .map(|&p| {
                        let (x, y) = frame.px(p);
                        format!("{x:.2},{y:.2}")
                    })
                    .collect();
                let mut line = Polyline::new()
                    .set("points", coords.join(" "))
                    .set("fill", "none")
                    .set("stroke", stroke.colour)
                    .set("stroke-width", stroke.width)
                    .set("stroke-linejoin", "round");
                if stroke.dashed {
                    line = line.set("stroke-dasharray", "6 4");
                }
                group = group.add(line);
                if let Some(label) = label {
                    legend.push((stroke.colour, label.clone(), None));
                }
            }
            Item::Markers {
                points,
                shape,
                colour,
                size,
                label,
            } => {
                let (points, thin) = thin(points, MAX_MARKERS);
                thinned |= thin;
                for p in points {
                    let (x, y) = frame.px(p);
                    group = group.add(marker(x, y, *shape, colour, *size));
                }
                if let Some(label) = label {
                    legend.push((*colour, label.clone(), Some(*shape)));
                }
            }
            Item::Arrow { from, to, colour } => {
                let (x1, y1) = frame.px(*from);
                let (x2, y2) = frame.px(*to);
                let (dx, dy) = (x2 - x1, y2 - y1);
                let len = dx.hypot(dy).max(1e-9);
                let (ux, uy) = (dx / len, dy / len);
                let head = 8.0_f64.min(0.5 * len);
                group = group.add(line_px(x1, y1, x2, y2, colour, 2.0));
                for side in [-1.0, 1.0] {
                    let hx = x2 - head * ux + side * 0.5 * head * uy;
                    let hy = y2 - head * uy - side * 0.5 * head * ux;
                    group = group.add(line_px(x2, y2, hx, hy, colour, 2.0));
                }
            }
            Item::Label {
                at,
                text: content,
                colour,
            } => {
                let (x, y) = frame.px(*at);
                group =
                    group.add(text(x + 4.0, y - 4.0, content, 11.0, "start").set("fill", *colour));
            }
            Item::Image { href, lo, hi } => {
                let (xa, ya) = frame.px(*lo);
                let (xb, yb) = frame.px(*hi);
                group = group.add(
                    SvgImage::new()
                        .set("href", href.as_str())
                        .set("x", xa.min(xb))
                        .set("y", ya.min(yb))
                        .set("width", (xb - xa).abs())
                        .set("height", (yb - ya).abs())
                        .set("preserveAspectRatio", "none"),
                );
            }
        }
    }
    for (k, (colour, label, shape)) in legend.iter().enumerate() {
        let y = y0 + 14.0 + 15.0 * k as f64;
        group = match shape {
            None => group.add(line_px(x0 + 8.0, y - 4.0, x0 + 26.0, y - 4.0, colour, 3.0)),
            Some(shape) => group.add(marker(x0 + 17.0, y - 4.0, *shape, colour, 3.5)),
        }
        .add(text(x0 + 30.0, y, label, 11.0, "start"));
    }
    (group, thinned)
}

fn marker(x: f64, y: f64, shape: Shape, colour: &'static str, size: f64) -> Group {
    let group = Group::new();
    match shape {
        Shape::Dot => group.add(
            Circle::new()
                .set("cx", x)
                .set("cy", y)
                .set("r", size)
                .set("fill", colour),
        ),
        Shape::Ring => group.add(
            Circle::new()
                .set("cx", x)
                .set("cy", y)
                .set("r", size + 1.0)
                .set("fill", "none")
                .set("stroke", colour)
                .set("stroke-width", 1.5),
        ),
        Shape::Cross => group
            .add(line_px(x - size, y - size, x + size, y + size, colour, 2.0))
            .add(line_px(x - size, y + size, x + size, y - size, colour, 2.0)),
    }
}

fn line_px(x1: f64, y1: f64, x2: f64, y2: f64, colour: &str, width: f64) -> Line {
    Line::new()
        .set("x1", x1)
        .set("y1", y1)
        .set("x2", x2)
        .set("y2", y2)
        .set("stroke", colour)
        .set("stroke-width", width)
}

fn grid_line(x1: f64, y1: f64, x2: f64, y2: f64) -> Line {
    line_px(x1, y1, x2, y2, "#e3e3e3", 1.0)
}

fn text(x: f64, y: f64, content: &str, size: f64, anchor: &str) -> TextElement {
    TextElement::new(content)
        .set("x", x)
        .set("y", y)
        .set("font-size", size)
        .set("text-anchor", anchor)
        .add(Title::new(content))
}

/// Round tick positions covering [lo, hi], about five of them.
fn ticks(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return (Vec::new(), 1.0);
    }
    let raw = span / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    ((first..=last).map(|k| k as f64 * step).collect(), step)
}

/// A tick label with just the decimals that the tick step needs (10, 20 / 2.5, 5.0 / 0.05).
fn tick_label(value: f64, step: f64) -> String {
    let decimals = (0..=12)
        .find(|&d| {
            let scaled = step * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(12) as usize;
    let label = format!("{value:.decimals$}");
    if label.starts_with('-') && label.trim_start_matches(['-', '0', '.']).is_empty() {
        label[1..].to_owned()
    } else {
        label
    }
}
