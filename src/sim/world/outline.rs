//! Checks of obstacle outlines: finite points, chains, simple polygons, convexity.

use super::*;

pub(super) fn finite_point(name: &str, p: [f64; 2]) -> Result<()> {
    if p[0].is_finite() && p[1].is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            format!("must be finite, got ({}, {})", p[0], p[1]),
        ))
    }
}

pub(super) fn reason(e: &Error) -> String {
    match e {
        Error::InvalidArgument { reason, .. } => reason.clone(),
    }
}

/// Finite points without consecutive repeats.
pub(super) fn dedup(points: &[[f64; 2]]) -> Result<Vec<[f64; 2]>> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for (i, &p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::invalid(
                "points",
                format!("point {i} is not finite: ({}, {})", p[0], p[1]),
            ));
        }
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    Ok(out)
}

/// The points of a polyline: at least two distinct, consecutive repeats dropped.
pub(super) fn chain(points: &[[f64; 2]]) -> Result<Vec<[f64; 2]>> {
    let out = dedup(points)?;
    if out.len() < 2 {
        return Err(Error::invalid(
            "points",
            format!(
                "a polyline needs at least 2 distinct points, got {}",
                points.len()
            ),
        ));
    }
    Ok(out)
}

/// The vertex loop of a polygon in counter-clockwise order, checked: >= 3 vertices, non-zero
/// area, no two edges crossing.
pub(super) fn polygon_loop(points: &[[f64; 2]]) -> Result<Vec<[f64; 2]>> {
    let mut pts = dedup(points)?;
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    if pts.len() < 3 {
        return Err(Error::invalid(
            "points",
            format!(
                "a polygon needs at least 3 distinct points, got {}",
                pts.len()
            ),
        ));
    }
    let n = pts.len();
    let mut area2 = 0.0;
    let mut scale = 0.0f64;
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        area2 += cross(a, b);
        scale = scale.max(a[0].abs()).max(a[1].abs());
    }
    let (lo, hi) = extent(&pts);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    // a crossing is named first (a bow-tie has zero area too), then no area, then a fold
    let mut fold = None;
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        for j in i + 1..n {
            let (c, d) = (pts[j], pts[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // neighbours share a vertex; they must not fold back onto each other
                let (u, v) = if j == i + 1 {
                    ([b[0] - a[0], b[1] - a[1]], [d[0] - c[0], d[1] - c[1]])
                } else {
                    ([d[0] - c[0], d[1] - c[1]], [b[0] - a[0], b[1] - a[1]])
                };
                let lu = hypot(u[0], u[1]);
                let lv = hypot(v[0], v[1]);
                if cross(u, v).abs() <= 1e-12 * lu * lv && u[0] * v[0] + u[1] * v[1] < 0.0 {
                    fold = fold.or(Some((i, j)));
                }
            } else if segments_touch(a, b, c, d) {
                return Err(Error::invalid(
                    "points",
                    format!("the polygon is not simple: edges {i} and {j} cross"),
                ));
            }
        }
    }
    if area2.abs() <= 1e-12 * size * size.max(scale) || area2.abs() < 1e-300 {
        return Err(Error::invalid("points", "the polygon has zero area"));
    }
    if let Some((i, j)) = fold {
        return Err(Error::invalid(
            "points",
            format!("polygon edges {i} and {j} fold back onto each other"),
        ));
    }
    if area2 < 0.0 {
        pts.reverse();
    }
    Ok(pts)
}

pub(super) fn extent(pts: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pts {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    (lo, hi)
}

/// Whether the closed segments `a b` and `c d` share a point.
pub(super) fn segments_touch(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let sub = |p: [f64; 2], q: [f64; 2]| [p[0] - q[0], p[1] - q[1]];
    let o1 = cross(sub(b, a), sub(c, a));
    let o2 = cross(sub(b, a), sub(d, a));
    let o3 = cross(sub(d, c), sub(a, c));
    let o4 = cross(sub(d, c), sub(b, c));
    let on = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        // r on segment p q, given collinear
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on(a, b, c))
        || (o2 == 0.0 && on(a, b, d))
        || (o3 == 0.0 && on(c, d, a))
        || (o4 == 0.0 && on(c, d, b))
}

/// Whether a counter-clockwise loop turns left (or goes straight) at every vertex.
pub(super) fn is_convex_ccw(pts: &[[f64; 2]]) -> bool {
    let n = pts.len();
    (0..n).all(|i| {
        let (a, b, c) = (pts[i], pts[(i + 1) % n], pts[(i + 2) % n]);
        let u = [b[0] - a[0], b[1] - a[1]];
        let v = [c[0] - b[0], c[1] - b[1]];
        cross(u, v) >= -1e-12 * hypot(u[0], u[1]) * hypot(v[0], v[1])
    })
}
