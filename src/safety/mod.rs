//! The safety layer after the fuzzy command (`docs/ALGORITHM.md`, "Safety layer"): the base's
//! dynamics and a last-line governor.
//!
//! Three stages, each a switch of [`SafetyConfig`]:
//!
//! 1. **Braking bound** (both modes): the speed along the chosen direction never exceeds what
//!    the base can still stop from before the free distance along that direction minus `d_s`,
//!    counting one cycle of latency: `v dt + v^2 / (2 a_max) <= free - d_s`.
//! 2. **Dynamic window** (default mode): the command is the velocity closest to the fuzzy one
//!    that the base can reach from its present velocity within one cycle.
//! 3. **Governor** (both modes, [`Governor`]): the command is followed along its whole stopping
//!    trajectory, rotation included, against the scan; it is scaled down (to a stop) where a
//!    circle would come within `d_s / 2 + margin` of a point, and slowed, then stopped, in
//!    directions the scan has been blind to.
//!
//! The paper's method has none of them; `SafetyConfig::OFF` turns them all off.

mod blind;
mod governor;
mod limits;
mod points;

pub(crate) use governor::replace_movers;
pub use governor::{Governed, Governor, GovernorConfig, Intervention, Interventions, Mover};
pub use limits::{check_velocity, MotionLimits};

use crate::footprint::Circle;

/// Which safety stages the controller runs after the fuzzy command, and their settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyConfig {
    /// The governor (on by default in both modes).
    pub governor: bool,
    /// The dynamic window around the present velocity (on by default; the default mode only:
    /// the paper's command is never re-chosen).
    pub window: bool,
    /// The braking bound along the chosen direction (on by default, both modes).
    pub braking: bool,
    /// The base's limits and the governor's settings. Its `safe_distance` is ignored: the
    /// controller's `d_s` is used.
    pub settings: GovernorConfig,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            governor: true,
            window: true,
            braking: true,
            settings: GovernorConfig::default(),
        }
    }
}

impl SafetyConfig {
    /// Every stage off: the fuzzy command as computed (the paper's and the golden tests').
    pub const OFF: SafetyConfig = SafetyConfig {
        governor: false,
        window: false,
        braking: false,
        settings: GovernorConfig::DEFAULT,
    };

    /// Whether any stage runs.
    pub fn any(&self) -> bool {
        self.governor || self.window || self.braking
    }
}

/// What the safety layer did to one command (see [`crate::Command::safety`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyReport {
    /// The braking bound on the speed along the chosen direction \[m/s\] (`+inf`: none).
    pub speed_limit: f64,
    /// The fraction of the command the governor kept, in \[0, 1\].
    pub scale: f64,
    /// What the governor did.
    pub intervention: Intervention,
    /// The footprint's clearance to the nearest scan point \[m\] (`+inf` when not computed).
    pub clearance: f64,
    /// Whether D12's escape replaced the translation (a mover would have been met;
    /// `docs/ALGORITHM.md`, "D12").
    pub escaping: bool,
}

impl Default for SafetyReport {
    fn default() -> Self {
        SafetyReport {
            speed_limit: f64::INFINITY,
            scale: 1.0,
            intervention: Intervention::None,
            clearance: f64::INFINITY,
            escaping: false,
        }
    }
}

/// How far \[m\] the footprint can translate along the unit direction `dir` before a circle
/// touches one of `points` (0 when one already overlaps; `+inf` when none is in the way), up to
/// `horizon`: points that no circle can reach within `horizon` of travel are left out, so a
/// result above `horizon` means only "at least `horizon`".
pub fn free_distance(circles: &[Circle], points: &[[f64; 2]], dir: [f64; 2], horizon: f64) -> f64 {
    // a point farther from the line of travel than every circle's band cannot be hit, nor one
    // farther from the origin than the circles reach plus the horizon
    let mut band = 0.0f64;
    let mut reach = 0.0f64;
    for c in circles {
        band = band.max((c.center[0] * dir[1] - c.center[1] * dir[0]).abs() + c.radius);
        reach = reach.max(c.center[0].hypot(c.center[1]) + c.radius);
    }
    let far = reach + horizon.max(0.0);
    let far2 = far * far;
    let outside = |p: &[f64; 2]| {
        ((p[0] * dir[1] - p[1] * dir[0]).abs() > band) | (p[0] * p[0] + p[1] * p[1] > far2)
    };
    let mut best = f64::INFINITY;
    // blocks with no point in the way (most) are skipped after a branch-free test
    const BLOCK: usize = 16;
    for block in points.chunks(BLOCK) {
        let candidates: u32 = block.iter().map(|p| !outside(p) as u32).sum();
        if candidates == 0 {
            continue;
        }
        for p in block.iter().filter(|p| !outside(p)) {
            for c in circles {
                let q = [p[0] - c.center[0], p[1] - c.center[1]];
                let along = q[0] * dir[0] + q[1] * dir[1];
                let q2 = q[0] * q[0] + q[1] * q[1];
                let r2 = c.radius * c.radius;
                if q2 <= r2 {
                    return 0.0;
                }
                if along <= 0.0 {
                    continue;
                }
                let perp2 = q2 - along * along;
                if perp2 < r2 {
                    best = best.min(along - (r2 - perp2).sqrt());
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_distance_of_a_circle_to_a_wall() {
        let c = [Circle::new([0.0, 0.0], 0.3).unwrap()];
        let wall: Vec<[f64; 2]> = (0..41).map(|i| [1.0, -2.0 + 0.1 * i as f64]).collect();
        let h = f64::INFINITY;
        assert!((free_distance(&c, &wall, [1.0, 0.0], h) - 0.7).abs() < 1e-12);
        assert_eq!(free_distance(&c, &wall, [-1.0, 0.0], h), f64::INFINITY);
        // along the wall nothing is in the way
        assert_eq!(free_distance(&c, &wall, [0.0, 1.0], h), f64::INFINITY);
        assert_eq!(free_distance(&c, &[[0.1, 0.0]], [0.0, 1.0], h), 0.0);
        // beyond the horizon: "at least the horizon"
        assert!(free_distance(&c, &wall, [1.0, 0.0], 0.5) >= 0.5);
        assert!((free_distance(&c, &wall, [1.0, 0.0], 0.8) - 0.7).abs() < 1e-12);
    }
}
