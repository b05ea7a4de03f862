//! `[[obstacles]]`: each table to a named, checked [`Obstacle`] of the simulator's world; and
//! `[crowd]`, the social walkers spawned at random ([`Crowd`]).

use super::table::{as_string, err, numbers, pair, positive, type_name, Res, Table};
use super::ScenarioError;
use crate::sim::{Behavior, Crowd, Obstacle, ObstacleShape, Route};
use toml::Value;

/// The obstacle kinds of `[[obstacles]]`, and the keys each takes besides `name` and `kind`.
pub const KINDS: [(&str, &[&str]); 5] = [
    (
        "circle",
        &[
            "center",
            "radius",
            "velocity",
            "waypoints",
            "speed",
            "loop",
            "behavior",
        ],
    ),
    ("box", &["center", "size", "angle", "angle_deg"]),
    ("polygon", &["points"]),
    ("segment", &["points"]),
    ("polyline", &["points"]),
];

/// `[[obstacles]]`; an unnamed obstacle is `"<kind> <n>"`, n counting that kind's obstacles.
pub(super) fn obstacles(items: &[Value]) -> Res<Vec<Obstacle>> {
    let parsed = items
        .iter()
        .enumerate()
        .map(|(i, item)| obstacle(Table::new(item, format!("obstacles[{i}]"))?))
        .collect::<Res<Vec<_>>>()?;
    let mut taken: Vec<String> = parsed
        .iter()
        .filter(|o| !o.name.is_empty())
        .map(|o| o.name.clone())
        .collect();
    let mut counts: Vec<(&'static str, usize)> = Vec::new();
    let mut out: Vec<Obstacle> = Vec::with_capacity(parsed.len());
    for (i, mut o) in parsed.into_iter().enumerate() {
        if o.name.is_empty() {
            let kind = o.shape.kind();
            let slot = match counts.iter().position(|(k, _)| *k == kind) {
                Some(p) => p,
                None => {
                    counts.push((kind, 0));
                    counts.len() - 1
                }
            };
            let name = loop {
                counts[slot].1 += 1;
                let candidate = format!("{kind} {}", counts[slot].1);
                if !taken.contains(&candidate) {
                    break candidate;
                }
            };
            taken.push(name.clone());
            o.name = name;
        }
        if let Some(j) = out.iter().position(|p| p.name == o.name) {
            return Err(err(
                format!("obstacles[{i}].name"),
                format!("duplicate name \"{}\" (also obstacles[{j}])", o.name),
            ));
        }
        out.push(o);
    }
    Ok(out)
}

/// One obstacle table.
fn obstacle(mut t: Table) -> Res<Obstacle> {
    let name = t.string("name", "")?;
    let kind = as_string(t.required("kind")?, &t.key("kind"))?;
    let Some((kind, keys)) = KINDS.iter().find(|(k, _)| *k == kind) else {
        let all: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
        return Err(err(
            t.key("kind"),
            format!("unknown kind \"{kind}\" ({})", all.join(", ")),
        ));
    };
    let mut allowed = vec!["name", "kind"];
    allowed.extend_from_slice(keys);
    t.finish_with(&allowed, &format!(" for kind \"{kind}\""))?;
    let native = |t: &Table, e: crate::Error| {
        let crate::Error::InvalidArgument { name, reason } = e;
        let key = if name == "a" || name == "b" {
            "points"
        } else {
            &name
        };
        ScenarioError::new(t.key(key), reason)
    };
    let mut route = None;
    let mut behavior = Behavior::Route;
    let (shape, velocity) = match *kind {
        "circle" if t.has("waypoints") => {
            // a walker: from its first waypoint, at `speed`, round again with `loop`
            let radius = positive(&t.key("radius"), t.number_req("radius")?)?;
            let pts = t.points("waypoints")?;
            for (k, why) in [
                (
                    "center",
                    "a walker starts at its first waypoint: give center or waypoints, not both",
                ),
                ("velocity", "give velocity or waypoints, not both"),
            ] {
                if t.has(k) {
                    return Err(err(t.key(k), why));
                }
            }
            if !t.has("speed") {
                return Err(err(
                    t.key("speed"),
                    "missing (waypoints need a walking speed)",
                ));
            }
            let speed = t.number_req("speed")?;
            let looped = t.boolean("loop", false)?;
            let b = t.string("behavior", Behavior::Route.as_str())?;
            behavior = Behavior::from_name(&b).ok_or_else(|| {
                err(
                    t.key("behavior"),
                    format!("must be \"route\" or \"social\", got \"{b}\""),
                )
            })?;
            let r = Route::new(pts, speed, looped).map_err(|e| native(&t, e))?;
            let center = r.waypoints()[0];
            route = Some(r);
            (ObstacleShape::Circle { center, radius }, [0.0, 0.0])
        }
        "circle" => {
            for k in ["speed", "loop", "behavior"] {
                if t.has(k) {
                    return Err(err(t.key(k), "only with waypoints"));
                }
            }
            let center = t.point_req("center")?;
            let radius = positive(&t.key("radius"), t.number_req("radius")?)?;
            let velocity = match t.raw("velocity") {
                Some(v) => pair(v, &t.key("velocity"))?,
                None => [0.0, 0.0],
            };
            (ObstacleShape::Circle { center, radius }, velocity)
        }
        "box" => {
            let center = t.point_req("center")?;
            let size = t.point_req("size")?;
            for (j, s) in size.iter().enumerate() {
                positive(&format!("{}[{j}]", t.key("size")), *s)?;
            }
            let angle = t.angle("angle", 0.0)?;
            (
                ObstacleShape::Box {
                    center,
                    size,
                    angle,
                },
                [0.0, 0.0],
            )
        }
        _ => {
            let key = t.key("points");
            let raw = match t.required("points")? {
                Value::Array(a) => a,
                other => {
                    return Err(err(
                        key,
                        format!("expected an array, got {}", type_name(other)),
                    ))
                }
            };
            let pts = raw
                .iter()
                .enumerate()
                .map(|(j, p)| pair(p, &format!("{key}[{j}]")))
                .collect::<Res<Vec<_>>>()?;
            let need = if *kind == "polygon" { 3 } else { 2 };
            if *kind == "segment" && pts.len() != 2 {
                return Err(err(
                    key,
                    format!("a segment needs exactly 2 points, got {}", pts.len()),
                ));
            }
            if pts.len() < need {
                return Err(err(
                    key,
                    format!("a {kind} needs at least {need} points, got {}", pts.len()),
                ));
            }
            // consecutive repeats are dropped, and a polygon's closing point
            let mut p: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
            for q in pts {
                if p.last() != Some(&q) {
                    p.push(q);
                }
            }
            if *kind == "polygon" && p.len() > 1 && p.first() == p.last() {
                p.pop();
            }
            if p.len() < need {
                return Err(err(
                    key,
                    format!(
                        "a {kind} needs at least {need} distinct points, got {}",
                        p.len()
                    ),
                ));
            }
            let shape = match *kind {
                "polygon" => ObstacleShape::Polygon { points: p },
                "segment" => ObstacleShape::Segment { a: p[0], b: p[1] },
                _ => ObstacleShape::Polyline { points: p },
            };
            (shape, [0.0, 0.0])
        }
    };
    let o = Obstacle {
        name,
        shape,
        velocity,
        route,
        behavior,
    };
    o.validate().map_err(|e| native(&t, e))?;
    Ok(o)
}

/// The keys of `[crowd]`.
pub const CROWD_KEYS: [&str; 7] = [
    "count",
    "area",
    "speed",
    "radius",
    "seed",
    "waypoints",
    "loop",
];

/// `[crowd]`: `count`, `area` and `speed` required, the rest [`Crowd::new`]'s defaults; checked
/// by [`Crowd::validate`] (whether the walkers find their places is checked across the tables,
/// once the start and the goal are known).
pub(super) fn crowd(mut t: Table) -> Res<Crowd> {
    let d = Crowd::new(1, [0.0, 0.0, 1.0, 1.0], [1.0, 1.0]);
    let named = |t: &Table, e: crate::Error| {
        let crate::Error::InvalidArgument { name, reason } = e;
        ScenarioError::new(t.key(&name), reason)
    };
    for k in ["count", "area", "speed"] {
        if !t.has(k) {
            return Err(err(t.key(k), "missing"));
        }
    }
    let count = t.integer("count", 0)?;
    Crowd::check_count(count).map_err(|e| named(&t, e))?;
    let area = numbers(
        t.required("area")?,
        &t.key("area"),
        "[xmin, ymin, xmax, ymax]",
    )?;
    let speed = numbers(t.required("speed")?, &t.key("speed"), "[lo, hi]")?;
    let radius = t.number("radius", d.radius)?;
    let seed = t.integer("seed", d.seed as i64)?;
    if seed < 0 {
        return Err(err(
            t.key("seed"),
            format!("must be in 0..2**63-1, got {seed}"),
        ));
    }
    let waypoints = t.integer("waypoints", d.waypoints as i64)?;
    Crowd::check_waypoints(waypoints).map_err(|e| named(&t, e))?;
    let looped = t.boolean("loop", d.looped)?;
    t.finish_with(&CROWD_KEYS, "")?;
    let c = Crowd {
        count: count as usize,
        area,
        speed,
        radius,
        seed: seed as u64,
        waypoints: waypoints as usize,
        looped,
    };
    c.validate().map_err(|e| named(&t, e))?;
    Ok(c)
}
