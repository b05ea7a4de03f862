//! How long each direction sector has gone without an informative beam ("unknown is not free").
//!
//! Beams are read as REP 117 does (see [`crate::scan::Beam`]): a return, `+inf` (nothing within
//! `range_max`) and `-inf` (an object too close to measure) each tell something about their
//! direction; NaN, a value below `range_min` and a zero tell nothing. A sector that no beam of
//! the scan covers at all (outside a partial field of view) is never seen.

use crate::scan::{Beam, LaserScan};
use std::f64::consts::{PI, TAU};

/// Per-sector blind time, robot frame.
#[derive(Debug, Clone)]
pub(crate) struct BlindSectors {
    /// Time \[s\] since each sector last had an informative beam (`+inf`: never).
    age: Vec<f64>,
    /// Scratch: whether each sector had one in this scan.
    seen: Vec<bool>,
    /// The beams of the last scan layout as runs of consecutive beams in one sector
    /// (sector, first beam, end) ...
    runs: Vec<(u32, u32, u32)>,
    /// ... which is this: bits of mount yaw, angle_min, angle_increment; beam count.
    layout: Option<(u64, u64, u64, usize)>,
}

impl BlindSectors {
    /// `n` sectors of `2 pi / n` each, sector 0 starting at `-pi`; all never seen.
    pub(crate) fn new(n: usize) -> Self {
        BlindSectors {
            age: vec![f64::INFINITY; n],
            seen: vec![false; n],
            runs: Vec::new(),
            layout: None,
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.age.len()
    }

    /// Forget everything: every sector never seen.
    pub(crate) fn reset(&mut self) {
        self.age.fill(f64::INFINITY);
    }

    /// Mark every sector seen now (input without beams: a point array).
    pub(crate) fn all_seen(&mut self) {
        self.age.fill(0.0);
    }

    fn sector(&self, angle: f64) -> usize {
        let n = self.age.len();
        let a = (angle + PI).rem_euclid(TAU);
        ((a / TAU * n as f64) as usize).min(n - 1)
    }

    /// Update from one scan taken `dt` seconds after the previous one.
    pub(crate) fn observe(&mut self, scan: &LaserScan, dt: f64) {
        self.seen.fill(false);
        let yaw = scan.mount.map_or(0.0, |m| m[2]);
        let n = scan.ranges.len();
        let key = (
            yaw.to_bits(),
            scan.angle_min.to_bits(),
            scan.angle_increment.to_bits(),
            n,
        );
        if self.layout != Some(key) {
            // the beams' sectors, computed once per layout, as runs
            self.runs.clear();
            for k in 0..n {
                let s = self.sector(yaw + scan.angle_min + k as f64 * scan.angle_increment) as u32;
                match self.runs.last_mut() {
                    Some(r) if r.0 == s => r.2 = k as u32 + 1,
                    _ => self.runs.push((s, k as u32, k as u32 + 1)),
                }
            }
            self.layout = Some(key);
        }
        let rmin = scan.range_min;
        for &(s, a, b) in &self.runs {
            let seen = &mut self.seen[s as usize];
            // (a sector already seen needs no more beams)
            if !*seen {
                *seen = scan.ranges[a as usize..b as usize].iter().any(|&r| {
                    // not Beam::Invalid: NaN, or finite and below range_min or not above zero
                    !(r.is_nan() | (r.is_finite() & ((r < rmin) | (r <= 0.0))))
                });
            }
        }
        debug_assert!(scan.ranges.iter().enumerate().all(|(k, &r)| matches!(
            scan.beam(r),
            Beam::Invalid
        ) || self.seen
            [self.sector(yaw + scan.angle_min + k as f64 * scan.angle_increment)]));
        for (a, &s) in self.age.iter_mut().zip(&self.seen) {
            *a = if s { 0.0 } else { *a + dt };
        }
    }

    /// The longest blind time \[s\] among the sectors within `half_angle` of direction `phi`
    /// (robot frame).
    pub(crate) fn age_towards(&self, phi: f64, half_angle: f64) -> f64 {
        let n = self.age.len();
        let w = TAU / n as f64;
        let reach = ((half_angle / w).ceil() as usize).min(n / 2);
        let c = self.sector(phi);
        let mut worst = 0.0f64;
        for d in 0..=reach {
            for s in [(c + d) % n, (c + n - d % n) % n] {
                // a sector counts when any part of it lies within the cone
                let mid = -PI + (s as f64 + 0.5) * w;
                let off = crate::angle::wrap(mid - phi).abs();
                if off <= half_angle + w / 2.0 {
                    worst = worst.max(self.age[s]);
                }
            }
        }
        worst
    }

    /// The longest blind time \[s\] of any sector.
    #[cfg(test)]
    pub(crate) fn max_age(&self) -> f64 {
        self.age.iter().copied().fold(0.0, f64::max)
    }

    /// The shortest blind time \[s\] of any sector (`+inf` when nothing was ever seen).
    pub(crate) fn min_age(&self) -> f64 {
        self.age.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sectors_age_until_seen() {
        let mut b = BlindSectors::new(8);
        assert_eq!(b.min_age(), f64::INFINITY);
        // the front half NaN, the rear half returns
        let ranges: Vec<f64> = (0..360)
            .map(|k| {
                let a = -PI + (k as f64 + 0.5) * TAU / 360.0;
                if a.cos() > 0.0 {
                    f64::NAN
                } else {
                    2.0
                }
            })
            .collect();
        let scan = LaserScan::new(&ranges, -PI + 0.5 * TAU / 360.0, TAU / 360.0);
        b.observe(&scan, 0.1);
        assert_eq!(b.age_towards(PI, 0.3), 0.0);
        assert_eq!(b.age_towards(0.0, 0.3), f64::INFINITY);
        let clear = vec![f64::INFINITY; 360];
        let scan = LaserScan::new(&clear, -PI, TAU / 360.0);
        b.observe(&scan, 0.1);
        assert_eq!(b.max_age(), 0.0);
        let blind = vec![f64::NAN; 360];
        let scan = LaserScan::new(&blind, -PI, TAU / 360.0);
        b.observe(&scan, 0.1);
        b.observe(&scan, 0.1);
        assert!((b.age_towards(1.0, 0.5) - 0.2).abs() < 1e-12);
    }
}
