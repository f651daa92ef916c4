//! Finding the tube without end points: the longest coherent curved ridge.
//!
//! 1. Ridge pixels: responses that are maxima along their normal (non-maximum suppression,
//!    Canny 1986) and above 0.1·r_ref, r_ref the 99.9th response percentile.
//! 2. Pieces: ordered curves tracked both ways from each still unclaimed ridge pixel above
//!    0.3·r_ref, strongest first. Each step goes to the neighbour best aligned with the
//!    running direction whose tangent agrees within 20°; where there is none (a crossing
//!    line, a change of background) the tracker jumps up to `max_gap` px straight ahead
//!    (±15°) to a ridge pixel whose tangent agrees. It stops where the direction turns by
//!    more than 20° within 20 px (a junction followed into another line). The tracking of
//!    all pieces together is bounded by 4 steps or bridge samples per image pixel (the
//!    real images need 0.2; noise would need the number of seeds times the image size).
//! 3. The tube: the longest piece whose sagitta (largest distance of its pixels from the
//!    chord between its extremities) exceeds 2 % of the chord and 3 px: straight lines (a
//!    grid) are skipped.
//!    Its extremities become the end points, the thicker end (larger ridge scale over
//!    the end quarter) first, since concentric tubes thin toward the tip.
//! 4. [`follow_tube`]: the points traced between those ends, followed beyond both ends to
//!    the whole visible tube (`follow.rs`): a piece stops where the background changes
//!    or something crosses the tube.

use std::cell::Cell;

use super::RidgeMap;
use super::follow::extend;
use super::path::percentile;
use crate::FitError;

/// End points found by [`find_tube`].
#[derive(Debug, Clone, PartialEq)]
pub struct TubeEnds {
    /// The thicker end (pixels).
    pub from: [f64; 2],
    /// The thinner end (pixels).
    pub to: [f64; 2],
    /// Length of the piece (pixels).
    pub length: f64,
    /// Pieces examined.
    pub chains: usize,
}

/// Tracking work allowed per image pixel (steps and bridge samples, over every piece):
/// pieces that bridge gap after gap (as in noise, where a ridge pixel lies ahead of every
/// end) would otherwise cost the number of seeds times the image size.
const WORK_PER_PIXEL: usize = 4;

/// Ridge pixels more isotropic than this (crossings, blobs) split pieces.
const MAX_ANISOTROPY: f32 = 0.5;
const COS_20: f64 = 0.939_692_620_785_908_4;
const COS_45: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The tube's end points: see the module docs. `max_gap` (pixels) is the widest
/// interruption bridged, e.g. a crossing line's width plus four ridge scales.
pub fn find_tube(ridge: &RidgeMap, max_gap: f64) -> Result<TubeEnds, FitError> {
    let (w, h) = (ridge.width(), ridge.height());
    let resp = ridge.response();
    let r_ref = percentile(resp, 0.999);
    let (low, high) = (0.1 * r_ref, 0.3 * r_ref);
    let pos = |i: usize| [(i % w) as f64, (i / w) as f64];
    // 1. non-maximum suppression
    let mut ridge_px = vec![false; w * h];
    for (i, flag) in ridge_px.iter_mut().enumerate() {
        let r = resp[i];
        if r <= low || r <= 0.0 || ridge.anisotropy_at(i) > MAX_ANISOTROPY {
            continue;
        }
        let n = ridge.normal_at(i);
        let [x, y] = pos(i);
        let s = |t: f64| {
            ridge
                .sample(x + t * f64::from(n[0]), y + t * f64::from(n[1]))
                .map_or(0.0, |s| s.response as f32)
        };
        *flag = r >= s(1.0) && r > s(-1.0);
    }
    // 2. pieces: ridge curves tracked from the strongest pixels both ways
    let mut owner = vec![u32::MAX; w * h];
    let mut order: Vec<usize> = (0..w * h).filter(|&i| ridge_px[i]).collect();
    order.sort_by(|&a, &b| resp[b].total_cmp(&resp[a]));
    let mut pieces = Vec::new();
    let tracker = Tracker {
        ridge,
        ridge_px: &ridge_px,
        max_gap,
        work: Cell::new(0),
        budget: WORK_PER_PIXEL * w * h,
    };
    for &seed in &order {
        if tracker.exhausted() {
            break;
        }
        if owner[seed] != u32::MAX || resp[seed] <= high {
            continue;
        }
        let id = pieces.len() as u32;
        owner[seed] = id;
        let n = ridge.normal_at(seed);
        let t = [-f64::from(n[1]), f64::from(n[0])];
        let mut pixels = tracker.track(&mut owner, id, seed, [-t[0], -t[1]]);
        pixels.reverse();
        pixels.push(seed);
        pixels.extend(tracker.track(&mut owner, id, seed, t));
        if pixels.len() >= 10 {
            pieces.push(pixels);
        } else {
            pieces.push(Vec::new());
        }
    }
    // 3. the longest curved piece
    let mut best: Option<(f64, &Vec<usize>)> = None; // length, pixels
    for piece in &pieces {
        let (Some(&first), Some(&last)) = (piece.first(), piece.last()) else {
            continue;
        };
        let (a, b) = (pos(first), pos(last));
        let chord = (b[0] - a[0]).hypot(b[1] - a[1]);
        if chord < 1.0 {
            continue;
        }
        let sagitta = piece
            .iter()
            .map(|&i| {
                let p = pos(i);
                ((p[0] - a[0]) * (b[1] - a[1]) - (p[1] - a[1]) * (b[0] - a[0])).abs() / chord
            })
            .fold(0.0, f64::max);
        let length = path_length(piece, w);
        let curved = sagitta > (0.02 * chord).max(3.0);
        if curved && best.is_none_or(|b| length > b.0) {
            best = Some((length, piece));
        }
    }
    let chains = pieces.len();
    let longest = pieces.iter().map(|p| path_length(p, w)).fold(0.0, f64::max);
    let Some((_, piece)) = best else {
        return Err(FitError::NoTubeFound { chains, longest });
    };
    let path: Vec<[f64; 2]> = piece.iter().map(|&i| pos(i)).collect();
    let scales = end_scales(ridge, &path);
    let (a, b) = (path[0], path[path.len() - 1]);
    let (from, to) = if scales[0] >= scales[1] {
        (a, b)
    } else {
        (b, a)
    };
    Ok(TubeEnds {
        from,
        to,
        length: polyline_length(&path),
        chains,
    })
}

/// The ends of the whole visible tube: the traced points `points` (ordered, as from
/// [`super::trace_centreline`] between the ends of a piece) followed beyond both ends
/// along their predicted course, across changes of background and through gaps up to
/// `max_gap` pixels (`follow.rs`). Returns the new first and last points.
pub fn follow_tube(ridge: &RidgeMap, points: &[[f64; 2]], max_gap: f64) -> ([f64; 2], [f64; 2]) {
    let mut path = points.to_vec();
    if path.is_empty() {
        return ([0.0; 2], [0.0; 2]);
    }
    let forward = extend(ridge, &path, max_gap);
    path.extend(forward);
    path.reverse();
    let backward = extend(ridge, &path, max_gap);
    path.extend(backward);
    (path[path.len() - 1], path[0])
}

/// Follows one ridge curve.
struct Tracker<'a> {
    ridge: &'a RidgeMap,
    ridge_px: &'a [bool],
    max_gap: f64,
    /// Steps and bridge samples spent so far, over every piece.
    work: Cell<usize>,
    /// The most work for the whole image: [`WORK_PER_PIXEL`] per pixel.
    budget: usize,
}

impl Tracker<'_> {
    /// Whether the work budget is spent: no further piece is tracked (the pieces are
    /// seeded strongest first, so the tube's own come before).
    fn exhausted(&self) -> bool {
        self.work.get() >= self.budget
    }

    fn spend(&self, units: usize) {
        self.work.set(self.work.get() + units);
    }

    /// The ordered pixels of a ridge curve from `start` along `dir`: each step goes to the
    /// unowned ridge neighbour best aligned with the running direction whose own tangent
    /// agrees within 20°; where there is none, the nearest ridge pixel (of any other piece)
    /// within `max_gap` px and 15° of straight ahead whose tangent agrees; tracking stops
    /// where there is neither, where the direction over the last 10 px has turned by more
    /// than 20° from the 10 px before (a junction followed into another line), or after
    /// 4 × (width + height) pixels.
    fn track(&self, owner: &mut [u32], id: u32, start: usize, dir: [f64; 2]) -> Vec<usize> {
        let (w, h) = (self.ridge.width() as isize, self.ridge.height() as isize);
        let pos = |i: usize| [(i % w as usize) as f64, (i / w as usize) as f64];
        let mut out: Vec<usize> = Vec::new();
        let (mut p, mut d) = (start, dir);
        let tangent_along = |q: usize, d: [f64; 2]| {
            let nq = self.ridge.normal_at(q);
            let tq = [-f64::from(nq[1]), f64::from(nq[0])];
            if tq[0] * d[0] + tq[1] * d[1] < 0.0 {
                [-tq[0], -tq[1]]
            } else {
                tq
            }
        };
        while out.len() < 4 * (w + h) as usize && !self.exhausted() {
            self.spend(1);
            let (x, y) = ((p % w as usize) as isize, (p / w as usize) as isize);
            let mut best: Option<(f64, usize)> = None;
            for dy in -1..=1_isize {
                for dx in -1..=1_isize {
                    let (nx, ny) = (x + dx, y + dy);
                    if (dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h {
                        continue;
                    }
                    let q = (ny * w + nx) as usize;
                    if !self.ridge_px[q] || owner[q] != u32::MAX {
                        continue;
                    }
                    let len = ((dx * dx + dy * dy) as f64).sqrt();
                    let along = (dx as f64 * d[0] + dy as f64 * d[1]) / len;
                    let tq = tangent_along(q, d);
                    let agree = tq[0] * d[0] + tq[1] * d[1];
                    if along >= COS_45 && agree >= COS_20 && best.is_none_or(|b| along > b.0) {
                        best = Some((along, q));
                    }
                }
            }
            let q = match best {
                Some((_, q)) => q,
                None => match self.bridge(owner, id, p, d) {
                    Some(q) => q,
                    None => break,
                },
            };
            owner[q] = id;
            // the pixels beside q across the ridge belong to the same line
            let nq = self.ridge.normal_at(q);
            for side in [-1.0_f32, 1.0] {
                let sx = (q as isize % w) + (side * nq[0]).round() as isize;
                let sy = (q as isize / w) + (side * nq[1]).round() as isize;
                if sx >= 0 && sy >= 0 && sx < w && sy < h {
                    let s = (sy * w + sx) as usize;
                    if owner[s] == u32::MAX {
                        owner[s] = id;
                    }
                }
            }
            out.push(q);
            let tq = tangent_along(q, d);
            let (mx, my) = (0.5 * (d[0] + tq[0]), 0.5 * (d[1] + tq[1]));
            let m = mx.hypot(my);
            d = [mx / m, my / m];
            p = q;
            let k = out.len();
            if k >= 21 {
                let (a, b, c) = (pos(out[k - 21]), pos(out[k - 11]), pos(out[k - 1]));
                let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
                let cos = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
                if cos < COS_20 {
                    out.truncate(k - 10);
                    break;
                }
            }
        }
        out
    }

    /// The nearest ridge pixel not of piece `id` within `max_gap` and 15° ahead of p along d
    /// whose tangent agrees within 20°.
    fn bridge(&self, owner: &[u32], id: u32, p: usize, d: [f64; 2]) -> Option<usize> {
        let (w, h) = (self.ridge.width(), self.ridge.height());
        let (x, y) = ((p % w) as f64, (p / w) as f64);
        let max_angle = 15_f64.to_radians();
        let mut dist = 2.0;
        while dist <= self.max_gap {
            let steps = (max_angle * dist).ceil() as i32;
            self.spend(2 * steps as usize + 1);
            for k in -steps..=steps {
                let a = max_angle * f64::from(k) / f64::from(steps.max(1));
                let (c, s) = (a.cos(), a.sin());
                let dir = [c * d[0] - s * d[1], s * d[0] + c * d[1]];
                let (qx, qy) = ((x + dist * dir[0]).round(), (y + dist * dir[1]).round());
                if qx < 0.0 || qy < 0.0 || qx >= w as f64 || qy >= h as f64 {
                    continue;
                }
                let q = qy as usize * w + qx as usize;
                if !self.ridge_px[q] || owner[q] == id {
                    continue;
                }
                let nq = self.ridge.normal_at(q);
                let agree = (-f64::from(nq[1]) * d[0] + f64::from(nq[0]) * d[1]).abs();
                if agree >= COS_20 {
                    return Some(q);
                }
            }
            dist += 1.0;
        }
        None
    }
}

/// Mean ridge scale over the first and the last quarter of a path.
fn end_scales(ridge: &RidgeMap, path: &[[f64; 2]]) -> [f64; 2] {
    let q = (path.len() / 4).max(1);
    let mean = |points: &[[f64; 2]]| {
        points
            .iter()
            .map(|p| ridge.sample(p[0], p[1]).map_or(0.0, |s| s.scale))
            .sum::<f64>()
            / points.len().max(1) as f64
    };
    [mean(&path[..q]), mean(&path[path.len() - q..])]
}

fn polyline_length(path: &[[f64; 2]]) -> f64 {
    path.windows(2)
        .map(|p| (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]))
        .sum()
}

/// Length of an ordered pixel path (pixels).
fn path_length(pixels: &[usize], w: usize) -> f64 {
    pixels
        .windows(2)
        .map(|p| {
            let (a, b) = (p[0], p[1]);
            (((a % w) as f64 - (b % w) as f64).hypot((a / w) as f64 - (b / w) as f64)).min(1e9)
        })
        .sum()
}
