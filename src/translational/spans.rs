//! The collision windows of eq. 3 as spans of direction bins: the fast estimate (f32 and f64,
//! AVX2 where the CPU has it) and the exact test where the estimate cannot decide.

use super::*;

/// Relative margin of the fast window test ([`window_holds`]).
pub(super) const WINDOW_MARGIN: f64 = 1e-7;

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
pub(super) fn estimate_spans(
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
pub(super) const F32_MAX_DIRECTIONS: usize = 4096;

/// Margin \[bins\] of the single-precision estimates ([`span_f32`]) for a grid of `n` bins:
/// more than ten times their largest error, [`ATAN2_F32_ERROR`] for each of the two angles
/// plus the rounding of the point to single precision (`2^-24` rad) times `N / 2 pi`, and four
/// roundings of a value below `N` in bins.
#[cfg(any(target_arch = "x86_64", test))]
pub(super) fn margin_f32(n: usize) -> f32 {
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
pub(super) fn span_f32(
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
pub(super) fn estimate_spans_f32_avx2(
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
pub(super) fn estimate_spans_avx2(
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
pub(super) fn estimate_spans_loop<const FMA: bool>(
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
pub(super) const EDGE_MARGIN: f64 = 1e-7;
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
pub(super) fn span_or_exact(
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
pub(super) fn span_estimate_or_exact(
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
pub(super) fn window_span_exact(
    grid: &DirectionGrid,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
) -> (usize, usize) {
    let (beta, half) = circle_window(ci, p, d_s);
    grid.arc(beta, half).span(grid.len())
}

/// Whether bin `k` lies in the window of eq. 3 of the one circle `ci` for `p`, decided as
/// `grid.arc(circle_window(ci, p, d_s)).contains(k)` decides it (the fast test of
/// [`window_decides`], the exact path on the window's edge).
#[inline(always)]
pub(super) fn circle_window_holds(
    grid: &DirectionGrid,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
    k: usize,
) -> bool {
    match window_decides(ci, p, ci.radius + d_s, grid.cos(k), grid.sin(k)) {
        Some(inside) => inside,
        None => circle_window_holds_exact(grid, ci, p, d_s, k),
    }
}

/// The exact path of [`circle_window_holds`] (the bin is on the window's edge).
#[inline(never)]
pub(super) fn circle_window_holds_exact(
    grid: &DirectionGrid,
    ci: &Circle,
    p: [f64; 2],
    d_s: f64,
    k: usize,
) -> bool {
    let (beta, half) = circle_window(ci, p, d_s);
    grid.arc(beta, half).contains(k)
}
