//! The nearest point whose collision window (eq. 3) covers each bin, per circle and run: what
//! the obstacle MF of eq. 4 needs (`docs/ALGORITHM.md`, "Translational motion").

use super::*;

/// A run and a circle (centre `c`, inflated radius `rp` = radius + d_s + the run's deviation),
/// with everything of [`ReachPair::interval`] that does not depend on the bin.
#[derive(Debug, Clone, Copy)]
pub(super) struct ReachPair {
    /// The run's origin relative to the circle's centre.
    pub(super) ac: [f64; 2],
    /// The run's unit direction.
    pub(super) d: [f64; 2],
    pub(super) x_lo: f64,
    pub(super) x_hi: f64,
    pub(super) rp: f64,
    pub(super) slack: f64,
    /// The run's deviation with its rounding margin.
    pub(super) ea: f64,
}

impl ReachPair {
    /// The pair of `run` and the circle of centre `c`, inflated radius `rp`.
    #[inline(always)]
    pub(super) fn new(run: &Run, c: [f64; 2], rp: f64) -> Self {
        let (lo, hi) = (run.x_lo, run.x_hi);
        ReachPair {
            ac: [run.a[0] - c[0], run.a[1] - c[1]],
            d: run.d,
            x_lo: lo,
            x_hi: hi,
            rp,
            slack: 1e-9 * (1.0 + lo.abs().max(hi.abs())),
            ea: run.e * (1.0 + 1e-9) + 1e-12,
        }
    }

    /// The interval of positions `x` along the run where a member can lie in the window of
    /// eq. 3 of the circle for the bin direction `(cs, sn)`: `|b(x)| <= rp` and `a(x) > -e`,
    /// with `a`, `b` the coordinates of the run's line point relative to the circle's centre
    /// along and across the direction, or `None`.
    #[inline(always)]
    pub(super) fn interval(&self, cs: f64, sn: f64) -> Option<Reach> {
        let (ac, d, rp, slack, ea) = (self.ac, self.d, self.rp, self.slack, self.ea);
        let alpha = d[0] * cs + d[1] * sn;
        let beta = d[0] * sn - d[1] * cs;
        let a0 = ac[0] * cs + ac[1] * sn;
        let b0 = ac[0] * sn - ac[1] * cs;
        let (mut lo, mut hi) = (self.x_lo, self.x_hi);
        // the values are finite (finite points): plain comparisons give what `f64::max` and
        // `f64::min` give, in one instruction each
        let inv_b = if beta.abs() > 1e-12 {
            let inv = 1.0 / beta;
            let x1 = (-rp - b0) * inv;
            let x2 = (rp - b0) * inv;
            let (x_min, x_max) = if x1 < x2 { (x1, x2) } else { (x2, x1) };
            let (l, h) = (x_min - slack, x_max + slack);
            lo = if l > lo { l } else { lo };
            hi = if h < hi { h } else { hi };
            inv
        } else if b0.abs() > rp * (1.0 + 1e-9) {
            return None;
        } else {
            0.0
        };
        if alpha.abs() > 1e-12 {
            let xa = (-ea - a0) / alpha;
            if alpha > 0.0 {
                let l = xa - slack;
                lo = if l > lo { l } else { lo };
            } else {
                let h = xa + slack;
                hi = if h < hi { h } else { hi };
            }
        } else if a0 < -ea - 1e-9 {
            return None;
        }
        (lo <= hi).then_some(Reach {
            lo,
            hi,
            alpha,
            beta,
            a0,
            b0,
            inv_b,
        })
    }
}

/// The result of [`ReachPair::interval`]: the positions `[lo, hi]`, the lines
/// `a(x) = a0 + alpha x`, `b(x) = b0 + beta x`, and `1 / beta` (0 for `beta` near 0).
#[derive(Debug, Clone, Copy)]
pub(super) struct Reach {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) alpha: f64,
    pub(super) beta: f64,
    pub(super) a0: f64,
    pub(super) b0: f64,
    pub(super) inv_b: f64,
}

/// The interval minimum of eq. 4 (and of the free distance of eq. 15) on runs: for every bin,
/// the smallest range `|P|` among the members of the runs of `runs` with at least `min_members`
/// members, with `|P| < limit` (real points only unless `virtual_points`) whose window of
/// eq. 3 (union over `circles`, inflated by `d_s`) holds the bin; `limit` where none does. The same values, bit for bit, as painting every
/// window in ascending order of range: for each run, circle and bin, members are visited
/// outward from the run's point nearest the robot, within the positions that can lie in the
/// window, until the run's line (less its deviation) is farther than the best range.
/// Each circle's walk tests the members against that circle's window only (the union is
/// the union of the walks).
#[allow(clippy::too_many_arguments)]
pub(crate) fn nearest_in_windows(
    grid: &DirectionGrid,
    circles: &[Circle],
    d_s: f64,
    runs: &Runs,
    limit: f64,
    virtual_points: bool,
    min_members: usize,
    out: &mut Vec<f64>,
) {
    let n = grid.len();
    out.clear();
    out.resize(n, limit);
    for run in &runs.runs {
        if (run.virtual_points && !virtual_points) || ((run.end - run.start) as usize) < min_members
        {
            continue;
        }
        let members = &runs.order[run.start as usize..run.end as usize];
        let line2s = &runs.line2[run.start as usize..run.end as usize];
        // |A + x d| is smallest at x0
        let x0 = -(run.a[0] * run.d[0] + run.a[1] * run.d[1]);
        let pos0 = members.partition_point(|e| e.0 < x0);
        let line2 = |x: f64| {
            let (px, py) = (run.a[0] + x * run.d[0], run.a[1] + x * run.d[1]);
            px * px + py * py
        };
        // members whose line point is at least this far (squared) cannot beat `best`
        let limit2 = |best: f64| {
            let l = best + run.e;
            l * l * (1.0 + 1e-9) + 1e-12
        };
        for ci in circles {
            let big_r = ci.radius + d_s;
            let rp = big_r + run.e;
            let (k0, count) = capsule_bins(grid, run, ci.center, rp);
            let geom = ReachPair::new(run, ci.center, rp);
            let mut cur = pos0;
            let mut k = k0.rem_euclid(n as isize) as usize;
            for _ in 0..count {
                let kk = k;
                k += 1;
                if k == n {
                    k = 0;
                }
                let mut best = out[kk];
                if run.near >= best {
                    continue;
                }
                let (cs, sn) = (grid.cos(kk), grid.sin(kk));
                let Some(Reach { lo, hi, .. }) = geom.interval(cs, sn) else {
                    continue;
                };
                let xc = x0.clamp(lo, hi);
                let mut lim = limit2(best);
                if line2(xc) >= lim {
                    continue;
                }
                let pos = if xc == x0 {
                    pos0
                } else {
                    cur = track_position(members, cur, xc);
                    cur
                };
                // this circle's window only: a member held by another circle's window lies
                // in that circle's reach interval and bins and is found by that circle's walk
                for j in pos..members.len() {
                    let (x, m) = members[j];
                    if x > hi || line2s[j] >= lim {
                        break;
                    }
                    let d = runs.dist[m as usize];
                    if d < best && circle_window_holds(grid, ci, runs.pts[m as usize], d_s, kk) {
                        best = d;
                        lim = limit2(d);
                    }
                }
                for j in (0..pos).rev() {
                    let (x, m) = members[j];
                    if x < lo || line2s[j] >= lim {
                        break;
                    }
                    let d = runs.dist[m as usize];
                    if d < best && circle_window_holds(grid, ci, runs.pts[m as usize], d_s, kk) {
                        best = d;
                        lim = limit2(d);
                    }
                }
                out[kk] = best;
            }
        }
    }
}

/// Buffers of [`nearest_in_windows_of`]; no allocation once warm.
#[derive(Debug, Clone, Default)]
pub(crate) struct MinimumScratch {
    arcs: ArcMinimum,
    spans: SpanScratch,
    sparse: Vec<(f64, [f64; 2])>,
    part: Vec<f64>,
}

/// Buffers of [`nearest_in_point_windows`]: the spans of one circle's windows and the points'
/// coordinates; no allocation once warm.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpanScratch {
    spans: Vec<i32>,
    coords: Vec<f64>,
    /// The windows of one circle to record, a bit each ([`windows_to_record`]).
    pub(super) record: Vec<u64>,
}

/// In a dense scan, runs of at least this many members go through the sweep of
/// [`nearest_in_windows`]; the points of shorter runs are taken one by one.
pub(crate) const SWEEP_MIN_MEMBERS: usize = 32;

/// A scan is dense (worth the runs for eq. 4 and 15) when it has at least this many points
/// within `t_l_th` per direction bin. Only speed depends on it (both ways give the same bits).
/// With the single-precision estimates the windows one by one are the faster way up to about
/// 4 points per bin (corridor scene, paper mode: 2.7 per bin 58-60 -> 42-45 us, 3.8 per bin
/// 120 -> 113-115 us; 7.6 per bin 97 against 107-118, 9.5 per bin 235 against 273-277 us for
/// the runs); it was 2 before them.
pub(crate) const DENSE_POINTS_PER_BIN: usize = 4;

/// Interval minimum of eq. 4 / eq. 15 (see [`nearest_in_point_windows`]) over the points
/// `near`. With `runs` (the same points as near-linear runs, for a dense scan) the long runs
/// are swept ([`nearest_in_windows`], whose cost per run does not grow with its member count)
/// and only the members of short runs are taken one by one; the minimum of the two parts is
/// the same, bit for bit.
#[allow(clippy::too_many_arguments)]
pub(crate) fn nearest_in_windows_of(
    grid: &DirectionGrid,
    circles: &[Circle],
    d_s: f64,
    near: &[(f64, [f64; 2])],
    runs: Option<&Runs>,
    virtual_points: bool,
    limit: f64,
    scratch: &mut MinimumScratch,
    out: &mut Vec<f64>,
) {
    let s = scratch;
    let Some(runs) = runs else {
        nearest_in_point_windows(
            grid,
            circles,
            d_s,
            near,
            limit,
            &mut s.arcs,
            &mut s.spans,
            out,
        );
        return;
    };
    nearest_in_windows(
        grid,
        circles,
        d_s,
        runs,
        limit,
        virtual_points,
        SWEEP_MIN_MEMBERS,
        out,
    );
    s.sparse.clear();
    for run in &runs.runs {
        if (run.virtual_points && !virtual_points)
            || (run.end - run.start) as usize >= SWEEP_MIN_MEMBERS
        {
            continue;
        }
        for &(_, m) in &runs.order[run.start as usize..run.end as usize] {
            s.sparse.push((runs.dist[m as usize], runs.pts[m as usize]));
        }
    }
    nearest_in_point_windows(
        grid,
        circles,
        d_s,
        &s.sparse,
        limit,
        &mut s.arcs,
        &mut s.spans,
        &mut s.part,
    );
    for (o, &v) in out.iter_mut().zip(&s.part) {
        *o = if v < *o { v } else { *o };
    }
}

/// Interval minimum of eq. 4 (and of eq. 15's free distance, with one circle of radius
/// `w_min / 2 + d_s` at the origin and `d_s = 0`): `out[k]` = the smallest `|P_j|` among the
/// points `near` (`(|P|, P)`) whose window (union over `circles`, eq. 3) holds bin k, or
/// `limit` where none does (points at `limit` or farther are skipped). Each window is located
/// in O(1) ([`estimate_spans`], in a vectorised loop) and, unless a neighbour's window holds it
/// ([`windows_to_record`]; points in scan order leave most windows out), recorded in O(1)
/// ([`ArcMinimum`]); no sorting. Any order of the points gives the same values.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn nearest_in_point_windows(
    grid: &DirectionGrid,
    circles: &[Circle],
    d_s: f64,
    near: &[(f64, [f64; 2])],
    limit: f64,
    table: &mut ArcMinimum,
    scratch: &mut SpanScratch,
    out: &mut Vec<f64>,
) {
    let n = grid.len();
    table.reset(n);
    let bins_per_rad = n as f64 / TAU;
    let m = near.len();
    let SpanScratch {
        spans,
        coords,
        record,
    } = scratch;
    if spans.len() < 2 * m {
        spans.resize(2 * m, 0);
    }
    let (firsts, counts) = spans[..2 * m].split_at_mut(m);
    // the coordinates and ranges apart (contiguous loads for the single-precision estimates
    // and for the neighbours' test)
    coords.clear();
    coords.extend(near.iter().map(|e| e.1[0]));
    coords.extend(near.iter().map(|e| e.1[1]));
    coords.extend(near.iter().map(|e| e.0));
    let (xs, rest) = coords.split_at(m);
    let (ys, ds) = rest.split_at(m);
    for ci in circles {
        // the spans first, in a loop without branches (vectorised), then the windows to
        // record (a neighbour's holding none of them), then their records
        estimate_spans(bins_per_rad, n, ci, near, xs, ys, d_s, firsts, counts);
        windows_to_record(n, firsts, counts, ds, limit, record);
        for (w, &word) in record.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let j = (w << 6) | bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let (d, p) = near[j];
                let (first, count) = span_or_exact((firsts[j], counts[j]), grid, ci, p, d_s);
                table.paint(first, count, d);
            }
        }
    }
    table.finish(limit, out);
}

/// Whether the window of span `(fa, ca)` holds the window of span `(fb, cb)` (cyclic spans of
/// a grid of `n` bins, counts below `n`; a count of -1, a span not yet decided, holds nothing
/// and is held by nothing).
#[inline(always)]
pub(super) fn span_holds(n: i32, fa: i32, ca: i32, fb: i32, cb: i32) -> bool {
    let off = fb - fa;
    let off = if off < 0 { off + n } else { off };
    (ca >= 0) & (cb >= 0) & (off + cb <= ca)
}

/// Whether window j (of spans `firsts`, `counts` and ranges `ds`, in the order of the points)
/// is to be recorded: its range is below `limit` and no neighbour's window that comes before
/// it in the order (range, index) holds it (that of j - 1 with `ds[j - 1] <= ds[j]`, or of
/// j + 1 with `ds[j + 1] < ds[j]`).
#[inline(always)]
pub(super) fn records_window(
    n: i32,
    firsts: &[i32],
    counts: &[i32],
    ds: &[f64],
    limit: f64,
    j: usize,
) -> bool {
    let m = ds.len();
    let (f, c, d) = (firsts[j], counts[j], ds[j]);
    let before = j > 0 && span_holds(n, firsts[j - 1], counts[j - 1], f, c) && ds[j - 1] <= d;
    let after = j + 1 < m && span_holds(n, firsts[j + 1], counts[j + 1], f, c) && ds[j + 1] < d;
    !(before || after || d >= limit)
}

/// The windows of one circle to record for the interval minimum (eq. 4, 15), one bit each
/// (bit `j % 64` of `bits[j / 64]`, see [`records_window`]): those a neighbour's window holds
/// are left out. That changes no bin's minimum: following the neighbours down the order
/// (range, index) ends at a window that is recorded, holds the one left out, and has a
/// range no larger (or one at `limit` or beyond, and then so is the range of the window left
/// out). Along a wall the windows of neighbouring beams often hold the same bins (their edges
/// move by less than a bin from beam to beam): 57-67 % of the windows of the corridor scene.
/// On x86-64 CPUs with AVX2 (checked at run time) eight windows at a time; the same bits.
pub(super) fn windows_to_record(
    n: usize,
    firsts: &[i32],
    counts: &[i32],
    ds: &[f64],
    limit: f64,
    bits: &mut Vec<u64>,
) {
    let m = firsts.len().min(counts.len()).min(ds.len());
    let (firsts, counts, ds) = (&firsts[..m], &counts[..m], &ds[..m]);
    bits.clear();
    bits.resize(m.div_ceil(64), 0);
    #[cfg(target_arch = "x86_64")]
    let j = if crate::simd::avx2() {
        // SAFETY: the CPU supports AVX2 (checked just above).
        unsafe { windows_to_record_avx2(n, firsts, counts, ds, limit, bits) }
    } else {
        0
    };
    #[cfg(not(target_arch = "x86_64"))]
    let j = 0;
    let ni = n as i32;
    for i in j..m {
        bits[i >> 6] |= (records_window(ni, firsts, counts, ds, limit, i) as u64) << (i & 63);
    }
}

/// [`records_window`] for the windows 8 to `8 k - 1` (the largest `k` with `8 k < m`), eight at a
/// time; the rest (the first eight and the last ones) are left to the caller. Returns `8 k`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn windows_to_record_avx2(
    n: usize,
    firsts: &[i32],
    counts: &[i32],
    ds: &[f64],
    limit: f64,
    bits: &mut [u64],
) -> usize {
    use std::arch::x86_64::*;
    let m = firsts.len().min(counts.len()).min(ds.len());
    let ni = n as i32;
    for i in 0..8.min(m) {
        bits[i >> 6] |= (records_window(ni, firsts, counts, ds, limit, i) as u64) << (i & 63);
    }
    if m < 8 {
        return m;
    }
    let mut i = 8;
    // SAFETY: AVX2 is enabled for this function; every load reads 8 elements (4 for the
    // ranges) from index i - 1 >= 7 up to i + 8 < m of slices at least m long, and the
    // masks go to word i / 64 < bits.len() (bit i % 64, a multiple of 8, and the 7 above it).
    unsafe {
        let vn = _mm256_set1_epi32(ni);
        let minus_one = _mm256_set1_epi32(-1);
        let vlimit = _mm256_set1_pd(limit);
        let load = |v: &[i32], o: usize| _mm256_loadu_si256(v.as_ptr().add(o) as *const __m256i);
        let loadd = |o: usize| _mm256_loadu_pd(ds.as_ptr().add(o));
        // span_holds, 8 lanes (all ones where a holds b)
        let holds = |fa: __m256i, ca: __m256i, fb: __m256i, cb: __m256i| {
            let off = _mm256_sub_epi32(fb, fa);
            let off = _mm256_add_epi32(
                off,
                _mm256_and_si256(_mm256_cmpgt_epi32(_mm256_setzero_si256(), off), vn),
            );
            let decided = _mm256_and_si256(
                _mm256_cmpgt_epi32(ca, minus_one),
                _mm256_cmpgt_epi32(cb, minus_one),
            );
            _mm256_andnot_si256(_mm256_cmpgt_epi32(_mm256_add_epi32(off, cb), ca), decided)
        };
        // the low 32 bits of each 64-bit lane of two masks as one 8-lane mask
        let pack = |lo: __m256d, hi: __m256d| {
            let idx = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
            let l = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(lo), idx);
            let h = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(hi), idx);
            _mm256_permute2x128_si256(l, h, 0x20)
        };
        while i + 8 < m {
            let (fc, cc) = (load(firsts, i), load(counts, i));
            let before = holds(load(firsts, i - 1), load(counts, i - 1), fc, cc);
            let after = holds(load(firsts, i + 1), load(counts, i + 1), fc, cc);
            let (d0, d1) = (loadd(i), loadd(i + 4));
            let before_d = pack(
                _mm256_cmp_pd(loadd(i - 1), d0, _CMP_LE_OQ),
                _mm256_cmp_pd(loadd(i + 3), d1, _CMP_LE_OQ),
            );
            let after_d = pack(
                _mm256_cmp_pd(loadd(i + 1), d0, _CMP_LT_OQ),
                _mm256_cmp_pd(loadd(i + 5), d1, _CMP_LT_OQ),
            );
            let far = pack(
                _mm256_cmp_pd(d0, vlimit, _CMP_GE_OQ),
                _mm256_cmp_pd(d1, vlimit, _CMP_GE_OQ),
            );
            let skip = _mm256_or_si256(
                _mm256_or_si256(
                    _mm256_and_si256(before, before_d),
                    _mm256_and_si256(after, after_d),
                ),
                far,
            );
            let keep = !_mm256_movemask_ps(_mm256_castsi256_ps(skip)) as u64 & 0xff;
            bits[i >> 6] |= keep << (i & 63);
            i += 8;
        }
    }
    i
}

/// Whether some circle's window of eq. 3 for `p` holds bin `k` (the test `blocks` makes on the
/// grid, decided exactly as `grid.arc` decides it); circle `first` is tried first.
#[inline(never)]
pub(super) fn window_holds(
    grid: &DirectionGrid,
    circles: &[Circle],
    p: [f64; 2],
    d_s: f64,
    k: usize,
    first: usize,
) -> bool {
    let (c, s) = (grid.cos(k), grid.sin(k));
    let mut unsure = false;
    let mut check = |ci: &Circle| match window_decides(ci, p, ci.radius + d_s, c, s) {
        Some(inside) => inside,
        None => {
            unsure = true;
            false
        }
    };
    if check(&circles[first]) {
        return true;
    }
    for (i, ci) in circles.iter().enumerate() {
        if i != first && check(ci) {
            return true;
        }
    }
    unsure
        && circles.iter().any(|ci| {
            let (beta, half) = circle_window(ci, p, d_s);
            grid.arc(beta, half).contains(k)
        })
}

/// The bins (first bin, count; cyclic) of the directions from `c` that meet the segment of
/// `run` inflated by `rad`, with two bins to spare on each side; every bin when `c` lies
/// within `rad` of the segment.
pub(super) fn capsule_bins(
    grid: &DirectionGrid,
    run: &Run,
    c: [f64; 2],
    rad: f64,
) -> (isize, usize) {
    let n = grid.len();
    if segment_distance(run.a, run.d, run.x_lo, run.x_hi, c) <= rad * (1.0 + 1e-9) + 1e-9 {
        return (0, n);
    }
    // the fast atan2 (error 2e-10 rad, and about 1e-8 rad for asin near 1 from the square
    // root) is far inside the two bins to spare: the same bins can be reached
    let end = |x: f64| {
        let (px, py) = (
            run.a[0] + x * run.d[0] - c[0],
            run.a[1] + x * run.d[1] - c[1],
        );
        let r2 = px * px + py * py;
        // asin(min(rad / r, 1))
        let half = if rad * rad >= r2 {
            FRAC_PI_2
        } else {
            atan2_fast_first_quadrant::<false>(rad, (r2 - rad * rad).sqrt())
        };
        (atan2_fast_with::<false>(py, px), half)
    };
    let (ta, ha) = end(run.x_lo);
    let (tb, hb) = end(run.x_hi);
    let tb = ta + wrap_near(tb - ta);
    let lo = (ta - ha).min(tb - hb);
    let hi = (ta + ha).max(tb + hb);
    let step = grid.step();
    let k_lo = ((lo + PI) / step).floor() as isize - 2;
    let k_hi = ((hi + PI) / step).ceil() as isize + 2;
    (k_lo, ((k_hi - k_lo + 1).max(0) as usize).min(n))
}

/// The first index of `members` (sorted by `x`) whose `x` is not below `xc`, i.e.
/// `members.partition_point(|e| e.0 < xc)`, found by stepping from `cur` (the answer for a
/// nearby `xc`, as from the previous bin) and falling back to the binary search after a few
/// steps. The same index, always.
#[inline(always)]
pub(super) fn track_position(members: &[(f64, u32)], cur: usize, xc: f64) -> usize {
    const STEPS: usize = 8;
    let mut pos = cur.min(members.len());
    if xc.is_nan() {
        return members.partition_point(|e| e.0 < xc);
    }
    for _ in 0..STEPS {
        if pos < members.len() && members[pos].0 < xc {
            pos += 1;
        } else if pos > 0 && members[pos - 1].0 >= xc {
            pos -= 1;
        } else {
            return pos;
        }
    }
    members.partition_point(|e| e.0 < xc)
}

/// Paper-mode obstacle MF (eq. 3, 4) from the interval minimum of [`nearest_in_point_windows`]
/// (`nearest[k]` = the smallest `|P_j|` whose window holds bin k, `t_threshold` where none).
pub(crate) fn obstacle_mf_from_nearest(
    tables: &FootprintTables,
    nearest: &[f64],
    d_s: f64,
    t_threshold: f64,
    out: &mut [f64],
) {
    let n = out.len();
    let (nearest, contour) = (&nearest[..n], &tables.contour[..n]);
    #[cfg(target_arch = "x86_64")]
    {
        if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { grades_from_nearest_avx2(contour, nearest, d_s, t_threshold, out) };
            return;
        }
    }
    grades_from_nearest(contour, nearest, d_s, t_threshold, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn grades_from_nearest_avx2(
    contour: &[f64],
    nearest: &[f64],
    d_s: f64,
    t_threshold: f64,
    out: &mut [f64],
) {
    grades_from_nearest(contour, nearest, d_s, t_threshold, out);
}

/// The loop of [`obstacle_mf_from_nearest`] (eq. 3, 4): the grade of every bin computed and
/// kept where a window holds the bin, a select instead of a branch, so that it vectorises (for
/// 4 lanes in [`grades_from_nearest_avx2`]).
#[inline(always)]
pub(super) fn grades_from_nearest(
    contour: &[f64],
    nearest: &[f64],
    d_s: f64,
    t_threshold: f64,
    out: &mut [f64],
) {
    for ((o, &d), &l) in out.iter_mut().zip(nearest).zip(contour) {
        let grade = obstacle_grade(d - l - d_s, l, d_s, t_threshold);
        *o = if d < t_threshold { grade } else { 1.0 };
    }
}
