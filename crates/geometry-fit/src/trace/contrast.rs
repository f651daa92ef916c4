//! The feature image: how much each pixel belongs to a thin structure that differs from its
//! surroundings.
//!
//! With the opponent channels L = (R+G+B)/3, O₁ = (R−G)/2, O₂ = (R+G)/4 − B/2 and the
//! morphological top-hats T⁺(f) = f − open(f) (bright detail) and T⁻(f) = close(f) − f (dark
//! detail) over a (2r+1)² square, the feature is
//!
//! F = √( T^±(L)² + T⁺(O₁)² + T⁻(O₁)² + T⁺(O₂)² + T⁻(O₂)² )
//!
//! with T⁺(L) for [`Polarity::Bright`] and T⁻(L) for [`Polarity::Dark`]. A top-hat keeps only
//! structure narrower than the element (Serra 1982, ch. 6), so plates, bands and their edges
//! vanish; the colour terms keep a coloured tube visible where it is no brighter than its
//! background (a gold tube over a white plate). For a grey image the colour terms are zero
//! and F is the plain top-hat of the chosen polarity.
//!
//! Large images are done in horizontal bands in parallel (`bands.rs`), each with the 2r
//! rows an opening reaches above and below: the same F, bit for bit.

use super::bands::in_bands;
use super::morph::Morphology;
use super::{ColorImage, GrayImage};

/// Which luminance contrast the tube has against its background.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Polarity {
    /// The tube is brighter than (or coloured differently from) its background.
    #[default]
    Bright,
    /// The tube is darker than (or coloured differently from) its background.
    Dark,
}

/// The feature image F of the module docs; `max_width` (pixels) is the widest structure kept
/// (the element is the odd square just wider).
///
/// ```
/// use geometry_fit::{contrast_map, ColorImage, GrayImage, Polarity};
/// // a 3-px bright vertical bar on a 0.5 background with a step at x = 15
/// let mut g = GrayImage::new(20, 10);
/// for y in 0..10 {
///     for x in 0..20 {
///         g.data_mut()[y * 20 + x] = if (4..7).contains(&x) { 1.0 } else if x >= 15 { 0.8 } else { 0.5 };
///     }
/// }
/// let f = contrast_map(&ColorImage::from_gray(&g), Polarity::Bright, 5.0);
/// assert!((f.get(5, 5) - 0.5).abs() < 1e-6); // the bar's contrast
/// assert_eq!(f.get(15, 5), 0.0); // the step is gone
/// ```
pub fn contrast_map(image: &ColorImage, polarity: Polarity, max_width: f64) -> GrayImage {
    let (w, h) = (image.width(), image.height());
    let r = (max_width.max(1.0) / 2.0).floor() as usize + 1;
    if w * h == 0 {
        return GrayImage::new(w, h);
    }
    // an opening or closing reaches r rows for each of its two filters
    let mut bands = in_bands(image.data(), w, h, 2 * r, |pixels, rows| {
        contrast(pixels, w, rows, polarity, r)
    });
    let data = match bands.len() {
        1 => bands.swap_remove(0).0,
        _ => bands
            .iter()
            .flat_map(|(band, rows)| &band[rows.start * w..rows.end * w])
            .copied()
            .collect(),
    };
    GrayImage::from_parts(w, h, data)
}

/// F of `pixels` (`w` a row, `h` rows) with the (2r+1)² element.
fn contrast(pixels: &[[f32; 3]], w: usize, h: usize, polarity: Polarity, r: usize) -> Vec<f32> {
    let n = w * h;
    let mut morph = Morphology::default();
    let mut channel = vec![0.0_f32; n];
    let mut filtered = vec![0.0_f32; n];
    let mut sum = vec![0.0_f32; n];
    let extract: [fn([f32; 3]) -> f32; 3] = [
        |p| (p[0] + p[1] + p[2]) / 3.0,
        |p| (p[0] - p[1]) / 2.0,
        |p| (p[0] + p[1]) / 4.0 - p[2] / 2.0,
    ];
    for (c, f) in extract.iter().enumerate() {
        for (dst, &p) in channel.iter_mut().zip(pixels) {
            *dst = f(p);
        }
        let bright = c > 0 || polarity == Polarity::Bright;
        let dark = c > 0 || polarity == Polarity::Dark;
        if bright {
            morph.open(&channel, w, h, r, &mut filtered);
            for ((s, &v), &o) in sum.iter_mut().zip(&channel).zip(&filtered) {
                *s += (v - o).powi(2);
            }
        }
        if dark {
            morph.close(&channel, w, h, r, &mut filtered);
            for ((s, &v), &o) in sum.iter_mut().zip(&channel).zip(&filtered) {
                *s += (o - v).powi(2);
            }
        }
    }
    for s in &mut sum {
        *s = s.sqrt();
    }
    sum
}
