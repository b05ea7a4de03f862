//! The multi-circle footprint of paper section 2: contour `l_R` (eq. 1) and width `w_R` (eq. 2).
//!
//! A footprint is a set of circles in the robot frame. The first circle is the body; arms
//! (moving parts) are circles on a joint, so a robot that moves its arms while driving
//! changes only a few numbers (see [`Footprint::set_arm_angle`]).

use crate::angle::wrap_half;
use crate::distance::hypot;
use crate::error::{finite, positive, Error, Result};
use crate::grid::DirectionGrid;
use std::f64::consts::PI;

/// Largest distance \[m\] from the robot origin that a footprint circle may reach. Far beyond any
/// robot; it keeps `r^2` and the contour (eq. 1) finite, so a unit mistake (millimetres for
/// metres, 1e300) is an error naming the circle instead of an infinite `l_R`.
pub const MAX_REACH: f64 = 1e6;

/// One circle of the footprint, robot frame, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre (x forward, y left).
    pub center: [f64; 2],
    /// Radius, > 0.
    pub radius: f64,
}

impl Circle {
    /// A circle, validated: finite centre, finite radius > 0.
    pub fn new(center: [f64; 2], radius: f64) -> Result<Self> {
        finite("center", center[0])?;
        finite("center", center[1])?;
        positive("radius", radius)?;
        Ok(Circle { center, radius })
    }
}

/// Which side of the body an arm is mounted on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Left (+y); positive joint angle swings the arm towards +y.
    Left,
    /// Right (-y); positive joint angle swings the arm towards -y.
    Right,
}

impl std::str::FromStr for Side {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "left" | "Left" | "LEFT" | "l" | "L" => Ok(Side::Left),
            "right" | "Right" | "RIGHT" | "r" | "R" => Ok(Side::Right),
            other => Err(Error::invalid(
                "side",
                format!("must be \"left\" or \"right\", got {other:?}"),
            )),
        }
    }
}

/// A moving part: a circle of `radius` at distance `length` from the joint `axis`.
///
/// Centre (paper section 2; `docs/ALGORITHM.md`, "Readings of the paper"): left
/// `A + L (cos t, sin t)`, right `A + L (cos t, -sin t)`; `angle = 0` points the arm forward,
/// positive angles swing it outward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arm {
    /// Mounting side.
    pub side: Side,
    /// Joint axis in the robot frame.
    pub axis: [f64; 2],
    /// Distance from the axis to the arm circle's centre (>= 0).
    pub length: f64,
    /// Radius of the arm circle (> 0).
    pub radius: f64,
    /// Joint angle theta in radians.
    pub angle: f64,
}

impl Arm {
    /// Validate every field; errors name the field.
    pub fn validate(&self) -> Result<()> {
        finite("axis", self.axis[0])?;
        finite("axis", self.axis[1])?;
        let l = finite("length", self.length)?;
        if l < 0.0 {
            return Err(Error::invalid("length", format!("must be >= 0, got {l}")));
        }
        positive("radius", self.radius)?;
        finite("angle", self.angle)?;
        Ok(())
    }

    /// The arm's circle (`docs/ALGORITHM.md`, "Readings of the paper").
    pub fn circle(&self) -> Circle {
        let (s, c) = self.angle.sin_cos();
        let sy = match self.side {
            Side::Left => s,
            Side::Right => -s,
        };
        Circle {
            center: [
                self.axis[0] + self.length * c,
                self.axis[1] + self.length * sy,
            ],
            radius: self.radius,
        }
    }
}

/// A multi-circle footprint.
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    circles: Vec<Circle>,
    /// Arms, when built with [`Footprint::with_arms`]; arm `i` is circle `i + 1`.
    arms: Vec<Arm>,
}

impl Footprint {
    /// A footprint from circles (the first is the body). Errors on an empty list or a bad circle.
    pub fn from_circles(circles: Vec<Circle>) -> Result<Self> {
        if circles.is_empty() {
            return Err(Error::invalid("circles", "needs at least one circle"));
        }
        for (i, c) in circles.iter().enumerate() {
            Circle::new(c.center, c.radius).map_err(|e| {
                Error::invalid(format!("circles[{i}].{}", e.argument()), reason(&e))
            })?;
            check_reach(&format!("circles[{i}]"), c)?;
        }
        Ok(Footprint {
            circles,
            arms: Vec::new(),
        })
    }

    /// A body circle of `body_radius` at the origin plus arms.
    pub fn with_arms(body_radius: f64, arms: &[Arm]) -> Result<Self> {
        Self::with_arms_at([0.0, 0.0], body_radius, arms)
    }

    /// A body circle of `body_radius` at `body_center` plus arms.
    pub fn with_arms_at(body_center: [f64; 2], body_radius: f64, arms: &[Arm]) -> Result<Self> {
        positive("body_radius", body_radius)?;
        finite("body_center", body_center[0])?;
        finite("body_center", body_center[1])?;
        let mut circles = Vec::with_capacity(1 + arms.len());
        circles.push(Circle {
            center: body_center,
            radius: body_radius,
        });
        check_reach("body_radius", &circles[0])?;
        for (i, a) in arms.iter().enumerate() {
            a.validate()
                .map_err(|e| Error::invalid(format!("arms[{i}].{}", e.argument()), reason(&e)))?;
            // the arm circle reaches at most |axis| + length + radius, whatever its angle
            let reach = hypot(a.axis[0], a.axis[1]) + a.length + a.radius;
            if reach > MAX_REACH {
                return Err(Error::invalid(
                    format!("arms[{i}]"),
                    format!("reaches {reach:e} m from the robot origin, more than {MAX_REACH:e} m"),
                ));
            }
            circles.push(a.circle());
        }
        Ok(Footprint {
            circles,
            arms: arms.to_vec(),
        })
    }

    /// Copy `other` into `self`, reusing the buffers (no allocation when the sizes fit).
    pub fn assign(&mut self, other: &Footprint) {
        self.circles.clear();
        self.circles.extend_from_slice(&other.circles);
        self.arms.clear();
        self.arms.extend_from_slice(&other.arms);
    }

    /// The circles, body first.
    pub fn circles(&self) -> &[Circle] {
        &self.circles
    }

    /// The arms (empty for a footprint built from circles).
    pub fn arms(&self) -> &[Arm] {
        &self.arms
    }

    /// Move arm `index` to joint angle `angle` (radians). O(1), no allocation.
    pub fn set_arm_angle(&mut self, index: usize, angle: f64) -> Result<()> {
        finite("angle", angle)?;
        let n = self.arms.len();
        let arm = self.arms.get_mut(index).ok_or_else(|| {
            Error::invalid("index", format!("arm {index} does not exist ({n} arms)"))
        })?;
        arm.angle = angle;
        self.circles[index + 1] = arm.circle();
        Ok(())
    }

    /// The footprint rotated by `psi` about the robot origin (its circles in a frame turned by -psi).
    pub fn rotated(&self, psi: f64) -> Footprint {
        let (s, c) = psi.sin_cos();
        Footprint {
            circles: self
                .circles
                .iter()
                .map(|ci| Circle {
                    center: [
                        c * ci.center[0] - s * ci.center[1],
                        s * ci.center[0] + c * ci.center[1],
                    ],
                    radius: ci.radius,
                })
                .collect(),
            arms: Vec::new(),
        }
    }

    /// Contour `l_R(phi)` (eq. 1): distance from the origin to the farthest point of the union
    /// of circles along the ray of direction `phi`; 0 where the ray meets no circle. NaN for a
    /// non-finite `phi`.
    pub fn contour(&self, phi: f64) -> f64 {
        if !phi.is_finite() {
            return f64::NAN;
        }
        contour_of(&self.circles, phi.cos(), phi.sin())
    }

    /// Width `w_R(phi)` (eq. 2): the extent of the footprint along the normal of the travel
    /// direction `phi`, i.e. the width swept when translating along `phi`. Period pi. NaN for a
    /// non-finite `phi`.
    pub fn width(&self, phi: f64) -> f64 {
        if !phi.is_finite() {
            return f64::NAN;
        }
        width_of(&self.circles, phi.cos(), phi.sin())
    }

    /// Largest distance from the origin to any point of the footprint.
    pub fn reach(&self) -> f64 {
        self.circles
            .iter()
            .map(|c| hypot(c.center[0], c.center[1]) + c.radius)
            .fold(0.0, f64::max)
    }

    /// Minimum of `w_R` over all directions: a 0.1 degree scan refined by golden-section search.
    pub fn min_width(&self) -> f64 {
        self.extremum_width(1.0)
    }

    /// Maximum of `w_R` over all directions (same method as [`Footprint::min_width`]).
    pub fn max_width(&self) -> f64 {
        -self.extremum_width(-1.0)
    }

    /// The narrowest travel direction `phi_star` on a 0.1 degree grid, in [-pi/2, pi/2),
    /// ties broken towards 0 (`docs/ALGORITHM.md`, "Readings of the paper").
    pub fn narrowest_direction(&self) -> f64 {
        let grid = DirectionGrid::new(3600).expect("3600 is a valid grid size");
        wrap_half(self.tables(&grid).phi_star)
    }

    fn extremum_width(&self, sign: f64) -> f64 {
        let f = |phi: f64| sign * self.width(phi);
        let n = 1800; // 0.1 degree over one period (pi)
        let step = PI / n as f64;
        let (mut best_k, mut best) = (0usize, f64::INFINITY);
        for k in 0..n {
            let v = f(-PI / 2.0 + k as f64 * step);
            if v < best {
                best = v;
                best_k = k;
            }
        }
        let centre = -PI / 2.0 + best_k as f64 * step;
        let (mut a, mut b) = (centre - step, centre + step);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..60 {
            if f1 <= f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - g * (b - a);
                f1 = f(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + g * (b - a);
                f2 = f(x2);
            }
        }
        best.min(f(0.5 * (a + b)))
    }

    /// The grid tables the controller needs (eq. 1, 2 sampled on the direction grid).
    pub fn tables(&self, grid: &DirectionGrid) -> FootprintTables {
        let mut t = FootprintTables::default();
        t.update(self, grid);
        t
    }
}

/// A circle must stay within [`MAX_REACH`] of the robot origin.
fn check_reach(name: &str, c: &Circle) -> Result<()> {
    let reach = hypot(c.center[0], c.center[1]) + c.radius;
    if reach <= MAX_REACH {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            format!("reaches {reach:e} m from the robot origin, more than {MAX_REACH:e} m"),
        ))
    }
}

fn reason(e: &Error) -> String {
    match e {
        Error::InvalidArgument { reason, .. } => reason.clone(),
    }
}

/// eq. 1 for a unit direction (c, s).
#[inline]
pub(crate) fn contour_of(circles: &[Circle], c: f64, s: f64) -> f64 {
    let mut best = 0.0f64;
    for ci in circles {
        let along = ci.center[0] * c + ci.center[1] * s;
        let cross = ci.center[0] * s - ci.center[1] * c;
        let disc = ci.radius * ci.radius - cross * cross;
        if disc >= 0.0 {
            best = best.max(along + disc.sqrt());
        }
    }
    best
}

/// eq. 2 for a unit direction (c, s): extent along the normal n = (-s, c).
#[inline]
pub(crate) fn width_of(circles: &[Circle], c: f64, s: f64) -> f64 {
    let mut hi = f64::NEG_INFINITY;
    let mut lo = f64::INFINITY;
    for ci in circles {
        let p = -s * ci.center[0] + c * ci.center[1];
        hi = hi.max(p + ci.radius);
        lo = lo.min(p - ci.radius);
    }
    hi - lo
}

/// `l_R`, `w_R` on the direction grid and the derived values `w_min`, `w_max`, `phi_star`
/// (`docs/ALGORITHM.md`, "Footprint").
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FootprintTables {
    /// `l_R(phi_k)` (eq. 1).
    pub contour: Vec<f64>,
    /// `w_R(phi_k)` (eq. 2).
    pub width: Vec<f64>,
    /// `min_k w_R(phi_k)`.
    pub w_min: f64,
    /// `max_k w_R(phi_k)`.
    pub w_max: f64,
    /// Bin of `phi_star` (argmax-with-ties of `-w_R`, preferred 0).
    pub k_star: usize,
    /// `phi_star`: the travel direction in which the robot is narrowest.
    pub phi_star: f64,
    /// `max_k l_R(phi_k)`.
    pub contour_max: f64,
}

impl FootprintTables {
    /// Recompute in place (no allocation once sized for the grid).
    pub fn update(&mut self, fp: &Footprint, grid: &DirectionGrid) {
        let n = grid.len();
        self.contour.resize(n, 0.0);
        self.width.resize(n, 0.0);
        let circles = fp.circles();
        for k in 0..n {
            let (c, s) = (grid.cos(k), grid.sin(k));
            self.contour[k] = contour_of(circles, c, s);
            self.width[k] = width_of(circles, c, s);
        }
        self.w_min = self.width.iter().copied().fold(f64::INFINITY, f64::min);
        self.w_max = self.width.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        self.contour_max = self.contour.iter().copied().fold(0.0, f64::max);
        self.k_star = grid.argmax_with_ties(|k| -self.width[k], 0.0);
        self.phi_star = grid.phi(self.k_star);
    }
}
