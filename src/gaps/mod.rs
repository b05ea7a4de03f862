//! Segmentation and gaps (paper section 3.2.1; `docs/ALGORITHM.md`, "Readings of the paper"): edges
//! (eq. 10), obstacle gaps and movable gaps (eq. 11).

use crate::distance::hypot;

/// One obstacle gap: the pair of points (eq. 11), its width, centre `P_Mk` and direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// First point of the pair.
    pub a: [f64; 2],
    /// Second point of the pair.
    pub b: [f64; 2],
    /// Width `w_k = |a - b|`.
    pub width: f64,
    /// Centre `P_Mk` (midpoint).
    pub center: [f64; 2],
    /// `phi_Mk = atan2(P_Mk)`.
    pub direction: f64,
}

impl Gap {
    /// The passage direction through the gap: the normal of the pair `a`-`b` (period pi).
    pub fn passage_direction(&self) -> f64 {
        (self.b[1] - self.a[1]).atan2(self.b[0] - self.a[0]) + std::f64::consts::FRAC_PI_2
    }

    fn new(a: [f64; 2], b: [f64; 2]) -> Gap {
        let center = [(a[0] + b[0]) * 0.5, (a[1] + b[1]) * 0.5];
        Gap {
            a,
            b,
            width: dist(a, b),
            center,
            direction: center[1].atan2(center[0]),
        }
    }
}

#[inline]
fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    hypot(a[0] - b[0], a[1] - b[1])
}

/// `dist(a, b) > lim`, deciding on the squared distance unless it is within 1e-9 (relative) of
/// `lim^2`, where the exact `hypot` decides: the same answer for a fraction of the cost.
#[inline]
fn farther_than(a: [f64; 2], b: [f64; 2], lim: f64) -> bool {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    let sq = dx * dx + dy * dy;
    let l2 = lim * lim;
    if sq > l2 * (1.0 + 1e-9) {
        true
    } else if sq < l2 * (1.0 - 1e-9) {
        false
    } else {
        hypot(dx, dy) > lim
    }
}

/// Points per block of [`nearest_in`]'s first pass: a block is read with fixed-length loops
/// (unrolled and vectorised), and only the few blocks that can hold the nearest point are
/// read again point by point (16 takes fewer instructions than 8 or 32).
const BLOCK: usize = 16;

/// Consecutive pairs per block of the edge pass of [`GapFinder::find_gaps`], likewise (8
/// takes fewer instructions than 16).
const EDGE_BLOCK: usize = 8;

/// `|from - c|^2` (the squared distance the candidates are picked by; `c - from` is exactly
/// `-(from - c)`, so the square is the same, and it subtracts from the point as loaded).
#[inline(always)]
fn sq_dist(from: [f64; 2], c: [f64; 2]) -> f64 {
    let (dx, dy) = (c[0] - from[0], c[1] - from[1]);
    dx * dx + dy * dy
}

/// The smallest squared distance from `from` to the points of one block, by selects on `<`
/// (`inf` if all are NaN). Squares are never -0 and a NaN is never selected, so the result does
/// not depend on the order: four independent minima keep the chain of comparisons short.
#[inline(always)]
fn block_min_sq(block: &[[f64; 2]; BLOCK], from: [f64; 2]) -> f64 {
    let mut acc = [f64::INFINITY; 4];
    for c in block.chunks_exact(4) {
        for (a, p) in acc.iter_mut().zip(c) {
            let v = sq_dist(from, *p);
            *a = if v < *a { v } else { *a };
        }
    }
    let (l, r) = (
        if acc[1] < acc[0] { acc[1] } else { acc[0] },
        if acc[3] < acc[2] { acc[3] } else { acc[2] },
    );
    if r < l {
        r
    } else {
        l
    }
}

/// The first point of `pts[start..start + len]` (indices modulo `pts.len()`) nearest to `from`
/// and its distance, exactly as a scan with `dist` and strict `<` finds it; `(none, inf)` for
/// an empty range. Squared distances pick the candidates (within 1e-9 of the smallest); `dist`
/// decides among them. `block_min` is scratch space: the smallest squared distance of every
/// block of [`BLOCK`] points, so that only the blocks holding a candidate are read again.
fn nearest_in(
    pts: &[[f64; 2]],
    start: usize,
    len: usize,
    from: [f64; 2],
    none: [f64; 2],
    block_min: &mut Vec<f64>,
) -> ([f64; 2], f64) {
    let m = pts.len();
    // the range as at most two slices, in order (no index wrap inside the loops)
    let first = &pts[start..(start + len).min(m)];
    let second = &pts[..(start + len).saturating_sub(m)];
    let n_first = first.len().div_ceil(BLOCK);
    block_min.clear();
    block_min.resize(n_first + second.len().div_ceil(BLOCK), 0.0);
    let (min_first, min_second) = block_min.split_at_mut(n_first);
    for (part, mins) in [(first, min_first), (second, min_second)] {
        let blocks = part.chunks_exact(BLOCK);
        let rest = blocks.remainder();
        let (full, tail) = mins.split_at_mut(part.len() / BLOCK);
        for (block, slot) in blocks.zip(full) {
            *slot = block_min_sq(block.try_into().expect("a block"), from);
        }
        if let Some(slot) = tail.first_mut() {
            *slot = rest
                .iter()
                .map(|c| sq_dist(from, *c))
                .fold(f64::INFINITY, |m, v| if v < m { v } else { m });
        }
    }
    // (the minimum of the block minima is the minimum of all squares)
    let best_sq = block_min
        .iter()
        .copied()
        .fold(f64::INFINITY, |m, v| if v < m { v } else { m });
    let cut = best_sq * (1.0 + 1e-9);
    let (mut q, mut dq) = (none, f64::INFINITY);
    // the candidates (`sq <= cut`) in order: a block whose minimum exceeds `cut` holds none
    let (min_first, min_second) = block_min.split_at(n_first);
    for (part, mins) in [(first, min_first), (second, min_second)] {
        let mut i = 0;
        while let Some(k) = mins[i..].iter().position(|&bm| bm <= cut) {
            i += k;
            for c in &part[i * BLOCK..part.len().min((i + 1) * BLOCK)] {
                if sq_dist(from, *c) <= cut {
                    let d = dist(from, *c);
                    if d < dq {
                        dq = d;
                        q = *c;
                    }
                }
            }
            i += 1;
        }
    }
    (q, dq)
}

/// Reusable buffers for [`GapFinder::find_gaps`].
#[derive(Debug, Clone, Default)]
pub struct GapFinder {
    edges: Vec<usize>,
    /// Per block of consecutive pairs: whether one may be an edge.
    block_hit: Vec<bool>,
    /// Per block of points: the smallest squared distance (see [`nearest_in`]).
    block_min: Vec<f64>,
}

impl GapFinder {
    /// Edges (eq. 10) and obstacle gaps (eq. 11) of `pts`, the points with `|P| < r_l_th` in
    /// angular order. An edge follows point j when `|P_{j+1} - P_j| > 2 d_s`; with `cyclic`
    /// (full-circle scan) the last and first points are consecutive too. Every gap is appended
    /// to `out` (movable or not; see [`is_movable`]).
    #[inline(never)]
    pub fn find_gaps(&mut self, pts: &[[f64; 2]], cyclic: bool, d_s: f64, out: &mut Vec<Gap>) {
        out.clear();
        self.edges.clear();
        let m = pts.len();
        if m < 2 {
            return;
        }
        let lim = 2.0 * d_s;
        // `farther_than` is false below `lo` (the same bound, computed the same way); a block
        // of pairs all below it holds no edge and is not read again
        let lo = lim * lim * (1.0 - 1e-9);
        // pairs (j, j + 1), j < m - 1, in blocks of EDGE_BLOCK: whether any is not below `lo`
        // (NaN included)
        let n_blocks = (m - 1) / EDGE_BLOCK;
        self.block_hit.clear();
        self.block_hit.resize(n_blocks, false);
        let pairs = pts
            .chunks_exact(EDGE_BLOCK)
            .zip(pts[1..].chunks_exact(EDGE_BLOCK));
        for ((p, q), hit) in pairs.zip(self.block_hit.iter_mut()) {
            let (p, q): (&[[f64; 2]; EDGE_BLOCK], &[[f64; 2]; EDGE_BLOCK]) = (
                p.try_into().expect("a block"),
                q.try_into().expect("a block"),
            );
            let mut below = true;
            for i in 0..EDGE_BLOCK {
                below &= sq_dist(p[i], q[i]) < lo;
            }
            *hit = !below;
        }
        let mut b = 0;
        while let Some(k) = self.block_hit[b..].iter().position(|&hit| hit) {
            b += k;
            for j in b * EDGE_BLOCK..(b + 1) * EDGE_BLOCK {
                if farther_than(pts[j], pts[j + 1], lim) {
                    self.edges.push(j);
                }
            }
            b += 1;
        }
        for j in n_blocks * EDGE_BLOCK..m - 1 {
            if farther_than(pts[j], pts[j + 1], lim) {
                self.edges.push(j);
            }
        }
        if cyclic && farther_than(pts[m - 1], pts[0], lim) {
            self.edges.push(m - 1);
        }
        let ne = self.edges.len();
        if ne == 0 {
            return;
        }
        if cyclic && ne == 1 {
            // one cluster whose two ends meet at this edge
            let j = self.edges[0];
            out.push(Gap::new(pts[j], pts[(j + 1) % m]));
            return;
        }
        for e in 0..ne {
            let j = self.edges[e];
            // cluster A: from after the previous edge up to j; cluster B: from j+1 to the next edge
            let (a_start, a_len) = if e > 0 {
                (self.edges[e - 1] + 1, j - self.edges[e - 1])
            } else if cyclic {
                let prev = self.edges[ne - 1];
                ((prev + 1) % m, (j + m - prev) % m)
            } else {
                (0, j + 1)
            };
            let b_start = (j + 1) % m;
            let b_len = if e + 1 < ne {
                self.edges[e + 1] - j
            } else if cyclic {
                (self.edges[0] + m - j) % m
            } else {
                m - 1 - j
            };
            let a = pts[j];
            let b = pts[b_start];
            let (q, dq) = nearest_in(pts, b_start, b_len, a, b, &mut self.block_min);
            let (p, dp) = nearest_in(pts, a_start, a_len, b, a, &mut self.block_min);
            out.push(if dq <= dp {
                Gap::new(a, q)
            } else {
                Gap::new(p, b)
            });
        }
    }
}

/// The clusters of `pts` (points in angular order) between the edges of eq. 10, with the limit
/// given per pair: an edge follows point j when `|P_{j+1} - P_j| > limit(P_j, P_{j+1})` (eq. 10
/// itself is `limit = 2 d_s`). Each cluster is `(start, len)`, its points `start, start + 1,
/// ...` modulo `pts.len()`; with `cyclic` (a full-circle scan) the last and first points are
/// consecutive too, so a cluster may run over the seam. Written to `out` in order; the tracker
/// ([`crate::track`]) segments a scan with it.
pub fn clusters(
    pts: &[[f64; 2]],
    cyclic: bool,
    limit: impl Fn([f64; 2], [f64; 2]) -> f64,
    out: &mut Vec<(usize, usize)>,
) {
    out.clear();
    let m = pts.len();
    if m == 0 {
        return;
    }
    let mut start = 0;
    for j in 0..m - 1 {
        if farther_than(pts[j], pts[j + 1], limit(pts[j], pts[j + 1])) {
            out.push((start, j + 1 - start));
            start = j + 1;
        }
    }
    out.push((start, m - start));
    let seam_joined = cyclic && out.len() > 1 && {
        let (a, b) = (pts[m - 1], pts[0]);
        !farther_than(a, b, limit(a, b))
    };
    if seam_joined {
        // the last cluster runs on into the first
        let (last_start, last_len) = out.pop().expect("two clusters");
        out[0] = (last_start, last_len + out[0].1);
    }
}

/// Movable gap test (eq. 11): `w_k > w_min + 2 d_s`.
#[inline]
pub fn is_movable(gap: &Gap, w_min: f64, d_s: f64) -> bool {
    gap.width > w_min + 2.0 * d_s
}

/// Near-linear runs of consecutive points: a partition of a point set into pieces that each lie
/// within `e` of a line. The controller's sweeps bound whole runs at once (the distance to a
/// point of a run, or the travel to contact with it, is bounded by the same quantity for the
/// run's line, inflated by `e`), so they visit only the few points that can matter. Any
/// partition and any `e` at least the true deviation give exact results; straight walls make
/// long runs with `e` near zero, which is what makes the bounds tight.
#[derive(Debug, Clone, Default)]
pub(crate) struct Runs {
    /// The points, in the order given (angular order of the scan, then the virtual points).
    pub pts: Vec<[f64; 2]>,
    /// `|P|` of each point (the same `hypot` the controller uses).
    pub dist: Vec<f64>,
    /// The runs.
    pub runs: Vec<Run>,
    /// Members of every run, sorted by their coordinate `x` along the run's line:
    /// `(x, index into pts)`; run `r` owns `order[r.start..r.end]`.
    pub order: Vec<(f64, u32)>,
    /// `|A + x d|^2` of each entry of `order`: the squared range of the member's line point.
    pub line2: Vec<f64>,
    chains: Vec<(u32, u32)>,
    stack: Vec<(u32, u32)>,
    /// Points from this index on are virtual (departure D8).
    first_virtual: usize,
}

/// One run: the points `A + x d + n`, `|n| <= e`, for the members' `x` in `[x_lo, x_hi]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    /// Origin of the line (the first member).
    pub a: [f64; 2],
    /// Unit direction of the line.
    pub d: [f64; 2],
    /// Largest distance of a member from the line (with a rounding margin).
    pub e: f64,
    /// Smallest member coordinate along the line.
    pub x_lo: f64,
    /// Largest member coordinate along the line.
    pub x_hi: f64,
    /// The run's members are `order[start..end]`.
    pub start: u32,
    /// End of the members (exclusive).
    pub end: u32,
    /// A lower bound of `|P|` over the members.
    pub near: f64,
    /// Whether the members are virtual points (departure D8) rather than scan points.
    pub virtual_points: bool,
}

/// Runs longer than this between consecutive points are split \[m\].
const RUN_JUMP: f64 = 0.3;
/// Largest distance of a member from its run's line before the run is split \[m\]. Only speed
/// depends on it (the sweeps are exact for any value): 0.03 keeps a wall with a few cm of range
/// noise in a few runs (noisy corridor, default mode: 558 us at 0.01, 350 at 0.02, 230 at 0.03,
/// 245 at 0.04; the clean corridor is the same within the noise).
const RUN_DEVIATION: f64 = 0.03;

impl Runs {
    /// Forget every point.
    pub fn clear(&mut self) {
        self.pts.clear();
        self.dist.clear();
        self.runs.clear();
        self.order.clear();
        self.chains.clear();
        self.first_virtual = usize::MAX;
    }

    /// Mark the points pushed from now on as virtual (their own chains).
    pub fn start_virtual(&mut self) {
        self.first_virtual = self.pts.len();
    }

    /// Add `(range, point)` pairs, each as [`Runs::push`] adds it without `break_chain` (one
    /// pass for the chains, then the copies).
    pub fn extend(&mut self, pts: &[(f64, [f64; 2])]) {
        let base = self.pts.len();
        let mut prev = self.pts.last().copied();
        for (k, &(_, p)) in pts.iter().enumerate() {
            let i = (base + k) as u32;
            let jump = match prev {
                Some(q) => {
                    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
                    dx * dx + dy * dy > RUN_JUMP * RUN_JUMP
                }
                None => true,
            };
            prev = Some(p);
            if jump || i as usize == self.first_virtual || self.chains.is_empty() {
                // (the chain before ends here)
                if let Some(last) = self.chains.last_mut() {
                    last.1 = i;
                }
                self.chains.push((i, i + 1));
            }
        }
        if !pts.is_empty() {
            self.chains.last_mut().expect("a chain").1 = (base + pts.len()) as u32;
        }
        self.pts.extend(pts.iter().map(|&(_, p)| p));
        self.dist.extend(pts.iter().map(|&(d, _)| d));
    }

    /// Add a point with its range; consecutive points form chains, `break_chain` starts a new
    /// one before this point.
    #[inline]
    pub fn push(&mut self, p: [f64; 2], d: f64, break_chain: bool) {
        let i = self.pts.len() as u32;
        let jump = match self.pts.last() {
            Some(q) => {
                let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
                dx * dx + dy * dy > RUN_JUMP * RUN_JUMP
            }
            None => true,
        };
        let first_virtual = i as usize == self.first_virtual;
        if break_chain || jump || first_virtual || self.chains.is_empty() {
            self.chains.push((i, i + 1));
        } else {
            self.chains.last_mut().expect("a chain").1 = i + 1;
        }
        self.pts.push(p);
        self.dist.push(d);
    }

    /// Split the chains into runs (Douglas-Peucker on the largest deviation) and sort each
    /// run's members along its line; runs come out nearest first.
    #[inline(never)]
    pub fn build(&mut self) {
        self.runs.clear();
        self.order.clear();
        self.line2.clear();
        self.stack.clear();
        self.stack.extend(self.chains.iter().rev().copied());
        while let Some((s, t)) = self.stack.pop() {
            let (s_, t_) = (s as usize, t as usize);
            let a = self.pts[s_];
            let b = self.pts[t_ - 1];
            let (vx, vy) = (b[0] - a[0], b[1] - a[1]);
            let len = hypot(vx, vy);
            let d = if len > 1e-9 {
                [vx / len, vy / len]
            } else {
                [1.0, 0.0]
            };
            let (worst, worst_i) = deviation(&self.pts[s_..t_], a, d);
            let worst_i = s_ + worst_i;
            if worst > RUN_DEVIATION && t_ - s_ > 2 {
                // split at the farthest point (it ends the first piece)
                let cut = (worst_i.max(s_ + 1).min(t_ - 2) + 1) as u32;
                self.stack.push((cut, t));
                self.stack.push((s, cut));
                continue;
            }
            let start = self.order.len() as u32;
            let (mut x_lo, mut x_hi) = (f64::INFINITY, f64::NEG_INFINITY);
            let mut prev = f64::NEG_INFINITY;
            let mut sorted = true;
            self.order
                .extend(self.pts[s_..t_].iter().zip(s..t).map(|(&q, i)| {
                    let x = (q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1];
                    // selects, not f64::min / max (whose NaN handling lengthens the chain; x is
                    // never NaN)
                    x_lo = if x < x_lo { x } else { x_lo };
                    x_hi = if x > x_hi { x } else { x_hi };
                    sorted &= prev <= x; // (the sort's own test, x never NaN)
                    prev = x;
                    (x, i)
                }));
            let members = &mut self.order[start as usize..];
            // nearly always sorted already (scan order along a wall); else insertion sort
            if !sorted {
                insertion_sort(members);
            }
            self.line2.extend(members.iter().map(|&(x, _)| {
                let (px, py) = (a[0] + x * d[0], a[1] + x * d[1]);
                px * px + py * py
            }));
            // the margin covers the rounding of every bound computed from the line
            let scale = a[0].abs() + a[1].abs() + x_lo.abs().max(x_hi.abs()) + 1.0;
            let e = worst * (1.0 + 1e-9) + 1e-12 * scale;
            let near = (segment_distance(a, d, x_lo, x_hi, [0.0, 0.0]) - e) * (1.0 - 1e-12) - 1e-12;
            self.runs.push(Run {
                a,
                d,
                e,
                x_lo,
                x_hi,
                start,
                end: self.order.len() as u32,
                near,
                virtual_points: s_ >= self.first_virtual,
            });
        }
        self.runs.sort_unstable_by(|p, q| p.near.total_cmp(&q.near));
    }
}

/// The largest `|(q - a) x d|` over `pts` (at least 0) and the first index holding it (0 if
/// it is 0), exactly as a scan with strict `>` finds them: four lanes, each keeping the first
/// index of its own maximum (the maximum of non-NaN values does not depend on the order, and the
/// first of the lanes' indices holding it is the first overall).
#[inline]
fn deviation(pts: &[[f64; 2]], a: [f64; 2], d: [f64; 2]) -> (f64, usize) {
    let dev = |q: [f64; 2]| ((q[0] - a[0]) * d[1] - (q[1] - a[1]) * d[0]).abs();
    let (mut acc, mut at) = ([0.0f64; 4], [0usize; 4]);
    let blocks = pts.chunks_exact(4);
    let rest = blocks.remainder();
    for (b, c) in blocks.enumerate() {
        for k in 0..4 {
            let n = dev(c[k]);
            let hit = n > acc[k];
            acc[k] = if hit { n } else { acc[k] };
            at[k] = if hit { 4 * b + k } else { at[k] };
        }
    }
    let (mut worst, mut worst_i) = (0.0f64, 0);
    for k in 0..4 {
        if acc[k] > worst || (acc[k] == worst && at[k] < worst_i) {
            worst = acc[k];
            worst_i = at[k];
        }
    }
    let base = pts.len() - rest.len();
    for (k, &q) in rest.iter().enumerate() {
        let n = dev(q);
        if n > worst {
            worst = n;
            worst_i = base + k;
        }
    }
    (worst, worst_i)
}

/// Sort by the first field, equal keys keeping their order (no NaN keys).
fn insertion_sort(members: &mut [(f64, u32)]) {
    for i in 1..members.len() {
        let mut j = i;
        while j > 0 && members[j - 1].0 > members[j].0 {
            members.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// Distance from `c` to the segment `a + x d`, `x` in `[x_lo, x_hi]` (`d` a unit vector).
#[inline]
pub(crate) fn segment_distance(a: [f64; 2], d: [f64; 2], x_lo: f64, x_hi: f64, c: [f64; 2]) -> f64 {
    let (wx, wy) = (c[0] - a[0], c[1] - a[1]);
    let x = (wx * d[0] + wy * d[1]).clamp(x_lo, x_hi);
    hypot(wx - x * d[0], wy - x * d[1])
}

#[cfg(test)]
mod tests;
