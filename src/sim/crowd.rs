//! [`Crowd`]: social walkers spawned at random in an area (`[crowd]` in a scenario file), each
//! walking its own random waypoints; seeded, so the same crowd on every machine.

use super::world::social::REACHED;
use super::{Obstacle, Route, SplitMix64, World};
use crate::distance::hypot;
use crate::error::{positive, Error, Result};
use crate::footprint::Footprint;

/// Draws of a walker's start point, or of one of its waypoints, before the crowd is given up.
pub const PLACEMENT_TRIES: usize = 1000;
/// The least gap \[m\] between a walker's disc at the start and the robot's footprint at its
/// start pose, and between the disc and the goal.
pub const KEEP_CLEAR: f64 = 1.0;
/// The most walkers a crowd may have.
pub const MAX_WALKERS: usize = 10_000;
/// The most of the area the walkers may claim: `count * pi * (2 radius)^2` (each walker with
/// a radius of room round it) must be at most this fraction of the area.
pub const MAX_FILL: f64 = 0.5;

/// A crowd of social walkers ([`super::Behavior::Social`]) at random, non-overlapping start
/// points in `area`, clear of every obstacle and at least [`KEEP_CLEAR`] from the robot's start
/// and from the goal, each at a preferred speed drawn uniformly from `speed`, walking a route
/// of `waypoints` points (its start point first, the others drawn uniformly in the area, clear
/// of the obstacles, each more than 0.6 m from the one before).
#[derive(Debug, Clone, PartialEq)]
pub struct Crowd {
    /// Number of walkers, >= 1.
    pub count: usize,
    /// `[xmin, ymin, xmax, ymax]` \[m\], world frame: where the walkers start and walk.
    pub area: [f64; 4],
    /// `[lo, hi]` \[m/s\], `0 < lo <= hi`: the range of the preferred speeds.
    pub speed: [f64; 2],
    /// Radius of each walker \[m\], > 0 (0.25: a person).
    pub radius: f64,
    /// Seed of the draws (0).
    pub seed: u64,
    /// Points of each walker's route, its start point first, >= 2 (4).
    pub waypoints: usize,
    /// Round again after the last waypoint (true), else stay there.
    pub looped: bool,
}

impl Crowd {
    /// The radius of a walker unless given \[m\]: a person.
    pub const DEFAULT_RADIUS: f64 = 0.25;
    /// The points of a walker's route unless given.
    pub const DEFAULT_WAYPOINTS: usize = 4;

    /// `count` walkers in `area` at preferred speeds in `speed`; radius, seed, waypoints and
    /// loop their defaults (0.25 m, 0, 4, true).
    pub fn new(count: usize, area: [f64; 4], speed: [f64; 2]) -> Crowd {
        Crowd {
            count,
            area,
            speed,
            radius: Crowd::DEFAULT_RADIUS,
            seed: 0,
            waypoints: Crowd::DEFAULT_WAYPOINTS,
            looped: true,
        }
    }

    /// Check every field ([`Crowd::check_count`], [`Crowd::check_waypoints`]), and that the
    /// walkers fit: `count * pi * (2 radius)^2` at most [`MAX_FILL`] of the area. Errors name
    /// `count`, `area`, `speed`, `radius` or `waypoints`.
    pub fn validate(&self) -> Result<()> {
        Crowd::check_count(self.count.try_into().unwrap_or(i64::MAX))?;
        let [x0, y0, x1, y1] = self.area;
        if !self.area.iter().all(|v| v.is_finite()) || x1 <= x0 || y1 <= y0 {
            return Err(Error::invalid(
                "area",
                format!(
                    "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, got \
                     [{x0}, {y0}, {x1}, {y1}]"
                ),
            ));
        }
        let [lo, hi] = self.speed;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
            return Err(Error::invalid(
                "speed",
                format!("must be [lo, hi] with 0 < lo <= hi, got [{lo}, {hi}]"),
            ));
        }
        positive("radius", self.radius)?;
        Crowd::check_waypoints(self.waypoints.try_into().unwrap_or(i64::MAX))?;
        let room = (x1 - x0) * (y1 - y0);
        let need = self.count as f64 * std::f64::consts::PI * (2.0 * self.radius).powi(2);
        if need > MAX_FILL * room {
            return Err(Error::invalid(
                "count",
                format!(
                    "{} walkers of radius {} m need {need:.1} m^2 (count * pi * (2 radius)^2), \
                     more than half the area ({room:.1} m^2): give fewer, smaller walkers or a \
                     larger area",
                    self.count, self.radius
                ),
            ));
        }
        Ok(())
    }

    /// Check a number of walkers: from 1 to [`MAX_WALKERS`] (error: `count`).
    pub fn check_count(count: i64) -> Result<()> {
        if (1..=MAX_WALKERS as i64).contains(&count) {
            Ok(())
        } else {
            Err(Error::invalid(
                "count",
                format!("must be in 1..{MAX_WALKERS}, got {count}"),
            ))
        }
    }

    /// Check a number of route points: at least 2 (error: `waypoints`).
    pub fn check_waypoints(waypoints: i64) -> Result<()> {
        if waypoints >= 2 {
            Ok(())
        } else {
            Err(Error::invalid(
                "waypoints",
                format!("must be >= 2 (a route has at least 2 points), got {waypoints}"),
            ))
        }
    }

    /// The walkers, for a robot with `footprint` starting at `start` (x, y, yaw) toward
    /// `goal` among `obstacles`: named `crowd <n>` (n counting up from 1, past the names the
    /// obstacles take). The same fields give the same walkers. Errors: as
    /// [`Crowd::validate`]; `count` when a walker finds no start point in
    /// [`PLACEMENT_TRIES`] draws, `waypoints` when a waypoint finds no place.
    pub fn spawn(
        &self,
        obstacles: &[Obstacle],
        footprint: &Footprint,
        start: [f64; 3],
        goal: [f64; 2],
    ) -> Result<Vec<Obstacle>> {
        self.validate()?;
        let world = World::new(obstacles.to_vec())?;
        let (s, c) = start[2].sin_cos();
        let mut keep: Vec<([f64; 2], f64)> = footprint
            .circles()
            .iter()
            .map(|ci| {
                let p = ci.center;
                (
                    [
                        start[0] + c * p[0] - s * p[1],
                        start[1] + s * p[0] + c * p[1],
                    ],
                    ci.radius,
                )
            })
            .collect();
        keep.push((goal, 0.0));
        let r = self.radius;
        let [x0, y0, x1, y1] = self.area;
        let mut rng = SplitMix64::new(self.seed);
        // uniform in [lo, hi)
        let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * (1.0 - rng.next_unit());
        let clear_of_world = |p: [f64; 2], still_only: bool| {
            (0..world.len()).all(|i| {
                (still_only && obstacles[i].is_moving()) || world.point_distance(i, p, 0.0) >= r
            })
        };
        let mut starts: Vec<[f64; 2]> = Vec::with_capacity(self.count);
        let mut out = Vec::with_capacity(self.count);
        let mut number = 0;
        for k in 0..self.count {
            let p = (0..PLACEMENT_TRIES)
                .map(|_| [draw(x0, x1), draw(y0, y1)])
                .find(|&p| {
                    clear_of_world(p, false)
                        && starts
                            .iter()
                            .all(|q| hypot(p[0] - q[0], p[1] - q[1]) >= 2.0 * r)
                        && keep
                            .iter()
                            .all(|(q, rq)| hypot(p[0] - q[0], p[1] - q[1]) - rq - r >= KEEP_CLEAR)
                })
                .ok_or_else(|| {
                    Error::invalid(
                        "count",
                        format!(
                            "found no start point for walker {} of {} in {PLACEMENT_TRIES} \
                             draws (clear of the obstacles and the other walkers, \
                             {KEEP_CLEAR} m from the start and the goal): give fewer walkers \
                             or a larger area",
                            k + 1,
                            self.count
                        ),
                    )
                })?;
            starts.push(p);
            let speed = draw(self.speed[0], self.speed[1]).max(self.speed[0]);
            let mut points = vec![p];
            for j in 1..self.waypoints {
                let prev = points[j - 1];
                let q = (0..PLACEMENT_TRIES)
                    .map(|_| [draw(x0, x1), draw(y0, y1)])
                    .find(|&q| {
                        hypot(q[0] - prev[0], q[1] - prev[1]) > 2.0 * REACHED
                            && clear_of_world(q, true)
                    })
                    .ok_or_else(|| {
                        Error::invalid(
                            "waypoints",
                            format!(
                                "found no place for waypoint {j} of walker {} in \
                                 {PLACEMENT_TRIES} draws (clear of the static obstacles, more \
                                 than {} m from the waypoint before)",
                                k + 1,
                                2.0 * REACHED
                            ),
                        )
                    })?;
                points.push(q);
            }
            let name = loop {
                number += 1;
                let name = format!("crowd {number}");
                if !obstacles.iter().any(|o| o.name == name) {
                    break name;
                }
            };
            let route = Route::new(points, speed, self.looped)?;
            out.push(Obstacle::social(name, r, route)?);
        }
        Ok(out)
    }
}
