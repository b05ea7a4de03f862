//! The governor's point sets: the scan's points sorted for one cycle (in reach, too near a
//! circle), and the sweep's hit tests, both in blocks the compiler runs several points at
//! a time.

use crate::footprint::Circle;

/// Points as two coordinate arrays (the sweep's loop runs several points at a time).
#[derive(Debug, Clone, Default)]
pub(super) struct Points {
    pub(super) x: Vec<f64>,
    pub(super) y: Vec<f64>,
}

impl Points {
    pub(super) fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
    }

    pub(super) fn extend(&mut self, points: &[[f64; 2]]) {
        self.x.extend(points.iter().map(|p| p[0]));
        self.y.extend(points.iter().map(|p| p[1]));
    }

    pub(super) fn push(&mut self, p: [f64; 2]) {
        self.x.push(p[0]);
        self.y.push(p[1]);
    }
}

/// Points per block of [`sort_points`].
pub(super) const SORT_BLOCK: usize = 16;

/// Where [`sort_points`] writes: the governor's scratch.
pub(super) struct Sorted<'a> {
    pub(super) near: &'a mut Points,
    pub(super) close: &'a mut Vec<([f64; 2], u64)>,
    pub(super) lanes: &'a mut Vec<[f64; SORT_BLOCK]>,
    pub(super) nearest2: &'a mut Vec<f64>,
}

/// Sort `points` for one cycle (`limits`: `(keep, reach2)`): into `near` those within
/// `sqrt(reach2)` of the origin, except those nearer than `keep` to a circle, which go to `close` with the set of the circles (of
/// the first 64) they are that near to (a point near only circles beyond the 64th stays in
/// `near`: every sweep tests it, which blocks any motion of those circles, on the safe side);
/// both in order. `nearest2` gets per circle the smallest squared distance of a point in reach
/// to its centre (`+inf` for none). In blocks, each first computed branch-free (the compiler runs
/// several points at a time, `lanes` holding the running minima side by side): a block in
/// reach and near no circle, the common case, moves to `near` as it is.
/// On x86-64 CPUs with AVX2 (checked at run time) the same arithmetic four points at a time:
/// the same result.
pub(super) fn sort_points(
    points: &[[f64; 2]],
    circles: &[Circle],
    limits: (f64, f64),
    out: Sorted,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { sort_points_avx2(points, circles, limits, out) };
    }
    sort_points_body(points, circles, limits, out)
}

/// [`sort_points`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sort_points_avx2(points: &[[f64; 2]], circles: &[Circle], limits: (f64, f64), out: Sorted) {
    sort_points_body(points, circles, limits, out)
}

/// The body of [`sort_points`], inlined into each variant.
#[inline(always)]
fn sort_points_body(points: &[[f64; 2]], circles: &[Circle], limits: (f64, f64), out: Sorted) {
    let (keep, reach2) = limits;
    let Sorted {
        near,
        close,
        lanes,
        nearest2,
    } = out;
    near.clear();
    close.clear();
    lanes.clear();
    lanes.resize(circles.len(), [f64::INFINITY; SORT_BLOCK]);
    // full blocks as they are, the last one padded with points at infinity (never in
    // reach, near nothing, no nearer than any point): each block a fixed trip count
    let mut full = points.chunks_exact(SORT_BLOCK);
    let tail = full.remainder();
    let mut padded = [[f64::INFINITY, 0.0]; SORT_BLOCK];
    padded[..tail.len()].copy_from_slice(tail);
    let blocks = full
        .by_ref()
        .map(|b| (b, SORT_BLOCK))
        .chain((!tail.is_empty()).then_some((&padded[..], tail.len())));
    for (block, n) in blocks {
        let block: &[[f64; 2]; SORT_BLOCK] = block.try_into().expect("a full block");
        let mut inside = 0usize;
        let mut far = [0.0f64; SORT_BLOCK];
        for (q, p) in block.iter().enumerate() {
            let out = p[0] * p[0] + p[1] * p[1] > reach2;
            inside += !out as usize;
            far[q] = if out { f64::INFINITY } else { 0.0 };
        }
        if inside == 0 {
            continue;
        }
        let mut masks = [0u64; SORT_BLOCK];
        for (i, (c, lane)) in circles.iter().zip(lanes.iter_mut()).enumerate() {
            let lim2 = (c.radius + keep) * (c.radius + keep);
            let bit = if i < 64 { 1u64 << i } else { 0 };
            for q in 0..SORT_BLOCK {
                let (dx, dy) = (block[q][0] - c.center[0], block[q][1] - c.center[1]);
                // a point out of reach counts for nothing (+inf)
                let d2 = dx * dx + dy * dy + far[q];
                lane[q] = if d2 < lane[q] { d2 } else { lane[q] };
                masks[q] |= if d2 < lim2 { bit } else { 0 };
            }
        }
        let any_close = masks.iter().fold(0u64, |a, &m| a | m) != 0;
        if inside == SORT_BLOCK && !any_close {
            near.extend(block);
            continue;
        }
        for ((p, &mask), &out) in block[..n].iter().zip(&masks).zip(&far) {
            if out > 0.0 {
                continue; // out of reach
            }
            if mask != 0 {
                close.push((*p, mask));
            } else {
                near.push(*p);
            }
        }
    }
    nearest2.clear();
    nearest2.extend(lanes.iter().map(|l| {
        l.iter()
            .fold(f64::INFINITY, |a, &b| if b < a { b } else { a })
    }));
}

/// Append to `out` the points that a disc of radius `sqrt(rho2)` whose centre moves from `a`
/// by `len` along the unit direction `dir` contains at some time (at the start included): the
/// points nearer than that to the segment the centre runs along. Blocks of points without a
/// hit are tested branch-free, so that the compiler runs several at a time.
pub(super) fn collect_hits(
    a: [f64; 2],
    dir: [f64; 2],
    len: f64,
    rho2: f64,
    points: &Points,
    out: &mut Vec<[f64; 2]>,
) {
    const BLOCK: usize = 32;
    let d2 = |x: f64, y: f64| {
        let (qx, qy) = (x - a[0], y - a[1]);
        let t = (qx * dir[0] + qy * dir[1]).clamp(0.0, len);
        let (dx, dy) = (qx - t * dir[0], qy - t * dir[1]);
        dx * dx + dy * dy
    };
    for (xs, ys) in points.x.chunks(BLOCK).zip(points.y.chunks(BLOCK)) {
        let hits: u32 = xs
            .iter()
            .zip(ys)
            .map(|(&x, &y)| (d2(x, y) < rho2) as u32)
            .sum();
        if hits > 0 {
            out.extend(
                xs.iter()
                    .zip(ys)
                    .filter(|(&x, &y)| d2(x, y) < rho2)
                    .map(|(&x, &y)| [x, y]),
            );
        }
    }
}

/// [`collect_hits`] for one point, with `rho2 = rho^2`.
#[inline]
pub(super) fn disc_hits(a: [f64; 2], dir: [f64; 2], len: f64, rho2: f64, p: [f64; 2]) -> bool {
    let (qx, qy) = (p[0] - a[0], p[1] - a[1]);
    let t = (qx * dir[0] + qy * dir[1]).clamp(0.0, len);
    let (dx, dy) = (qx - t * dir[0], qy - t * dir[1]);
    dx * dx + dy * dy < rho2
}
