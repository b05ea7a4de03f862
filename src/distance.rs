//! The length of a vector, `hypot(x, y)`, with the same bits on every platform and four of
//! them at a time where the processor has AVX2.
//!
//! Every range of a point (`|P_j|` of eq. 3, the thresholds `t_l_th` and `r_th`, the gaps of
//! eq. 10) is a `hypot`. The platform's `f64::hypot` is a library call per point (about a
//! tenth of a paper-mode cycle) and differs between C libraries; this one is the algorithm of
//! glibc's `hypot` since 2.35 (C. F. Borges, "An improved algorithm for hypot(a, b)", 2019:
//! the square root of the sum of squares, corrected by the error of its square worked out
//! from exact differences), its form without fused multiply-adds, which is what glibc runs on
//! x86-64. Made of IEEE additions, multiplications, one division and one square root, it
//! gives the same bits in a scalar loop, in an AVX2 loop, on ARM and under any C library, and
//! on x86-64 glibc the bits of `f64::hypot` (tested). Its error is below one ulp (Borges:
//! correctly rounded but for rare cases).

/// 2^-600: the scale of inputs too large or too small to square.
const SCALE: f64 = f64::from_bits(0x1a70_0000_0000_0000);
/// 2^511: above it `ax^2` may overflow.
const LARGE: f64 = f64::from_bits(0x5fe0_0000_0000_0000);
/// 2^-459: below it `ay^2` may lose bits to underflow.
const TINY: f64 = f64::from_bits(0x2340_0000_0000_0000);
/// 2^-54: below `EPS * ax`, `ay` does not change the rounded length.
const EPS: f64 = f64::from_bits(0x3c90_0000_0000_0000);

/// The corrected square root for `ax >= ay >= 0` whose squares (and that of `ax - ay`) neither
/// overflow nor underflow.
#[inline(always)]
fn kernel(ax: f64, ay: f64) -> f64 {
    let h = (ax * ax + ay * ay).sqrt();
    let (t1, t2) = if h <= 2.0 * ay {
        let delta = h - ay;
        (ax * (2.0 * delta - ax), (delta - 2.0 * (ax - ay)) * delta)
    } else {
        let delta = h - ax;
        (
            2.0 * delta * (ax - 2.0 * ay),
            (4.0 * delta - ay) * ay + delta * delta,
        )
    };
    h - (t1 + t2) / (2.0 * h)
}

/// `sqrt(x^2 + y^2)` without undue overflow or underflow, within one ulp; `+inf` if either is
/// infinite (also with a NaN), else NaN if either is NaN. The same bits on every platform.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    if !x.is_finite() || !y.is_finite() {
        return if x.is_infinite() || y.is_infinite() {
            f64::INFINITY
        } else {
            x + y
        };
    }
    let (x, y) = (x.abs(), y.abs());
    let (ax, ay) = if x < y { (y, x) } else { (x, y) };
    if ax > LARGE {
        if ay <= ax * EPS {
            return ax + ay;
        }
        return kernel(ax * SCALE, ay * SCALE) / SCALE;
    }
    if ay < TINY {
        if ax >= ay / EPS {
            return ax + ay;
        }
        return kernel(ax / SCALE, ay / SCALE) * SCALE;
    }
    if ay <= ax * EPS {
        return ax + ay;
    }
    kernel(ax, ay)
}

/// The range of every point (`hypot`), or `+inf` for a point whose `x^2 + y^2` exceeds
/// `beyond2` (a point no threshold can keep: its range is never read); `out` as long as
/// `points`. The AVX2 loop where the processor has it, the same bits either way.
pub(crate) fn ranges_into(points: &[[f64; 2]], beyond2: f64, out: &mut [f64]) {
    assert_eq!(points.len(), out.len(), "one range per point");
    let done = {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::simd::avx2() {
                // SAFETY: AVX2 is available (checked above)
                unsafe { ranges_avx2(points, beyond2, out) }
            } else {
                0
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            0
        }
    };
    for (q, d) in points[done..].iter().zip(&mut out[done..]) {
        *d = range(*q, beyond2);
    }
}

/// One point of [`ranges_into`].
#[inline(always)]
fn range(q: [f64; 2], beyond2: f64) -> f64 {
    // (`>`: with beyond2 = +inf no point is left out)
    if q[0] * q[0] + q[1] * q[1] > beyond2 {
        f64::INFINITY
    } else {
        hypot(q[0], q[1])
    }
}

/// [`ranges_into`] four points at a time, as far as whole groups of four go; returns how many
/// points it did. A group with a coordinate outside `kernel`'s plain range (`ay < TINY`, which
/// includes 0, `ax > LARGE`, a NaN or an infinity) goes through [`range`] instead.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn ranges_avx2(points: &[[f64; 2]], beyond2: f64, out: &mut [f64]) -> usize {
    use std::arch::x86_64::*;
    let n = points.len().min(out.len());
    let p = points.as_ptr() as *const f64;
    let o = out.as_mut_ptr();
    let mut k = 0;
    // SAFETY: points k..k + 4 lie in `points` and `out` (k + 4 <= n)
    unsafe {
        let sign = _mm256_set1_pd(-0.0);
        let two = _mm256_set1_pd(2.0);
        let four = _mm256_set1_pd(4.0);
        let tiny = _mm256_set1_pd(TINY);
        let large = _mm256_set1_pd(LARGE);
        let eps = _mm256_set1_pd(EPS);
        let far = _mm256_set1_pd(beyond2);
        let inf = _mm256_set1_pd(f64::INFINITY);
        while k + 4 <= n {
            let p01 = _mm256_loadu_pd(p.add(2 * k));
            let p23 = _mm256_loadu_pd(p.add(2 * k + 4));
            // lanes in the order of points 0, 2, 1, 3
            let x = _mm256_andnot_pd(sign, _mm256_unpacklo_pd(p01, p23));
            let y = _mm256_andnot_pd(sign, _mm256_unpackhi_pd(p01, p23));
            let ax = _mm256_max_pd(x, y);
            let ay = _mm256_min_pd(x, y);
            // every lane in the plain range (false for a NaN)
            let plain = _mm256_and_pd(
                _mm256_cmp_pd(ay, tiny, _CMP_GE_OQ),
                _mm256_cmp_pd(ax, large, _CMP_LE_OQ),
            );
            let d = if _mm256_movemask_pd(plain) == 0b1111 {
                let s = _mm256_add_pd(_mm256_mul_pd(ax, ax), _mm256_mul_pd(ay, ay));
                let h = _mm256_sqrt_pd(s);
                let near = _mm256_cmp_pd(h, _mm256_mul_pd(two, ay), _CMP_LE_OQ);
                let d1 = _mm256_sub_pd(h, ay);
                let t1a = _mm256_mul_pd(ax, _mm256_sub_pd(_mm256_mul_pd(two, d1), ax));
                let t2a = _mm256_mul_pd(
                    _mm256_sub_pd(d1, _mm256_mul_pd(two, _mm256_sub_pd(ax, ay))),
                    d1,
                );
                let d2 = _mm256_sub_pd(h, ax);
                let t1b = _mm256_mul_pd(
                    _mm256_mul_pd(two, d2),
                    _mm256_sub_pd(ax, _mm256_mul_pd(two, ay)),
                );
                let t2b = _mm256_add_pd(
                    _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(four, d2), ay), ay),
                    _mm256_mul_pd(d2, d2),
                );
                let t1 = _mm256_blendv_pd(t1b, t1a, near);
                let t2 = _mm256_blendv_pd(t2b, t2a, near);
                let hc = _mm256_sub_pd(
                    h,
                    _mm256_div_pd(_mm256_add_pd(t1, t2), _mm256_mul_pd(two, h)),
                );
                // ay <= ax * EPS: ax + ay; x^2 + y^2 > beyond2: +inf
                let small = _mm256_cmp_pd(ay, _mm256_mul_pd(ax, eps), _CMP_LE_OQ);
                let hc = _mm256_blendv_pd(hc, _mm256_add_pd(ax, ay), small);
                let d = _mm256_blendv_pd(hc, inf, _mm256_cmp_pd(s, far, _CMP_GT_OQ));
                _mm256_permute4x64_pd(d, 0b11_01_10_00)
            } else {
                let q = |i: usize| [*p.add(2 * (k + i)), *p.add(2 * (k + i) + 1)];
                _mm256_setr_pd(
                    range(q(0), beyond2),
                    range(q(1), beyond2),
                    range(q(2), beyond2),
                    range(q(3), beyond2),
                )
            };
            _mm256_storeu_pd(o.add(k), d);
            k += 4;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small generator (xorshift) of test inputs.
    fn inputs(n: usize) -> Vec<[f64; 2]> {
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut v = Vec::with_capacity(n);
        for i in 0..n {
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let w = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let p = match i % 8 {
                // points of a scan: ranges 0-80 m in any direction
                0..=3 => {
                    let (r, a) = (80.0 * u, std::f64::consts::TAU * w);
                    [r * a.cos(), r * a.sin()]
                }
                // one coordinate much smaller than the other
                4 => [u, w * 1e-9],
                // equal or nearly equal coordinates
                5 => [u, u * (1.0 + 1e-15 * w)],
                // random bits: any exponent, sign, NaN, infinity, subnormal
                6 => [f64::from_bits(next()), f64::from_bits(next())],
                // the edges of the plain range
                _ => {
                    let e = [0.0, TINY, LARGE, f64::MIN_POSITIVE, 1e-310, f64::MAX];
                    [
                        e[(next() % 6) as usize] * (1.0 + u),
                        e[(next() % 6) as usize] * w,
                    ]
                }
            };
            v.push(p);
        }
        v
    }

    #[test]
    fn ranges_into_equals_hypot_point_by_point() {
        let mut pts = inputs(4003);
        pts.extend([
            [0.0, 0.0],
            [-0.0, 3.0],
            [f64::INFINITY, f64::NAN],
            [f64::NAN, 1.0],
        ]);
        let mut out = vec![0.0; pts.len()];
        for beyond2 in [f64::INFINITY, 25.0, 0.0] {
            ranges_into(&pts, beyond2, &mut out);
            for (q, &d) in pts.iter().zip(&out) {
                let want = if q[0] * q[0] + q[1] * q[1] > beyond2 {
                    f64::INFINITY
                } else {
                    hypot(q[0], q[1])
                };
                assert_eq!(d.to_bits(), want.to_bits(), "{q:?}, beyond^2 {beyond2}");
            }
        }
    }

    #[test]
    fn hypot_within_one_ulp_of_the_true_length() {
        // the true length from the exact square sum (two-product and two-sum), one Newton step
        let two_prod = |a: f64, b: f64| {
            let p = a * b;
            (p, a.mul_add(b, -p))
        };
        for q in inputs(20_000) {
            let (x, y) = (q[0].abs(), q[1].abs());
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            let (ax, ay) = if x < y { (y, x) } else { (x, y) };
            if ax == 0.0 || ax > 1e150 || ay < 1e-150 {
                continue; // the scaled paths: checked against the library below
            }
            let (xx, xe) = two_prod(ax, ax);
            let (yy, ye) = two_prod(ay, ay);
            let s = xx + yy;
            let se = (xx - s) + yy + xe + ye;
            let h = s.sqrt();
            // h_true = h + (s + se - h^2) / (2h)
            let (hh, he) = two_prod(h, h);
            let want = h + ((s - hh) - he + se) / (2.0 * h);
            let got = hypot(q[0], q[1]);
            let ulp = f64::from_bits(want.to_bits() + 1) - want;
            assert!((got - want).abs() <= ulp, "{q:?}: {got} vs {want}");
        }
        for q in inputs(20_000) {
            let (got, lib) = (hypot(q[0], q[1]), q[0].hypot(q[1]));
            if lib.is_nan() {
                assert!(got.is_nan(), "{q:?}");
            } else if lib.is_infinite() || got.is_infinite() {
                assert_eq!(got, lib, "{q:?}");
            } else {
                assert!(
                    (got - lib).abs() <= 2.0 * lib * f64::EPSILON,
                    "{q:?}: {got} vs {lib}"
                );
            }
        }
    }

    /// On x86-64 glibc 2.35 or later (this algorithm; no FMA variant of `hypot`) the bits are
    /// the library's.
    #[test]
    #[cfg(all(target_arch = "x86_64", target_os = "linux", target_env = "gnu"))]
    fn hypot_has_the_bits_of_glibc_on_x86_64() {
        unsafe extern "C" {
            fn gnu_get_libc_version() -> *const std::ffi::c_char;
        }
        // SAFETY: glibc returns a static NUL-terminated string
        let version = unsafe { std::ffi::CStr::from_ptr(gnu_get_libc_version()) };
        let version = version.to_str().unwrap_or("0.0");
        let mut parts = version.split('.').map(|v| v.parse::<u32>().unwrap_or(0));
        let (major, minor) = (parts.next().unwrap_or(0), parts.next().unwrap_or(0));
        if (major, minor) < (2, 35) {
            eprintln!("glibc {version}: its hypot is an older algorithm; nothing to compare");
            return;
        }
        for q in inputs(40_000) {
            let (got, lib) = (hypot(q[0], q[1]), q[0].hypot(q[1]));
            assert!(
                got.to_bits() == lib.to_bits() || (got.is_nan() && lib.is_nan()),
                "{q:?}: {got:e} vs {lib:e}"
            );
        }
    }
}
