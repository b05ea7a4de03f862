//! Evidence that a body moved, from the scans alone (`docs/ALGORITHM.md`, "Tracking"): a
//! detection's points are looked up along the rays of a scan taken about `evidence_lag` earlier,
//! and the earlier scan's points near it along the rays of this one. A point the other scan's
//! rays passed through (its range there is longer by more than `motion_threshold`) was free
//! space then: the body has moved into it, or out of it. A point at about the range the other
//! scan saw was a still surface; one hidden behind something nearer tells nothing. A still
//! surface seen from a moving robot (a wall's end coming into view, a wall at a grazing angle)
//! changes its cluster's shape and centre, which the filter alone reads as a velocity; its
//! points stay on surfaces the earlier scan saw, so it shows no such evidence.

use crate::scan::{Beam, LaserScan};
use std::collections::VecDeque;

/// One scan kept for the evidence: the sensor's pose in the odometry frame and its ranges
/// (a return's range, `+inf` for nothing within range (free up to `reach`), NaN for no
/// information).
#[derive(Debug, Clone, Default)]
pub(crate) struct Snapshot {
    pub time: f64,
    sensor: [f64; 3],
    angle_min: f64,
    increment: f64,
    cyclic: bool,
    /// How far a beam with nothing within range saw free space \[m\].
    reach: f64,
    ranges: Vec<f64>,
}

impl Snapshot {
    fn fill(&mut self, scan: &LaserScan, pose: [f64; 3], time: f64, max_range: f64) {
        let (mx, my, myaw) = scan.mount.map_or((0.0, 0.0, 0.0), |[x, y, a]| (x, y, a));
        let (s, c) = pose[2].sin_cos();
        self.time = time;
        self.sensor = [
            pose[0] + c * mx - s * my,
            pose[1] + s * mx + c * my,
            pose[2] + myaw,
        ];
        self.angle_min = scan.angle_min;
        self.increment = scan.angle_increment;
        self.cyclic = scan.is_full_circle();
        self.reach = scan.range_max.min(max_range);
        self.ranges.clear();
        self.ranges.extend(
            scan.ranges
                .iter()
                .map(|&r| match scan.beam(r).within(max_range) {
                    Beam::Return(r) => r,
                    Beam::Clear => f64::INFINITY,
                    Beam::Invalid => f64::NAN,
                }),
        );
    }

    /// The distance of odometry point `p` from the sensor and the shortest range of the beams
    /// nearest its bearing (the beam it falls in and one on each side); `None` outside the field
    /// of view or where none of them tells anything.
    fn range_toward(&self, p: [f64; 2]) -> Option<(f64, f64)> {
        let (dx, dy) = (p[0] - self.sensor[0], p[1] - self.sensor[1]);
        let d = dx.hypot(dy);
        let bearing = dy.atan2(dx) - self.sensor[2];
        let k = self.index_of(bearing)?;
        let n = self.ranges.len() as isize;
        let mut r = f64::INFINITY;
        let mut any = false;
        for j in [k - 1, k, k + 1] {
            let j = if self.cyclic { j.rem_euclid(n) } else { j };
            if (0..n).contains(&j) {
                let v = self.ranges[j as usize];
                // nothing within range: free up to the reach, unknown beyond it
                if !v.is_nan() && (v.is_finite() || d <= self.reach) {
                    any = true;
                    r = r.min(v);
                }
            }
        }
        any.then_some((d, r))
    }

    /// The beam index nearest `bearing` \[rad\] (sensor frame); `None` outside the view.
    fn index_of(&self, bearing: f64) -> Option<isize> {
        let n = self.ranges.len() as isize;
        let rel =
            crate::angle::wrap(bearing - self.angle_min - 0.5 * self.increment * (n - 1) as f64)
                + 0.5 * self.increment * (n - 1) as f64;
        let k = (rel / self.increment).round() as isize;
        if self.cyclic {
            Some(k.rem_euclid(n))
        } else {
            (0..n).contains(&k).then_some(k)
        }
    }

    /// This scan's return points (odometry frame) within `radius` of `c`.
    fn points_near(&self, c: [f64; 2], radius: f64, out: &mut Vec<[f64; 2]>) {
        out.clear();
        let (dx, dy) = (c[0] - self.sensor[0], c[1] - self.sensor[1]);
        let d = dx.hypot(dy);
        if d <= radius || self.ranges.is_empty() {
            return;
        }
        let bearing = dy.atan2(dx) - self.sensor[2];
        let half = (radius / d).asin();
        let span = (half / self.increment.abs()).ceil() as isize;
        let Some(k0) = self.index_of(bearing) else {
            return;
        };
        let n = self.ranges.len() as isize;
        for j in k0 - span..=k0 + span {
            let j = if self.cyclic { j.rem_euclid(n) } else { j };
            if !(0..n).contains(&j) {
                continue;
            }
            let r = self.ranges[j as usize];
            if !r.is_finite() {
                continue;
            }
            let a = self.sensor[2] + self.angle_min + j as f64 * self.increment;
            let p = [self.sensor[0] + r * a.cos(), self.sensor[1] + r * a.sin()];
            if (p[0] - c[0]).hypot(p[1] - c[1]) <= radius {
                out.push(p);
            }
        }
    }
}

/// How the points of one side compare with the other scan's rays.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Evidence {
    /// Points the other scan's rays passed through.
    pub free: usize,
    /// Points the other scan has an answer for (free, or a surface at about that range).
    pub counted: usize,
}

impl Evidence {
    fn add(&mut self, other: &Snapshot, p: [f64; 2], threshold: f64) {
        if let Some((d, r)) = other.range_toward(p) {
            if r > d + threshold {
                self.free += 1;
                self.counted += 1;
            } else if r >= d - threshold {
                self.counted += 1;
            }
        }
    }
}

/// The last second or so of scans, oldest first, with their buffers reused.
#[derive(Debug, Clone, Default)]
pub(crate) struct History {
    snaps: VecDeque<Snapshot>,
    spare: Vec<Snapshot>,
    near: Vec<[f64; 2]>,
}

impl History {
    /// Keep `scan`, dropping scans older than `keep` \[s\] before `time` (but one older than
    /// `lag` is kept while there is one).
    pub fn push(&mut self, scan: &LaserScan, pose: [f64; 3], time: f64, max_range: f64, keep: f64) {
        while self.snaps.len() > 1 && self.snaps[1].time <= time - keep {
            let old = self.snaps.pop_front().expect("two snapshots");
            self.spare.push(old);
        }
        let mut s = self.spare.pop().unwrap_or_default();
        s.fill(scan, pose, time, max_range);
        self.snaps.push_back(s);
    }

    /// Forget every scan.
    pub fn clear(&mut self) {
        self.spare.extend(self.snaps.drain(..));
    }

    /// The evidence for a detection of `points` (odometry frame) centred at `centre` with
    /// `radius` \[m\], seen in the latest scan, against the newest earlier scan at least `lag`
    /// \[s\] old (or the oldest there is): its points along that scan's rays, and that scan's
    /// points within `radius + reach` of the centre along the latest scan's rays.
    pub fn evidence(
        &mut self,
        points: &[[f64; 2]],
        centre: [f64; 2],
        radius: f64,
        reach: f64,
        lag: f64,
        threshold: f64,
    ) -> Evidence {
        let mut e = Evidence::default();
        let n = self.snaps.len();
        if n < 2 {
            return e;
        }
        let now = &self.snaps[n - 1];
        let time = now.time;
        let past = self
            .snaps
            .iter()
            .take(n - 1)
            .rev()
            .find(|s| s.time <= time - lag)
            .unwrap_or(&self.snaps[0]);
        for &p in points {
            e.add(past, p, threshold);
        }
        past.points_near(centre, radius + reach, &mut self.near);
        for &q in &self.near {
            e.add(now, q, threshold);
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_within_range_is_free_only_up_to_the_range() {
        // a 4 m scan from x = 0 with nothing within range, then one from x = 0.5
        let n = 720;
        let (a0, inc) = (-std::f64::consts::PI, std::f64::consts::TAU / n as f64);
        let clear = vec![f64::INFINITY; n];
        let mut scan = LaserScan::new(&clear, a0, inc);
        scan.range_max = 4.0;
        let mut h = History::default();
        h.push(&scan, [0.0, 0.0, 0.0], 0.0, 8.0, 1.0);
        h.push(&scan, [0.5, 0.0, 0.0], 0.5, 8.0, 1.0);
        let mut at = |x: f64| h.evidence(&[[x, 0.0]], [x, 0.0], 0.05, 0.1, 0.3, 0.05);
        // a point 3.5 m from the first pose was seen free then; one 4.2 m away was not seen
        assert_eq!(
            at(3.5),
            Evidence {
                free: 1,
                counted: 1
            }
        );
        assert_eq!(at(4.2), Evidence::default());
    }
}
