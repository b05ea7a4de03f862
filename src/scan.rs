//! Scan input (SPEC section 2): obstacle points in the robot frame, from an (M, 2) array or a
//! ROS `sensor_msgs/LaserScan`-style polar scan.

use crate::error::{finite, Error, Result};
use std::f64::consts::TAU;

/// Largest `|angle_min|` and `|mount yaw|` accepted \[rad\]: beyond it, adding `k * increment`
/// loses the beam spacing to rounding (at 1e12 rad one ulp is already 1e-4 rad), so the beams of
/// a scan would silently collapse onto a few directions. ROS scans use [-2 pi, 2 pi].
pub const MAX_ANGLE: f64 = 1e6;

/// A polar scan in ROS `sensor_msgs/LaserScan` form. Beam k is at angle
/// `angle_min + k * angle_increment` in the sensor frame.
#[derive(Debug, Clone, Copy)]
pub struct LaserScan<'a> {
    /// Ranges \[m\]; NaN, +-inf, `< range_min` or `> range_max` mean "no return" (dropped).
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
    /// Only then is the point sequence cyclic in the gap search (SPEC section 4).
    pub fn is_full_circle(&self) -> bool {
        let inc = self.angle_increment.abs();
        self.ranges.len() as f64 * inc >= TAU - inc / 2.0
    }

    /// Whether beam range `r` is a return (ROS meaning).
    #[inline]
    pub fn is_valid_range(&self, r: f64) -> bool {
        // finite, `range_min <= r <= range_max`: comparisons without branches for the per-beam
        // loops (NaN fails every one; `r > -inf` and `r <= f64::MAX` stand for `is_finite`)
        (r > f64::NEG_INFINITY) & (r >= self.range_min) & (r <= self.range_max.min(f64::MAX))
    }

    /// Append the valid returns as robot-frame points, in scan order. No validation.
    pub fn points_into(&self, out: &mut Vec<[f64; 2]>) {
        let (mx, my, myaw) = match self.mount {
            Some([x, y, yaw]) => (x, y, yaw),
            None => (0.0, 0.0, 0.0),
        };
        // rotate beam directions incrementally would accumulate error; use sin_cos per beam
        for (k, &r) in self.ranges.iter().enumerate() {
            if !self.is_valid_range(r) {
                continue;
            }
            let a = myaw + self.angle_min + k as f64 * self.angle_increment;
            let (s, c) = a.sin_cos();
            out.push([mx + r * c, my + r * s]);
        }
    }

    /// Number of beams that are returns.
    pub fn valid_count(&self) -> usize {
        self.ranges
            .iter()
            .filter(|&&r| self.is_valid_range(r))
            .count()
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

    #[test]
    fn ros_invalid_beams_are_dropped() {
        let r = [1.0, f64::NAN, f64::INFINITY, -f64::INFINITY, 0.05, 5.0, 2.0];
        let mut s = LaserScan::new(&r, 0.0, 0.1);
        s.range_min = 0.1;
        s.range_max = 4.0;
        s.validate().unwrap();
        let mut out = Vec::new();
        s.points_into(&mut out);
        assert_eq!(out.len(), 2);
        assert!((out[0][0] - 1.0).abs() < 1e-12);
        let a = 0.6f64;
        assert!((out[1][0] - 2.0 * a.cos()).abs() < 1e-12);
        assert_eq!(s.valid_count(), 2);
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
}
