//! A small SVG plotting layer shared by every command that writes `--svg`: a [`Figure`]
//! is a title, a grid of [`Panel`]s (2-D axes with ticks and labels, optionally at equal
//! aspect) and a caption. Panels hold polylines, markers, arrows and labels in data units;
//! [`Figure::render`] writes the SVG (`render.rs`: layout, axes, ticks and the items).

mod render;

/// Colours of a categorical palette (Okabe–Ito, readable by colour-blind readers).
pub const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000",
];

/// The colour of series `i` of the palette.
pub fn colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// How a polyline is stroked.
#[derive(Debug, Clone, Copy)]
pub struct Stroke {
    /// The colour (any SVG colour).
    pub colour: &'static str,
    /// The width in pixels.
    pub width: f64,
    /// Whether the line is dashed.
    pub dashed: bool,
}

impl Stroke {
    /// A solid line of `width` pixels.
    pub fn solid(colour: &'static str, width: f64) -> Self {
        Self {
            colour,
            width,
            dashed: false,
        }
    }

    /// A dashed line of `width` pixels.
    pub fn dashed(colour: &'static str, width: f64) -> Self {
        Self {
            colour,
            width,
            dashed: true,
        }
    }
}

/// The shape drawn at a marker point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A filled disc.
    Dot,
    /// An open ring.
    Ring,
    /// A diagonal cross.
    Cross,
}

/// One thing drawn in a panel, in data coordinates.
#[derive(Debug, Clone)]
pub enum Item {
    /// A connected line through the points.
    Polyline {
        /// The vertices.
        points: Vec<[f64; 2]>,
        /// How it is stroked.
        stroke: Stroke,
        /// Its legend entry, if any.
        label: Option<String>,
    },
    /// A marker at every point.
    Markers {
        /// Where the markers are.
        points: Vec<[f64; 2]>,
        /// Their shape.
        shape: Shape,
        /// Their colour.
        colour: &'static str,
        /// Their radius in pixels.
        size: f64,
        /// Their legend entry, if any.
        label: Option<String>,
    },
    /// An arrow from `from` to `to`.
    Arrow {
        /// The tail.
        from: [f64; 2],
        /// The head.
        to: [f64; 2],
        /// The colour.
        colour: &'static str,
    },
    /// Text anchored at a point.
    Label {
        /// The anchor.
        at: [f64; 2],
        /// The text.
        text: String,
        /// The colour.
        colour: &'static str,
    },
    /// A raster picture (`href`, e.g. a `data:image/png;base64,…` URI) stretched over the
    /// data rectangle from `lo` to `hi`.
    Image {
        /// The picture's URI.
        href: String,
        /// The data corner at the lowest coordinates.
        lo: [f64; 2],
        /// The opposite corner.
        hi: [f64; 2],
    },
}

/// One set of 2-D axes.
#[derive(Debug, Clone)]
pub struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    equal_aspect: bool,
    y_down: bool,
    hide_x_ticks: bool,
    items: Vec<Item>,
}

impl Panel {
    /// An empty panel with a title and axis labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            equal_aspect: false,
            y_down: false,
            hide_x_ticks: false,
            items: Vec::new(),
        }
    }

    /// Makes one data unit the same length on both axes.
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// Makes y grow downward (image rows), x still to the right.
    pub fn y_down(mut self) -> Self {
        self.y_down = true;
        self
    }

    /// Draws no x ticks, labels or grid (for a panel whose x has no meaning, e.g. a
    /// colour bar).
    pub fn without_x_ticks(mut self) -> Self {
        self.hide_x_ticks = true;
        self
    }

    /// Adds an item.
    pub fn push(&mut self, item: Item) -> &mut Self {
        self.items.push(item);
        self
    }

    /// Adds a polyline.
    pub fn line(
        &mut self,
        points: Vec<[f64; 2]>,
        stroke: Stroke,
        label: Option<&str>,
    ) -> &mut Self {
        self.push(Item::Polyline {
            points,
            stroke,
            label: label.map(str::to_owned),
        })
    }

    /// Adds markers.
    pub fn markers(
        &mut self,
        points: Vec<[f64; 2]>,
        shape: Shape,
        colour: &'static str,
        label: Option<&str>,
    ) -> &mut Self {
        self.push(Item::Markers {
            points,
            shape,
            colour,
            size: 3.5,
            label: label.map(str::to_owned),
        })
    }

    fn bounds(&self) -> Option<([f64; 2], [f64; 2])> {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut include = |p: &[f64; 2]| {
            if p[0].is_finite() && p[1].is_finite() {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        };
        for item in &self.items {
            match item {
                Item::Polyline { points, .. } | Item::Markers { points, .. } => {
                    points.iter().for_each(&mut include);
                }
                Item::Arrow { from, to, .. } => {
                    include(from);
                    include(to);
                }
                Item::Label { at, .. } => include(at),
                Item::Image { lo, hi, .. } => {
                    include(lo);
                    include(hi);
                }
            }
        }
        (lo[0] <= hi[0]).then_some((lo, hi))
    }
}

/// A titled figure of panels laid out in a grid.
#[derive(Debug, Clone)]
pub struct Figure {
    title: String,
    panels: Vec<Panel>,
    columns: usize,
    panel_width: f64,
    panel_height: f64,
    caption: Vec<String>,
}

impl Figure {
    /// An empty figure whose panels are `panel_width × panel_height` pixels each.
    pub fn new(title: &str, columns: usize, panel_width: f64, panel_height: f64) -> Self {
        Self {
            title: title.to_owned(),
            panels: Vec::new(),
            columns: columns.max(1),
            panel_width,
            panel_height,
            caption: Vec::new(),
        }
    }

    /// Adds a panel.
    pub fn panel(&mut self, panel: Panel) -> &mut Self {
        self.panels.push(panel);
        self
    }

    /// Adds a caption line below the panels.
    pub fn caption(&mut self, line: impl Into<String>) -> &mut Self {
        self.caption.push(line.into());
        self
    }
}
