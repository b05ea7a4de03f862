//! The footprint and obstacles as parry shapes. Every parry call of the crate lives here, so a
//! move of parry to another linear-algebra backend stays local.

use crate::footprint::Footprint;
use nalgebra::{Isometry2, Point2, Vector2};
use parry2d_f64::shape::{Ball, Compound, SharedShape};

/// The footprint as a parry compound of balls, in the robot frame.
pub fn footprint_compound(fp: &Footprint) -> Compound {
    let parts = fp
        .circles()
        .iter()
        .map(|c| {
            (
                Isometry2::translation(c.center[0], c.center[1]),
                SharedShape::new(Ball::new(c.radius)),
            )
        })
        .collect();
    Compound::new(parts)
}

/// A robot pose (x, y, yaw) as an isometry.
pub fn pose(x: f64, y: f64, yaw: f64) -> Isometry2<f64> {
    Isometry2::new(Vector2::new(x, y), yaw)
}

/// A point.
pub fn point(p: [f64; 2]) -> Point2<f64> {
    Point2::new(p[0], p[1])
}

/// A ball of `radius` centred at its local origin.
pub fn ball(radius: f64) -> SharedShape {
    SharedShape::ball(radius)
}

/// An axis-aligned box of half extents `half` centred at its local origin.
pub fn cuboid(half: [f64; 2]) -> SharedShape {
    SharedShape::cuboid(half[0], half[1])
}

/// A segment from `a` to `b`.
pub fn segment(a: [f64; 2], b: [f64; 2]) -> SharedShape {
    SharedShape::segment(point(a), point(b))
}

/// A convex polygon from its vertices in counter-clockwise order (collinear vertices are
/// dropped). `None` when the points are (nearly) collinear.
pub fn convex_polygon(ccw: &[[f64; 2]]) -> Option<SharedShape> {
    SharedShape::convex_polyline(ccw.iter().map(|&p| point(p)).collect())
}

/// A polyline through `points`; `closed` adds the edge from the last point back to the first.
/// Needs at least two points.
pub fn polyline(points: &[[f64; 2]], closed: bool) -> SharedShape {
    let n = points.len() as u32;
    let mut indices: Vec<[u32; 2]> = (1..n).map(|i| [i - 1, i]).collect();
    if closed && n > 2 {
        indices.push([n - 1, 0]);
    }
    SharedShape::polyline(points.iter().map(|&p| point(p)).collect(), Some(indices))
}

/// Distance from `p` to `shape` placed at `iso`; solid shapes give 0 for a point inside.
pub fn point_distance(shape: &SharedShape, iso: &Isometry2<f64>, p: [f64; 2]) -> f64 {
    shape.distance_to_point(iso, &point(p), true)
}

/// The point of `shape` placed at `iso` nearest to `p`, and whether `p` lies inside the solid
/// shape (the point is then `p` itself).
pub fn project_point(shape: &SharedShape, iso: &Isometry2<f64>, p: [f64; 2]) -> ([f64; 2], bool) {
    let q = shape.project_point(iso, &point(p), true);
    ([q.point.x, q.point.y], q.is_inside)
}

/// Whether `p` lies inside (or on) the solid `shape` placed at `iso`.
pub fn contains_point(shape: &SharedShape, iso: &Isometry2<f64>, p: [f64; 2]) -> bool {
    shape.contains_point(iso, &point(p))
}

/// Whether `p` lies inside the simple polygon `poly` (even-odd rule; any orientation).
pub fn point_in_polygon(p: [f64; 2], poly: &[Point2<f64>]) -> bool {
    parry2d_f64::utils::point_in_poly2d(&point(p), poly)
}

/// Time of impact of the ray `origin + s * dir` (s in [0, max_toi]) with `shape` placed at
/// `iso`, treating the shape as solid (a ray starting inside hits at 0). `None` when it misses.
pub fn cast_ray(
    shape: &SharedShape,
    iso: &Isometry2<f64>,
    origin: [f64; 2],
    dir: [f64; 2],
    max_toi: f64,
) -> Option<f64> {
    let ray = parry2d_f64::query::Ray::new(point(origin), Vector2::new(dir[0], dir[1]));
    shape.cast_ray(iso, &ray, max_toi, true)
}
