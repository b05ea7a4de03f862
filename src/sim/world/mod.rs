//! Obstacles and the world of the simulator (`docs/ALGORITHM.md`, "Simulator").
//!
//! Solid circles, boxes and polygons, open segments and polylines (walls), and circles that
//! move at a constant velocity, walk a route, or walk their waypoints as social walkers (the
//! social force model, `social.rs`). Every obstacle is turned once into a parry shape (for the
//! distance and containment queries of [`World::distances`] and [`World::collides`]) and into
//! a list of boundary edges (for the lidar's ray casting, which is analytic and prefiltered by
//! the angular extent of each edge as seen from the sensor).

use super::lidar::Beams;
use crate::distance::hypot;
use crate::error::{Error, Result};
use crate::footprint::Footprint;
use crate::geometry;
use nalgebra::{Isometry2, Point2, Vector2};
use parry2d_f64::shape::SharedShape;
use std::f64::consts::{PI, TAU};
use std::ops::Range;

mod obstacle;
mod outline;
mod rays;
mod route;
pub mod social;

pub use obstacle::{Obstacle, ObstacleShape};
use outline::*;
use rays::*;
pub use route::Route;
pub use social::Behavior;
use social::{Scratch as SocialScratch, Track, Walker};

/// Points closer than this to an open obstacle (segment, polyline) count as lying on it.
const ON_LINE: f64 = 1e-9;

/// How a body answers containment and distance queries.
#[derive(Debug, Clone)]
enum Kind {
    /// A disc; its centre moves with the body's velocity.
    Circle { center: [f64; 2], radius: f64 },
    /// A convex solid (box or convex polygon): the parry shape is exact.
    Convex,
    /// A non-convex simple polygon: the parry shape is its closed boundary; the outline gives
    /// the inside test.
    Concave { outline: Vec<Point2<f64>> },
    /// A segment or polyline: no interior.
    Open,
}

/// One obstacle, prepared for queries.
#[derive(Debug, Clone)]
struct Body {
    shape: SharedShape,
    /// Placement of `shape` at time 0.
    iso: Isometry2<f64>,
    kind: Kind,
    /// Boundary edges in [`World::edges`].
    edges: Range<usize>,
    /// Bounding circle at time 0.
    bound_center: [f64; 2],
    bound_radius: f64,
    velocity: [f64; 2],
    /// The route of a walker of [`Behavior::Route`].
    route: Option<Route>,
    /// The step of a social walker (its place is the world's state).
    track: Option<Track>,
}

impl Body {
    /// How far the body has moved from its place at time 0 by time `t`.
    fn offset(&self, t: f64) -> [f64; 2] {
        match (&self.track, &self.route) {
            (Some(k), _) => k.at(t),
            (None, Some(r)) => {
                let (p, p0) = (r.position(t), r.waypoints()[0]);
                [p[0] - p0[0], p[1] - p0[1]]
            }
            (None, None) => [self.velocity[0] * t, self.velocity[1] * t],
        }
    }

    fn still(&self) -> bool {
        self.velocity == [0.0, 0.0] && self.route.is_none() && self.track.is_none()
    }

    fn bound_center_at(&self, t: f64) -> [f64; 2] {
        let d = self.offset(t);
        [self.bound_center[0] + d[0], self.bound_center[1] + d[1]]
    }

    fn iso_at(&self, t: f64) -> Isometry2<f64> {
        if self.still() {
            self.iso
        } else {
            let d = self.offset(t);
            let mut iso = self.iso;
            iso.translation.vector += Vector2::new(d[0], d[1]);
            iso
        }
    }

    /// Distance from `p` to the body at time `t` (0 inside a solid body).
    fn distance(&self, p: [f64; 2], t: f64) -> f64 {
        match &self.kind {
            Kind::Circle { center, radius } => {
                let c = self.moved(*center, t);
                (hypot(p[0] - c[0], p[1] - c[1]) - radius).max(0.0)
            }
            Kind::Concave { outline } => {
                if geometry::point_in_polygon(p, outline) {
                    0.0
                } else {
                    geometry::point_distance(&self.shape, &self.iso, p)
                }
            }
            Kind::Convex | Kind::Open => geometry::point_distance(&self.shape, &self.iso_at(t), p),
        }
    }

    /// Whether `p` is inside the solid body at time `t` (never for an open body).
    fn contains(&self, p: [f64; 2], t: f64) -> bool {
        match &self.kind {
            Kind::Circle { center, radius } => {
                let c = self.moved(*center, t);
                hypot(p[0] - c[0], p[1] - c[1]) <= *radius
            }
            Kind::Convex => geometry::contains_point(&self.shape, &self.iso_at(t), p),
            Kind::Concave { outline } => geometry::point_in_polygon(p, outline),
            Kind::Open => false,
        }
    }

    fn moved(&self, c: [f64; 2], t: f64) -> [f64; 2] {
        if self.still() {
            return c;
        }
        let d = self.offset(t);
        [c[0] + d[0], c[1] + d[1]]
    }
}

/// The obstacles of a simulation, with their shapes built once.
///
/// Queries take a time `t` \[s\] for the moving circles (position `center + velocity * t`, or
/// on the route); a social walker is where [`World::step_walkers`] put it (on the straight
/// line of its last step for a `t` within it).
#[derive(Debug, Clone)]
pub struct World {
    obstacles: Vec<Obstacle>,
    bodies: Vec<Body>,
    /// Vertices of all boundary edges.
    verts: Vec<[f64; 2]>,
    /// Boundary edges as vertex indices.
    edges: Vec<[u32; 2]>,
    /// The social walkers, in obstacle order.
    walkers: Vec<Walker>,
    /// Buffers of [`World::step_walkers`].
    social: SocialScratch,
}

/// Per-scan buffers of [`World::scan_into`], reused from scan to scan.
#[derive(Debug, Clone, Default)]
pub(crate) struct ScanScratch {
    /// World-frame unit direction of each beam.
    dirs: Vec<[f64; 2]>,
    /// Bearing of each vertex from the sensor.
    bearing: Vec<f64>,
}

impl World {
    /// A world of `obstacles` (may be empty). Errors name the obstacle and the field, e.g.
    /// `obstacles[2].radius`.
    pub fn new(obstacles: Vec<Obstacle>) -> Result<Self> {
        let mut w = World {
            obstacles: Vec::new(),
            bodies: Vec::with_capacity(obstacles.len()),
            verts: Vec::new(),
            edges: Vec::new(),
            walkers: Vec::new(),
            social: SocialScratch::default(),
        };
        for (i, o) in obstacles.iter().enumerate() {
            o.validate().map_err(|e| {
                Error::invalid(format!("obstacles[{i}].{}", e.argument()), reason(&e))
            })?;
            let body = w.build(o).map_err(|e| {
                Error::invalid(format!("obstacles[{i}].{}", e.argument()), reason(&e))
            })?;
            w.bodies.push(body);
        }
        w.add_walkers(&obstacles)?;
        w.obstacles = obstacles;
        Ok(w)
    }

    /// Prepare one validated obstacle: parry shape, edges, bounding circle.
    fn build(&mut self, o: &Obstacle) -> Result<Body> {
        let first_edge = self.edges.len();
        let (shape, iso, kind) = match &o.shape {
            ObstacleShape::Circle { center, radius } => (
                geometry::ball(*radius),
                geometry::pose(center[0], center[1], 0.0),
                Kind::Circle {
                    center: *center,
                    radius: *radius,
                },
            ),
            ObstacleShape::Box {
                center,
                size,
                angle,
            } => {
                let (hx, hy) = (0.5 * size[0], 0.5 * size[1]);
                let (s, c) = angle.sin_cos();
                let corners = [[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]]
                    .map(|[x, y]| [center[0] + c * x - s * y, center[1] + s * x + c * y]);
                self.add_chain(&corners, true);
                (
                    geometry::cuboid([hx, hy]),
                    geometry::pose(center[0], center[1], *angle),
                    Kind::Convex,
                )
            }
            ObstacleShape::Polygon { points } => {
                let ccw = polygon_loop(points)?;
                self.add_chain(&ccw, true);
                let convex = is_convex_ccw(&ccw);
                match (convex, geometry::convex_polygon(&ccw)) {
                    (true, Some(shape)) => (shape, Isometry2::identity(), Kind::Convex),
                    _ => (
                        geometry::polyline(&ccw, true),
                        Isometry2::identity(),
                        Kind::Concave {
                            outline: ccw.iter().map(|&p| geometry::point(p)).collect(),
                        },
                    ),
                }
            }
            ObstacleShape::Segment { a, b } => {
                self.add_chain(&[*a, *b], false);
                (geometry::segment(*a, *b), Isometry2::identity(), Kind::Open)
            }
            ObstacleShape::Polyline { points } => {
                let pts = chain(points)?;
                self.add_chain(&pts, false);
                (
                    geometry::polyline(&pts, false),
                    Isometry2::identity(),
                    Kind::Open,
                )
            }
        };
        let edges = first_edge..self.edges.len();
        let (bound_center, bound_radius) = match kind {
            Kind::Circle { center, radius } => (center, radius),
            _ => self.bounding_circle(edges.clone()),
        };
        Ok(Body {
            shape,
            iso,
            kind,
            edges,
            bound_center,
            bound_radius,
            velocity: o.velocity,
            route: o.route.clone().filter(|_| o.behavior == Behavior::Route),
            track: (o.behavior == Behavior::Social && o.route.is_some()).then_some(Track::STILL),
        })
    }

    fn add_chain(&mut self, pts: &[[f64; 2]], closed: bool) {
        let base = self.verts.len() as u32;
        let n = pts.len() as u32;
        self.verts.extend_from_slice(pts);
        for i in 1..n {
            self.edges.push([base + i - 1, base + i]);
        }
        if closed {
            self.edges.push([base + n - 1, base]);
        }
    }

    /// Centre of the bounding box of the edges' vertices and the farthest vertex from it.
    fn bounding_circle(&self, edges: Range<usize>) -> ([f64; 2], f64) {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for e in &self.edges[edges.clone()] {
            for &v in e {
                let p = self.verts[v as usize];
                for d in 0..2 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
        }
        let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let mut r = 0.0f64;
        for e in &self.edges[edges] {
            for &v in e {
                let p = self.verts[v as usize];
                r = r.max(hypot(p[0] - c[0], p[1] - c[1]));
            }
        }
        // a hair larger, so that rounding never puts a boundary point outside
        (c, r * (1.0 + 1e-12) + 1e-12)
    }

    /// The obstacles, in the order given.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether the world has no obstacle.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Range \[m\] along the ray from `origin` in world direction `angle` to the first obstacle at
    /// time `t`; `+inf` when nothing is hit within `max_range` (which may be `+inf`). A ray that
    /// starts inside a solid obstacle returns 0. Non-finite arguments give `+inf`.
    pub fn cast(&self, origin: [f64; 2], angle: f64, max_range: f64, t: f64) -> f64 {
        let (s, c) = angle.sin_cos();
        let d = [c, s];
        let mut best = f64::INFINITY;
        for body in &self.bodies {
            match body.kind {
                Kind::Circle { center, radius } => {
                    let ctr = body.moved(center, t);
                    let w = [ctr[0] - origin[0], ctr[1] - origin[1]];
                    if hypot(w[0], w[1]) <= radius {
                        return 0.0;
                    }
                    best = best.min(ray_circle(w, radius, d));
                }
                Kind::Convex | Kind::Concave { .. } if body.contains(origin, t) => return 0.0,
                _ => {
                    for e in &self.edges[body.edges.clone()] {
                        let a = self.verts[e[0] as usize];
                        let b = self.verts[e[1] as usize];
                        best = best.min(ray_segment(origin, d, a, b));
                    }
                }
            }
        }
        if best <= max_range {
            best
        } else {
            f64::INFINITY
        }
    }

    /// Cast every beam of `beams` from the sensor at `pose` (x, y, yaw; beam angles relative to
    /// yaw) at time `t` into `out` (length `beams.len()`): the range to the first hit, `+inf`
    /// when nothing is hit within `max_range`. Each obstacle edge is tested only against the
    /// beams inside its angular extent. No allocation once `scratch` is warm.
    pub(crate) fn scan_into(
        &self,
        pose: [f64; 3],
        beams: &Beams,
        max_range: f64,
        t: f64,
        scratch: &mut ScanScratch,
        out: &mut [f64],
    ) {
        let o = [pose[0], pose[1]];
        let yaw = pose[2];
        out.fill(f64::INFINITY);
        let (sy, cy) = yaw.sin_cos();
        scratch.dirs.clear();
        scratch.dirs.extend(
            beams
                .dirs()
                .iter()
                .map(|d| [cy * d[0] - sy * d[1], sy * d[0] + cy * d[1]]),
        );
        let dirs = &scratch.dirs;
        scratch.bearing.clear();
        scratch
            .bearing
            .extend(self.verts.iter().map(|v| (v[1] - o[1]).atan2(v[0] - o[0])));
        let bearing = &scratch.bearing;

        for body in &self.bodies {
            if let Kind::Circle { center, radius } = body.kind {
                let ctr = body.moved(center, t);
                let w = [ctr[0] - o[0], ctr[1] - o[1]];
                let d = hypot(w[0], w[1]);
                if d <= radius {
                    out.fill(0.0);
                    return;
                }
                if d - radius > max_range {
                    continue;
                }
                let half = (radius / d).min(1.0).asin();
                let start = w[1].atan2(w[0]) - half;
                beams.visit(yaw, start, 2.0 * half, |k| {
                    let r = ray_circle(w, radius, dirs[k]);
                    if r < out[k] {
                        out[k] = r;
                    }
                });
                continue;
            }
            if !matches!(body.kind, Kind::Open) {
                let bc = body.bound_center_at(t);
                if hypot(o[0] - bc[0], o[1] - bc[1]) <= body.bound_radius && body.contains(o, t) {
                    out.fill(0.0);
                    return;
                }
            }
            for e in &self.edges[body.edges.clone()] {
                let (ia, ib) = (e[0] as usize, e[1] as usize);
                let (a, b) = (self.verts[ia], self.verts[ib]);
                let pa = [a[0] - o[0], a[1] - o[1]];
                let pb = [b[0] - o[0], b[1] - o[1]];
                let near = point_segment_distance(pa, pb);
                if near > max_range {
                    continue;
                }
                let cr = cross(pa, pb);
                let (start, width) = if near < ON_LINE {
                    (0.0, TAU)
                } else if cr >= 0.0 {
                    (bearing[ia], (bearing[ib] - bearing[ia]).rem_euclid(TAU))
                } else {
                    (bearing[ib], (bearing[ia] - bearing[ib]).rem_euclid(TAU))
                };
                // a segment that misses the sensor subtends less than a half turn; anything
                // else is rounding of a (nearly) radial segment: test every beam
                let width = if width > PI { TAU } else { width };
                let rays = SegmentRays::new(o, a, b);
                beams.visit(yaw, start, width, |k| {
                    let r = rays.range(dirs[k]);
                    if r < out[k] {
                        out[k] = r;
                    }
                });
            }
        }
        for r in out.iter_mut() {
            if r.is_nan() || *r > max_range {
                *r = f64::INFINITY;
            }
        }
    }

    /// Per obstacle (in order), the distance \[m\] from the footprint at `pose` (x, y, yaw) to the
    /// obstacle at time `t`: the smallest gap between any footprint circle and the obstacle,
    /// 0 when they overlap. `out` is cleared first.
    pub fn distances(&self, fp: &Footprint, pose: [f64; 3], t: f64, out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            self.bodies
                .iter()
                .map(|b| self.signed_clearance(b, fp, pose, t).max(0.0)),
        );
    }

    /// The smallest of [`World::distances`] (`+inf` for an empty world).
    pub fn min_distance(&self, fp: &Footprint, pose: [f64; 3], t: f64) -> f64 {
        self.bodies
            .iter()
            .map(|b| self.signed_clearance(b, fp, pose, t).max(0.0))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether any footprint circle at `pose` overlaps any obstacle at time `t` (touching is
    /// not overlapping).
    pub fn collides(&self, fp: &Footprint, pose: [f64; 3], t: f64) -> bool {
        self.footprint_overlaps(fp, pose, t).is_some()
    }

    /// The index of the first obstacle the footprint at `pose` overlaps at time `t`, if any.
    pub fn footprint_overlaps(&self, fp: &Footprint, pose: [f64; 3], t: f64) -> Option<usize> {
        self.bodies
            .iter()
            .position(|b| self.overlaps(b, fp, pose, t))
    }

    /// Whether the point `p` lies inside a solid obstacle or on a wall at time `t`.
    pub fn contains_point(&self, p: [f64; 2], t: f64) -> bool {
        self.obstacle_at(p, t).is_some()
    }

    /// The index of the first obstacle containing `p` (inside a solid one or on a wall) at
    /// time `t`, if any.
    pub fn obstacle_at(&self, p: [f64; 2], t: f64) -> Option<usize> {
        self.bodies.iter().position(|b| match b.kind {
            Kind::Open => b.distance(p, t) <= ON_LINE,
            _ => b.contains(p, t),
        })
    }

    /// Distance \[m\] from the point `p` to obstacle `i` at time `t` (0 inside a solid one).
    pub(crate) fn point_distance(&self, i: usize, p: [f64; 2], t: f64) -> f64 {
        self.bodies[i].distance(p, t)
    }

    /// Number of obstacles (bodies) — the length of [`World::distances`]' output.
    pub(crate) fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// Speed \[m/s\] of obstacle `i` (0 for static ones).
    pub(crate) fn speed(&self, i: usize) -> f64 {
        let b = &self.bodies[i];
        match (&b.track, &b.route) {
            (Some(k), _) => k.speed(),
            (None, Some(r)) => r.speed(),
            (None, None) => hypot(b.velocity[0], b.velocity[1]),
        }
    }

    /// `min_i (distance(center_i, obstacle) - r_i)` over the footprint circles: negative when a
    /// circle overlaps obstacle `i`.
    pub(crate) fn signed_clearance_of(
        &self,
        i: usize,
        fp: &Footprint,
        pose: [f64; 3],
        t: f64,
    ) -> f64 {
        self.signed_clearance(&self.bodies[i], fp, pose, t)
    }

    fn signed_clearance(&self, b: &Body, fp: &Footprint, pose: [f64; 3], t: f64) -> f64 {
        let (s, c) = pose[2].sin_cos();
        let mut best = f64::INFINITY;
        for ci in fp.circles() {
            let p = to_world(pose, s, c, ci.center);
            best = best.min(b.distance(p, t) - ci.radius);
        }
        best
    }

    fn overlaps(&self, b: &Body, fp: &Footprint, pose: [f64; 3], t: f64) -> bool {
        let (s, c) = pose[2].sin_cos();
        let bc = b.bound_center_at(t);
        fp.circles().iter().any(|ci| {
            let p = to_world(pose, s, c, ci.center);
            // bounding-circle prefilter
            if hypot(p[0] - bc[0], p[1] - bc[1]) >= b.bound_radius + ci.radius {
                return false;
            }
            b.distance(p, t) < ci.radius
        })
    }
}

#[cfg(test)]
mod tests;
