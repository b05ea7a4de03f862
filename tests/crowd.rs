//! Crowds (`sim::Crowd`, `[crowd]`): social walkers at random start points, clear of the
//! obstacles, of each other, of the robot's start and of the goal; the same for a seed, other
//! for another; and the crowds that cannot be made.

mod common;
use common::worlds::*;
use common::*;
use fuzzyavoid::sim::social::REACHED;
use fuzzyavoid::sim::{Behavior, Crowd, Obstacle, ObstacleShape, World, KEEP_CLEAR};

fn furnished_room() -> Vec<Obstacle> {
    vec![
        room("walls", 10.0),
        rect("table", [4.0, 6.0], [4.0, 5.0]),
        // an obstacle named as a crowd walker would be
        obstacle(
            "crowd 2",
            ObstacleShape::Circle {
                center: [8.0, 2.0],
                radius: 0.3,
            },
        ),
    ]
}

const START: [f64; 3] = [1.0, 1.0, 0.0];
const GOAL: [f64; 2] = [9.0, 9.0];

fn crowd(count: usize, seed: u64) -> Crowd {
    Crowd {
        seed,
        ..Crowd::new(count, [0.0, 0.0, 10.0, 10.0], [0.5, 1.2])
    }
}

fn starts(walkers: &[Obstacle]) -> Vec<[f64; 2]> {
    walkers
        .iter()
        .map(|o| match o.shape {
            ObstacleShape::Circle { center, .. } => center,
            _ => panic!("a walker is a circle"),
        })
        .collect()
}

#[test]
fn a_crowd_is_placed_clear_of_everything_and_walks_its_own_waypoints() {
    let fp = arm_robot(45.0, 45.0);
    let walkers = crowd(12, 3)
        .spawn(&furnished_room(), &fp, START, GOAL)
        .unwrap();
    assert_eq!(walkers.len(), 12);
    let statics = World::new(furnished_room()).unwrap();
    let person = disc(0.25);
    let names: Vec<&str> = walkers.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names[..3],
        ["crowd 1", "crowd 3", "crowd 4"],
        "past the names taken"
    );
    let at = starts(&walkers);
    for (k, o) in walkers.iter().enumerate() {
        assert_eq!(o.behavior, Behavior::Social);
        let route = o.route.as_ref().unwrap();
        assert!(route.looped());
        assert_eq!(route.waypoints().len(), 4);
        assert_eq!(
            route.waypoints()[0],
            at[k],
            "it starts at its first waypoint"
        );
        assert!((0.5..=1.2).contains(&route.speed()), "{}", route.speed());
        for (j, w) in route.waypoints().iter().enumerate() {
            assert!((0.0..=10.0).contains(&w[0]) && (0.0..=10.0).contains(&w[1]));
            assert!(
                !statics.collides(&person, [w[0], w[1], 0.0], 0.0),
                "{k}: {w:?}"
            );
            if j > 0 {
                let prev = route.waypoints()[j - 1];
                assert!((w[0] - prev[0]).hypot(w[1] - prev[1]) > 2.0 * REACHED);
            }
        }
        for q in &at[k + 1..] {
            assert!(
                (at[k][0] - q[0]).hypot(at[k][1] - q[1]) >= 0.5,
                "overlapping starts"
            );
        }
        // a metre from the robot's start footprint (facing +x) and from the goal
        let p = at[k];
        for c in fp.circles() {
            let q = [START[0] + c.center[0], START[1] + c.center[1]];
            assert!((p[0] - q[0]).hypot(p[1] - q[1]) - c.radius - 0.25 >= KEEP_CLEAR);
        }
        assert!((p[0] - GOAL[0]).hypot(p[1] - GOAL[1]) - 0.25 >= KEEP_CLEAR);
    }
    // the world takes them, and they walk
    let mut all = furnished_room();
    all.extend(walkers);
    let mut world = World::new(all).unwrap();
    let before: Vec<[f64; 2]> = world.walkers().map(|(_, p)| p).collect();
    for k in 0..50 {
        world.step_walkers(k as f64 * 0.1, 0.1, &fp, START, [0.0; 3]);
    }
    let moved = world
        .walkers()
        .zip(&before)
        .filter(|((_, p), q)| (p[0] - q[0]).hypot(p[1] - q[1]) > 1.0)
        .count();
    assert!(moved >= 10, "{moved} of 12 walked a metre in 5 s");
}

#[test]
fn a_crowd_is_the_same_for_a_seed_and_another_for_another() {
    let fp = disc(0.3);
    let a = crowd(8, 7)
        .spawn(&furnished_room(), &fp, START, GOAL)
        .unwrap();
    let b = crowd(8, 7)
        .spawn(&furnished_room(), &fp, START, GOAL)
        .unwrap();
    let c = crowd(8, 8)
        .spawn(&furnished_room(), &fp, START, GOAL)
        .unwrap();
    assert_eq!(a, b);
    assert_ne!(starts(&a), starts(&c));
    let route = |w: &[Obstacle]| w[0].route.clone().unwrap();
    assert_ne!(route(&a).waypoints(), route(&c).waypoints());
    // with the defaults: radius 0.25 m, 4 waypoints, round again, seed 0
    let d = Crowd::new(3, [0.0, 0.0, 10.0, 10.0], [1.0, 1.0]);
    assert_eq!(
        (d.radius, d.waypoints, d.looped, d.seed),
        (0.25, 4, true, 0)
    );
}

#[test]
fn crowds_that_cannot_be_made_are_named() {
    let fp = disc(0.3);
    let area = [0.0, 0.0, 10.0, 10.0];
    let err = |c: Crowd| {
        c.spawn(&furnished_room(), &fp, START, GOAL)
            .unwrap_err()
            .to_string()
    };
    let with = |f: fn(&mut Crowd)| {
        let mut c = Crowd::new(5, area, [0.5, 1.2]);
        f(&mut c);
        err(c)
    };
    assert_eq!(with(|c| c.count = 0), "count: must be in 1..10000, got 0");
    assert_eq!(
        Crowd::check_count(-3).unwrap_err().to_string(),
        "count: must be in 1..10000, got -3"
    );
    assert!(with(|c| c.area = [0.0, 0.0, -1.0, 5.0])
        .starts_with("area: must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax"));
    assert!(with(|c| c.area = [0.0, 3.0, 5.0, 3.0]).starts_with("area: "));
    assert_eq!(
        with(|c| c.speed = [-0.5, 1.0]),
        "speed: must be [lo, hi] with 0 < lo <= hi, got [-0.5, 1]"
    );
    assert_eq!(
        with(|c| c.speed = [1.0, 0.5]),
        "speed: must be [lo, hi] with 0 < lo <= hi, got [1, 0.5]"
    );
    assert!(with(|c| c.speed = [0.0, 1.0]).starts_with("speed: "));
    assert_eq!(
        with(|c| c.radius = 0.0),
        "radius: must be finite and > 0, got 0"
    );
    assert_eq!(
        with(|c| c.waypoints = 1),
        "waypoints: must be >= 2 (a route has at least 2 points), got 1"
    );
    // more than the area holds: 40 * pi * 0.5^2 = 31.4 m^2 > half of 50 m^2
    let full = err(Crowd::new(40, [0.0, 0.0, 10.0, 5.0], [1.0, 1.0]));
    assert!(
        full.starts_with("count: 40 walkers of radius 0.25 m need 31.4 m^2"),
        "{full}"
    );
    // room enough by area, but all of it within a metre of the goal
    let mut near = Crowd::new(1, [8.5, 8.5, 9.5, 9.5], [1.0, 1.0]);
    near.radius = 0.1;
    let near = err(near);
    assert!(
        near.starts_with("count: found no start point for walker 1 of 1 in 1000 draws"),
        "{near}"
    );
    // a start, but no second waypoint more than 0.6 m from it
    let mut tiny = Crowd::new(1, [2.0, 7.0, 2.4, 7.4], [1.0, 1.0]);
    tiny.radius = 0.05;
    let e = err(tiny);
    assert!(
        e.starts_with("waypoints: found no place for waypoint 1 of walker 1"),
        "{e}"
    );
}

// ---------------------------------------------------------------- the scenario's [crowd]

use fuzzyavoid::scenario::Scenario;

/// A 10 m x 10 m room, the robot from (1, 1) to (9, 9), and `extra`.
fn scenario(extra: &str) -> Result<Scenario, String> {
    let text = format!(
        r#"
        obstacles = [
          {{ name = "walls", kind = "polyline",
             points = [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]] }},
        ]
        [robot]
        circles = [{{ radius = 0.3 }}]
        [start]
        pose = [1.0, 1.0, 45.0]
        [goal]
        position = [9.0, 9.0]
        [run]
        max_time = 20.0
        {extra}
        "#
    );
    Scenario::from_toml(&text).map_err(|e| e.to_string())
}

#[test]
fn a_scenario_crowd_spawns_the_same_walkers_and_runs_the_same_way() {
    let crowd = "[crowd]\ncount = 5\narea = [0.5, 0.5, 9.5, 9.5]\nspeed = [0.5, 1.2]\n";
    let s = scenario(crowd).unwrap();
    let c = s.crowd.clone().unwrap();
    assert_eq!(
        c,
        Crowd::new(5, [0.5, 0.5, 9.5, 9.5], [0.5, 1.2]),
        "the defaults are the crate's"
    );
    let walkers = s.crowd_walkers().unwrap();
    assert_eq!(walkers.len(), 5);
    assert_eq!(
        s.obstacles.len(),
        1,
        "the walkers are not obstacles of the file"
    );
    let world = s.world().unwrap();
    assert_eq!((world.len(), world.walkers().count()), (6, 5));
    let (a, b) = (
        s.simulation(None).unwrap().run(),
        s.simulation(None).unwrap().run(),
    );
    assert_eq!(a, b, "same scenario, same rows");
    assert_eq!(a.walkers.len(), 5);
    assert_eq!(a.walkers[0].1.len(), a.trajectory.len());
    let other = scenario(&format!("{crowd}seed = 1\n")).unwrap();
    assert_ne!(other.crowd_walkers().unwrap(), walkers);
    assert_ne!(other.simulation(None).unwrap().run().walkers, a.walkers);
    // every key
    let all = scenario(
        "[crowd]\ncount = 3\narea = [2, 2, 8, 8]\nspeed = [1, 1]\nradius = 0.3\nseed = 9\n\
         waypoints = 2\nloop = false\n",
    )
    .unwrap();
    let w = all.crowd_walkers().unwrap();
    let r = w[0].route.as_ref().unwrap();
    assert_eq!(
        (r.waypoints().len(), r.looped(), r.speed()),
        (2, false, 1.0)
    );
}

#[test]
fn bad_crowds_and_social_walkers_are_named_in_one_line() {
    let base = "[crowd]\narea = [0.5, 0.5, 9.5, 9.5]\nspeed = [0.5, 1.2]\n";
    let cases: &[(&str, &str)] = &[
        (
            "[crowd]\narea = [0, 0, 9, 9]\nspeed = [1, 1]\n",
            "crowd.count: missing",
        ),
        (
            "[crowd]\ncount = 2\nspeed = [1, 1]\n",
            "crowd.area: missing",
        ),
        (
            "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\n",
            "crowd.speed: missing",
        ),
        ("count = 0\n", "crowd.count: must be in 1..10000, got 0"),
        ("count = -2\n", "crowd.count: must be in 1..10000, got -2"),
        ("count = 1.5\n", "crowd.count: expected an integer, got 1.5"),
        (
            "count = 500\n",
            "crowd.count: 500 walkers of radius 0.25 m need 392.7 m^2",
        ),
        (
            "count = 2\nradius = 0.0\n",
            "crowd.radius: must be finite and > 0, got 0",
        ),
        (
            "count = 2\nradius = -0.1\n",
            "crowd.radius: must be finite and > 0, got -0.1",
        ),
        (
            "count = 2\nseed = -1\n",
            "crowd.seed: must be in 0..2**63-1, got -1",
        ),
        (
            "count = 2\nwaypoints = 1\n",
            "crowd.waypoints: must be >= 2 (a route has at least 2 points), got 1",
        ),
        (
            "count = 2\nloop = 1\n",
            "crowd.loop: expected true or false, got integer",
        ),
        (
            "count = 2\nsize = 1\n",
            "crowd.size: unknown key; allowed keys: area, count, loop, radius, seed, speed, \
             waypoints",
        ),
    ];
    let crowds: &[(&str, &str)] = &[
        (
            "[crowd]\ncount = 2\narea = [5, 5, 1, 9]\nspeed = [1, 1]\n",
            "crowd.area: must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, \
             got [5, 5, 1, 9]",
        ),
        (
            "[crowd]\ncount = 2\narea = [0, 0, 9]\nspeed = [1, 1]\n",
            "crowd.area: expected an array [xmin, ymin, xmax, ymax] of 4 numbers, got 3 elements",
        ),
        (
            "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [-0.5, 1]\n",
            "crowd.speed: must be [lo, hi] with 0 < lo <= hi, got [-0.5, 1]",
        ),
        (
            "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = [1.2, 0.5]\n",
            "crowd.speed: must be [lo, hi] with 0 < lo <= hi, got [1.2, 0.5]",
        ),
        (
            "[crowd]\ncount = 2\narea = [0, 0, 9, 9]\nspeed = 1\n",
            "crowd.speed: expected an array [lo, hi] of 2 numbers, got integer",
        ),
        (
            "[crowd]\ncount = 1\narea = [8.6, 8.6, 9.4, 9.4]\nspeed = [1, 1]\nradius = 0.1\n",
            "crowd.count: found no start point for walker 1 of 1 in 1000 draws",
        ),
    ];
    // one more obstacle of the room, as inline keys
    let walkers: &[(&str, &str)] = &[
        (
            r#"kind = "circle", radius = 0.25, waypoints = [[3, 3], [5, 5]], speed = 1, behavior = "crowd""#,
            "obstacles[1].behavior: must be \"route\" or \"social\", got \"crowd\"",
        ),
        (
            r#"kind = "circle", center = [3, 3], radius = 0.25, behavior = "social""#,
            "obstacles[1].behavior: only with waypoints",
        ),
        (
            r#"kind = "circle", radius = 0.25, waypoints = [[3, 3], [5, 5]], speed = -1, behavior = "social""#,
            "obstacles[1].speed: must be finite and > 0, got -1",
        ),
        (
            r#"kind = "circle", radius = 0.25, waypoints = [[3, 3]], speed = 1, behavior = "social""#,
            "obstacles[1].waypoints: needs at least 2 points, got 1",
        ),
        (
            r#"kind = "circle", radius = 0.25, waypoints = [[0.1, 5], [5, 5]], speed = 1, behavior = "social""#,
            "obstacles[1].waypoints: a social walker must start clear of the static obstacles: \
             its first waypoint is within its radius of obstacle 0 (\"walls\")",
        ),
    ];
    for (extra, want) in cases {
        let text = if extra.starts_with('[') {
            extra.to_string()
        } else {
            format!("{base}{extra}")
        };
        let got = scenario(&text).unwrap_err();
        assert!(got.starts_with(want), "{text:?}: got {got:?}");
        assert!(!got.contains('\n'));
    }
    for (text, want) in crowds {
        let got = scenario(text).unwrap_err();
        assert!(got.starts_with(want), "{text:?}: got {got:?}");
    }
    for (keys, want) in walkers {
        let got = obstacle_error(keys);
        assert!(got.starts_with(want), "{keys:?}: got {got:?}");
    }
}

/// The error of the room scenario with one more obstacle, given as inline keys.
fn obstacle_error(keys: &str) -> String {
    let text = format!(
        r#"
        obstacles = [
          {{ name = "walls", kind = "polyline",
             points = [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]] }},
          {{ {keys} }},
        ]
        [start]
        pose = [1.0, 1.0, 45.0]
        [goal]
        position = [9.0, 9.0]
        "#
    );
    Scenario::from_toml(&text).unwrap_err().to_string()
}
