//! [`Route`]: a path a moving circle walks along at a constant speed (`[[obstacles]]
//! waypoints`, `speed`, `loop` in a scenario file).

use crate::distance::hypot;
use crate::error::{Error, Result};

/// A path a circle walks along, world frame: from the first waypoint to each next in turn at
/// `speed`; after the last it stays there, or with `looped` walks back to the first and round
/// again.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    waypoints: Vec<[f64; 2]>,
    speed: f64,
    looped: bool,
    /// Distance along the route \[m\] at each waypoint (and back at the first when looped).
    along: Vec<f64>,
}

impl Route {
    /// A route through `waypoints` (at least 2, finite; consecutive ones may not coincide) at
    /// `speed` \[m/s\] (finite, > 0). Errors name `waypoints` or `speed`.
    pub fn new(waypoints: Vec<[f64; 2]>, speed: f64, looped: bool) -> Result<Route> {
        if waypoints.len() < 2 {
            return Err(Error::invalid(
                "waypoints",
                format!("needs at least 2 points, got {}", waypoints.len()),
            ));
        }
        if let Some((i, p)) = waypoints
            .iter()
            .enumerate()
            .find(|(_, p)| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(Error::invalid(
                "waypoints",
                format!("point {i} must be finite, got ({}, {})", p[0], p[1]),
            ));
        }
        if !(speed.is_finite() && speed > 0.0) {
            return Err(Error::invalid(
                "speed",
                format!("must be finite and > 0, got {speed}"),
            ));
        }
        let mut along = vec![0.0];
        let n = waypoints.len();
        let legs = if looped { n } else { n - 1 };
        for i in 0..legs {
            let (a, b) = (waypoints[i], waypoints[(i + 1) % n]);
            let d = hypot(b[0] - a[0], b[1] - a[1]);
            if d == 0.0 {
                return Err(Error::invalid(
                    "waypoints",
                    format!("points {i} and {} coincide", (i + 1) % n),
                ));
            }
            along.push(along[i] + d);
        }
        Ok(Route {
            waypoints,
            speed,
            looped,
            along,
        })
    }

    /// The waypoints \[m\].
    pub fn waypoints(&self) -> &[[f64; 2]] {
        &self.waypoints
    }

    /// The walking speed \[m/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Whether it goes round again after the last waypoint.
    pub fn looped(&self) -> bool {
        self.looped
    }

    /// Where the walker is at time `t` \[s\] (at the first waypoint at `t <= 0`).
    pub fn position(&self, t: f64) -> [f64; 2] {
        let total = *self.along.last().expect("two points");
        let mut s = self.speed * t.max(0.0);
        if self.looped {
            s %= total;
        } else if s >= total {
            return *self.waypoints.last().expect("two points");
        }
        let n = self.waypoints.len();
        // the leg that holds s (few legs: a scan)
        let i = self.along.partition_point(|&a| a <= s).saturating_sub(1);
        let (a, b) = (self.waypoints[i % n], self.waypoints[(i + 1) % n]);
        let f = (s - self.along[i]) / (self.along[i + 1] - self.along[i]);
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walker_goes_from_point_to_point_and_stays_or_goes_round() {
        let pts = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]];
        let r = Route::new(pts.clone(), 1.0, false).unwrap();
        assert_eq!(r.position(-1.0), [0.0, 0.0]);
        assert_eq!(r.position(0.5), [0.5, 0.0]);
        assert_eq!(r.position(2.5), [2.0, 0.5]);
        assert_eq!(r.position(10.0), [2.0, 1.0]);
        let l = Route::new(pts, 0.5, true).unwrap();
        // legs 2, 1 and sqrt(5): round in (3 + sqrt 5) / 0.5 s
        let lap = (3.0 + 5f64.sqrt()) / 0.5;
        let p = l.position(lap + 1.0);
        assert!((p[0] - 0.5).abs() < 1e-12 && p[1].abs() < 1e-12, "{p:?}");
        let back = l.position(lap - 0.01);
        assert!(back[0] < 0.01 && back[1] < 0.01, "{back:?}");
        assert_eq!(l.speed(), 0.5);
        assert!(l.looped() && l.waypoints().len() == 3);
    }

    #[test]
    fn bad_routes_are_named() {
        let arg = |r: Result<Route>| r.unwrap_err().to_string();
        assert_eq!(
            arg(Route::new(vec![[0.0, 0.0]], 1.0, false)),
            "waypoints: needs at least 2 points, got 1"
        );
        assert_eq!(
            arg(Route::new(vec![[0.0, 0.0], [1.0, 0.0]], -0.5, false)),
            "speed: must be finite and > 0, got -0.5"
        );
        assert_eq!(
            arg(Route::new(vec![[0.0, 0.0], [f64::NAN, 0.0]], 1.0, false)),
            "waypoints: point 1 must be finite, got (NaN, 0)"
        );
        assert_eq!(
            arg(Route::new(vec![[1.0, 0.0], [1.0, 0.0]], 1.0, false)),
            "waypoints: points 0 and 1 coincide"
        );
        // a closed loop back onto its start
        assert_eq!(
            arg(Route::new(
                vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]],
                1.0,
                true
            )),
            "waypoints: points 2 and 0 coincide"
        );
    }
}
