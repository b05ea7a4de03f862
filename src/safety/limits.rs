//! The base's motion limits and the two dynamic bounds of a command: the dynamic window (what
//! the base can reach in one cycle) and the braking bound (what it can still stop from).

use crate::distance::hypot;
use crate::error::{finite, positive, Error, Result};

/// 60 degrees in radians, as `60f64.to_radians()` rounds it (1.0471975511965976, an ulp below
/// `FRAC_PI_3`): the paper's limits, written the same way everywhere.
pub(crate) const SIXTY_DEGREES: f64 = 1.047_197_551_196_597_6;

/// Motion limits of an omnidirectional base. Defaults: the paper's (0.5 m/s^2, 60 deg/s^2,
/// 0.1 s), the same as the simulator's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// Largest translational acceleration \[m/s^2\] (norm of the velocity change per second), > 0.
    pub a_max: f64,
    /// Largest rotational acceleration \[rad/s^2\], > 0.
    pub alpha_max: f64,
    /// Control cycle \[s\], > 0.
    pub dt: f64,
}

impl Default for MotionLimits {
    fn default() -> Self {
        MotionLimits::DEFAULT
    }
}

impl MotionLimits {
    /// The defaults: 0.5 m/s^2, 60 deg/s^2, 0.1 s.
    pub const DEFAULT: MotionLimits = MotionLimits {
        a_max: 0.5,
        alpha_max: SIXTY_DEGREES,
        dt: 0.1,
    };

    /// Check every field; the error names the field.
    pub fn validate(&self) -> Result<()> {
        positive("a_max", self.a_max)?;
        positive("alpha_max", self.alpha_max)?;
        positive("dt", self.dt)?;
        Ok(())
    }

    /// The dynamic window: the velocity `(vx, vy, omega)` closest to `command` that the base can
    /// reach from `velocity` within one cycle: the translational change limited to
    /// `a_max * dt` in norm (along the change), the turn-rate change to `alpha_max * dt`.
    pub fn window(&self, velocity: [f64; 3], command: [f64; 3]) -> [f64; 3] {
        let (mut dx, mut dy) = (command[0] - velocity[0], command[1] - velocity[1]);
        let mut norm = hypot(dx, dy);
        if norm == f64::INFINITY {
            // a change beyond f64's range (finite inputs near f64::MAX): its direction from
            // the halves, so that `inf * 0` never makes a NaN
            (dx, dy) = (
                0.5 * command[0] - 0.5 * velocity[0],
                0.5 * command[1] - 0.5 * velocity[1],
            );
            norm = hypot(dx, dy);
        }
        let lim = self.a_max * self.dt;
        let f = if norm > lim { lim / norm } else { 1.0 };
        let dw = self.alpha_max * self.dt;
        [
            velocity[0] + dx * f,
            velocity[1] + dy * f,
            velocity[2] + (command[2] - velocity[2]).clamp(-dw, dw),
        ]
    }

    /// The braking bound: the largest speed \[m/s\] from which the base, holding it for
    /// `latency` seconds and then braking at `a_max`, stops within `free` metres:
    /// `v * latency + v^2 / (2 a_max) <= max(0, free)`, i.e.
    /// `v = -a_max latency + sqrt((a_max latency)^2 + 2 a_max max(0, free))`.
    /// `+inf` for an infinite `free`.
    pub fn braking_speed(&self, free: f64, latency: f64) -> f64 {
        if free == f64::INFINITY {
            return f64::INFINITY;
        }
        let f = free.max(0.0);
        let al = self.a_max * latency;
        (-al + (al * al + 2.0 * self.a_max * f).sqrt()).max(0.0)
    }

    /// The distance \[m\] the base covers from speed `v`, holding it for `latency` seconds and
    /// then braking at `a_max`: `v * latency + v^2 / (2 a_max)`.
    pub fn stopping_distance(&self, v: f64, latency: f64) -> f64 {
        v * latency + v * v / (2.0 * self.a_max)
    }
}

/// Check a velocity `(vx, vy, omega)`: every component finite; the error names `name`.
pub fn check_velocity(name: &str, v: [f64; 3]) -> Result<()> {
    for x in v {
        finite(name, x).map_err(|_| {
            Error::invalid(
                name,
                format!("must be finite, got ({}, {}, {})", v[0], v[1], v[2]),
            )
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixty_degrees_is_what_to_radians_gives() {
        assert_eq!(SIXTY_DEGREES.to_bits(), 60f64.to_radians().to_bits());
        assert_eq!(MotionLimits::default().alpha_max, 60f64.to_radians());
    }

    #[test]
    fn braking_speed_inverts_stopping_distance() {
        let m = MotionLimits::default();
        for &free in &[0.0, 0.01, 0.3, 1.0, 4.0] {
            for &lat in &[0.0, 0.1, 0.3] {
                let v = m.braking_speed(free, lat);
                assert!(
                    (m.stopping_distance(v, lat) - free).abs() < 1e-12,
                    "{free} {lat}"
                );
            }
        }
        assert_eq!(m.braking_speed(-1.0, 0.1), 0.0);
        assert_eq!(m.braking_speed(f64::INFINITY, 0.1), f64::INFINITY);
        // without latency the textbook sqrt(2 a d)
        assert!((m.braking_speed(1.0, 0.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn window_limits_the_change() {
        let m = MotionLimits::default();
        let w = m.window([0.9, 0.4, 0.0], [-0.7, 0.7, 2.0]);
        let dv = hypot(w[0] - 0.9, w[1] - 0.4);
        assert!((dv - 0.05).abs() < 1e-12);
        assert!((w[2] - m.alpha_max * m.dt).abs() < 1e-12);
        // a change beyond f64's range keeps its direction, with no NaN
        let w = m.window([-f64::MAX, 0.0, 0.0], [f64::MAX, 0.0, f64::MAX]);
        assert_eq!(w, [-f64::MAX + 0.05, 0.0, m.alpha_max * m.dt]);
        // a reachable command is returned as it is
        assert_eq!(
            m.window([0.1, 0.0, 0.0], [0.12, 0.01, 0.05]),
            [0.12, 0.01, 0.05]
        );
    }
}
