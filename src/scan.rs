//! Scan input (`docs/ALGORITHM.md`, "Scan input"): obstacle points in the robot frame, from an
//! (M, 2) array or a ROS `sensor_msgs/LaserScan`-style polar scan.

use crate::error::{finite, Error, Result};
use std::f64::consts::TAU;

/// Largest `|angle_min|` and `|mount yaw|` accepted \[rad\]: beyond it, adding `k * increment`
/// loses the beam spacing to rounding (at 1e12 rad one ulp is already 1e-4 rad), so the beams of
/// a scan would silently collapse onto a few directions. ROS scans use [-2 pi, 2 pi].
pub const MAX_ANGLE: f64 = 1e6;

/// Range \[m\] given to a beam that reads `-inf` (an object too close to measure) when
/// `range_min` is below it.
pub const TOO_CLOSE: f64 = 1e-3;

/// What one beam says, read as REP 117 does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Beam {
    /// An obstacle at this range \[m\]: a finite range in `[range_min, range_max]` above zero,
    /// or `-inf` (an object too close to measure), read as `max(range_min, TOO_CLOSE)`.
    Return(f64),
    /// Nothing within `range_max`: `+inf` or a finite range beyond `range_max`.
    Clear,
    /// No information: NaN, a range below `range_min`, zero or a negative range.
    Invalid,
}

impl Beam {
    /// A return farther than `max_range` \[m\] read as nothing within range (the tracker's
    /// shorter range).
    pub(crate) fn within(self, max_range: f64) -> Beam {
        match self {
            Beam::Return(r) if r > max_range => Beam::Clear,
            b => b,
        }
    }
}

/// A polar scan in ROS `sensor_msgs/LaserScan` form. Beam k is at angle
/// `angle_min + k * angle_increment` in the sensor frame.
#[derive(Debug, Clone, Copy)]
pub struct LaserScan<'a> {
    /// Ranges \[m\], read as REP 117 does (see [`Beam`]): a return in `[range_min, range_max]`
    /// is a point; `-inf` is an obstacle at `range_min` (at least [`TOO_CLOSE`]); `+inf` or a
    /// range beyond `range_max` is free space; NaN, zero, negative or `< range_min` tells nothing
    /// (dropped; the safety governor counts such directions as blind).
    pub ranges: &'a [f64],
    /// Angle of beam 0 \[rad\].
    pub angle_min: f64,
    /// Angle between beams \[rad\], non-zero (negative for a clockwise scan).
    pub angle_increment: f64,
    /// Shortest valid range \[m\].
    pub range_min: f64,
    /// Longest valid range \[m\] (may be +inf).
    pub range_max: f64,
    /// Sensor pose in the robot frame (x, y, yaw); `None` = at the origin, facing forward.
    pub mount: Option<[f64; 3]>,
}

impl<'a> LaserScan<'a> {
    /// A scan of `f32` ranges (as ROS `sensor_msgs/LaserScan` and most drivers give them),
    /// converted into `buffer` (cleared and reused, so a loop allocates once); otherwise as
    /// [`LaserScan::new`]. NaN and +-inf keep their meaning (REP 117).
    ///
    /// ```
    /// use fuzzyavoid::LaserScan;
    /// let ranges: [f32; 4] = [1.5, f32::NAN, f32::INFINITY, 2.25];
    /// let mut buffer = Vec::new();
    /// let scan = LaserScan::from_f32(&ranges, -1.0, 0.5, &mut buffer);
    /// assert_eq!(scan.ranges[0], 1.5);
    /// assert!(scan.ranges[1].is_nan() && scan.ranges[2] == f64::INFINITY);
    /// assert_eq!(scan.valid_count(), 2);
    /// ```
    pub fn from_f32(
        ranges: &[f32],
        angle_min: f64,
        angle_increment: f64,
        buffer: &'a mut Vec<f64>,
    ) -> Self {
        buffer.clear();
        buffer.extend(ranges.iter().map(|&r| f64::from(r)));
        LaserScan::new(buffer, angle_min, angle_increment)
    }

    /// A scan from the sensor at the robot origin, all ranges valid from 0 to +inf.
    pub fn new(ranges: &'a [f64], angle_min: f64, angle_increment: f64) -> Self {
        LaserScan {
            ranges,
            angle_min,
            angle_increment,
            range_min: 0.0,
            range_max: f64::INFINITY,
            mount: None,
        }
    }

    /// Check the scan's parameters; errors name the field.
    pub fn validate(&self) -> Result<()> {
        finite("angle_min", self.angle_min)?;
        if self.angle_min.abs() > MAX_ANGLE {
            return Err(Error::invalid(
                "angle_min",
                format!(
                    "must be within +-{MAX_ANGLE:e} rad (beam angles lose precision beyond), got {:?}",
                    self.angle_min
                ),
            ));
        }
        finite("angle_increment", self.angle_increment)?;
        if self.angle_increment == 0.0 {
            return Err(Error::invalid("angle_increment", "must be non-zero"));
        }
        if self.angle_increment.abs() * self.ranges.len() as f64 > TAU + self.angle_increment.abs()
        {
            return Err(Error::invalid(
                "angle_increment",
                format!(
                    "{} beams of {} rad cover more than one turn",
                    self.ranges.len(),
                    self.angle_increment
                ),
            ));
        }
        if self.range_min.is_nan() || self.range_min < 0.0 || self.range_min == f64::INFINITY {
            return Err(Error::invalid(
                "range_min",
                format!("must be finite and >= 0, got {}", self.range_min),
            ));
        }
        if self.range_max.is_nan() || self.range_max <= 0.0 {
            return Err(Error::invalid(
                "range_max",
                format!("must be > 0 (may be inf), got {}", self.range_max),
            ));
        }
        if self.range_min > self.range_max {
            return Err(Error::invalid(
                "range_min",
                format!(
                    "must not exceed range_max ({} > {})",
                    self.range_min, self.range_max
                ),
            ));
        }
        if let Some(m) = self.mount {
            for v in m {
                finite("mount", v)?;
            }
            if m[2].abs() > MAX_ANGLE {
                return Err(Error::invalid(
                    "mount",
                    format!("yaw must be within +-{MAX_ANGLE:e} rad, got {:?}", m[2]),
                ));
            }
        }
        Ok(())
    }

    /// Whether the beams cover the full circle: `|N * increment| >= 2 pi - increment / 2`.
    /// Only then is the point sequence cyclic in the gap search (eq. 10).
    pub fn is_full_circle(&self) -> bool {
        let inc = self.angle_increment.abs();
        self.ranges.len() as f64 * inc >= TAU - inc / 2.0
    }

    /// What beam range `r` says (REP 117).
    pub fn beam(&self, r: f64) -> Beam {
        if r == f64::NEG_INFINITY {
            Beam::Return(self.too_close())
        } else if r.is_nan() {
            Beam::Invalid
        } else if r > self.range_max || r == f64::INFINITY {
            Beam::Clear
        } else if r >= self.range_min && r > 0.0 {
            Beam::Return(r)
        } else {
            Beam::Invalid
        }
    }

    /// The range a `-inf` beam is read at: `max(range_min, TOO_CLOSE)`.
    #[inline]
    pub fn too_close(&self) -> f64 {
        self.range_min.max(TOO_CLOSE)
    }

    /// The range beam `r` stands for when it is a return: `-inf` becomes
    /// [`LaserScan::too_close`], anything else stays.
    #[inline]
    fn return_range(&self, r: f64) -> f64 {
        if r == f64::NEG_INFINITY {
            self.too_close()
        } else {
            r
        }
    }

    /// Whether beam range `r` (with `-inf` already read as [`LaserScan::too_close`]) is a return.
    #[inline]
    pub fn is_valid_range(&self, r: f64) -> bool {
        // finite, above zero, `range_min <= r <= range_max`: comparisons without branches for
        // the per-beam loops (NaN fails every one; `r <= f64::MAX` stands for `is_finite`)
        (r > 0.0) & (r >= self.range_min) & (r <= self.range_max.min(f64::MAX))
    }

    /// Append the valid returns as robot-frame points, in scan order. No validation.
    pub fn points_into(&self, out: &mut Vec<[f64; 2]>) {
        let (mx, my, myaw) = match self.mount {
            Some([x, y, yaw]) => (x, y, yaw),
            None => (0.0, 0.0, 0.0),
        };
        // rotate beam directions incrementally would accumulate error; use sin_cos per beam
        for (k, &r) in self.ranges.iter().enumerate() {
            let r = self.return_range(r);
            if !self.is_valid_range(r) {
                continue;
            }
            let a = myaw + self.angle_min + k as f64 * self.angle_increment;
            let (s, c) = a.sin_cos();
            out.push([mx + r * c, my + r * s]);
        }
    }

    /// [`LaserScan::points_into`] with the beams' `[cos, sin]` given (`trig[k]` for beam k, of
    /// the angle `mount yaw + angle_min + k * angle_increment`): the valid returns' points,
    /// in scan order, written to the front of `out` (at least as long as the scan); returns
    /// how many. The same arithmetic, so the same points. On x86-64 CPUs with AVX2 (checked at
    /// run time) four beams at a time. No validation; `trig` as long as the scan.
    pub(crate) fn points_with(&self, trig: &[[f64; 2]], out: &mut [[f64; 2]]) -> usize {
        let n = self.ranges.len();
        let (trig, out) = (&trig[..n], &mut out[..n]);
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { self.points_with_avx2(trig, out) };
        }
        self.points_with_from(0, 0, trig, out)
    }

    /// The plain loop of [`LaserScan::points_with`] from beam `k`, `len` points kept so far
    /// (every beam's point is written, a valid one kept: compaction without branches).
    fn points_with_from(
        &self,
        k: usize,
        mut len: usize,
        trig: &[[f64; 2]],
        out: &mut [[f64; 2]],
    ) -> usize {
        let (mx, my) = self.mount.map_or((0.0, 0.0), |m| (m[0], m[1]));
        for (&r, &[c, s]) in self.ranges[k..].iter().zip(&trig[k..]) {
            let r = self.return_range(r);
            out[len] = [mx + r * c, my + r * s];
            len += self.is_valid_range(r) as usize;
        }
        len
    }

    /// [`LaserScan::points_with`] four beams at a time: the four points in two vectors (`mx +
    /// r * c`, `my + r * s`, each a rounded product and a rounded sum, as the plain loop), stored
    /// as a whole when all four beams are valid, else one by one.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn points_with_avx2(&self, trig: &[[f64; 2]], out: &mut [[f64; 2]]) -> usize {
        use std::arch::x86_64::*;
        let n = self.ranges.len().min(trig.len()).min(out.len());
        let (mx, my) = self.mount.map_or((0.0, 0.0), |m| (m[0], m[1]));
        let mut len = 0;
        let mut k = 0;
        let r_ptr = self.ranges.as_ptr();
        let t_ptr = trig.as_ptr() as *const f64;
        let o_ptr = out.as_mut_ptr() as *mut f64;
        // SAFETY: AVX2 is enabled for this function; beams k..k + 4 lie in `ranges` and
        // `trig` (k + 4 <= n), and the points kept so far (`len <= k`) plus four lie in `out`
        unsafe {
            let mxy = _mm256_setr_pd(mx, my, mx, my);
            let lo = _mm256_set1_pd(f64::NEG_INFINITY);
            let close = _mm256_set1_pd(self.too_close());
            let zero = _mm256_setzero_pd();
            let rmin = _mm256_set1_pd(self.range_min);
            let rmax = _mm256_set1_pd(self.range_max.min(f64::MAX));
            while k + 4 <= n {
                let r = _mm256_loadu_pd(r_ptr.add(k));
                // return_range: -inf reads as too_close
                let r = _mm256_blendv_pd(r, close, _mm256_cmp_pd(r, lo, _CMP_EQ_OQ));
                let r01 = _mm256_permute4x64_pd(r, 0b01_01_00_00);
                let r23 = _mm256_permute4x64_pd(r, 0b11_11_10_10);
                let p01 = _mm256_add_pd(mxy, _mm256_mul_pd(r01, _mm256_loadu_pd(t_ptr.add(2 * k))));
                let p23 = _mm256_add_pd(
                    mxy,
                    _mm256_mul_pd(r23, _mm256_loadu_pd(t_ptr.add(2 * k + 4))),
                );
                // is_valid_range, lane by lane (NaN fails every comparison)
                let ok = _mm256_and_pd(
                    _mm256_and_pd(
                        _mm256_cmp_pd(r, zero, _CMP_GT_OQ),
                        _mm256_cmp_pd(r, rmin, _CMP_GE_OQ),
                    ),
                    _mm256_cmp_pd(r, rmax, _CMP_LE_OQ),
                );
                let mask = _mm256_movemask_pd(ok);
                let o = o_ptr.add(2 * len);
                if mask == 0b1111 {
                    _mm256_storeu_pd(o, p01);
                    _mm256_storeu_pd(o.add(4), p23);
                    len += 4;
                } else {
                    let mut o = o;
                    let mut keep = |p: __m128d, bit: i32| {
                        _mm_storeu_pd(o, p);
                        let b = ((mask >> bit) & 1) as usize;
                        o = o.add(2 * b);
                        len += b;
                    };
                    keep(_mm256_castpd256_pd128(p01), 0);
                    keep(_mm256_extractf128_pd(p01, 1), 1);
                    keep(_mm256_castpd256_pd128(p23), 2);
                    keep(_mm256_extractf128_pd(p23, 1), 3);
                }
                k += 4;
            }
        }
        self.points_with_from(k, len, trig, out)
    }

    /// The ranges with each return nearer by more than [`MEDIAN_TOLERANCE`] than both of its
    /// neighbours (returns too; a full circle wraps) raised to the nearer neighbour (the median
    /// of the three), by at most `max_raise` \[m\] (`f64::INFINITY`: no bound). Every other beam (a dropout, a clear beam, an end of a partial scan, a
    /// return beside a non-return, one within the tolerance, one farther than its neighbours)
    /// stays as it is; `-inf` reads as [`LaserScan::too_close`]. Into `out` (cleared; no
    /// allocation once warm). A lone short beam (noise, speckle) then closes no direction,
    /// while an object two beams wide keeps its nearest range and a clean surface its exact
    /// points (departure D11 of `docs/ALGORITHM.md`).
    pub fn median_ranges_into(&self, max_raise: f64, out: &mut Vec<f64>) {
        let r = self.ranges;
        let n = r.len();
        out.clear();
        out.extend_from_slice(r);
        if n < 3 {
            return;
        }
        // a beam's return range, NaN when it is none (NaN fails every comparison below)
        let ret = |v: f64| {
            let v = self.return_range(v);
            if self.is_valid_range(v) {
                v
            } else {
                f64::NAN
            }
        };
        // a lone near beam is raised to the nearer of its neighbours, by at most `max_raise`
        let raised = |before: f64, here: f64, after: f64| {
            let lo = if before < after { before } else { after };
            (here < lo - MEDIAN_TOLERANCE && !(before + after).is_nan())
                .then_some(lo.min(here + max_raise))
        };
        let (first, second) = (ret(r[0]), ret(r[1]));
        let (mut before, mut here) = (first, second);
        for (k, &next) in r.iter().enumerate().skip(2) {
            let after = ret(next);
            if let Some(lo) = raised(before, here, after) {
                out[k - 1] = lo;
            }
            before = here;
            here = after;
        }
        if self.is_full_circle() {
            if let Some(lo) = raised(before, here, first) {
                out[n - 1] = lo;
            }
            if let Some(lo) = raised(here, first, second) {
                out[0] = lo;
            }
        }
    }

    /// Number of beams that are returns.
    pub fn valid_count(&self) -> usize {
        self.ranges
            .iter()
            .filter(|&&r| self.is_valid_range(self.return_range(r)))
            .count()
    }
}

/// How far \[m\] a return may lie outside the span of its two neighbours before
/// [`LaserScan::median_ranges_into`] moves it (2 mm: the range resolution of common scanners;
/// the nearest point of a clean wall or post, a local minimum by micrometres, stays exact).
pub const MEDIAN_TOLERANCE: f64 = 0.002;

/// The `[cos, sin]` of each beam of the last scan layout seen, so that a scan's points cost no
/// trigonometry while the layout (mount yaw, `angle_min`, `angle_increment`, beam count) stays.
#[derive(Debug, Clone, Default)]
pub(crate) struct BeamTrig {
    trig: Vec<[f64; 2]>,
    /// Bits of mount yaw, angle_min, angle_increment; beam count.
    key: Option<(u64, u64, u64, usize)>,
}

impl BeamTrig {
    /// The `[cos, sin]` of every beam of `scan` (angle `mount yaw + angle_min + k inc`),
    /// computed again only when the layout changed since the last call.
    pub(crate) fn of(&mut self, scan: &LaserScan) -> &[[f64; 2]] {
        let myaw = scan.mount.map_or(0.0, |m| m[2]);
        let n = scan.ranges.len();
        let key = (
            myaw.to_bits(),
            scan.angle_min.to_bits(),
            scan.angle_increment.to_bits(),
            n,
        );
        if self.key != Some(key) {
            self.trig.clear();
            self.trig.extend((0..n).map(|k| {
                let a = myaw + scan.angle_min + k as f64 * scan.angle_increment;
                let (s, c) = a.sin_cos();
                [c, s]
            }));
            self.key = Some(key);
        }
        &self.trig
    }

    /// `scan.points_into(out)` (after clearing `out`), with the trigonometry kept from the
    /// last call of the same layout: the same numbers.
    pub(crate) fn points(&mut self, scan: &LaserScan, out: &mut Vec<[f64; 2]>) {
        let n = scan.ranges.len();
        let trig = self.of(scan);
        // (into a buffer that only grows, then cut to the kept length)
        if out.len() < n {
            out.resize(n, [0.0; 2]);
        }
        let len = scan.points_with(trig, out);
        out.truncate(len);
    }
}

/// Check an obstacle point array: every coordinate finite. The error names `points` and the row.
pub fn validate_points(points: &[[f64; 2]]) -> Result<()> {
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::invalid(
                "points",
                format!("row {i} is not finite: ({}, {})", p[0], p[1]),
            ));
        }
    }
    Ok(())
}

/// View a flat row-major buffer of length 2M as M points without copying.
/// Errors if the length is odd.
pub fn as_points(flat: &[f64]) -> Result<&[[f64; 2]]> {
    if flat.len() % 2 != 0 {
        return Err(Error::invalid(
            "points",
            format!("flat buffer length {} is not a multiple of 2", flat.len()),
        ));
    }
    // SAFETY: [f64; 2] has the size of two f64 and the alignment of f64; the length is even.
    Ok(unsafe { std::slice::from_raw_parts(flat.as_ptr() as *const [f64; 2], flat.len() / 2) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Uniform numbers in [0, 1) from a seeded LCG.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn points_with_equals_points_into() {
        let special = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.0,
            0.0,
            0.1,
            3.0,
            1e300,
        ];
        let mut rnd = uniform(11);
        for (case, beams) in [0usize, 1, 3, 4, 5, 8, 31, 360, 1081, 1440]
            .into_iter()
            .enumerate()
        {
            // blocks of valid beams, of invalid ones and of mixtures
            let invalid_share = [0.0, 0.02, 0.3, 0.9][case % 4];
            let ranges: Vec<f64> = (0..beams)
                .map(|_| {
                    let u = rnd();
                    if u < invalid_share {
                        special[(rnd() * special.len() as f64) as usize]
                    } else {
                        0.05 + 4.0 * rnd()
                    }
                })
                .collect();
            let mut scan = LaserScan::new(&ranges, -3.0, 6.0 / beams.max(1) as f64);
            if case % 2 == 1 {
                scan.range_min = 0.1;
                scan.range_max = 3.0;
                scan.mount = Some([0.1, -0.05, 0.3]);
            }
            let yaw = scan.mount.map_or(0.0, |m| m[2]);
            let trig: Vec<[f64; 2]> = (0..beams)
                .map(|k| {
                    let (s, c) = (yaw + scan.angle_min + k as f64 * scan.angle_increment).sin_cos();
                    [c, s]
                })
                .collect();
            let mut want = Vec::new();
            scan.points_into(&mut want);
            let bits = |v: &[[f64; 2]]| -> Vec<[u64; 2]> {
                v.iter().map(|q| [q[0].to_bits(), q[1].to_bits()]).collect()
            };
            // the dispatched loop (AVX2 where the CPU has it) and the plain one
            let mut out = vec![[7.0, 7.0]; beams];
            let len = scan.points_with(&trig, &mut out);
            assert_eq!(bits(&out[..len]), bits(&want), "case {case}");
            let mut out = vec![[7.0, 7.0]; beams];
            let len = scan.points_with_from(0, 0, &trig, &mut out);
            assert_eq!(bits(&out[..len]), bits(&want), "case {case} (plain)");
        }
    }

    #[test]
    fn ros_invalid_beams_are_dropped() {
        // REP 117: -inf is an object too close (a point at range_min), NaN, below range_min and
        // zero tell nothing, +inf and beyond range_max are free space
        let r = [
            1.0,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            0.05,
            5.0,
            2.0,
            0.0,
        ];
        let mut s = LaserScan::new(&r, 0.0, 0.1);
        s.range_min = 0.1;
        s.range_max = 4.0;
        s.validate().unwrap();
        let mut out = Vec::new();
        s.points_into(&mut out);
        assert_eq!(out.len(), 3);
        assert!((out[0][0] - 1.0).abs() < 1e-12);
        let a = 0.3f64;
        assert!((out[1][0] - 0.1 * a.cos()).abs() < 1e-12);
        let a = 0.6f64;
        assert!((out[2][0] - 2.0 * a.cos()).abs() < 1e-12);
        assert_eq!(s.valid_count(), 3);
        let kinds: Vec<Beam> = r.iter().map(|&x| s.beam(x)).collect();
        assert_eq!(
            kinds,
            [
                Beam::Return(1.0),
                Beam::Invalid,
                Beam::Clear,
                Beam::Return(0.1),
                Beam::Invalid,
                Beam::Clear,
                Beam::Return(2.0),
                Beam::Invalid
            ]
        );
        // with range_min 0, -inf reads as TOO_CLOSE and zero still tells nothing
        let z = LaserScan::new(&r, 0.0, 0.1);
        assert_eq!(z.beam(f64::NEG_INFINITY), Beam::Return(TOO_CLOSE));
        assert_eq!(z.beam(0.0), Beam::Invalid);
    }

    #[test]
    fn full_circle_detection() {
        let r = vec![1.0; 1440];
        assert!(LaserScan::new(&r, -PI, TAU / 1440.0).is_full_circle());
        assert!(LaserScan::new(&r, PI, -TAU / 1440.0).is_full_circle());
        // one beam short of the circle: 1439 * inc = 2 pi - inc < 2 pi - inc / 2
        let r2 = vec![1.0; 1439];
        assert!(!LaserScan::new(&r2, -PI, TAU / 1440.0).is_full_circle());
        let r3 = vec![1.0; 1438];
        assert!(!LaserScan::new(&r3, -PI, TAU / 1440.0).is_full_circle());
        let r4 = vec![1.0; 181];
        assert!(!LaserScan::new(&r4, -PI / 2.0, PI / 180.0).is_full_circle());
    }

    #[test]
    fn mount_pose_is_applied() {
        let r = [1.0];
        let mut s = LaserScan::new(&r, 0.0, 0.1);
        s.mount = Some([0.2, -0.1, PI / 2.0]);
        let mut out = Vec::new();
        s.points_into(&mut out);
        assert!((out[0][0] - 0.2).abs() < 1e-12 && (out[0][1] - 0.9).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_named() {
        let r = [1.0; 3];
        let e = LaserScan::new(&r, f64::NAN, 0.1).validate().unwrap_err();
        assert_eq!(e.argument(), "angle_min");
        let e = LaserScan::new(&r, 0.0, 0.0).validate().unwrap_err();
        assert_eq!(e.argument(), "angle_increment");
        let e = LaserScan::new(&r, 1e300, 0.1).validate().unwrap_err();
        assert_eq!(e.argument(), "angle_min");
        let mut s = LaserScan::new(&r, 0.0, 0.1);
        s.mount = Some([0.0, 0.0, -1e12]);
        assert_eq!(s.validate().unwrap_err().argument(), "mount");
        let mut s = LaserScan::new(&r, 0.0, 0.1);
        s.range_min = 5.0;
        s.range_max = 4.0;
        assert_eq!(s.validate().unwrap_err().argument(), "range_min");
        assert_eq!(
            validate_points(&[[0.0, 1.0], [f64::NAN, 0.0]])
                .unwrap_err()
                .argument(),
            "points"
        );
    }

    #[test]
    fn median_of_neighbours_moves_lone_beams_only() {
        use std::f64::consts::TAU;
        let (nan, inf) = (f64::NAN, f64::INFINITY);
        // a partial scan: the ends, dropouts, clear beams and their neighbours stay
        let r = [
            0.5, 2.0, 2.0, 0.7, 2.0, 2.0, 1.0, 1.0, 2.0, nan, 0.3, 2.0, inf, 2.0,
        ];
        let s = LaserScan::new(&r, 0.0, 0.01);
        let mut out = vec![9.0; 40];
        s.median_ranges_into(f64::INFINITY, &mut out);
        let want = [
            0.5, 2.0, 2.0, 2.0, 2.0, 2.0, 1.0, 1.0, 2.0, nan, 0.3, 2.0, inf, 2.0,
        ];
        // (a lone far beam stays: it closes nothing)
        let r2 = [1.0, 1.0, 3.0, 1.0, 1.0];
        LaserScan::new(&r2, 0.0, 0.01).median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out, r2.to_vec());
        let mut out = vec![9.0; 40];
        s.median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out.len(), r.len());
        for (k, (o, w)) in out.iter().zip(want).enumerate() {
            assert!(
                o == &w || (o.is_nan() && w.is_nan()),
                "beam {k}: {o} != {w}"
            );
        }
        // a full circle wraps: the first and last beams are each other's neighbours
        let n = 8;
        let mut r = vec![1.0; n];
        r[0] = 0.2;
        r[n - 1] = 3.0;
        let s = LaserScan::new(&r, 0.0, TAU / n as f64);
        s.median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out[0], 1.0);
        assert_eq!(out[n - 1], 3.0);
        r[0] = 1.0;
        r[n - 1] = 0.4;
        LaserScan::new(&r, 0.0, TAU / n as f64).median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out, vec![1.0; n]);
        // not a full circle: the ends stay
        LaserScan::new(&r, 0.0, 0.01).median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out, r);
        // -inf is a return at too_close (here range_min): two of them stay, a lone one moves
        let r = [
            1.0,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            1.0,
            1.1,
            f64::NEG_INFINITY,
            1.2,
        ];
        let mut s = LaserScan::new(&r, 0.0, 0.01);
        s.range_min = 0.1;
        s.median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out[1], f64::NEG_INFINITY);
        assert_eq!(out[2], f64::NEG_INFINITY);
        assert_eq!(out[3], 1.0);
        assert_eq!(out[5], 1.1);
        // within MEDIAN_TOLERANCE of the neighbours' span a beam stays exact: a clean surface's
        // nearest point, a local minimum by less than the tolerance
        let r = [
            1.0,
            1.0 - 0.5 * MEDIAN_TOLERANCE,
            1.0001,
            2.0,
            2.0 - 1.5 * MEDIAN_TOLERANCE,
            2.0,
        ];
        LaserScan::new(&r, 0.0, 0.01).median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out[1], r[1]);
        assert_eq!(out[4], 2.0);
        // raised by at most max_raise
        let r = [1.0, 0.9, 1.0];
        LaserScan::new(&r, 0.0, 0.01).median_ranges_into(0.04, &mut out);
        assert_eq!(out, vec![1.0, 0.9 + 0.04, 1.0]);
        // fewer than three beams: as they are
        let r = [0.3, 0.9];
        LaserScan::new(&r, 0.0, 0.01).median_ranges_into(f64::INFINITY, &mut out);
        assert_eq!(out, vec![0.3, 0.9]);
    }

    #[test]
    fn median_keeps_every_object_two_beams_wide() {
        // random walls with objects of two or more beams: each object's nearest range stays
        let mut rnd = uniform(5);
        let mut out = Vec::new();
        for _ in 0..200 {
            let n = 60;
            let mut r: Vec<f64> = (0..n).map(|_| 2.0 + rnd()).collect();
            let start = 1 + (rnd() * 50.0) as usize;
            let width = 2 + (rnd() * 6.0) as usize;
            let near = 0.2 + rnd();
            for v in &mut r[start..(start + width).min(n - 1)] {
                *v = near + 0.01 * rnd();
            }
            let s = LaserScan::new(&r, 0.0, 0.01);
            s.median_ranges_into(f64::INFINITY, &mut out);
            let least = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
            let lo = start.saturating_sub(1);
            let hi = (start + width + 1).min(n);
            assert!(least(&out[lo..hi]) <= least(&r[lo..hi]) + 0.01);
        }
    }
}
