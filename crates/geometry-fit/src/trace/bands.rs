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

#[cfg(test)]
mod tests {
    use super::super::{
        MIN_TUBE_WIDTH, Polarity, SceneGrid, SceneSection, TubeScene, contrast_map, ridge_map,
        ridge_scales,
    };

    #[test]
    fn bands_give_the_whole_image_maps_bit_for_bit() {
        // a tube crossing a grid and a band edge, large enough for bands
        let scene = TubeScene {
            width: 640,
            height: 420,
            background: [0.2, 0.17, 0.16],
            bands: vec![([0.0, 200.0], [0.95, 0.95, 0.95])],
            grid: Some(SceneGrid {
                pitch: [90.0, 90.0],
                line_width: 4.0,
                colour: [0.75, 0.75, 0.75],
                origin: [20.0, 35.0],
                angle: 0.01,
            }),
            start: [40.0, 380.0],
            heading: -0.5,
            sections: vec![SceneSection {
                curvature: -1.0 / 500.0,
                length: 600.0,
                width: 7.0,
                colour: [0.9, 0.75, 0.3],
            }],
            occluders: Vec::new(),
            blur: 1.0,
            noise: 0.03,
            seed: 11,
        };
        let image = scene.render();
        let maps = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            pool.install(|| {
                let feature = contrast_map(&image, Polarity::Bright, 12.0);
                let ridge = ridge_map(&feature, &ridge_scales(MIN_TUBE_WIDTH, 12.0));
                (feature, ridge)
            })
        };
        let (whole, whole_ridge) = maps(1);
        for threads in [2, 3, 5] {
            let (feature, ridge) = maps(threads);
            // no assert_eq: a failure would print a million pixels
            assert!(feature == whole, "{threads} bands: contrast map");
            assert!(ridge == whole_ridge, "{threads} bands: ridge map");
        }
    }
}
