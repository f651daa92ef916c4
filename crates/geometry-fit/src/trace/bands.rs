//! Horizontal bands of an image filtered in parallel (rayon): each band is filtered with
//! `halo` rows of the image above and below it, at least the filter's reach, so that its
//! rows come out exactly as from the whole image; the bands' rows are then joined in order.
//! One band, on the calling thread, when the image is small or rayon has one thread
//! (`RAYON_NUM_THREADS=1`).

use std::ops::Range;

use rayon::prelude::*;

/// Images with fewer pixels are filtered whole.
const MIN_PIXELS: usize = 1 << 17;

/// `filter(rows, height)` on each band of `input` (`w` values a row, `h` rows) with its
/// halo; returns each band's output with the range of its rows (in the output's own row
/// numbers) that belong to the band, in image order.
pub(super) fn in_bands<I: Sync, B: Send>(
    input: &[I],
    w: usize,
    h: usize,
    halo: usize,
    filter: impl Fn(&[I], usize) -> B + Sync,
) -> Vec<(B, Range<usize>)> {
    // a band of at least four halos, so that the halos add at most half the work
    let most = h / (4 * halo).max(16);
    let count = rayon::current_num_threads().min(most);
    if count <= 1 || w * h < MIN_PIXELS {
        return vec![(filter(input, h), 0..h)];
    }
    (0..count)
        .into_par_iter()
        .map(|b| {
            let (start, end) = (b * h / count, (b + 1) * h / count);
            let (lo, hi) = (start.saturating_sub(halo), (end + halo).min(h));
            let output = filter(&input[lo * w..hi * w], hi - lo);
            (output, start - lo..end - lo)
        })
        .collect()
}
