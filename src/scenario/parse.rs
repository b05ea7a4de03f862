//! The scenario parser: a TOML table to a checked [`Scenario`], table by table in the order of
//! `docs/scenario-format.md`, then the checks across tables (the parameters against the
//! footprint, the start and the goal against the obstacles).

use super::obstacles::{crowd, obstacles};
use super::table::{
    as_string, check, err, fmt_f, fmt_g, non_negative, pair, positive, type_name, Res, Table,
};
use super::{Planner, Robot, Scenario, ScenarioError};
use crate::controller::Controller;
use crate::footprint::{Arm, Circle, Side};
use crate::nav::{NavConfig, Navigator};
use crate::params::{Departures, Mode, Params};
use crate::safety::{GovernorConfig, MotionLimits, SafetyConfig};
use crate::sim::{EpisodeConfig, LidarConfig, World};
use std::f64::consts::TAU;
use toml::Value;

/// The top-level keys of a scenario file.
pub const TOP_KEYS: [&str; 13] = [
    "name",
    "description",
    "robot",
    "controller",
    "motion",
    "sensor",
    "safety",
    "navigation",
    "obstacles",
    "crowd",
    "start",
    "goal",
    "run",
];

/// The departure switches of `[controller.departures]`, in the order of [`Departures`].
pub const DEPARTURES: [&str; 12] = Departures::NAMES;

/// The whole file.
pub(super) fn scenario(d: &toml::Table, source: &str) -> Res<Scenario> {
    let mut top = Table::of(d, "");
    top.finish_with(&TOP_KEYS, "")?;
    let default_name = match source.strip_suffix(".toml") {
        Some(stem) => std::path::Path::new(stem)
            .file_name()
            .map_or(stem.to_string(), |n| n.to_string_lossy().into_owned()),
        None if source.is_empty() => "scenario".to_string(),
        None => source.to_string(),
    };
    let name = top.string("name", &default_name)?;
    let description = top
        .string("description", "")?
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let robot = robot(top.table("robot")?)?;
    let (params, departures, predict) = controller(top.table("controller")?)?;
    let motion = motion(top.table("motion")?)?;
    let sensor = sensor(top.table("sensor")?)?;
    let mut safety = safety(top.table("safety")?)?;
    safety.settings.limits = motion;
    safety.settings.safe_distance = params.safe_distance;
    let (planner, navigation) = navigation(top.table("navigation")?)?;
    if !top.has("obstacles") {
        return Err(err("obstacles", "missing"));
    }
    let items = top.array("obstacles")?;
    let obstacles = obstacles(items)?;
    let crowd = if top.has("crowd") {
        Some(crowd(top.table("crowd")?)?)
    } else {
        None
    };
    if !top.has("start") {
        return Err(err("start", "missing"));
    }
    let start = start(top.table("start")?)?;
    if !top.has("goal") {
        return Err(err("goal", "missing"));
    }
    let mut g = top.table("goal")?;
    let goal = g.point_req("position")?;
    let goal_tolerance = positive(&g.key("tolerance"), g.number("tolerance", 0.1)?)?;
    let waypoints = g.points("waypoints")?;
    g.finish()?;
    let d = EpisodeConfig::default();
    let mut r = top.table("run")?;
    let episode = EpisodeConfig {
        goal,
        goal_tolerance,
        max_time: positive(&r.key("max_time"), r.number("max_time", d.max_time)?)?,
        stuck_window: positive(
            &r.key("stuck_window"),
            r.number("stuck_window", d.stuck_window)?,
        )?,
        stuck_distance: non_negative(
            &r.key("stuck_distance"),
            r.number("stuck_distance", d.stuck_distance)?,
        )?,
    };
    r.finish()?;
    let s = Scenario {
        name,
        description,
        robot,
        params,
        departures,
        predict,
        motion,
        sensor,
        safety,
        planner,
        navigation,
        obstacles,
        crowd,
        start,
        episode,
        waypoints,
        source: source.to_string(),
    };
    check_native(&s)?;
    check_start_goal(&s)?;
    // the crowd finds its places among the obstacles, clear of the start and the goal
    s.crowd_walkers()?;
    Ok(s)
}

/// `[robot]`.
fn robot(mut t: Table) -> Res<Robot> {
    if t.has("circles") {
        for k in ["body_radius", "body_center", "arms"] {
            if t.has(k) {
                return Err(err(
                    t.key(k),
                    "give either circles or body_radius/body_center/arms, not both",
                ));
            }
        }
        let key = t.key("circles");
        let items = t.array("circles")?;
        if items.is_empty() {
            return Err(err(key, "needs at least one circle"));
        }
        let mut circles = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let mut c = Table::new(item, format!("{key}[{i}]"))?;
            let center = c.point("center", [0.0, 0.0])?;
            let radius = positive(&c.key("radius"), c.number_req("radius")?)?;
            c.finish()?;
            circles.push(Circle { center, radius });
        }
        t.finish()?;
        return Ok(Robot::Circles(circles));
    }
    let Robot::Arms {
        body_radius: r0,
        body_center: c0,
        arms: paper,
    } = Robot::default()
    else {
        unreachable!("the default robot has arms")
    };
    let body_radius = positive(&t.key("body_radius"), t.number("body_radius", r0)?)?;
    let body_center = t.point("body_center", c0)?;
    let arms = if t.has("arms") {
        let key = t.key("arms");
        t.array("arms")?
            .iter()
            .enumerate()
            .map(|(i, a)| arm(Table::new(a, format!("{key}[{i}]"))?))
            .collect::<Res<Vec<_>>>()?
    } else {
        paper
    };
    t.finish_with(&["body_radius", "body_center", "arms", "circles"], "")?;
    Ok(Robot::Arms {
        body_radius,
        body_center,
        arms,
    })
}

/// One entry of `robot.arms`.
fn arm(mut a: Table) -> Res<Arm> {
    let side = match a.required("side")? {
        Value::String(s) if s == "left" => Side::Left,
        Value::String(s) if s == "right" => Side::Right,
        _ => return Err(err(a.key("side"), "must be \"left\" or \"right\"")),
    };
    let paper = Robot::paper_arms()[usize::from(side == Side::Right)];
    let axis = a.point("axis", paper.axis)?;
    let length = non_negative(&a.key("length"), a.number("length", paper.length)?)?;
    let radius = positive(&a.key("radius"), a.number("radius", paper.radius)?)?;
    let angle = a.angle("angle", paper.angle)?;
    a.finish()?;
    Ok(Arm {
        side,
        axis,
        length,
        radius,
        angle,
    })
}

/// The departure switches a file sets: (name, on).
type Switches = Vec<(&'static str, bool)>;

/// `[controller]`, the departure switches it sets, and `predict`.
fn controller(mut t: Table) -> Res<(Params, Switches, bool)> {
    let d = Params::default();
    let eta = |t: &mut Table, k: &str, dv: f64| -> Res<f64> {
        let v = t.number(k, dv)?;
        check(&t.key(k), v, (0.0..1.0).contains(&v), "in [0, 1)", false)
    };
    let safe_distance = non_negative(
        &t.key("safe_distance"),
        t.number("safe_distance", d.safe_distance)?,
    )?;
    let t_threshold = positive(
        &t.key("t_threshold"),
        t.number("t_threshold", d.t_threshold)?,
    )?;
    let r_threshold = positive(
        &t.key("r_threshold"),
        t.number("r_threshold", d.r_threshold)?,
    )?;
    let t_eta = eta(&mut t, "t_eta", d.t_eta)?;
    let r_eta = eta(&mut t, "r_eta", d.r_eta)?;
    let v_max = positive(&t.key("v_max"), t.number("v_max", d.v_max)?)?;
    let w = t.angle("omega_max", d.omega_max)?;
    let omega_max = check(&t.angle_key("omega_max"), w, w > 0.0, "> 0", true)?;
    let rotation = t.boolean("rotation", d.rotation)?;
    let n = t.integer("directions", d.directions as i64)?;
    if n < 8 || n % 4 != 0 {
        return Err(err(
            t.key("directions"),
            format!("must be a multiple of 4 and >= 8, got {n}"),
        ));
    }
    let mode_s = t.string("mode", d.mode.as_str())?;
    let mode = match mode_s.as_str() {
        "default" => Mode::Default,
        "paper" => Mode::Paper,
        other => {
            return Err(err(
                t.key("mode"),
                format!("must be \"default\" or \"paper\", got \"{other}\""),
            ))
        }
    };
    let mut departures = Vec::new();
    if t.has("departures") {
        let mut dt = t.table("departures")?;
        for k in DEPARTURES {
            if dt.has(k) {
                departures.push((k, dt.boolean(k, true)?));
            }
        }
        dt.finish_with(&DEPARTURES, "")?;
        // a departure switched on in a file that asks for the paper mode would be ignored
        // there (every departure is off in it): say so instead of running something else
        if let Some((k, _)) = departures.iter().find(|(_, on)| *on) {
            if mode == Mode::Paper {
                return Err(err(
                    format!("{}.{k}", t.key("departures")),
                    "has no effect in mode = \"paper\" (every departure is off there); remove \
                     it, or use mode = \"default\"",
                ));
            }
        }
    }
    let predict = t.boolean("predict", mode == Mode::Default)?;
    t.finish()?;
    let mut dep = Departures::DEFAULT;
    for &(k, on) in &departures {
        if let Some(slot) = dep.switch_mut(k) {
            *slot = on;
        }
    }
    let params = Params {
        safe_distance,
        t_threshold,
        r_threshold,
        t_eta,
        r_eta,
        v_max,
        omega_max,
        rotation,
        directions: usize::try_from(n).unwrap_or(usize::MAX),
        mode,
        departures: dep,
        ..d
    };
    Ok((params, departures, predict))
}

/// `[motion]`.
fn motion(mut t: Table) -> Res<MotionLimits> {
    let d = MotionLimits::DEFAULT;
    let a_max = positive(&t.key("a_max"), t.number("a_max", d.a_max)?)?;
    let al = t.angle("alpha_max", d.alpha_max)?;
    let alpha_max = check(&t.angle_key("alpha_max"), al, al > 0.0, "> 0", true)?;
    let dt = positive(&t.key("dt"), t.number("dt", d.dt)?)?;
    t.finish()?;
    Ok(MotionLimits {
        a_max,
        alpha_max,
        dt,
    })
}

/// `[sensor]`.
fn sensor(mut t: Table) -> Res<LidarConfig> {
    let d = LidarConfig::default();
    let beams = t.integer("beams", d.beams as i64)?;
    if beams < 1 {
        return Err(err(t.key("beams"), format!("must be >= 1, got {beams}")));
    }
    let f = t.angle("fov", d.fov)?;
    let fov = check(
        &t.angle_key("fov"),
        f,
        f > 0.0 && f <= TAU + 1e-12,
        "in (0, 360] degrees",
        true,
    )?;
    let range_max = positive(&t.key("range_max"), t.number("range_max", d.range_max)?)?;
    let noise_std = non_negative(&t.key("noise_std"), t.number("noise_std", d.noise_std)?)?;
    let seed = t.integer("seed", d.seed as i64)?;
    if seed < 0 {
        return Err(err(
            t.key("seed"),
            format!("must be in 0..2**63-1, got {seed}"),
        ));
    }
    let p = t.number("dropout", d.dropout)?;
    let dropout = check(
        &t.key("dropout"),
        p,
        (0.0..1.0).contains(&p),
        "in [0, 1)",
        false,
    )?;
    let blackout = match t.raw("blackout") {
        None => None,
        Some(v) => {
            let [a, b] = pair(v, &t.key("blackout"))?;
            if !(0.0 <= a && a <= b) {
                return Err(err(
                    t.key("blackout"),
                    format!(
                        "must be [t_start, t_end] with 0 <= t_start <= t_end, got [{}, {}]",
                        fmt_f(a),
                        fmt_f(b)
                    ),
                ));
            }
            Some([a, b])
        }
    };
    t.finish()?;
    Ok(LidarConfig {
        beams: usize::try_from(beams).unwrap_or(usize::MAX),
        fov,
        range_max,
        noise_std,
        seed: seed as u64,
        dropout,
        blackout,
    })
}

/// `[safety]` (its limits and `d_s` are set from `[motion]` and `[controller]` after).
fn safety(mut t: Table) -> Res<SafetyConfig> {
    let d = SafetyConfig::default();
    let g = GovernorConfig::DEFAULT;
    let governor = t.boolean("governor", d.governor)?;
    let window = t.boolean("window", d.window)?;
    let braking = t.boolean("braking", d.braking)?;
    let margin = non_negative(&t.key("margin"), t.number("margin", g.margin)?)?;
    let latency = non_negative(&t.key("latency"), t.number("latency", g.latency)?)?;
    let sectors = t.integer("sectors", g.sectors as i64)?;
    if !(4..=3600).contains(&sectors) {
        return Err(err(
            t.key("sectors"),
            format!("must be in 4..3600, got {sectors}"),
        ));
    }
    let blind_time = positive(&t.key("blind_time"), t.number("blind_time", g.blind_time)?)?;
    let h = t.angle("blind_half_angle", g.blind_half_angle)?;
    let blind_half_angle = check(
        &t.angle_key("blind_half_angle"),
        h,
        h > 0.0 && h <= std::f64::consts::PI,
        "in (0, 180] degrees",
        true,
    )?;
    t.finish()?;
    Ok(SafetyConfig {
        governor,
        window,
        braking,
        settings: GovernorConfig {
            margin,
            latency,
            sectors: sectors as usize,
            blind_time,
            blind_half_angle,
            ..g
        },
    })
}

/// `[navigation]`.
fn navigation(mut t: Table) -> Res<(Option<Planner>, NavConfig)> {
    let d = NavConfig::DEFAULT;
    let planner = match t.raw("planner") {
        None => None,
        Some(v) => match as_string(v, &t.key("planner"))?.as_str() {
            "none" => Some(Planner::None),
            "grid" => Some(Planner::Grid),
            other => {
                return Err(err(
                    t.key("planner"),
                    format!("must be \"none\" or \"grid\", got \"{other}\""),
                ))
            }
        },
    };
    let r = t.number("resolution", d.resolution)?;
    let resolution = check(&t.key("resolution"), r, r >= 1e-4, ">= 0.0001", false)?;
    let size = positive(&t.key("size"), t.number("size", d.size)?)?;
    let replan_period = positive(
        &t.key("replan_period"),
        t.number("replan_period", d.replan_period)?,
    )?;
    let lookahead = positive(&t.key("lookahead"), t.number("lookahead", d.lookahead)?)?;
    let inflation = match t.raw("inflation") {
        None => None,
        Some(_) => Some(non_negative(
            &t.key("inflation"),
            t.number("inflation", 0.0)?,
        )?),
    };
    let recovery = t.boolean("recovery", d.recovery)?;
    let q = t.number("squeeze", d.squeeze)?;
    let squeeze = check(
        &t.key("squeeze"),
        q,
        (0.5..=1.0).contains(&q),
        "within [0.5, 1]",
        false,
    )?;
    if size / resolution > 4096.0 {
        return Err(err(
            t.key("size"),
            format!(
                "size / resolution must be at most 4096 cells, got {}",
                fmt_g(size / resolution)
            ),
        ));
    }
    t.finish()?;
    Ok((
        planner,
        NavConfig {
            resolution,
            size,
            replan_period,
            lookahead,
            inflation,
            recovery,
            squeeze,
        },
    ))
}

/// `[start]`: `pose = [x, y, yaw_deg]`, or `position` with `yaw_deg` / `yaw`.
fn start(mut t: Table) -> Res<[f64; 3]> {
    const KEYS: [&str; 4] = ["pose", "position", "yaw", "yaw_deg"];
    if t.has("pose") {
        for k in ["position", "yaw", "yaw_deg"] {
            if t.has(k) {
                return Err(err(
                    t.key(k),
                    "give pose = [x, y, yaw_deg] or position (+ yaw_deg), not both",
                ));
            }
        }
        let key = t.key("pose");
        let v = t.required("pose")?;
        let a = match v {
            Value::Array(a) if a.len() == 3 => a,
            Value::Array(a) => {
                return Err(err(
                    key,
                    format!(
                        "expected an array [x, y, yaw_deg] of 3 numbers, got {} elements",
                        a.len()
                    ),
                ))
            }
            other => {
                return Err(err(
                    key,
                    format!(
                        "expected an array [x, y, yaw_deg] of 3 numbers, got {}",
                        type_name(other)
                    ),
                ))
            }
        };
        let mut xyz = [0.0; 3];
        for (j, x) in xyz.iter_mut().enumerate() {
            *x = super::table::number(&a[j], &format!("{key}[{j}]"))?;
        }
        t.finish_with(&KEYS, "")?;
        return Ok([xyz[0], xyz[1], xyz[2].to_radians()]);
    }
    if !t.has("position") {
        return Err(err(
            t.key("pose"),
            "missing (give pose = [x, y, yaw_deg] or position)",
        ));
    }
    let [x, y] = t.point_req("position")?;
    let yaw = t.angle("yaw", 0.0)?;
    t.finish_with(&KEYS, "")?;
    Ok([x, y, yaw])
}

/// What only the crate's own types know: the parameters against the footprint (e.g.
/// `t_threshold` against its reach), the safety settings, the navigation window.
fn check_native(s: &Scenario) -> Res<()> {
    let fp = s.footprint()?;
    Controller::new(fp.clone(), s.params).map_err(|e| ScenarioError::native(e, "controller"))?;
    s.sensor
        .validate()
        .map_err(|e| ScenarioError::native(e, "sensor"))?;
    s.safety
        .settings
        .validate()
        .map_err(|e| ScenarioError::native(e, "safety"))?;
    // the navigator of either mode, when it may run (a file that names no planner gets the
    // grid in the default mode, also under a mode given at run time)
    if s.planner != Some(Planner::None) {
        Navigator::new(&fp, s.params.safe_distance, s.navigation)
            .map_err(|e| ScenarioError::native(e, "navigation"))?;
    }
    Ok(())
}

/// The start footprint must not overlap an obstacle; the goal and the waypoints must not lie
/// inside one (or on a wall). (The crowd's walkers keep clear of them by construction.)
fn check_start_goal(s: &Scenario) -> Res<()> {
    let world = World::new(s.obstacles.clone()).map_err(ScenarioError::world)?;
    let fp = s.footprint()?;
    let [x, y, yaw] = s.start;
    let (si, c) = yaw.sin_cos();
    for (i, o) in s.obstacles.iter().enumerate() {
        for ci in fp.circles() {
            let w = [
                x + c * ci.center[0] - si * ci.center[1],
                y + si * ci.center[0] + c * ci.center[1],
            ];
            let gap = world.point_distance(i, w, 0.0) - ci.radius;
            if gap < 0.0 {
                return Err(err(
                    "start",
                    format!(
                        "footprint overlaps obstacle '{}' (by {:.3} m at ({:.2}, {:.2}))",
                        o.name, -gap, w[0], w[1]
                    ),
                ));
            }
        }
    }
    for (i, o) in s.obstacles.iter().enumerate() {
        if world.point_distance(i, s.episode.goal, 0.0) <= 1e-9 {
            return Err(err("goal", format!("inside obstacle '{}'", o.name)));
        }
        for (j, w) in s.waypoints.iter().enumerate() {
            if world.point_distance(i, *w, 0.0) <= 1e-9 {
                return Err(err(
                    format!("goal.waypoints[{j}]"),
                    format!("inside obstacle '{}'", o.name),
                ));
            }
        }
    }
    Ok(())
}
