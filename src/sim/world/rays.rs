//! Ray casts against circles and segments, for the simulated lidar.

use super::*;

#[inline]
pub(super) fn to_world(pose: [f64; 3], s: f64, c: f64, p: [f64; 2]) -> [f64; 2] {
    [pose[0] + c * p[0] - s * p[1], pose[1] + s * p[0] + c * p[1]]
}

#[inline]
pub(super) fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Range along the unit direction `d` from the origin to a disc whose centre is at `w`
/// (relative to the origin), assuming the origin is outside; `+inf` on a miss.
#[inline]
pub(super) fn ray_circle(w: [f64; 2], radius: f64, d: [f64; 2]) -> f64 {
    let along = w[0] * d[0] + w[1] * d[1];
    if along <= 0.0 {
        return f64::INFINITY;
    }
    let off = cross(w, d);
    let disc = radius * radius - off * off;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    (along - disc.sqrt()).max(0.0)
}

/// Range along the unit direction `d` from `o` to the segment `a b`; `+inf` on a miss, 0 when
/// `o` lies on the segment.
#[inline]
pub(super) fn ray_segment(o: [f64; 2], d: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    SegmentRays::new(o, a, b).range(d)
}

/// The rays from one origin to one segment: what [`ray_segment`] computes once per segment
/// (the segment's vector and length, its offset from the origin), so that a scan's beams only
/// add their own products. The same operations, so the same bits as one call per beam.
#[derive(Clone, Copy)]
pub(super) struct SegmentRays {
    pub(super) e: [f64; 2],
    pub(super) w: [f64; 2],
    pub(super) elen: f64,
    pub(super) cross_we: f64,
}

impl SegmentRays {
    #[inline]
    pub(super) fn new(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> SegmentRays {
        let e = [b[0] - a[0], b[1] - a[1]];
        let w = [a[0] - o[0], a[1] - o[1]];
        SegmentRays {
            e,
            w,
            elen: hypot(e[0], e[1]),
            cross_we: cross(w, e),
        }
    }

    /// The range along the unit direction `d` ([`ray_segment`]).
    #[inline]
    pub(super) fn range(&self, d: [f64; 2]) -> f64 {
        let (e, w) = (self.e, self.w);
        let denom = cross(d, e);
        if denom.abs() <= 1e-12 * self.elen {
            // parallel: a hit only when the segment lies on the ray's line
            if cross(w, d).abs() > ON_LINE {
                return f64::INFINITY;
            }
            let ta = w[0] * d[0] + w[1] * d[1];
            let tb = ta + e[0] * d[0] + e[1] * d[1];
            return if ta >= 0.0 && tb >= 0.0 {
                ta.min(tb)
            } else if ta < 0.0 && tb < 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
        }
        let t = self.cross_we / denom;
        let s = cross(w, d) / denom;
        // a hair of tolerance on s so that a ray through a shared vertex hits one of its edges
        if t >= 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s) {
            t
        } else {
            f64::INFINITY
        }
    }
}

/// Distance from the origin to the segment `a b` (both relative to the origin).
#[inline]
pub(super) fn point_segment_distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    let e = [b[0] - a[0], b[1] - a[1]];
    let len2 = e[0] * e[0] + e[1] * e[1];
    let s = if len2 > 0.0 {
        (-(a[0] * e[0] + a[1] * e[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    hypot(a[0] + s * e[0], a[1] + s * e[1])
}
