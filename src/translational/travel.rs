//! D1 `travel_distance` over runs of points: the travel to contact per direction bin
//! (`docs/ALGORITHM.md`, "D1").

use super::*;

/// Departure D1 on the runs of `runs` (the points `near` of [`obstacle_mf_travel`] split into
/// near-linear runs): the same result, bit for bit, visiting only the points that can be the
/// nearest contact. For each run, circle and bin of the run's window: the travel to contact with
/// any member is at least the contact of the circle inflated by the run's deviation `e` with
/// the run's line, a convex function of the position `x` along the line; the members are
/// visited outward from its minimum until that bound passes the best travel of the bin. The
/// (run, circle) pairs are taken nearest contact bound first (`pairs`: scratch), so that the
/// bins' best travels fall early and the bounds settle more bins of the later pairs.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn obstacle_mf_travel_runs(
    grid: &DirectionGrid,
    tables: &FootprintTables,
    circles: &[Circle],
    runs: &Runs,
    d_s: f64,
    t_threshold: f64,
    horizon: f64,
    best: &mut Vec<f64>,
    pairs: &mut Vec<(f64, u32, u32)>,
    out: &mut [f64],
) {
    let n = grid.len();
    best.clear();
    best.extend((0..n).map(|k| (t_threshold - tables.contour[k] - d_s).min(horizon)));
    // (run, circle) pairs nearest contact first: the bins' best travels fall early, so the
    // bounds settle more bins of the pairs that follow (any order gives the same minimum)
    pairs.clear();
    for (r, run) in runs.runs.iter().enumerate() {
        for (i, ci) in circles.iter().enumerate() {
            let rp = ci.radius + d_s + run.e;
            // no member is nearer to the circle's centre than this, so none is reached sooner
            let reach_lb =
                segment_distance(run.a, run.d, run.x_lo, run.x_hi, ci.center) - rp - 1e-9;
            pairs.push((reach_lb, r as u32, i as u32));
        }
    }
    pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    #[cfg(target_arch = "x86_64")]
    if crate::simd::avx2() {
        // SAFETY: the CPU supports AVX2 (checked just above).
        unsafe { travel_pairs_avx2(grid, circles, runs, d_s, pairs, best) };
    } else {
        travel_pairs::<false>(grid, circles, runs, d_s, pairs, best);
    }
    #[cfg(not(target_arch = "x86_64"))]
    travel_pairs::<false>(grid, circles, runs, d_s, pairs, best);
    for k in 0..n {
        let den = (t_threshold - tables.contour[k] - d_s).min(horizon);
        out[k] = if best[k] < den {
            (best[k] / den).clamp(0.0, 1.0)
        } else {
            1.0
        };
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn travel_pairs_avx2(
    grid: &DirectionGrid,
    circles: &[Circle],
    runs: &Runs,
    d_s: f64,
    pairs: &[(f64, u32, u32)],
    best: &mut [f64],
) {
    travel_pairs::<true>(grid, circles, runs, d_s, pairs, best);
}

/// The sweep of [`obstacle_mf_travel_runs`] (departure D1) over the (run, circle) `pairs`:
/// `best[k]` lowered to the smallest travel to contact along bin k of the members of each pair.
/// With `AVX` (only in code compiled for AVX2, [`travel_pairs_avx2`]) the bounds of four bins
/// are computed at once ([`bin_starts_avx2`], the same values as [`bin_start`]) and only the
/// bins they leave open are walked: most bins of a pair are settled by the bounds.
#[inline(always)]
pub(super) fn travel_pairs<const AVX: bool>(
    grid: &DirectionGrid,
    circles: &[Circle],
    runs: &Runs,
    d_s: f64,
    pairs: &[(f64, u32, u32)],
    best: &mut [f64],
) {
    let n = grid.len();
    let best = &mut best[..n];
    let (cos, sin) = (&grid.cos_table()[..n], &grid.sin_table()[..n]);
    for &(reach_lb, r, i) in pairs {
        let (run, i) = (&runs.runs[r as usize], i as usize);
        let ci = &circles[i];
        let members = &runs.order[run.start as usize..run.end as usize];
        let big_r = ci.radius + d_s;
        let rp = big_r + run.e;
        let rp2 = rp * rp * (1.0 + 1e-9);
        // the squared radius and the thresholds of window_decides
        let r2 = big_r * big_r;
        let (r2_lo, r2_hi, r2_far) = (
            r2 * (1.0 - WINDOW_MARGIN),
            r2 * (1.0 + WINDOW_MARGIN),
            r2 * 1e10,
        );
        // the bins where the circle can reach a member: the directions from the circle's
        // centre that meet the run's segment inflated by rp (a capsule)
        let (k0, count) = capsule_bins(grid, run, ci.center, rp);
        let mut cur = members.len() / 2;
        let geom = ReachPair::new(run, ci.center, rp);
        let lb = reach_lb.max(0.0);
        // the walk of bin kk (direction (c, s)) from its start: the members visited outward
        // from the bound's minimum; returns the bin's best travel
        let mut walk = |kk: usize, c: f64, s: f64, st: &BinStart, bk: f64| -> f64 {
            let BinStart {
                lo,
                hi,
                alpha,
                beta,
                a0,
                b0,
                xc,
                bound,
            } = *st;
            // lower bound at x below `bound`? (no square root)
            let below = |x: f64, bound: f64| {
                let a = a0 + alpha * x;
                let b = b0 + beta * x;
                let t = a - bound;
                t < 0.0 || t * t < rp2 - b * b
            };
            let mut bound = bound;
            // whether the member improves the bin's best travel (then in `best_k`)
            let visit = |idx: u32, best_k: &mut f64| {
                let p = runs.pts[idx as usize];
                // circle_travel and circle i's own window (window_decides), sharing the
                // products; the window is what window_holds tries first, the call is left
                // for the other circles and the edge cases
                let qx = p[0] - ci.center[0];
                let qy = p[1] - ci.center[1];
                let along = qx * c + qy * s;
                let cross = qx * s - qy * c;
                let rho2 = qx * qx + qy * qy;
                let cross2 = cross * cross;
                if rho2 <= r2 {
                    // circle_travel's margin case; window_decides' second case (the
                    // point is not at the centre when along * along > 0)
                    let ahead = if rho2 == 0.0 { c } else { along };
                    if ahead <= 0.0 || *best_k <= 0.0 {
                        return false;
                    }
                    if (rho2 < r2_lo && along * along > rho2 * 1e-14)
                        || window_holds(grid, circles, p, d_s, kk, i)
                    {
                        *best_k = 0.0;
                        return true;
                    }
                } else {
                    let disc = r2 - cross2;
                    if !(along > 0.0 && disc > 0.0) {
                        return false;
                    }
                    let v = (along - disc.sqrt()).max(0.0);
                    // window_decides' first case, with along > 0
                    if v < *best_k
                        && ((rho2 > r2_hi && rho2 < r2_far && cross2 < r2_lo)
                            || window_holds(grid, circles, p, d_s, kk, i))
                    {
                        *best_k = v;
                        return true;
                    }
                }
                false
            };
            let mut best_k = bk;
            cur = track_position(members, cur, xc);
            let pos = cur;
            // `bound` follows `best_k`, and a travel of 0 cannot be beaten (bk > 0 here)
            'walk: {
                for &(x, idx) in &members[pos..] {
                    if x > hi || !below(x, bound) {
                        break;
                    }
                    if visit(idx, &mut best_k) {
                        if best_k <= 0.0 {
                            break 'walk;
                        }
                        bound = best_k + 1e-9 * (1.0 + best_k.abs());
                    }
                }
                for &(x, idx) in members[..pos].iter().rev() {
                    if x < lo || !below(x, bound) {
                        break;
                    }
                    if visit(idx, &mut best_k) {
                        if best_k <= 0.0 {
                            break 'walk;
                        }
                        bound = best_k + 1e-9 * (1.0 + best_k.abs());
                    }
                }
            }
            best_k
        };
        // the cyclic range of bins as (at most) two plain ranges
        let k0 = k0.rem_euclid(n as isize) as usize;
        let head = count.min(n - k0);
        for (start, len) in [(k0, head), (0, count - head)] {
            let end = start + len;
            let mut k = start;
            // four bins at a time (fewer at the end), then the walks of those left open (one
            // call of `walk`, inlined)
            while k < end {
                let w = (end - k).min(4);
                let (bks, cs, sn) = (&best[k..k + w], &cos[k..k + w], &sin[k..k + w]);
                #[cfg(target_arch = "x86_64")]
                let (mut open, starts) = if AVX && w == 4 {
                    // SAFETY: the three slices hold four elements; AVX is set only in code
                    // compiled for AVX2 (travel_pairs_avx2)
                    unsafe { bin_starts_avx2(&geom, rp2, lb, bks, cs, sn) }
                } else {
                    bin_starts(&geom, rp2, lb, bks, cs, sn)
                };
                #[cfg(not(target_arch = "x86_64"))]
                let (mut open, starts) = bin_starts(&geom, rp2, lb, bks, cs, sn);
                while open != 0 {
                    let lane = open.trailing_zeros() as usize;
                    open &= open - 1;
                    let kk = k + lane;
                    let st = lane_start(&starts, lane);
                    best[kk] = walk(kk, cos[kk], sin[kk], &st, best[kk]);
                }
                k += w;
            }
        }
    }
}

/// Where the walk of one bin of a (run, circle) pair starts ([`bin_start`]): the positions
/// `[lo, hi]` and lines of [`Reach`], the position `xc` of the bound's minimum and the bound
/// `bound` on the travel (the bin's best travel with its margin).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct BinStart {
    lo: f64,
    hi: f64,
    alpha: f64,
    beta: f64,
    a0: f64,
    b0: f64,
    xc: f64,
    bound: f64,
}

/// The start of the walk of D1 for a bin of direction `(cs, sn)` whose best travel is `bk`
/// (the pair's lower bound `lb` on the travel, `rp2` its squared inflated radius with margin),
/// or `None` when the bounds settle the bin: `lb >= bk`, no member can lie in the window
/// ([`ReachPair::interval`]), or the convex lower bound `a(x) - sqrt(rp^2 - b(x)^2)` is not
/// below the bound at its minimum over the interval.
#[inline(always)]
pub(super) fn bin_start(
    geom: &ReachPair,
    rp2: f64,
    lb: f64,
    bk: f64,
    cs: f64,
    sn: f64,
) -> Option<BinStart> {
    // travels are >= 0: a bin already at 0 (a member inside the margin ahead) is settled
    if lb >= bk {
        return None;
    }
    let Reach {
        lo,
        hi,
        alpha,
        beta,
        a0,
        b0,
        inv_b,
    } = geom.interval(cs, sn)?;
    // the minimum of the convex bound over [lo, hi] (-alpha rp sign(beta), the sign taken by
    // a branch)
    let x_star = if beta.abs() > 1e-12 {
        let arp = alpha * geom.rp;
        let toward = if beta > 0.0 { -arp } else { arp };
        (toward - b0) * inv_b
    } else if alpha > 0.0 {
        lo
    } else {
        hi
    };
    let xc = x_star.clamp(lo, hi);
    let bound = bk + 1e-9 * (1.0 + bk.abs());
    // the bound at xc below `bound`? (no square root)
    let a = a0 + alpha * xc;
    let b = b0 + beta * xc;
    let t = a - bound;
    (t < 0.0 || t * t < rp2 - b * b).then_some(BinStart {
        lo,
        hi,
        alpha,
        beta,
        a0,
        b0,
        xc,
        bound,
    })
}

impl BinStart {
    /// The fields in the order of [`Starts`] (and of [`lane_start`]).
    #[inline(always)]
    fn fields(&self) -> [f64; 8] {
        [
            self.lo, self.hi, self.alpha, self.beta, self.a0, self.b0, self.xc, self.bound,
        ]
    }
}

/// The starts of four bins ([`bin_starts`]): the fields of [`BinStart`] in their order, each
/// for the four bins.
pub(super) type Starts = [[f64; 4]; 8];

/// The [`BinStart`] of lane `l` of `starts`.
#[inline(always)]
pub(super) fn lane_start(starts: &Starts, l: usize) -> BinStart {
    let v = |f: usize| starts[f][l];
    BinStart {
        lo: v(0),
        hi: v(1),
        alpha: v(2),
        beta: v(3),
        a0: v(4),
        b0: v(5),
        xc: v(6),
        bound: v(7),
    }
}

/// [`bin_start`] for up to four bins (best travels `bk`, directions `cos`, `sin`, of the same
/// length): bit `l` of the mask is set when bin `l` is to be walked, from lane `l` of the starts
/// ([`lane_start`]).
#[inline(always)]
pub(super) fn bin_starts(
    geom: &ReachPair,
    rp2: f64,
    lb: f64,
    bk: &[f64],
    cos: &[f64],
    sin: &[f64],
) -> (u32, Starts) {
    let mut starts = [[0.0; 4]; 8];
    let mut mask = 0;
    for (l, ((&b, &c), &s)) in bk.iter().zip(cos).zip(sin).take(4).enumerate() {
        if let Some(st) = bin_start(geom, rp2, lb, b, c, s) {
            for (v, x) in starts.iter_mut().zip(st.fields()) {
                v[l] = x;
            }
            mask |= 1 << l;
        }
    }
    (mask, starts)
}

/// [`bin_start`] for four bins at once (best travels `bk`, directions `cos`, `sin`, each of
/// four elements), operation for operation as it computes each (the same bits; tested):
/// bit `l` of the mask is set when bin `l` is to be walked, from lane `l` of the starts
/// ([`lane_start`]).
///
/// # Safety
///
/// Only in code compiled for AVX2; the three slices hold at least four elements.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn bin_starts_avx2(
    geom: &ReachPair,
    rp2: f64,
    lb: f64,
    bk: &[f64],
    cos: &[f64],
    sin: &[f64],
) -> (u32, Starts) {
    use std::arch::x86_64::*;
    // SAFETY: AVX2 is there (the caller's promise); each load reads four elements of a slice
    // that holds them
    unsafe {
        let set = |v: f64| _mm256_set1_pd(v);
        let abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
        let sign = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MIN));
        let abs = |v: __m256d| _mm256_and_pd(v, abs_mask);
        // m ? a : b, lane by lane
        let sel = |m: __m256d, a: __m256d, b: __m256d| _mm256_blendv_pd(b, a, m);
        let (add, sub, mul) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
        let (and, andnot, or) = (_mm256_and_pd, _mm256_andnot_pd, _mm256_or_pd);
        let gt = |a: __m256d, b: __m256d| _mm256_cmp_pd(a, b, _CMP_GT_OQ);
        let lt = |a: __m256d, b: __m256d| _mm256_cmp_pd(a, b, _CMP_LT_OQ);
        let zero = _mm256_setzero_pd();
        let bk = _mm256_loadu_pd(bk.as_ptr());
        // most bins are settled by lb >= bk alone (two thirds in the corridor scene)
        let open = _mm256_cmp_pd(set(lb), bk, _CMP_NGE_UQ);
        if _mm256_movemask_pd(open) == 0 {
            return (0, [[0.0; 4]; 8]);
        }
        let cs = _mm256_loadu_pd(cos.as_ptr());
        let sn = _mm256_loadu_pd(sin.as_ptr());
        // ReachPair::interval
        let (d0, d1) = (set(geom.d[0]), set(geom.d[1]));
        let (ac0, ac1) = (set(geom.ac[0]), set(geom.ac[1]));
        let alpha = add(mul(d0, cs), mul(d1, sn));
        let beta = sub(mul(d0, sn), mul(d1, cs));
        let a0 = add(mul(ac0, cs), mul(ac1, sn));
        let b0 = sub(mul(ac0, sn), mul(ac1, cs));
        let (rp, slack) = (set(geom.rp), set(geom.slack));
        let (x_lo, x_hi) = (set(geom.x_lo), set(geom.x_hi));
        let tiny = set(1e-12);
        let big_b = gt(abs(beta), tiny);
        let inv = _mm256_div_pd(set(1.0), beta);
        let x1 = mul(sub(set(-geom.rp), b0), inv);
        let x2 = mul(sub(rp, b0), inv);
        let first = lt(x1, x2);
        let (x_min, x_max) = (sel(first, x1, x2), sel(first, x2, x1));
        let (l, h) = (sub(x_min, slack), add(x_max, slack));
        let lo = sel(big_b, sel(gt(l, x_lo), l, x_lo), x_lo);
        let hi = sel(big_b, sel(lt(h, x_hi), h, x_hi), x_hi);
        let inv_b = and(big_b, inv);
        let none_b = andnot(big_b, gt(abs(b0), set(geom.rp * (1.0 + 1e-9))));
        let big_a = gt(abs(alpha), tiny);
        let xa = _mm256_div_pd(sub(set(-geom.ea), a0), alpha);
        let ahead = gt(alpha, zero);
        let l = sub(xa, slack);
        let lo = sel(and(and(big_a, ahead), gt(l, lo)), l, lo);
        let h = add(xa, slack);
        let hi = sel(andnot(ahead, and(big_a, lt(h, hi))), h, hi);
        let none_a = andnot(big_a, lt(a0, set(-geom.ea - 1e-9)));
        let reach = andnot(or(none_b, none_a), _mm256_cmp_pd(lo, hi, _CMP_LE_OQ));
        // bin_start
        let arp = mul(alpha, rp);
        let toward = sel(gt(beta, zero), _mm256_xor_pd(arp, sign), arp);
        let x_star = sel(big_b, mul(sub(toward, b0), inv_b), sel(ahead, lo, hi));
        let xc = sel(lt(x_star, lo), lo, x_star);
        let xc = sel(gt(xc, hi), hi, xc);
        let bound = add(bk, mul(set(1e-9), add(set(1.0), abs(bk))));
        let a = add(a0, mul(alpha, xc));
        let b = add(b0, mul(beta, xc));
        let t = sub(a, bound);
        let below = or(lt(t, zero), lt(mul(t, t), sub(set(rp2), mul(b, b))));
        let walk = and(and(open, reach), below);
        let mask = _mm256_movemask_pd(walk) as u32;
        let mut starts = [[0.0; 4]; 8];
        if mask != 0 {
            for (o, v) in starts
                .iter_mut()
                .zip([lo, hi, alpha, beta, a0, b0, xc, bound])
            {
                _mm256_storeu_pd(o.as_mut_ptr(), v);
            }
        }
        (mask, starts)
    }
}
