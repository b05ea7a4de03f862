//! Translational motion (paper section 3.1; `docs/ALGORITHM.md`, "Readings of the paper"):
//! collision windows and the obstacle MF (eq. 3, 4), the goal MF (eq. 5, 6), mixing and
//! defuzzification (eq. 7-9).

#[cfg(any(target_arch = "x86_64", test))]
use crate::angle::{atan2_f32, atan2_f32_first_quadrant, ATAN2_F32_ERROR};
use crate::angle::{atan2_fast_first_quadrant, atan2_fast_with, wrap, ATAN2_FAST_ERROR};
use crate::distance::hypot;
use crate::footprint::{Circle, FootprintTables};
use crate::gaps::{segment_distance, Run, Runs};
use crate::grid::{wrap_diff, wrap_near, ArcMinimum, DirectionGrid, MinPainter};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The collision window of one footprint circle for point `p` (eq. 3; `docs/ALGORITHM.md`,
/// "Readings of the paper"): the travel directions `phi` with `|wrap(phi - center)| < half` bring
/// the circle, inflated by `d_s`, onto `p`. Returns `(center, half)`; `half = pi/2` when `p` is
/// already inside the margin.
#[inline]
pub fn circle_window(circle: &Circle, p: [f64; 2], d_s: f64) -> (f64, f64) {
    let qx = p[0] - circle.center[0];
    let qy = p[1] - circle.center[1];
    let rho = hypot(qx, qy);
    let big_r = circle.radius + d_s;
    let beta = qy.atan2(qx);
    if rho > big_r {
        (beta, (big_r / rho).asin())
    } else {
        (beta, FRAC_PI_2)
    }
}

/// Whether travel direction `phi` is blocked by point `p` (the window of eq. 3: the union
/// over circles of [`circle_window`]).
pub fn blocks(circles: &[Circle], p: [f64; 2], d_s: f64, phi: f64) -> bool {
    circles.iter().any(|c| {
        let (beta, half) = circle_window(c, p, d_s);
        wrap(phi - beta).abs() < half
    })
}

/// Grade of eq. 3 inside a window: `clamp((dist - l_R - d_s) / (t_l_th - l_R - d_s), 0, 1)`.
/// In paper mode `dist - l_R - d_s` is `|P_j| - l_R(phi) - d_s`; with departure D1 it is the
/// travel distance to contact (see [`travel_distance`]), passed as `clear` with `l_r_ds = 0`.
#[inline]
pub fn obstacle_grade(clear: f64, contour: f64, d_s: f64, t_threshold: f64) -> f64 {
    ((clear) / (t_threshold - contour - d_s)).clamp(0.0, 1.0)
}

/// Departure D1: how far the footprint can translate along the unit direction `(c, s)` before a
/// circle inflated by `d_s` touches `p`; `None` if no circle's window holds the direction.
/// For the body circle and a point straight ahead this equals `|P| - r - d_s`, the paper's
/// numerator of eq. 3.
#[inline]
pub fn travel_distance(circles: &[Circle], p: [f64; 2], d_s: f64, c: f64, s: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for ci in circles {
        if let Some(d) = circle_travel(ci, p, d_s, c, s) {
            best = Some(best.map_or(d, |b: f64| b.min(d)));
        }
    }
    best
}

/// One circle's part of [`travel_distance`].
#[inline]
fn circle_travel(ci: &Circle, p: [f64; 2], d_s: f64, c: f64, s: f64) -> Option<f64> {
    let qx = p[0] - ci.center[0];
    let qy = p[1] - ci.center[1];
    let big_r = ci.radius + d_s;
    let along = qx * c + qy * s;
    let cross = qx * s - qy * c;
    let rho2 = qx * qx + qy * qy;
    if rho2 <= big_r * big_r {
        // inside the margin: directions that approach are blocked at once. A point exactly at
        // the circle's centre has no direction; like the window (atan2(0, 0) = 0) it blocks
        // the forward half-plane.
        let along = if rho2 == 0.0 { c } else { along };
        if along > 0.0 {
            Some(0.0)
        } else {
            None
        }
    } else {
        let disc = big_r * big_r - cross * cross;
        if along > 0.0 && disc > 0.0 {
            Some((along - disc.sqrt()).max(0.0))
        } else {
            None
        }
    }
}

/// Relative margin of the fast window test ([`window_holds`]).
const WINDOW_MARGIN: f64 = 1e-7;

/// Whether bin `k` lies in the window of eq. 3 of circle `ci` for point `p`, i.e.
/// `grid.arc(circle_window(ci, p, d_s)).contains(k)`: `Some` when cross and dot products
/// decide it with a margin far above every rounding error, `None` when the bin is (nearly) on
/// the window's edge.
#[inline]
pub(crate) fn window_decides(ci: &Circle, p: [f64; 2], big_r: f64, c: f64, s: f64) -> Option<bool> {
    let qx = p[0] - ci.center[0];
    let qy = p[1] - ci.center[1];
    let along = qx * c + qy * s;
    let cross = qx * s - qy * c;
    let rho2 = qx * qx + qy * qy;
    let r2 = big_r * big_r;
    if rho2 > r2 * (1.0 + WINDOW_MARGIN) && rho2 < r2 * 1e10 {
        // half-width asin(R / rho) < pi / 2: inside iff along > 0 and |cross| < R
        if along <= 0.0 || cross * cross > r2 * (1.0 + WINDOW_MARGIN) {
            Some(false)
        } else if cross * cross < r2 * (1.0 - WINDOW_MARGIN) {
            Some(true)
        } else {
            None
        }
    } else if rho2 < r2 * (1.0 - WINDOW_MARGIN) {
        // half-width pi / 2: inside iff along > 0
        if along * along > rho2 * 1e-14 {
            Some(along > 0.0)
        } else {
            None
        }
    } else {
        None
    }
}

/// The window of eq. 3 of every point of `near` (coordinates also as `xs`, `ys`) as a span of
/// bins into `firsts`, `counts` (count -1: the next path decides, [`span_or_exact`]). On x86-64
/// CPUs with AVX2 and FMA (checked at run time), for N <= [`F32_MAX_DIRECTIONS`]: the
/// single-precision estimates of [`span_f32`], 8 points at a time; otherwise
/// [`window_edges`] and [`span_of_edges`] in a loop without branches that the compiler
/// vectorises, for 4 lanes with fused multiply-adds where AVX2 and FMA are there, else for 2.
/// (Not AVX-512: 8 lanes of `f64` made paper mode 10 % faster but the default mode 3-5 % slower,
/// likely from a lower clock after them; BENCHMARKS.md.) The estimates only locate bins (see
/// [`EDGE_MARGIN`], [`margin_f32`]), so the results are the same on every CPU.
#[allow(clippy::too_many_arguments)]
fn estimate_spans(
    bins_per_rad: f64,
    n: usize,
    ci: &Circle,
    near: &[(f64, [f64; 2])],
    xs: &[f64],
    ys: &[f64],
    d_s: f64,
    firsts: &mut [i32],
    counts: &mut [i32],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::simd::avx2_fma() {
            if n <= F32_MAX_DIRECTIONS && (1e-6..=1e6).contains(&(ci.radius + d_s)) {
                // SAFETY: the CPU supports AVX2 and FMA (checked just above).
                unsafe { estimate_spans_f32_avx2(n, ci, xs, ys, d_s, firsts, counts) };
            } else {
                // SAFETY: as above.
                unsafe { estimate_spans_avx2(bins_per_rad, n, ci, near, d_s, firsts, counts) };
            }
            return;
        }
    }
    // (the single-precision loop, which reads the coordinates apart, is x86-64 only)
    let _ = (xs, ys);
    estimate_spans_loop::<false>(bins_per_rad, n, ci, near, d_s, firsts, counts);
}

/// Grids up to this many bins take the single-precision estimates ([`span_f32`]); finer grids
/// would send too many windows to the second estimate (the margin grows with N).
#[cfg(target_arch = "x86_64")]
const F32_MAX_DIRECTIONS: usize = 4096;

/// Margin \[bins\] of the single-precision estimates ([`span_f32`]) for a grid of `n` bins:
/// more than ten times their largest error, [`ATAN2_F32_ERROR`] for each of the two angles
/// plus the rounding of the point to single precision (`2^-24` rad) times `N / 2 pi`, and four
/// roundings of a value below `N` in bins.
#[cfg(any(target_arch = "x86_64", test))]
fn margin_f32(n: usize) -> f32 {
    let bins_per_rad = n as f64 / TAU;
    let rad = 10.0 * (2.0 * ATAN2_F32_ERROR + 2.0 * 2f64.powi(-24));
    let rounding = 10.0 * 4.0 * n as f64 * 2f64.powi(-24);
    (rad * bins_per_rad + rounding) as f32
}

/// The span of [`span_of_edges`] (the window of eq. 3 in bins) from single-precision estimates:
/// the point's offset from the circle's centre and `rho^2 - R^2` in double precision (as in
/// [`window_edges`]), the two angles in single precision, 8 lanes in the AVX2 loop;
/// `(first, -1)` when an edge lies within [`margin_f32`] of a bin (or on the circle, at its
/// centre), for the double-precision estimate to decide ([`span_or_exact`]).
/// `N <= F32_MAX_DIRECTIONS`, a multiple of 4.
#[inline(always)]
#[cfg(any(target_arch = "x86_64", test))]
fn span_f32(
    ci: &Circle,
    big_r: f64,
    bins_per_rad: f32,
    n: i32,
    margin: f32,
    p: [f64; 2],
) -> (i32, i32) {
    let qx = p[0] - ci.center[0];
    let qy = p[1] - ci.center[1];
    let rho2 = qx * qx + qy * qy;
    let r2 = big_r * big_r;
    let diff = rho2 - r2;
    // (not within 1e-6 R of the centre, nor so near 0 that the offset is subnormal in single
    // precision, nor so far that it overflows there)
    let sure =
        (diff.abs() > r2 * WINDOW_MARGIN) & (rho2 > r2 * 1e-12) & (rho2 > 1e-60) & (rho2 < 1e70);
    // inside the margin s = 0: the tangent is pi/2
    let s = (diff.max(0.0) as f32).sqrt();
    let half = atan2_f32_first_quadrant(big_r as f32, s);
    let beta = atan2_f32(qy as f32, qx as f32);
    // edges in bins from the direction -pi + N / 2 bins (bin N / 2 at angle 0)
    let mid = beta * bins_per_rad;
    let h = half * bins_per_rad;
    let (e1, e2) = (mid - h, mid + h);
    let nf = n as f32;
    // NaN fails these tests; the edges lie within 3 N / 4 of 0
    let ok = sure & (e1 > -nf) & (e2 < nf);
    let (e1, e2) = if ok { (e1, e2) } else { (0.5, 0.5) };
    let (f1, f2) = (e1.floor(), e2.floor());
    let ok = ok & ((e1 - f1 - 0.5).abs().max((e2 - f2 - 0.5).abs()) <= 0.5 - margin);
    // SAFETY: -N < f1, f2 < N: both fit an i32
    let (i1, i2) = unsafe { (f1.to_int_unchecked::<i32>(), f2.to_int_unchecked::<i32>()) };
    let mut first = i1 + 1 + n / 2;
    let count = i2 - i1;
    // first in (-N / 4, 5 N / 4]
    first += n * (first < 0) as i32;
    first -= n * (first >= n) as i32;
    let empty = count <= 0;
    let first = if empty { 0 } else { first };
    let count = if empty { 0 } else { count };
    (first, if ok { count } else { -1 })
}

/// [`span_f32`] for every point `(xs[j], ys[j])`, 8 at a time with AVX2 and FMA
/// intrinsics, operation for operation as [`span_f32`] computes it (the same bits; tested).
/// Two loops: the window edges in bins (kept in the span buffers, NaN where the estimate is
/// not sure), then the spans from them; one loop with both was held up by its long chain of
/// dependent operations per iteration (about 5 % of a paper-mode corridor step; BENCHMARKS.md).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn estimate_spans_f32_avx2(
    n: usize,
    ci: &Circle,
    xs: &[f64],
    ys: &[f64],
    d_s: f64,
    firsts: &mut [i32],
    counts: &mut [i32],
) {
    use std::arch::x86_64::*;
    let m = xs.len().min(ys.len()).min(firsts.len()).min(counts.len());
    let big_r = ci.radius + d_s;
    let bins_per_rad = (n as f64 / TAU) as f32;
    let margin = margin_f32(n);
    let ni = n as i32;
    let r2 = big_r * big_r;
    let c = &crate::angle::ATAN_POLY_F32;
    let mut j = 0;
    // SAFETY: AVX2 and FMA are enabled for this function; every load and store below reads
    // or writes 8 elements from index j, j + 8 <= m, of slices at least m long.
    unsafe {
        let cx = _mm256_set1_pd(ci.center[0]);
        let cy = _mm256_set1_pd(ci.center[1]);
        let vr2 = _mm256_set1_pd(r2);
        let band = _mm256_set1_pd(r2 * WINDOW_MARGIN);
        let tiny = _mm256_set1_pd(r2 * 1e-12);
        let floor_ = _mm256_set1_pd(1e-60);
        let ceiling = _mm256_set1_pd(1e70);
        let abs64 = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
        let zero64 = _mm256_setzero_pd();
        let sign = _mm256_castsi256_ps(_mm256_set1_epi32(i32::MIN));
        let zero = _mm256_setzero_ps();
        let half_c = _mm256_set1_ps(0.5);
        let pi2 = _mm256_set1_ps(std::f32::consts::FRAC_PI_2);
        let pi = _mm256_set1_ps(std::f32::consts::PI);
        let minpos = _mm256_set1_ps(f32::MIN_POSITIVE);
        let vr = _mm256_set1_ps(big_r as f32);
        let bpr = _mm256_set1_ps(bins_per_rad);
        let nf = _mm256_set1_ps(ni as f32);
        let neg_nf = _mm256_set1_ps(-(ni as f32));
        let lim = _mm256_set1_ps(0.5 - margin);
        let vn = _mm256_set1_epi32(ni);
        let first_off = _mm256_set1_epi32(1 + ni / 2);
        let minus_one = _mm256_set1_epi32(-1);
        let izero = _mm256_setzero_si256();
        let k = |v: f32| _mm256_set1_ps(v);
        // the low 32 bits of each 64-bit lane of two masks as one 8-lane mask
        let pack = |lo: __m256d, hi: __m256d| {
            let idx = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
            let l = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(lo), idx);
            let h = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(hi), idx);
            _mm256_castsi256_ps(_mm256_permute2x128_si256(l, h, 0x20))
        };
        let to_ps = |lo: __m256d, hi: __m256d| {
            _mm256_insertf128_ps(
                _mm256_castps128_ps256(_mm256_cvtpd_ps(lo)),
                _mm256_cvtpd_ps(hi),
                1,
            )
        };
        let atan_unit = |r: __m256| {
            let z = _mm256_mul_ps(r, r);
            let z2 = _mm256_mul_ps(z, z);
            let z4 = _mm256_mul_ps(z2, z2);
            let b0 = _mm256_fmadd_ps(
                _mm256_fmadd_ps(k(c[3]), z, k(c[2])),
                z2,
                _mm256_fmadd_ps(k(c[1]), z, k(c[0])),
            );
            let b1 = _mm256_fmadd_ps(
                _mm256_fmadd_ps(k(c[7]), z, k(c[6])),
                z2,
                _mm256_fmadd_ps(k(c[5]), z, k(c[4])),
            );
            _mm256_mul_ps(r, _mm256_fmadd_ps(b1, z4, b0))
        };
        while j + 8 <= m {
            let part = |v: &[f64], o: usize| _mm256_loadu_pd(v.as_ptr().add(j + o));
            let (qx0, qx1) = (
                _mm256_sub_pd(part(xs, 0), cx),
                _mm256_sub_pd(part(xs, 4), cx),
            );
            let (qy0, qy1) = (
                _mm256_sub_pd(part(ys, 0), cy),
                _mm256_sub_pd(part(ys, 4), cy),
            );
            let rho2 = |qx: __m256d, qy: __m256d| {
                _mm256_add_pd(_mm256_mul_pd(qx, qx), _mm256_mul_pd(qy, qy))
            };
            let (rho0, rho1) = (rho2(qx0, qy0), rho2(qx1, qy1));
            let (diff0, diff1) = (_mm256_sub_pd(rho0, vr2), _mm256_sub_pd(rho1, vr2));
            let sure = |rho: __m256d, diff: __m256d| {
                let a = _mm256_cmp_pd(_mm256_and_pd(diff, abs64), band, _CMP_GT_OQ);
                let b = _mm256_cmp_pd(rho, tiny, _CMP_GT_OQ);
                let c = _mm256_cmp_pd(rho, floor_, _CMP_GT_OQ);
                let d = _mm256_cmp_pd(rho, ceiling, _CMP_LT_OQ);
                _mm256_and_pd(_mm256_and_pd(a, b), _mm256_and_pd(c, d))
            };
            let ok = pack(sure(rho0, diff0), sure(rho1, diff1));
            let dpos = to_ps(_mm256_max_pd(diff0, zero64), _mm256_max_pd(diff1, zero64));
            let s = _mm256_sqrt_ps(dpos);
            // atan2_f32_first_quadrant(R, s)
            let swap_t = _mm256_cmp_ps(vr, s, _CMP_GT_OQ);
            let num_t = _mm256_blendv_ps(vr, s, swap_t);
            let den_t = _mm256_blendv_ps(s, vr, swap_t);
            let at = atan_unit(_mm256_div_ps(num_t, den_t));
            let half = _mm256_blendv_ps(at, _mm256_sub_ps(pi2, at), swap_t);
            // atan2_f32(qy, qx)
            let qx = to_ps(qx0, qx1);
            let qy = to_ps(qy0, qy1);
            let ax = _mm256_andnot_ps(sign, qx);
            let ay = _mm256_andnot_ps(sign, qy);
            let swap = _mm256_cmp_ps(ay, ax, _CMP_GT_OQ);
            let num = _mm256_blendv_ps(ay, ax, swap);
            let den = _mm256_max_ps(_mm256_blendv_ps(ax, ay, swap), minpos);
            let a = atan_unit(_mm256_div_ps(num, den));
            let a = _mm256_blendv_ps(a, _mm256_sub_ps(pi2, a), swap);
            let xneg = _mm256_cmp_ps(qx, zero, _CMP_LT_OQ);
            let a = _mm256_blendv_ps(a, _mm256_sub_ps(pi, a), xneg);
            let beta = _mm256_or_ps(_mm256_andnot_ps(sign, a), _mm256_and_ps(sign, qy));
            // the edges (NaN where not sure), kept in the span buffers until the second loop
            let mid = _mm256_mul_ps(beta, bpr);
            let h = _mm256_mul_ps(half, bpr);
            let (e1, e2) = (_mm256_sub_ps(mid, h), _mm256_add_ps(mid, h));
            let nan = _mm256_set1_ps(f32::NAN);
            let e1 = _mm256_blendv_ps(nan, e1, ok);
            _mm256_storeu_si256(
                firsts.as_mut_ptr().add(j) as *mut __m256i,
                _mm256_castps_si256(e1),
            );
            _mm256_storeu_si256(
                counts.as_mut_ptr().add(j) as *mut __m256i,
                _mm256_castps_si256(e2),
            );
            j += 8;
        }
        // the spans from the edges, in a second loop (shorter chains per iteration)
        let mut i = 0;
        while i + 8 <= j {
            let e1 =
                _mm256_castsi256_ps(_mm256_loadu_si256(firsts.as_ptr().add(i) as *const __m256i));
            let e2 =
                _mm256_castsi256_ps(_mm256_loadu_si256(counts.as_ptr().add(i) as *const __m256i));
            let ok = _mm256_cmp_ps(e1, e1, _CMP_ORD_Q);
            let ok = _mm256_and_ps(ok, _mm256_cmp_ps(e1, neg_nf, _CMP_GT_OQ));
            let ok = _mm256_and_ps(ok, _mm256_cmp_ps(e2, nf, _CMP_LT_OQ));
            let e1 = _mm256_blendv_ps(half_c, e1, ok);
            let e2 = _mm256_blendv_ps(half_c, e2, ok);
            let (f1, f2) = (_mm256_floor_ps(e1), _mm256_floor_ps(e2));
            let d1 = _mm256_andnot_ps(sign, _mm256_sub_ps(_mm256_sub_ps(e1, f1), half_c));
            let d2 = _mm256_andnot_ps(sign, _mm256_sub_ps(_mm256_sub_ps(e2, f2), half_c));
            let ok = _mm256_and_ps(ok, _mm256_cmp_ps(_mm256_max_ps(d1, d2), lim, _CMP_LE_OQ));
            let (i1, i2) = (_mm256_cvttps_epi32(f1), _mm256_cvttps_epi32(f2));
            let first = _mm256_add_epi32(i1, first_off);
            let count = _mm256_sub_epi32(i2, i1);
            let first = _mm256_add_epi32(
                first,
                _mm256_and_si256(_mm256_cmpgt_epi32(izero, first), vn),
            );
            let over = _mm256_cmpgt_epi32(first, _mm256_sub_epi32(vn, _mm256_set1_epi32(1)));
            let first = _mm256_sub_epi32(first, _mm256_and_si256(over, vn));
            let filled = _mm256_cmpgt_epi32(count, izero);
            let first = _mm256_and_si256(first, filled);
            let count = _mm256_and_si256(count, filled);
            let count = _mm256_blendv_epi8(minus_one, count, _mm256_castps_si256(ok));
            _mm256_storeu_si256(firsts.as_mut_ptr().add(i) as *mut __m256i, first);
            _mm256_storeu_si256(counts.as_mut_ptr().add(i) as *mut __m256i, count);
            i += 8;
        }
    }
    for i in j..m {
        (firsts[i], counts[i]) = span_f32(ci, big_r, bins_per_rad, ni, margin, [xs[i], ys[i]]);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn estimate_spans_avx2(
    bins_per_rad: f64,
    n: usize,
    ci: &Circle,
    near: &[(f64, [f64; 2])],
    d_s: f64,
    firsts: &mut [i32],
    counts: &mut [i32],
) {
    estimate_spans_loop::<true>(bins_per_rad, n, ci, near, d_s, firsts, counts);
}

#[inline(always)]
fn estimate_spans_loop<const FMA: bool>(
    bins_per_rad: f64,
    n: usize,
    ci: &Circle,
    near: &[(f64, [f64; 2])],
    d_s: f64,
    firsts: &mut [i32],
    counts: &mut [i32],
) {
    let nf = n as f64;
    let margin = EDGE_MARGIN * bins_per_rad;
    for ((f, c), &(_, p)) in firsts.iter_mut().zip(counts.iter_mut()).zip(near) {
        let (t1, t2) = window_edges::<FMA>(bins_per_rad, nf, ci, p, d_s);
        (*f, *c) = span_of_edges(t1, t2, margin, n);
    }
}

/// Margin \[rad\] of the window location ([`window_edges`]): a window edge estimated at least
/// this far from every bin is decided by the estimate (whose error is below 1e-9 rad:
/// [`ATAN2_FAST_ERROR`] for each of the two angles plus the rounding of `sqrt(rho^2 - R^2)`
/// outside the band `WINDOW_MARGIN`).
const EDGE_MARGIN: f64 = 1e-7;
const _: () = assert!(EDGE_MARGIN > 50.0 * (2.0 * ATAN2_FAST_ERROR + 1e-9));

/// The estimated edges of the window of eq. 3 in bins, plus one turn (`N`) so that both are
/// positive: bin k sits at `-pi + k / bins_per_rad`, and the window holds the bins strictly
/// between the edges. `half = atan2(R, sqrt(rho^2 - R^2)) = asin(R / rho)` outside the
/// margin, `pi/2` inside it; NaN for a point on the inflated circle (within `WINDOW_MARGIN`)
/// or at its centre, where only the exact path decides. No branch. With `FMA` the fast
/// `atan2`s evaluate their polynomial in fused multiply-adds ([`atan2_fast_with`]; for code
/// compiled with the `fma` target feature): other last bits of the estimates, the same bins.
#[inline(always)]
pub(crate) fn window_edges<const FMA: bool>(
    bins_per_rad: f64,
    nf: f64,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
) -> (f64, f64) {
    let qx = p[0] - ci.center[0];
    let qy = p[1] - ci.center[1];
    let big_r = ci.radius + d_s;
    let rho2 = qx * qx + qy * qy;
    let r2 = big_r * big_r;
    // inside the margin s = 0, and the tangent is atan2(R, 0) = pi/2 exactly, the half-width
    // there; only on the circle and at its centre does the exact path decide
    let sure = ((rho2 - r2).abs() > r2 * WINDOW_MARGIN) & (rho2 > r2 * 1e-20);
    let s = (rho2 - r2).max(0.0).sqrt();
    let tangent = atan2_fast_first_quadrant::<FMA>(big_r, s);
    let half = if sure { tangent } else { f64::NAN };
    let beta = atan2_fast_with::<FMA>(qy, qx);
    // (beta -+ half + pi) * bins_per_rad + N
    let offset = PI * bins_per_rad + nf;
    let mid = if FMA {
        beta.mul_add(bins_per_rad, offset)
    } else {
        beta * bins_per_rad + offset
    };
    let h = half * bins_per_rad;
    (mid - h, mid + h)
}

/// The span of bins strictly between the estimated edges `t1 < t2` of [`window_edges`] as
/// `(first, count)`, `first < N`; `count` is -1 when an edge lies within `margin` bins of a bin
/// (or is NaN): then [`window_span_exact`] decides. No branch (the spans of a whole scan are
/// computed in one vectorised loop, [`estimate_spans`]).
#[inline(always)]
pub(crate) fn span_of_edges(t1: f64, t2: f64, margin: f64, n: usize) -> (i32, i32) {
    // NaN fails these tests; the edges of a window lie below 3 N
    let top = (4 * n) as f64;
    let ok = (t1 >= 0.0) & (t2 >= 0.0) & (t1 < top) & (t2 < top);
    let (t1, t2) = if ok { (t1, t2) } else { (0.5, 0.5) };
    // SAFETY: 0 <= t1, t2 < 4 N <= 2^19: both fit an i32 (truncation is the floor)
    let (i1, i2) = unsafe { (t1.to_int_unchecked::<i32>(), t2.to_int_unchecked::<i32>()) };
    let f1 = t1 - i1 as f64;
    let f2 = t2 - i2 as f64;
    // both fractions in [margin, 1 - margin]
    let ok = ok & ((f1 - 0.5).abs().max((f2 - 0.5).abs()) <= 0.5 - margin);
    let mut first = i1 + 1;
    let count = i2 + 1 - first;
    // first < 3 N; no loop (the number of turns is unpredictable)
    let ni = n as i32;
    first -= ni * (first >= ni) as i32;
    first -= ni * (first >= ni) as i32;
    let empty = count <= 0;
    let first = if empty { 0 } else { first };
    let count = if empty { 0 } else { count };
    (first, if ok { count } else { -1 })
}

/// The span `(first, count)` of [`span_of_edges`] (or [`span_f32`]); when it has none, the
/// double-precision estimate's, then the exact path's.
#[inline(always)]
fn span_or_exact(
    span: (i32, i32),
    grid: &DirectionGrid,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
) -> (usize, usize) {
    if span.1 >= 0 {
        (span.0 as usize, span.1 as usize)
    } else {
        span_estimate_or_exact(grid, ci, p, d_s)
    }
}

/// The window of eq. 3 of circle `ci` for point `p` as a span of bins
/// `(first, count)`, `first < N`, cyclic: the same bins as
/// `grid.arc(circle_window(ci, p, d_s))`. The double-precision estimate ([`window_edges`],
/// [`span_of_edges`]) decides unless an edge lies within [`EDGE_MARGIN`] of a bin, or the
/// point is on the inflated circle; then the exact path ([`window_span_exact`]) does.
#[inline(never)]
fn span_estimate_or_exact(
    grid: &DirectionGrid,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
) -> (usize, usize) {
    let n = grid.len();
    let bins_per_rad = n as f64 / TAU;
    let (t1, t2) = window_edges::<false>(bins_per_rad, n as f64, ci, p, d_s);
    let (first, count) = span_of_edges(t1, t2, EDGE_MARGIN * bins_per_rad, n);
    if count >= 0 {
        (first as usize, count as usize)
    } else {
        window_span_exact(grid, ci, p, d_s)
    }
}

/// The exact path of the window location: `grid.arc(circle_window(ci, p, d_s))` as a span.
#[inline(never)]
fn window_span_exact(grid: &DirectionGrid, ci: &Circle, p: [f64; 2], d_s: f64) -> (usize, usize) {
    let (beta, half) = circle_window(ci, p, d_s);
    grid.arc(beta, half).span(grid.len())
}

/// Whether bin `k` lies in the window of eq. 3 of the one circle `ci` for `p`, decided as
/// `grid.arc(circle_window(ci, p, d_s)).contains(k)` decides it (the fast test of
/// [`window_decides`], the exact path on the window's edge).
#[inline(always)]
fn circle_window_holds(grid: &DirectionGrid, ci: &Circle, p: [f64; 2], d_s: f64, k: usize) -> bool {
    match window_decides(ci, p, ci.radius + d_s, grid.cos(k), grid.sin(k)) {
        Some(inside) => inside,
        None => circle_window_holds_exact(grid, ci, p, d_s, k),
    }
}

/// The exact path of [`circle_window_holds`] (the bin is on the window's edge).
#[inline(never)]
fn circle_window_holds_exact(
    grid: &DirectionGrid,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
    k: usize,
) -> bool {
    let (beta, half) = circle_window(ci, p, d_s);
    grid.arc(beta, half).contains(k)
}

/// A run and a circle (centre `c`, inflated radius `rp` = radius + d_s + the run's deviation),
/// with everything of [`ReachPair::interval`] that does not depend on the bin.
#[derive(Debug, Clone, Copy)]
struct ReachPair {
    /// The run's origin relative to the circle's centre.
    ac: [f64; 2],
    /// The run's unit direction.
    d: [f64; 2],
    x_lo: f64,
    x_hi: f64,
    rp: f64,
    slack: f64,
    /// The run's deviation with its rounding margin.
    ea: f64,
}

impl ReachPair {
    /// The pair of `run` and the circle of centre `c`, inflated radius `rp`.
    #[inline(always)]
    fn new(run: &Run, c: [f64; 2], rp: f64) -> Self {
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
    fn interval(&self, cs: f64, sn: f64) -> Option<Reach> {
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
struct Reach {
    lo: f64,
    hi: f64,
    alpha: f64,
    beta: f64,
    a0: f64,
    b0: f64,
    inv_b: f64,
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
    record: Vec<u64>,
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
fn span_holds(n: i32, fa: i32, ca: i32, fb: i32, cb: i32) -> bool {
    let off = fb - fa;
    let off = if off < 0 { off + n } else { off };
    (ca >= 0) & (cb >= 0) & (off + cb <= ca)
}

/// Whether window j (of spans `firsts`, `counts` and ranges `ds`, in the order of the points)
/// is to be recorded: its range is below `limit` and no neighbour's window that comes before
/// it in the order (range, index) holds it (that of j - 1 with `ds[j - 1] <= ds[j]`, or of
/// j + 1 with `ds[j + 1] < ds[j]`).
#[inline(always)]
fn records_window(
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
fn windows_to_record(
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
fn windows_to_record_avx2(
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
fn window_holds(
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
fn capsule_bins(grid: &DirectionGrid, run: &Run, c: [f64; 2], rad: f64) -> (isize, usize) {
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
fn track_position(members: &[(f64, u32)], cur: usize, xc: f64) -> usize {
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
fn grades_from_nearest_avx2(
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
fn grades_from_nearest(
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
fn travel_pairs_avx2(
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
fn travel_pairs<const AVX: bool>(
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
struct BinStart {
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
fn bin_start(geom: &ReachPair, rp2: f64, lb: f64, bk: f64, cs: f64, sn: f64) -> Option<BinStart> {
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
type Starts = [[f64; 4]; 8];

/// The [`BinStart`] of lane `l` of `starts`.
#[inline(always)]
fn lane_start(starts: &Starts, l: usize) -> BinStart {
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
fn bin_starts(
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
unsafe fn bin_starts_avx2(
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

/// Paper-mode obstacle MF `t_mu_O` (eq. 3, 4) for points already filtered to `|P| < t_l_th`
/// and sorted by ascending `|P|` (`near` holds `(|P|, P)`).
///
/// `t_mu_Oj` grows with `|P_j|`, so the minimum over j at a bin only needs the nearest point
/// whose window covers the bin: an interval-minimum problem solved by the painter in
/// O(M circles + N alpha(N)).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub fn obstacle_mf_paper(
    grid: &DirectionGrid,
    tables: &FootprintTables,
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    d_s: f64,
    t_threshold: f64,
    painter: &mut MinPainter,
    out: &mut [f64],
) {
    let n = grid.len();
    painter.reset(n, f64::INFINITY);
    for &(dist, p) in near {
        for c in circles {
            let (beta, half) = circle_window(c, p, d_s);
            painter.paint(&grid.arc(beta, half), dist);
        }
    }
    for k in 0..n {
        let d = painter.value[k];
        out[k] = if d.is_finite() {
            let l = tables.contour[k];
            obstacle_grade(d - l - d_s, l, d_s, t_threshold)
        } else {
            1.0
        };
    }
}

/// Obstacle MF with departure D1 (exact travel distance to contact inside each window).
/// With departure D6, `horizon` caps the normaliser of eq. 3: a direction whose free travel
/// reaches the target (`horizon` metres away) counts as free (`f64::INFINITY`: no cap).
#[allow(clippy::too_many_arguments)]
pub fn obstacle_mf_travel(
    grid: &DirectionGrid,
    tables: &FootprintTables,
    circles: &[Circle],
    near: &[(f64, [f64; 2])],
    d_s: f64,
    t_threshold: f64,
    horizon: f64,
    out: &mut [f64],
) {
    out.fill(1.0);
    for &(_, p) in near {
        for c in circles {
            let (beta, half) = circle_window(c, p, d_s);
            for k in grid.arc(beta, half).bins() {
                if let Some(s) = travel_distance(circles, p, d_s, grid.cos(k), grid.sin(k)) {
                    let l = tables.contour[k];
                    let den = (t_threshold - l - d_s).min(horizon);
                    let g = (s / den).clamp(0.0, 1.0);
                    if g < out[k] {
                        out[k] = g;
                    }
                }
            }
        }
    }
}

/// Goal MF (eq. 5, 6): a triangle of height `min(1, |P_G| / t_l_th)` at `phi_G` falling to
/// `t_eta` times that height at the opposite direction.
#[inline(never)]
pub fn goal_mf(
    grid: &DirectionGrid,
    goal_dist: f64,
    phi_g: f64,
    t_threshold: f64,
    eta: f64,
    out: &mut [f64],
) {
    let gmax = (goal_dist / t_threshold).min(1.0);
    goal_triangle(grid, gmax, phi_g, eta, out);
}

/// The triangle of eq. 6 (and eq. 18): `gmax` at `phi_g`, falling linearly in
/// `|wrap(phi - phi_g)|` to `eta gmax` at the opposite direction, held there where the
/// rounding would pass it by an ulp.
pub(crate) fn goal_triangle(
    grid: &DirectionGrid,
    gmax: f64,
    phi_g: f64,
    eta: f64,
    out: &mut [f64],
) {
    let gmin = eta * gmax;
    if phi_g.abs() <= PI {
        // phi_k - phi_g lies in [-2 pi, 2 pi]: the wrap without branches (vectorises; for 4
        // lanes on x86-64 CPUs with AVX2, checked at run time, with the same values)
        #[cfg(target_arch = "x86_64")]
        {
            if crate::simd::avx2() {
                // SAFETY: the CPU supports AVX2 (checked just above).
                unsafe { triangle_near_avx2(grid.phis(), gmax, gmin, phi_g, out) };
                return;
            }
        }
        triangle_near(grid.phis(), gmax, gmin, phi_g, out);
    } else {
        for (k, o) in out.iter_mut().enumerate() {
            let v = gmax - (gmax - gmin) * wrap_near(grid.phi(k) - phi_g).abs() / PI;
            *o = if v < gmin { gmin } else { v };
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn triangle_near_avx2(phis: &[f64], gmax: f64, gmin: f64, phi_g: f64, out: &mut [f64]) {
    triangle_near(phis, gmax, gmin, phi_g, out);
}

/// The triangle of eq. 6 over the bins at `phis` for `|phi_g| <= pi` (see [`goal_triangle`]).
#[inline(always)]
fn triangle_near(phis: &[f64], gmax: f64, gmin: f64, phi_g: f64, out: &mut [f64]) {
    for (o, &phi) in out.iter_mut().zip(phis) {
        let v = gmax - (gmax - gmin) * wrap_diff(phi - phi_g).abs() / PI;
        // the rounding can pass gmin by an ulp at the opposite direction (|wrap| = pi)
        *o = if v < gmin { gmin } else { v };
    }
}

/// Mix (eq. 7, product) into `mix` and defuzzify (eq. 8, 9): returns `(phi_out bin, v_out)`.
/// `keep`: departure D7, `(previous heading, band)`: among directions within `band` (a
/// fraction of the maximum) of the best, keep the one nearest the previous heading.
#[inline(never)]
pub fn mix_and_defuzzify(
    grid: &DirectionGrid,
    goal: &[f64],
    obstacle: &[f64],
    phi_g: f64,
    v_max: f64,
    keep: Option<(f64, f64)>,
    mix: &mut [f64],
) -> (usize, f64) {
    self::mix(goal, obstacle, mix);
    let k = match keep {
        Some((prev, band)) => {
            let max = mix.iter().copied().fold(0.0, f64::max);
            grid.argmax_of(mix, prev, (band * max).max(crate::grid::TIE_EPS))
        }
        None => grid.argmax_of(mix, phi_g, crate::grid::TIE_EPS),
    };
    (k, mix[k] * v_max)
}

/// Mix (eq. 7) only, into `mix`.
///
/// # Panics
///
/// If `goal` or `obstacle` is shorter than `mix`.
pub fn mix(goal: &[f64], obstacle: &[f64], mix: &mut [f64]) {
    let n = mix.len();
    for ((m, &g), &o) in mix.iter_mut().zip(&goal[..n]).zip(&obstacle[..n]) {
        *m = g * o;
    }
}

/// Departure D7, side commitment: once the robot leaves the target direction `phi_t` by more
/// than [`SIDE_ENTER`] to one side (`side` = +1 left, -1 right), directions more than
/// [`SIDE_EXCLUDE`] to the other side are set aside until the best direction comes back within
/// [`SIDE_ENTER`] of `phi_t`, or the committed side scores less than half the other: the robot
/// goes around an obstacle on the side it chose instead of dithering in front of it.
/// Returns the chosen bin and the new side.
pub fn committed_argmax(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
) -> (usize, i8) {
    committed_argmax_into(grid, mix, phi_t, prev, band, side, &mut Vec::new())
}

/// [`committed_argmax`] with a buffer for the committed side's values (no allocation once
/// warm); on x86-64 CPUs with AVX2 (checked at run time) its loops are compiled for 4 lanes,
/// with the same result.
#[inline(never)]
pub(crate) fn committed_argmax_into(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
    sided: &mut Vec<f64>,
) -> (usize, i8) {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { committed_argmax_avx2(grid, mix, phi_t, prev, band, side, sided) };
        }
    }
    committed_argmax_in(grid, mix, phi_t, prev, band, side, sided)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn committed_argmax_avx2(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
    sided: &mut Vec<f64>,
) -> (usize, i8) {
    committed_argmax_in(grid, mix, phi_t, prev, band, side, sided)
}

/// The work of [`committed_argmax_into`].
#[inline(always)]
fn committed_argmax_in(
    grid: &DirectionGrid,
    mix: &[f64],
    phi_t: f64,
    prev: f64,
    band: f64,
    side: i8,
    sided: &mut Vec<f64>,
) -> (usize, i8) {
    let (phis, n) = (grid.phis(), grid.len());
    let best_all = crate::grid::argmax_slice(phis, &mix[..n], prev, band * max_from_zero(mix));
    let off = |k: usize| wrap_near(grid.phi(k) - phi_t);
    let mut side = side;
    if side != 0 {
        let s = side as f64;
        // the committed side's values, -1 for the directions set aside (a loop without
        // branches: for phi_t in [-pi, pi], as from atan2, wrap_near is wrap_diff)
        sided.clear();
        sided.resize(mix.len(), 0.0);
        // (two loops: the remainder of wrap_near would be computed for every lane)
        let cells = sided.iter_mut().zip(phis).zip(mix);
        if (-PI..=PI).contains(&phi_t) {
            for ((o, &phi), &v) in cells {
                *o = if s * wrap_diff(phi - phi_t) >= -SIDE_EXCLUDE {
                    v
                } else {
                    -1.0
                };
            }
        } else {
            for ((o, &phi), &v) in cells {
                *o = if s * wrap_near(phi - phi_t) >= -SIDE_EXCLUDE {
                    v
                } else {
                    -1.0
                };
            }
        }
        let sided = &sided[..];
        let max_side = max_from_zero(sided);
        let max_all = mix[best_all];
        if max_side >= 0.5 * max_all && max_side > 0.0 {
            let k = crate::grid::argmax_slice(
                phis,
                &sided[..n],
                prev,
                (band * max_side).max(crate::grid::TIE_EPS),
            );
            if off(k).abs() < SIDE_ENTER {
                side = 0;
            }
            return (k, side);
        }
        side = 0;
    }
    let o = off(best_all);
    if o.abs() > SIDE_ENTER {
        side = if o > 0.0 { 1 } else { -1 };
    }
    (best_all, side)
}

/// `max(0, values...)` (NaN ignored, as by `f64::max`) with eight independent maxima.
fn max_from_zero(values: &[f64]) -> f64 {
    crate::grid::max_of(values, 0.0)
}

/// D7: deviation from the target direction that starts a side commitment \[rad\] (20 deg).
pub const SIDE_ENTER: f64 = 20.0 * PI / 180.0;
/// D7: directions more than this \[rad\] on the other side are set aside (10 deg).
pub const SIDE_EXCLUDE: f64 = 10.0 * PI / 180.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn avx2_loops_equal_the_plain_ones() {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            use crate::grid::tests::{odd_value, xorshift};
            let mut rnd = xorshift(0x2d35_8dcc_aa6c_78a5);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for &n in &[8usize, 12, 20, 360, 720, 1024] {
                let g = DirectionGrid::new(n).unwrap();
                for round in 0..60 {
                    let a: Vec<f64> = (0..n).map(|_| odd_value(&mut rnd)).collect();
                    let b: Vec<f64> = (0..n).map(|_| odd_value(&mut rnd)).collect();
                    let angle = |rnd: &mut dyn FnMut() -> u64| {
                        -PI + TAU * (rnd() % 100_000) as f64 / 100_000.0
                    };
                    // eq. 6, phi_g on a bin, at +-pi and between bins
                    let phi_g = match round % 4 {
                        0 => g.phi((rnd() % n as u64) as usize),
                        1 => PI,
                        2 => -PI,
                        _ => angle(&mut rnd),
                    };
                    let (gmax, gmin) = ([1.0, 0.37, 0.0][round % 3], [0.1, 0.0, -0.0][round % 3]);
                    let (mut want, mut got) = (vec![0.0; n], vec![0.0; n]);
                    triangle_near(g.phis(), gmax, gmin, phi_g, &mut want);
                    // SAFETY: the CPU supports AVX2 (checked above).
                    unsafe { triangle_near_avx2(g.phis(), gmax, gmin, phi_g, &mut got) };
                    assert_eq!(bits(&got), bits(&want), "eq. 6: n {n} round {round}");
                    // eq. 3, 4 from the nearest points
                    let (d_s, t_th) = (0.2, [2.0, 0.5, f64::INFINITY][round % 3]);
                    grades_from_nearest(&a, &b, d_s, t_th, &mut want);
                    // SAFETY: as above.
                    unsafe { grades_from_nearest_avx2(&a, &b, d_s, t_th, &mut got) };
                    assert_eq!(bits(&got), bits(&want), "eq. 3: n {n} round {round}");
                    // D7, on a side and not, phi_t inside and outside [-pi, pi]
                    let phi_t = [angle(&mut rnd), PI, -PI, 4.0, -7.5][round % 5];
                    let prev = angle(&mut rnd);
                    let band = [0.05, 0.0, 0.5][round % 3];
                    let mix: Vec<f64> = a.iter().map(|v| v.abs() * 0.5).collect();
                    for side in [-1i8, 0, 1] {
                        let want =
                            committed_argmax_in(&g, &mix, phi_t, prev, band, side, &mut Vec::new());
                        // SAFETY: as above.
                        let got = unsafe {
                            committed_argmax_avx2(
                                &g,
                                &mix,
                                phi_t,
                                prev,
                                band,
                                side,
                                &mut Vec::new(),
                            )
                        };
                        assert_eq!(got, want, "D7: n {n} round {round} side {side}");
                    }
                }
            }
        }
    }

    #[test]
    fn four_bin_starts_equal_the_plain_ones() {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            use crate::grid::tests::xorshift;
            #[target_feature(enable = "avx2")]
            fn four(
                g: &ReachPair,
                rp2: f64,
                lb: f64,
                bk: &[f64],
                c: &[f64],
                s: &[f64],
            ) -> (u32, Starts) {
                // SAFETY: compiled for AVX2 (checked by the caller); four elements each
                unsafe { bin_starts_avx2(g, rp2, lb, bk, c, s) }
            }
            let mut rnd = xorshift(0x5bd1_e995_1f3a_c0de);
            let mut uni = move |lo: f64, hi: f64| lo + (hi - lo) * (rnd() % 1_000_001) as f64 / 1e6;
            let grid = DirectionGrid::new(720).unwrap();
            let (mut walked, mut settled, mut along_bin, mut across_bin) = (0, 0, 0, 0);
            for case in 0..4000 {
                // a run: origin, direction (sometimes along a grid direction, so that beta or
                // alpha is 0 or tiny for some bin), extent and deviation
                let t = if case % 5 == 0 {
                    grid.phi((case * 7) % 720)
                } else {
                    uni(-PI, PI)
                };
                let x_lo = uni(-1.0, 0.5);
                let run = Run {
                    a: [uni(-2.0, 2.0), uni(-2.0, 2.0)],
                    d: [t.cos(), t.sin()],
                    e: [0.0, 0.01, 0.03][case % 3],
                    x_lo,
                    x_hi: x_lo + uni(0.0, 2.0),
                    start: 0,
                    end: 0,
                    near: 0.0,
                    virtual_points: false,
                };
                let c = [uni(-0.5, 0.5), uni(-0.5, 0.5)];
                let rp = uni(0.2, 0.7) + run.e;
                let geom = ReachPair::new(&run, c, rp);
                let rp2 = rp * rp * (1.0 + 1e-9);
                let lb = [0.0, uni(0.0, 1.0), 5.0][case % 3];
                // bins toward the run's middle (most are settled elsewhere), some anywhere
                let xm = 0.5 * (run.x_lo + run.x_hi);
                let (mx, my) = (
                    run.a[0] + xm * run.d[0] - c[0],
                    run.a[1] + xm * run.d[1] - c[1],
                );
                let k = if case % 10 == 0 {
                    // the run along a bin (beta 0 there), or across one (alpha 0)
                    (case * 7) % 720
                } else if case % 10 == 5 {
                    (case * 7 + 180) % 720
                } else if case % 4 == 0 {
                    (case * 13) % 720
                } else {
                    (grid.nearest(my.atan2(mx)) + 718 + case % 5) % 720
                }
                .min(716);
                let bk: Vec<f64> = (0..4)
                    .map(|_| {
                        [uni(0.0, 3.0), uni(1.0, 3.0), 0.0, lb, uni(0.0, 0.01)][(case / 3 + k) % 5]
                    })
                    .collect();
                let (cs, sn) = (&grid.cos_table()[k..k + 4], &grid.sin_table()[k..k + 4]);
                for (&c, &s) in cs.iter().zip(sn) {
                    along_bin += ((run.d[0] * s - run.d[1] * c).abs() <= 1e-12) as usize;
                    across_bin += ((run.d[0] * c + run.d[1] * s).abs() <= 1e-12) as usize;
                }
                let want = bin_starts(&geom, rp2, lb, &bk, cs, sn);
                // SAFETY: the CPU supports AVX2 (checked above).
                let got = unsafe { four(&geom, rp2, lb, &bk, cs, sn) };
                assert_eq!(got.0, want.0, "case {case}");
                for l in 0..4 {
                    if want.0 & (1 << l) != 0 {
                        walked += 1;
                        let bits =
                            |s: &Starts| s.iter().map(|v| v[l].to_bits()).collect::<Vec<_>>();
                        assert_eq!(bits(&got.1), bits(&want.1), "case {case} lane {l}");
                    } else {
                        settled += 1;
                    }
                }
            }
            // both outcomes are exercised
            assert!(
                walked > 1000 && settled > 1000,
                "{walked} walked, {settled} settled"
            );
            // and the bins along and across a run (beta, alpha 0 or nearly)
            assert!(
                along_bin > 50 && across_bin > 50,
                "{along_bin} along, {across_bin} across"
            );
        }
    }

    fn body() -> Vec<Circle> {
        vec![Circle {
            center: [0.0, 0.0],
            radius: 0.35,
        }]
    }

    #[test]
    fn window_of_point_straight_ahead() {
        let (beta, half) = circle_window(&body()[0], [1.1, 0.0], 0.2);
        assert_eq!(beta, 0.0);
        // asin(0.55 / 1.1) = 30 deg
        assert!((half - 30f64.to_radians()).abs() < 1e-12);
        assert!(blocks(&body(), [1.1, 0.0], 0.2, 0.5));
        assert!(!blocks(&body(), [1.1, 0.0], 0.2, 0.53));
    }

    #[test]
    fn glancing_point_only_blocks_a_thin_window() {
        // a point at distance 1 with lateral offset just inside R = 0.55
        let p = [0.8, 0.6];
        let (beta, half) = circle_window(&body()[0], p, 0.2);
        assert!((beta - 0.6f64.atan2(0.8)).abs() < 1e-12);
        assert!((half - 0.55f64.asin()).abs() < 1e-12);
        // travel straight ahead: lateral offset 0.6 > 0.55, free
        assert!(!blocks(&body(), p, 0.2, 0.0));
        assert_eq!(travel_distance(&body(), p, 0.2, 1.0, 0.0), None);
    }

    #[test]
    fn point_inside_margin_blocks_half_plane() {
        let p = [0.0, 0.5]; // rho 0.5 < 0.55
        let (beta, half) = circle_window(&body()[0], p, 0.2);
        assert!((beta - FRAC_PI_2).abs() < 1e-12);
        assert_eq!(half, FRAC_PI_2);
        assert!(blocks(&body(), p, 0.2, 0.1));
        assert!(!blocks(&body(), p, 0.2, -0.1)); // retreating is free
        assert_eq!(travel_distance(&body(), p, 0.2, 0.0, 1.0), Some(0.0));
    }

    #[test]
    fn travel_distance_equals_paper_value_straight_ahead() {
        let d = travel_distance(&body(), [1.5, 0.0], 0.2, 1.0, 0.0).unwrap();
        assert!((d - (1.5 - 0.35 - 0.2)).abs() < 1e-12);
        // diagonal approach: longer than |P| - l_R - d_s would say
        let a: f64 = 0.3;
        let d2 = travel_distance(&body(), [1.5, 0.0], 0.2, a.cos(), a.sin()).unwrap();
        let exact = 1.5 * a.cos() - (0.55f64.powi(2) - (1.5 * a.sin()).powi(2)).sqrt();
        assert!((d2 - exact).abs() < 1e-12 && d2 > d);
    }

    #[test]
    fn goal_mf_triangle() {
        let g = DirectionGrid::new(8).unwrap();
        let mut out = vec![0.0; 8];
        goal_mf(&g, 1.0, 0.0, 2.0, 0.2, &mut out);
        assert!((out[4] - 0.5).abs() < 1e-15); // phi = 0: tmax = 0.5
        assert!((out[0] - 0.1).abs() < 1e-15); // phi = -pi: tmin = 0.1
        assert!((out[6] - 0.3).abs() < 1e-15); // phi = pi/2: halfway
        goal_mf(&g, 5.0, 0.0, 2.0, 0.2, &mut out);
        assert!((out[4] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn goal_mfs_stay_between_their_bounds() {
        // at the opposite direction (|wrap| = pi) the formula rounds to gmin - 1 ulp for some
        // heights (t_eta = 0 gave -1.4e-17 before the clamp)
        for n in [8usize, 360, 720] {
            let g = DirectionGrid::new(n).unwrap();
            let (mut trans, mut rot) = (vec![0.0; n], vec![0.0; n]);
            for i in 0..400 {
                let dist = 0.01 + 0.01 * i as f64;
                let gmax = (dist / 2.0f64).min(1.0);
                for eta in [0.0, 0.2] {
                    for phi_g in [g.phi((i * 7) % n), 0.1 * i as f64 - 2.0] {
                        goal_mf(&g, dist, phi_g, 2.0, eta, &mut trans);
                        crate::rotational::goal_mf(&g, gmax, phi_g, eta, &mut rot);
                        for &v in trans.iter().chain(&rot) {
                            assert!(
                                v >= eta * gmax && v <= gmax,
                                "{v} not in [{}, {gmax}]",
                                eta * gmax
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn paper_mf_equals_bruteforce_minimum() {
        let g = DirectionGrid::new(360).unwrap();
        let circles = vec![
            Circle {
                center: [0.0, 0.0],
                radius: 0.35,
            },
            Circle {
                center: [0.18, 0.43],
                radius: 0.25,
            },
        ];
        let fp = crate::footprint::Footprint::from_circles(circles.clone()).unwrap();
        let tables = fp.tables(&g);
        let pts: [[f64; 2]; 5] = [
            [1.2, 0.3],
            [0.9, -0.8],
            [-1.5, 0.2],
            [0.4, 0.62],
            [1.0, 1.0],
        ];
        let mut near: Vec<(f64, [f64; 2])> = pts.iter().map(|p| (hypot(p[0], p[1]), *p)).collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = vec![0.0; 360];
        let mut painter = MinPainter::default();
        obstacle_mf_paper(
            &g,
            &tables,
            &circles,
            &near,
            0.2,
            2.0,
            &mut painter,
            &mut out,
        );
        for k in 0..360 {
            let phi = g.phi(k);
            let l = tables.contour[k];
            let brute = pts
                .iter()
                .map(|p| {
                    if blocks(&circles, *p, 0.2, phi) {
                        ((hypot(p[0], p[1]) - l - 0.2) / (2.0 - l - 0.2)).clamp(0.0, 1.0)
                    } else {
                        1.0
                    }
                })
                .fold(1.0, f64::min);
            assert!((out[k] - brute).abs() < 1e-15, "k={k}");
        }
    }

    /// Scans in beam order (walls, noisy walls, repeated points, equal ranges, points inside
    /// the margin): leaving out the windows a neighbour's holds must leave every bin's minimum
    /// as recording them all does (brute force over the exact arcs), bit for bit; and it must
    /// leave many out (else the test says nothing).
    #[test]
    fn windows_held_by_neighbours_change_no_minimum() {
        let mut rnd = uniform(0x9E37_79B9_7F4A_7C15);
        let (mut held, mut total) = (0usize, 0usize);
        for case in 0..48 {
            let n = [72usize, 360, 720, 1440][case % 4];
            let g = DirectionGrid::new(n).unwrap();
            let circles = random_circles(&mut rnd, case % 3);
            let d_s = [0.0, 0.1, 0.2][case % 3];
            let limit = 1.5 + 2.0 * rnd();
            let beams = 200 + (rnd() * 1300.0) as usize;
            let noise = [0.0, 0.0, 0.003, 0.02][case % 4];
            let (wall_y, wall_x) = (0.3 + rnd(), 0.4 + rnd());
            let mut near = Vec::new();
            for k in 0..beams {
                let a = -PI + TAU * k as f64 / beams as f64;
                let (sa, ca) = a.sin_cos();
                let mut r = f64::INFINITY;
                if sa.abs() > 1e-9 {
                    r = r.min(wall_y / sa.abs());
                }
                if ca > 1e-9 {
                    r = r.min(wall_x / ca);
                }
                let r = r + noise * (rnd() - 0.5);
                if !(r.is_finite() && r < 4.0) {
                    continue;
                }
                let q = [r * ca, r * sa];
                let d = hypot(q[0], q[1]);
                near.push((d, q));
                // a repeated point, and a point at the same range
                if case % 5 == 0 && k % 9 == 0 {
                    near.push((d, q));
                }
                if case % 5 == 1 && k % 11 == 0 {
                    near.push((d, [q[1].abs() * ca.signum(), q[0].abs() * sa.signum()]));
                }
            }
            let mut got = Vec::new();
            let (mut table, mut scratch) = (ArcMinimum::default(), SpanScratch::default());
            nearest_in_point_windows(
                &g,
                &circles,
                d_s,
                &near,
                limit,
                &mut table,
                &mut scratch,
                &mut got,
            );
            for (k, &v) in got.iter().enumerate() {
                let want = near
                    .iter()
                    .filter(|&&(d, p)| {
                        d < limit
                            && circles.iter().any(|ci| {
                                let (beta, half) = circle_window(ci, p, d_s);
                                g.arc(beta, half).contains(k)
                            })
                    })
                    .map(|e| e.0)
                    .fold(limit, f64::min);
                assert_eq!(v.to_bits(), want.to_bits(), "case {case} bin {k}");
            }
            // how many were left out (the last circle's windows)
            let recorded: u32 = scratch.record.iter().map(|w| w.count_ones()).sum();
            let within = near.iter().filter(|e| e.0 < limit).count();
            held += within - recorded as usize;
            total += within;
        }
        assert!(held * 3 > total, "{held} of {total} windows left out");
    }

    /// The AVX2 loop of `windows_to_record` gives the bits of the plain one: spans across bin
    /// 0, undecided (-1), empty, equal and NaN ranges, ranges at the limit.
    #[test]
    fn windows_to_record_avx2_equals_plain() {
        let mut rnd = uniform(0x1234_5678_9ABC_DEF1);
        for case in 0..400 {
            let n = [8usize, 72, 720][case % 3];
            let m = (rnd() * 300.0) as usize;
            let mut firsts = Vec::new();
            let mut counts = Vec::new();
            let mut ds = Vec::new();
            let (mut f, mut d) = ((rnd() * n as f64) as i32, 1.0);
            for _ in 0..m {
                // neighbours that mostly overlap
                f = (f + (rnd() * 3.0) as i32 - 1).rem_euclid(n as i32);
                let c = match (rnd() * 20.0) as u32 {
                    0 => -1,
                    1 => 0,
                    _ => (rnd() * (n as f64 / 2.0)) as i32,
                };
                d = match (rnd() * 12.0) as u32 {
                    0 => f64::NAN,
                    1 => 2.0,
                    2 => d,
                    _ => d + 0.1 * (rnd() - 0.5),
                };
                firsts.push(f);
                counts.push(c);
                ds.push(d);
            }
            let mut want = vec![0u64; m.div_ceil(64)];
            for i in 0..m {
                want[i >> 6] |=
                    (records_window(n as i32, &firsts, &counts, &ds, 2.0, i) as u64) << (i & 63);
            }
            let mut got = Vec::new();
            windows_to_record(n, &firsts, &counts, &ds, 2.0, &mut got);
            assert_eq!(got, want, "case {case}");
        }
    }

    /// A random footprint: a body at the origin and `arms` circles around it.
    fn random_circles(rnd: &mut impl FnMut() -> f64, arms: usize) -> Vec<Circle> {
        let mut circles = vec![Circle {
            center: [0.0, 0.0],
            radius: 0.2 + 0.3 * rnd(),
        }];
        for _ in 0..arms {
            circles.push(Circle {
                center: [0.6 * rnd() - 0.3, 0.8 * rnd() - 0.4],
                radius: 0.1 + 0.2 * rnd(),
            });
        }
        circles
    }

    /// A xorshift generator of numbers in [0, 1) (deterministic test scenes).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Random scenes: walls (exact and noisy), clusters, scattered points, a virtual-point
    /// chain; random footprints and grids. The run sweeps must equal the straightforward
    /// versions bit for bit.
    #[test]
    fn run_sweeps_equal_the_straightforward_versions() {
        let mut rnd = uniform(0x5DEECE66Du64);
        let (mut long_runs, mut short_runs) = (0usize, 0usize);
        // cases where D1 has bins at 0 (a point inside the margin ahead): they are settled early
        let mut zero_cases = 0usize;
        for case in 0..60 {
            let n = [8usize, 72, 360, 720][case % 4];
            let g = DirectionGrid::new(n).unwrap();
            let circles = random_circles(&mut rnd, case % 3);
            let fp = crate::footprint::Footprint::from_circles(circles.clone()).unwrap();
            let tables = fp.tables(&g);
            let d_s = [0.0, 0.1, 0.2][case % 3];
            let t_th = tables.contour_max + d_s + 0.5 + 2.0 * rnd();
            // points in angular order: a scan of segments and discs, some noise, some clutter
            let beams = 100 + (rnd() * 900.0) as usize;
            // (range noise of up to 4 cm: runs out of order, loose bounds, long walks)
            let noise = [0.0, 0.01, 0.0, 0.04][case % 4];
            let mut pts = Vec::new();
            let wall_y = 0.5 + rnd();
            for k in 0..beams {
                let a = -PI + std::f64::consts::TAU * k as f64 / beams as f64;
                let (sa, ca) = a.sin_cos();
                let mut r = f64::INFINITY;
                if sa.abs() > 1e-9 {
                    r = r.min(wall_y / sa.abs());
                }
                if ca > 1e-9 {
                    r = r.min((1.0 + rnd() * 0.01 * (case % 2) as f64) / ca);
                }
                if case % 5 == 0 && k % 7 == 0 {
                    r = 0.3 + 2.0 * rnd();
                }
                let r = r + noise * (rnd() - 0.5);
                if r.is_finite() && r < 4.0 {
                    pts.push([r * ca, r * sa]);
                }
            }
            let mut runs = Runs::default();
            runs.clear();
            let mut near = Vec::new();
            for &q in &pts {
                let d = hypot(q[0], q[1]);
                if d < t_th {
                    runs.push(q, d, false);
                    near.push((d, q));
                }
            }
            runs.start_virtual();
            let (a, b) = ([0.4 * rnd(), -0.8], [0.9, 0.3 + 0.5 * rnd()]);
            for i in 1..12 {
                let f = i as f64 / 12.0;
                let q = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                let d = hypot(q[0], q[1]);
                if d < t_th {
                    runs.push(q, d, i == 1);
                    near.push((d, q));
                }
            }
            runs.build();
            near.sort_by(|p, q| p.0.total_cmp(&q.0));
            // eq. 3, 4
            let mut want = vec![0.0; n];
            let mut painter = MinPainter::default();
            obstacle_mf_paper(
                &g,
                &tables,
                &circles,
                &near,
                d_s,
                t_th,
                &mut painter,
                &mut want,
            );
            let mut nearest = Vec::new();
            let (mut table, mut edges) = (ArcMinimum::default(), SpanScratch::default());
            // any order of the points gives the same minimum
            let shuffled: Vec<_> = near.iter().rev().copied().collect();
            nearest_in_point_windows(
                &g,
                &circles,
                d_s,
                &shuffled,
                t_th,
                &mut table,
                &mut edges,
                &mut nearest,
            );
            let mut got = vec![0.0; n];
            obstacle_mf_from_nearest(&tables, &nearest, d_s, t_th, &mut got);
            for k in 0..n {
                assert_eq!(
                    got[k].to_bits(),
                    want[k].to_bits(),
                    "case {case} eq. 3 bin {k}"
                );
            }
            // the same with the long runs swept (the dense-scan path)
            let mut scratch = MinimumScratch::default();
            let mut hybrid = Vec::new();
            nearest_in_windows_of(
                &g,
                &circles,
                d_s,
                &near,
                Some(&runs),
                true,
                t_th,
                &mut scratch,
                &mut hybrid,
            );
            assert_eq!(hybrid, nearest, "case {case} eq. 3 with runs");
            let long = runs
                .runs
                .iter()
                .filter(|r| (r.end - r.start) as usize >= SWEEP_MIN_MEMBERS)
                .count();
            long_runs += long;
            short_runs += runs.runs.len() - long;
            // D1, with and without a horizon
            for horizon in [f64::INFINITY, 0.3 + rnd()] {
                obstacle_mf_travel(&g, &tables, &circles, &near, d_s, t_th, horizon, &mut want);
                let mut scratch = Vec::new();
                obstacle_mf_travel_runs(
                    &g,
                    &tables,
                    &circles,
                    &runs,
                    d_s,
                    t_th,
                    horizon,
                    &mut scratch,
                    &mut Vec::new(),
                    &mut got,
                );
                for k in 0..n {
                    assert_eq!(
                        got[k].to_bits(),
                        want[k].to_bits(),
                        "case {case} D1 bin {k}"
                    );
                }
                zero_cases += want.contains(&0.0) as usize;
            }
            // eq. 15 free distance (real points only)
            let h = tables.w_min / 2.0 + d_s;
            let real: Vec<(f64, [f64; 2])> = {
                let mut v: Vec<_> = pts
                    .iter()
                    .map(|q| (hypot(q[0], q[1]), *q))
                    .filter(|e| e.0 < t_th)
                    .collect();
                v.sort_by(|p, q| p.0.total_cmp(&q.0));
                v
            };
            let r_th = t_th * (0.5 + 0.5 * rnd());
            let near_r: Vec<_> = real.iter().copied().filter(|e| e.0 < r_th).collect();
            crate::rotational::free_distance(&g, &near_r, h, r_th, &mut painter);
            let band = [Circle {
                center: [0.0, 0.0],
                radius: h,
            }];
            nearest_in_point_windows(
                &g,
                &band,
                0.0,
                &real,
                r_th,
                &mut table,
                &mut edges,
                &mut nearest,
            );
            for k in 0..n {
                assert_eq!(
                    nearest[k].to_bits(),
                    painter.value[k].to_bits(),
                    "case {case} eq. 15 bin {k}"
                );
            }
            nearest_in_windows_of(
                &g,
                &band,
                0.0,
                &near_r,
                Some(&runs),
                false,
                r_th,
                &mut scratch,
                &mut hybrid,
            );
            assert_eq!(hybrid, nearest, "case {case} eq. 15 with runs");
            // D4
            let v = [rnd() - 0.5, rnd() - 0.5];
            let omega = 2.0 * rnd() - 1.0;
            let want = crate::rotational::safe_turn_scale(
                &circles,
                &real,
                tables.contour_max,
                v,
                omega,
                0.5,
                d_s,
            );
            let got = crate::rotational::safe_turn_scale_runs(
                &circles,
                &runs,
                tables.contour_max,
                v,
                omega,
                0.5,
                d_s,
            );
            assert_eq!(got, want, "case {case} D4");
        }
        // both parts of the dense-scan path were exercised
        assert!(
            long_runs > 20 && short_runs > 20,
            "{long_runs} long, {short_runs} short runs"
        );
        assert!(zero_cases > 10, "{zero_cases} D1 results with a bin at 0");
    }

    /// A circle near the origin, `d_s` 0 or 0.2 by `case`, and the inflated radius.
    fn random_circle(rnd: &mut impl FnMut() -> f64, case: usize) -> (Circle, f64, f64) {
        let ci = Circle {
            center: [rnd() - 0.5, rnd() - 0.5],
            radius: 0.05 + 0.4 * rnd(),
        };
        let d_s = [0.0, 0.2][case % 2];
        let big_r = ci.radius + d_s;
        (ci, d_s, big_r)
    }

    #[test]
    fn batch_spans_equal_the_exact_arcs() {
        // the loop this CPU takes (single precision, 8 lanes, with AVX2 and FMA; double
        // precision otherwise), both double-precision forms and the single-precision one point
        // by point, against the exact path, over whole batches
        let mut rnd = uniform(0x0bad_cafe_1234_5678u64);
        let mut estimated = 0usize;
        let mut total = 0usize;
        #[cfg(target_arch = "x86_64")]
        let mut vectorised = 0usize;
        for &n in &[8usize, 360, 720, 1440, 4096, 8192] {
            let g = DirectionGrid::new(n).unwrap();
            let bins_per_rad = n as f64 / TAU;
            for case in 0..12 {
                let (ci, d_s, big_r) = random_circle(&mut rnd, case);
                let near: Vec<(f64, [f64; 2])> = (0..1003)
                    .map(|j| {
                        let rho = match j % 7 {
                            // beyond single precision now and then
                            0 if j % 3 == 0 => 1e39 * (1.0 + rnd()),
                            0 => big_r,
                            1 => big_r * (1.0 + 1e-8 * (rnd() - 0.5)),
                            2 => 0.0,
                            3 => big_r * rnd(),
                            _ => big_r + 3.0 * rnd(),
                        };
                        let a = if rho > 1e30 {
                            // one coordinate beyond single precision, the other not
                            [0.01, PI - 0.01, -0.01, PI + 0.01][j % 4]
                        } else if j % 11 == 0 {
                            // an edge exactly on a bin
                            let half = (big_r / rho.max(big_r)).asin();
                            g.phi((rnd() * n as f64) as usize % n) + half
                        } else if j % 5 == 0 {
                            // an edge 1e-7 to 1e-1 bins from a bin, either side
                            let half = (big_r / rho.max(big_r)).asin();
                            let off = 10f64.powf(-1.0 - 6.0 * rnd()) * g.step();
                            let off = if j % 2 == 0 { off } else { -off };
                            g.phi((rnd() * n as f64) as usize % n) + half + off
                        } else {
                            TAU * rnd()
                        };
                        let p = [ci.center[0] + rho * a.cos(), ci.center[1] + rho * a.sin()];
                        (hypot(p[0], p[1]), p)
                    })
                    .collect();
                let m = near.len();
                let (mut f, mut c) = (vec![0i32; m], vec![0i32; m]);
                let (mut f0, mut c0) = (vec![0i32; m], vec![0i32; m]);
                let (mut f1, mut c1) = (vec![0i32; m], vec![0i32; m]);
                let xs: Vec<f64> = near.iter().map(|e| e.1[0]).collect();
                let ys: Vec<f64> = near.iter().map(|e| e.1[1]).collect();
                estimate_spans(bins_per_rad, n, &ci, &near, &xs, &ys, d_s, &mut f, &mut c);
                estimate_spans_loop::<false>(bins_per_rad, n, &ci, &near, d_s, &mut f0, &mut c0);
                estimate_spans_loop::<true>(bins_per_rad, n, &ci, &near, d_s, &mut f1, &mut c1);
                // the single-precision estimates one by one, and 8 at a time where the CPU can
                let single: Vec<(i32, i32)> = near
                    .iter()
                    .map(|e| {
                        let bpr = bins_per_rad as f32;
                        span_f32(&ci, big_r, bpr, n as i32, margin_f32(n), e.1)
                    })
                    .collect();
                #[cfg(target_arch = "x86_64")]
                if n <= F32_MAX_DIRECTIONS && crate::simd::avx2_fma() {
                    let (mut fv, mut cv) = (vec![0i32; m], vec![0i32; m]);
                    // SAFETY: the CPU supports AVX2 and FMA (checked just above).
                    unsafe { estimate_spans_f32_avx2(n, &ci, &xs, &ys, d_s, &mut fv, &mut cv) };
                    for j in 0..m {
                        assert_eq!((fv[j], cv[j]), single[j], "8 lanes: n {n} point {j}");
                    }
                    vectorised += 1;
                }
                let norm = |s: (usize, usize)| if s.1 == 0 { (0, 0) } else { s };
                for (j, &(_, p)) in near.iter().enumerate() {
                    let want = norm(window_span_exact(&g, &ci, p, d_s));
                    for (name, span) in [
                        ("batch", (f[j], c[j])),
                        ("plain", (f0[j], c0[j])),
                        ("fused", (f1[j], c1[j])),
                        ("single", single[j]),
                    ] {
                        let got = norm(span_or_exact(span, &g, &ci, p, d_s));
                        assert_eq!(got, want, "{name}: n {n} case {case} point {j} {p:?}");
                        if span.1 >= 0 {
                            assert!((span.0 as usize) < n, "{name}: first {} of {n}", span.0);
                        }
                    }
                    if j % 7 >= 3 && j % 11 != 0 && j % 5 != 0 {
                        total += 1;
                        estimated += (c[j] >= 0) as usize;
                    }
                }
            }
        }
        // the special points (on the circle, at its centre, edges on bins) take the exact
        // path; the others nearly all the first estimate
        assert!(
            100 * estimated >= 95 * total,
            "{estimated} of {total} by the estimate"
        );
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2_fma() {
            assert!(vectorised > 0);
        }
    }

    #[test]
    fn window_spans_equal_the_exact_arcs() {
        // random points and circles, points on (and within 1e-8 of) the inflated circle, at its
        // centre, inside it, and windows whose edge falls exactly on a bin
        let mut rnd = uniform(0x1234_5678_9abc_def1u64);
        let (mut fast, mut generic) = (0usize, 0usize);
        for &n in &[8usize, 12, 360, 720, 4096] {
            let g = DirectionGrid::new(n).unwrap();
            let bins_per_rad = n as f64 / TAU;
            for case in 0..4000 {
                let (ci, d_s, big_r) = random_circle(&mut rnd, case);
                let a = TAU * rnd();
                let rho = match case % 6 {
                    0 => big_r,
                    1 => big_r * (1.0 + 1e-8 * (rnd() - 0.5)),
                    2 => 0.0,
                    3 => big_r * rnd(),
                    // the edge exactly on a bin: beta = phi_k + half
                    4 => big_r / (0.5 + 0.5 * rnd()),
                    _ => big_r + 3.0 * rnd(),
                };
                let a = if case % 6 == 4 {
                    let half = (big_r / rho).asin();
                    g.phi((rnd() * n as f64) as usize % n) + half
                } else {
                    a
                };
                let p = [ci.center[0] + rho * a.cos(), ci.center[1] + rho * a.sin()];
                let want = window_span_exact(&g, &ci, p, d_s);
                let got = span_estimate_or_exact(&g, &ci, p, d_s);
                let (t1, t2) = window_edges::<false>(bins_per_rad, n as f64, &ci, p, d_s);
                if matches!(case % 6, 3 | 5) {
                    generic += 1;
                    if span_of_edges(t1, t2, EDGE_MARGIN * bins_per_rad, n).1 >= 0 {
                        fast += 1;
                    }
                }
                let norm = |s: (usize, usize)| if s.1 == 0 { (0, 0) } else { s };
                assert_eq!(norm(got), norm(want), "n {n} case {case} p {p:?} {ci:?}");
                // the estimates with fused multiply-adds (the AVX2 + FMA loop) give the same
                let (f1, f2) = window_edges::<true>(bins_per_rad, n as f64, &ci, p, d_s);
                let fused = span_or_exact(
                    span_of_edges(f1, f2, EDGE_MARGIN * bins_per_rad, n),
                    &g,
                    &ci,
                    p,
                    d_s,
                );
                assert_eq!(norm(fused), norm(want), "FMA: n {n} case {case} p {p:?}");
            }
        }
        // nearly every window away from the special cases is located by the estimate
        assert!(
            100 * fast >= 99 * generic,
            "{fast} of {generic} by the estimate"
        );
    }
}
