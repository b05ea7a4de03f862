//! [`ObstacleShape`] and [`Obstacle`]: what a scenario or a caller puts in the world, checked.

use super::outline::*;
use super::{Behavior, Route};
use crate::error::{finite, positive, Error, Result};

/// The geometry of an obstacle, world frame, metres and radians.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A solid disc.
    Circle {
        /// Centre (at time 0 for a moving circle).
        center: [f64; 2],
        /// Radius, > 0.
        radius: f64,
    },
    /// A solid rectangle of `size` (width along its own x, height along its own y) centred at
    /// `center` and turned by `angle` (radians, CCW).
    Box {
        /// Centre.
        center: [f64; 2],
        /// Full side lengths, both > 0.
        size: [f64; 2],
        /// Rotation about the centre \[rad\].
        angle: f64,
    },
    /// A solid simple polygon (convex or not), given by its vertices in either orientation;
    /// the closing edge is implied (a repeated first point at the end is ignored). Simplicity
    /// is checked when the obstacle is built, in O(n^2) for n vertices.
    Polygon {
        /// At least three vertices, not all collinear, edges not crossing each other.
        points: Vec<[f64; 2]>,
    },
    /// A segment (a thin wall).
    Segment {
        /// One end.
        a: [f64; 2],
        /// The other end (distinct from `a`).
        b: [f64; 2],
    },
    /// An open chain of segments (a thin wall through the points; not closed).
    Polyline {
        /// At least two distinct points.
        points: Vec<[f64; 2]>,
    },
}

impl ObstacleShape {
    /// An unrotated box covering `x[0]..x[1]` by `y[0]..y[1]` (either order of the bounds).
    pub fn from_ranges(x: [f64; 2], y: [f64; 2]) -> ObstacleShape {
        ObstacleShape::Box {
            center: [0.5 * (x[0] + x[1]), 0.5 * (y[0] + y[1])],
            size: [(x[1] - x[0]).abs(), (y[1] - y[0]).abs()],
            angle: 0.0,
        }
    }

    /// The kind as a lower-case word: `circle`, `box`, `polygon`, `segment` or `polyline`.
    pub fn kind(&self) -> &'static str {
        match self {
            ObstacleShape::Circle { .. } => "circle",
            ObstacleShape::Box { .. } => "box",
            ObstacleShape::Polygon { .. } => "polygon",
            ObstacleShape::Segment { .. } => "segment",
            ObstacleShape::Polyline { .. } => "polyline",
        }
    }

    /// Whether the shape has an interior (circle, box, polygon) rather than being a thin wall.
    pub fn is_solid(&self) -> bool {
        matches!(
            self,
            ObstacleShape::Circle { .. }
                | ObstacleShape::Box { .. }
                | ObstacleShape::Polygon { .. }
        )
    }

    /// Check every field; the error names the field (`center`, `radius`, `size`, `angle`,
    /// `points`, `a`, `b`).
    pub fn validate(&self) -> Result<()> {
        match self {
            ObstacleShape::Circle { center, radius } => {
                finite_point("center", *center)?;
                positive("radius", *radius)?;
            }
            ObstacleShape::Box {
                center,
                size,
                angle,
            } => {
                finite_point("center", *center)?;
                positive("size", size[0])?;
                positive("size", size[1])?;
                finite("angle", *angle)?;
            }
            ObstacleShape::Polygon { points } => {
                polygon_loop(points)?;
            }
            ObstacleShape::Segment { a, b } => {
                finite_point("a", *a)?;
                finite_point("b", *b)?;
                if a == b {
                    return Err(Error::invalid("b", "must differ from a"));
                }
            }
            ObstacleShape::Polyline { points } => {
                chain(points)?;
            }
        }
        Ok(())
    }
}

/// A named obstacle. Only circles may move: at a constant `velocity` (world frame, m/s), along
/// a [`Route`], or toward its waypoints as a social walker ([`Behavior::Social`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name used in the per-obstacle clearance of an episode (need not be unique).
    pub name: String,
    /// Geometry (at time 0 for a moving circle).
    pub shape: ObstacleShape,
    /// Constant velocity \[m/s\]; `[0, 0]` for a static obstacle. Non-zero only for circles.
    pub velocity: [f64; 2],
    /// A path walked at a constant speed (only for a circle, whose centre is then its first
    /// waypoint; not with a velocity).
    pub route: Option<Route>,
    /// How a circle with a route walks it ([`Behavior::Route`] unless it is a social walker;
    /// `Social` needs a route).
    pub behavior: Behavior,
}

impl Obstacle {
    /// A static obstacle; errors name the offending field of the shape.
    pub fn new(name: impl Into<String>, shape: ObstacleShape) -> Result<Self> {
        let o = Obstacle {
            name: name.into(),
            shape,
            velocity: [0.0, 0.0],
            route: None,
            behavior: Behavior::Route,
        };
        o.validate()?;
        Ok(o)
    }

    /// A circle of `radius` walking `route` (its centre at time 0 is the first waypoint).
    pub fn walking(name: impl Into<String>, radius: f64, route: Route) -> Result<Self> {
        Obstacle::walker(name.into(), radius, route, Behavior::Route)
    }

    /// A social walker of `radius`: from the first waypoint of `route` toward each next in
    /// turn at the route's speed as its preferred speed, moved by the social force model
    /// ([`World::step_walkers`](super::World::step_walkers)).
    pub fn social(name: impl Into<String>, radius: f64, route: Route) -> Result<Self> {
        Obstacle::walker(name.into(), radius, route, Behavior::Social)
    }

    fn walker(name: String, radius: f64, route: Route, behavior: Behavior) -> Result<Self> {
        let o = Obstacle {
            name,
            shape: ObstacleShape::Circle {
                center: route.waypoints()[0],
                radius,
            },
            velocity: [0.0, 0.0],
            route: Some(route),
            behavior,
        };
        o.validate()?;
        Ok(o)
    }

    /// A circle of `radius` at `center` (time 0) moving at the constant `velocity`.
    pub fn moving(
        name: impl Into<String>,
        center: [f64; 2],
        radius: f64,
        velocity: [f64; 2],
    ) -> Result<Self> {
        let o = Obstacle {
            name: name.into(),
            shape: ObstacleShape::Circle { center, radius },
            velocity,
            route: None,
            behavior: Behavior::Route,
        };
        o.validate()?;
        Ok(o)
    }

    /// Check the shape, the velocity (finite; zero unless the shape is a circle), the route
    /// (only for a circle centred on its first waypoint, and not with a velocity) and the
    /// behaviour (social only with a route).
    pub fn validate(&self) -> Result<()> {
        self.shape.validate()?;
        finite_point("velocity", self.velocity)?;
        let circle = match self.shape {
            ObstacleShape::Circle { center, .. } => Some(center),
            _ => None,
        };
        if self.velocity != [0.0, 0.0] && circle.is_none() {
            return Err(Error::invalid(
                "velocity",
                format!("only circles may move, this is a {}", self.shape.kind()),
            ));
        }
        if self.behavior == Behavior::Social && self.route.is_none() {
            return Err(Error::invalid(
                "behavior",
                "a social walker needs waypoints (a route)",
            ));
        }
        if let Some(r) = &self.route {
            let Some(center) = circle else {
                return Err(Error::invalid(
                    "waypoints",
                    format!("only circles may move, this is a {}", self.shape.kind()),
                ));
            };
            if self.velocity != [0.0, 0.0] {
                return Err(Error::invalid(
                    "waypoints",
                    "give a velocity or waypoints, not both",
                ));
            }
            if center != r.waypoints()[0] {
                return Err(Error::invalid(
                    "waypoints",
                    "the circle's centre must be the first waypoint",
                ));
            }
        }
        Ok(())
    }

    /// Whether the obstacle moves.
    pub fn is_moving(&self) -> bool {
        self.velocity != [0.0, 0.0] || self.route.is_some()
    }

    /// The centre of a circle at time `t` (on its route, or `center + velocity * t`); `None`
    /// for other shapes, and for a social walker, whose place is state of the world
    /// ([`World::walkers`](super::World::walkers)).
    pub fn center_at(&self, t: f64) -> Option<[f64; 2]> {
        if self.behavior == Behavior::Social {
            return None;
        }
        match (&self.shape, &self.route) {
            (ObstacleShape::Circle { .. }, Some(r)) => Some(r.position(t)),
            (ObstacleShape::Circle { center, .. }, None) => Some([
                center[0] + self.velocity[0] * t,
                center[1] + self.velocity[1] * t,
            ]),
            _ => None,
        }
    }
}
