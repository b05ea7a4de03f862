//! Angle conventions (`docs/ALGORITHM.md`, "Conventions"; REP-103: CCW from the robot's front,
//! radians).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Map an angle into [-pi, pi).
#[inline]
pub fn wrap(a: f64) -> f64 {
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r >= PI {
        r - TAU
    } else {
        r
    }
}

/// Map an angle into [-pi/2, pi/2) (period pi, for the rotation axis of eq. 14).
#[inline]
pub fn wrap_half(a: f64) -> f64 {
    let r = (a + FRAC_PI_2).rem_euclid(PI) - FRAC_PI_2;
    if r >= FRAC_PI_2 {
        r - PI
    } else {
        r
    }
}

/// Largest error \[rad\] of [`atan2_fast`] (measured: 1.6e-10 over [0, 1] for the polynomial,
/// see the test `atan2_fast_error`); callers that decide bins from it keep a margin far above.
pub(crate) const ATAN2_FAST_ERROR: f64 = 2e-10;

/// Coefficients of `atan(x) / x` as a polynomial in `x^2` on `[0, 1]` (least squares on
/// Chebyshev nodes, degree 10).
const ATAN_POLY: [f64; 11] = [
    0.9999999962073864,
    -0.3333329867991556,
    0.19999056162344225,
    -0.14273702893207005,
    0.110246813212364,
    -0.08700869879034023,
    0.06514733965994826,
    -0.04174302958192705,
    0.020193828326896646,
    -0.006272996747882999,
    0.0009143653367479897,
];

/// `atan2(y, x)` to within [`ATAN2_FAST_ERROR`], in `[-pi, pi]`, with one division, no
/// library call and no branch (so that loops over points vectorise); the sign follows `y`
/// as in `atan2`, also for `y = -0`; `(+-0, +-0)` gives `+-0` (not `atan2`'s `+-pi` for
/// `x = -0`). An
/// estimate for locating bins, never a result: the exact `atan2` decides whatever lies within
/// the error of an edge.
#[inline(always)]
pub(crate) fn atan2_fast(y: f64, x: f64) -> f64 {
    atan2_fast_with::<false>(y, x)
}

/// [`atan2_fast`], with `FMA` the polynomial in fused multiply-adds (for code compiled with the
/// `fma` target feature, where they are single instructions; otherwise `mul_add` is a library
/// call). The two differ in the last bits, both within [`ATAN2_FAST_ERROR`] (tested).
#[inline(always)]
pub(crate) fn atan2_fast_with<const FMA: bool>(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    let a = atan_unit::<FMA>(num / den.max(f64::MIN_POSITIVE));
    let a = if swap { FRAC_PI_2 - a } else { a };
    let a = if x < 0.0 { PI - a } else { a };
    // the sign of y, as atan2 takes it (atan2(-0, -1) = -pi)
    a.copysign(y)
}

/// [`atan2_fast_with`] for `y > 0`, `x >= 0` (the first quadrant; the same value, fewer
/// operations): `atan2(y, 0) = pi/2` exactly.
#[inline(always)]
pub(crate) fn atan2_fast_first_quadrant<const FMA: bool>(y: f64, x: f64) -> f64 {
    let swap = y > x;
    let num = if swap { x } else { y };
    let den = if swap { y } else { x };
    let a = atan_unit::<FMA>(num / den);
    if swap {
        FRAC_PI_2 - a
    } else {
        a
    }
}

/// `atan(r)` for `r` in `[0, 1]` by the polynomial [`ATAN_POLY`] (Estrin's scheme: a short
/// dependency chain), in fused multiply-adds with `FMA`.
#[inline(always)]
fn atan_unit<const FMA: bool>(r: f64) -> f64 {
    let z = r * r;
    // a * b + c
    let ma = |a: f64, b: f64, c: f64| if FMA { a.mul_add(b, c) } else { a * b + c };
    let c = &ATAN_POLY;
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let b0 = ma(ma(c[3], z, c[2]), z2, ma(c[1], z, c[0]));
    let b1 = ma(ma(c[7], z, c[6]), z2, ma(c[5], z, c[4]));
    let b2 = ma(c[10], z2, ma(c[9], z, c[8]));
    let p = ma(b2, z8, ma(b1, z4, b0));
    r * p
}

/// Largest error \[rad\] of [`atan2_f32`] and [`atan2_f32_first_quadrant`] (measured: below
/// 4e-7, polynomial and single-precision rounding together; see the test `atan2_f32_error`).
#[cfg(any(target_arch = "x86_64", test))]
pub(crate) const ATAN2_F32_ERROR: f64 = 6e-7;

/// Coefficients of `atan(x) / x` as a polynomial in `x^2` on `[0, 1]` in single precision
/// (weighted least squares towards the minimax fit, degree 7: 4e-8 in exact arithmetic).
#[cfg(any(target_arch = "x86_64", test))]
pub(crate) const ATAN_POLY_F32: [f32; 8] = [
    0.999_999_34,
    -0.333_298_6,
    0.199_465_66,
    -0.139_086_29,
    0.096_421_97,
    -0.055_912_327,
    0.021_862_958,
    -0.004_054_567,
];

/// `atan(r)`, `r` in `[0, 1]`, in single precision with fused multiply-adds (Estrin's scheme).
#[inline(always)]
#[cfg(any(target_arch = "x86_64", test))]
fn atan_unit_f32(r: f32) -> f32 {
    let c = &ATAN_POLY_F32;
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let b0 = c[3].mul_add(z, c[2]).mul_add(z2, c[1].mul_add(z, c[0]));
    let b1 = c[7].mul_add(z, c[6]).mul_add(z2, c[5].mul_add(z, c[4]));
    r * b1.mul_add(z4, b0)
}

/// `atan2(y, x)` in single precision to within [`ATAN2_F32_ERROR`], in `[-pi, pi]`, with the
/// conventions of [`atan2_fast`]; for code compiled with the `fma` target feature (otherwise
/// `mul_add` is a library call). An estimate for locating bins, as [`atan2_fast`] is.
#[inline(always)]
#[cfg(any(target_arch = "x86_64", test))]
pub(crate) fn atan2_f32(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    let a = atan_unit_f32(num / den.max(f32::MIN_POSITIVE));
    let a = if swap {
        std::f32::consts::FRAC_PI_2 - a
    } else {
        a
    };
    let a = if x < 0.0 { std::f32::consts::PI - a } else { a };
    a.copysign(y)
}

/// [`atan2_f32`] for `y > 0`, `x >= 0`: fewer operations, `pi/2` (rounded) for `x = 0`.
#[inline(always)]
#[cfg(any(target_arch = "x86_64", test))]
pub(crate) fn atan2_f32_first_quadrant(y: f32, x: f32) -> f32 {
    let swap = y > x;
    let num = if swap { x } else { y };
    let den = if swap { y } else { x };
    let a = atan_unit_f32(num / den);
    if swap {
        std::f32::consts::FRAC_PI_2 - a
    } else {
        a
    }
}

/// [`atan2_fast`] of every point `(x, y)` into `out` (cleared first), in a loop the compiler
/// vectorises; on x86-64 CPUs with AVX2 (checked at run time) it is compiled for 4 lanes. The
/// same values on every CPU.
pub(crate) fn atan2_fast_points(points: &[[f64; 2]], out: &mut Vec<f64>) {
    out.clear();
    out.resize(points.len(), 0.0);
    #[cfg(target_arch = "x86_64")]
    {
        if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { atan2_points_avx2(points, out) };
            return;
        }
    }
    atan2_points(points, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn atan2_points_avx2(points: &[[f64; 2]], out: &mut [f64]) {
    atan2_points(points, out);
}

#[inline(always)]
fn atan2_points(points: &[[f64; 2]], out: &mut [f64]) {
    for (o, p) in out.iter_mut().zip(points) {
        *o = atan2_fast(p[1], p[0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_range() {
        assert_eq!(wrap(PI), -PI);
        assert_eq!(wrap(-PI), -PI);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap(-0.1) + 0.1).abs() < 1e-15);
        assert!(wrap(-1e-18) < PI);
        for i in -1000..1000 {
            let a = i as f64 * 0.037;
            let w = wrap(a);
            assert!((-PI..PI).contains(&w));
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn wrap_half_range() {
        assert_eq!(wrap_half(FRAC_PI_2), -FRAC_PI_2);
        assert!((wrap_half(PI * 0.75) + PI * 0.25).abs() < 1e-12);
        for i in -1000..1000 {
            let a = i as f64 * 0.037;
            let w = wrap_half(a);
            assert!((-FRAC_PI_2..FRAC_PI_2).contains(&w));
            assert!(((a - w) / PI - ((a - w) / PI).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn atan2_f32_error() {
        let mut worst = 0.0f64;
        let steps = 400_000;
        for i in 0..=steps {
            let t = -PI + TAU * i as f64 / steps as f64;
            for r in [1e-3, 0.3, 1.0, 7.5, 1e3] {
                let (y, x) = ((r * t.sin()) as f32, (r * t.cos()) as f32);
                // against the exact angle of the single-precision point
                let want = (y as f64).atan2(x as f64);
                let e = (atan2_f32(y, x) as f64 - want).abs();
                worst = worst.max(e.min((e - TAU).abs()));
                if y > 0.0 && x >= 0.0 {
                    let e = (atan2_f32_first_quadrant(y, x) as f64 - want).abs();
                    worst = worst.max(e);
                }
            }
        }
        assert!(worst <= ATAN2_F32_ERROR, "worst error {worst:e}");
        assert!(
            worst > ATAN2_F32_ERROR / 20.0,
            "worst error {worst:e}: the bound is loose"
        );
        assert_eq!(atan2_f32(0.0, 0.0), 0.0);
        assert_eq!(atan2_f32(-0.0, -1.0), -std::f32::consts::PI);
        assert_eq!(
            atan2_f32_first_quadrant(1.0, 0.0),
            std::f32::consts::FRAC_PI_2
        );
    }

    #[test]
    fn atan2_fast_error() {
        let mut worst = 0.0f64;
        let steps = 200_000;
        for i in 0..=steps {
            let t = -PI + TAU * i as f64 / steps as f64;
            for r in [1e-6, 0.3, 1.0, 7.5, 1e6] {
                let (y, x) = (r * t.sin(), r * t.cos());
                for a in [atan2_fast(y, x), atan2_fast_with::<true>(y, x)] {
                    let e = (a - y.atan2(x)).abs();
                    // +-pi are the same direction
                    let e = e.min((e - TAU).abs());
                    worst = worst.max(e);
                }
            }
        }
        for &(y, x) in &[
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (-2.0, -2.0),
        ] {
            let e = (atan2_fast(y, x) - f64::atan2(y, x)).abs();
            worst = worst.max(e.min((e - TAU).abs()));
        }
        assert!(worst <= ATAN2_FAST_ERROR, "worst error {worst:e}");
        assert_eq!(atan2_fast(0.0, 0.0), 0.0);
        // the batch form gives the same bits
        let pts: Vec<[f64; 2]> = (0..1000)
            .map(|i| {
                let t = -PI + TAU * i as f64 / 999.0;
                [t.cos() * (1.0 + i as f64), t.sin() * (0.5 + i as f64)]
            })
            .collect();
        let mut batch = Vec::new();
        atan2_fast_points(&pts, &mut batch);
        for (a, p) in batch.iter().zip(&pts) {
            assert_eq!(a.to_bits(), atan2_fast(p[1], p[0]).to_bits());
        }
        assert_eq!(atan2_fast(-0.0, -1.0), -PI);
        assert_eq!(atan2_fast(0.0, -1.0), PI);
        assert!(atan2_fast(-0.0, 1.0).is_sign_negative());
    }
}
