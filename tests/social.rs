//! Social walkers (`behavior = "social"`, `sim::social`): the social force model moves them
//! past each other, round a robot that stands in their way and along walls, never into a
//! static obstacle; the world's queries and the simulation see them where the model puts them.

mod common;
use common::worlds::*;
use common::*;
use fuzzyavoid::sim::social::{MAX_SPEED_FACTOR, REACHED};
use fuzzyavoid::sim::{Behavior, Obstacle, ObstacleShape, Outcome, Route, Simulation, World};
use fuzzyavoid::{Controller, Footprint, Params};

const DT: f64 = 0.1;

fn walker(name: &str, points: &[[f64; 2]], speed: f64, looped: bool) -> Obstacle {
    let route = Route::new(points.to_vec(), speed, looped).unwrap();
    Obstacle::social(name, 0.25, route).unwrap()
}

fn hypot(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The places of the walkers of `world` after each of `steps` steps of `DT`, with the robot
/// (`fp`) standing at `pose`.
fn walk(world: &mut World, fp: &Footprint, pose: [f64; 3], steps: usize) -> Vec<Vec<[f64; 2]>> {
    (0..steps)
        .map(|k| {
            world.step_walkers(k as f64 * DT, DT, fp, pose, [0.0; 3]);
            world.walkers().map(|(_, p)| p).collect()
        })
        .collect()
}

/// The robot far away, out of every walker's reach.
const AWAY: [f64; 3] = [100.0, 100.0, 0.0];

#[test]
fn two_walkers_head_on_in_a_corridor_pass_each_other_without_overlap() {
    // a corridor 2 m wide, one walker each way along its middle at 1 m/s
    let mut world = World::new(vec![
        segment("north wall", [-2.0, 1.0], [12.0, 1.0]),
        segment("south wall", [-2.0, -1.0], [12.0, -1.0]),
        walker("east", &[[0.0, 0.0], [10.0, 0.0]], 1.0, false),
        walker("west", &[[10.0, 0.0], [0.0, 0.0]], 1.0, false),
    ])
    .unwrap();
    let places = walk(&mut world, &disc(0.3), AWAY, 250);
    let mut closest = f64::INFINITY;
    let mut before = [[0.0, 0.0], [10.0, 0.0]];
    for p in &places {
        closest = closest.min(hypot(p[0], p[1]));
        for (k, q) in p.iter().enumerate() {
            // inside the corridor, and no faster than the cap
            assert!(q[1].abs() <= 1.0 - 0.25 + 1e-9, "{q:?}");
            assert!(hypot(*q, before[k]) <= MAX_SPEED_FACTOR * 1.0 * DT + 1e-9);
        }
        before = [p[0], p[1]];
    }
    assert!(
        closest >= 0.5,
        "the walkers overlapped: {closest:.3} m apart"
    );
    // they passed: each ends at its last waypoint
    let end = places.last().unwrap();
    assert!(hypot(end[0], [10.0, 0.0]) < 0.05, "{:?}", end[0]);
    assert!(hypot(end[1], [0.0, 0.0]) < 0.05, "{:?}", end[1]);
}

#[test]
fn a_walker_goes_round_a_robot_standing_in_its_way_and_reaches_its_waypoints() {
    // back and forth between (0, 0) and (6, 0); the robot stands at (3, 0), dead ahead
    let fp = arm_robot(45.0, 45.0);
    let pose = [3.0, 0.0, 0.0];
    let mut world =
        World::new(vec![walker("person", &[[0.0, 0.0], [6.0, 0.0]], 1.0, true)]).unwrap();
    let places = walk(&mut world, &fp, pose, 400);
    let (mut passed_far, mut back_home, mut closest) = (None, None, f64::INFINITY);
    for (k, p) in places.iter().enumerate() {
        let t = (k + 1) as f64 * DT;
        closest = closest.min(gap_to_robot(&fp, pose, p[0]));
        if hypot(p[0], [6.0, 0.0]) <= REACHED && passed_far.is_none() {
            passed_far = Some(t);
        }
        if passed_far.is_some() && hypot(p[0], [0.0, 0.0]) <= REACHED && back_home.is_none() {
            back_home = Some(t);
        }
    }
    assert!(closest > 0.0, "the walker touched the robot");
    let far = passed_far.expect("it never got past the robot to (6, 0)");
    let home = back_home.expect("it never came back to (0, 0)");
    // 6 m at 1 m/s with a detour: well under twice the straight time each way
    assert!(far < 12.0 && home - far < 12.0, "{far} s, {home} s");
    // and the simulation's own queries see the walker at its state
    let (i, p) = world.walkers().next().unwrap();
    assert_eq!(i, 0);
    let ray = world.cast([p[0], p[1] - 2.0], std::f64::consts::FRAC_PI_2, 10.0, 40.0);
    assert!((ray - 1.75).abs() < 1e-9, "{ray}");
}

/// The gap between a walker (r 0.25 m) at `p` and the footprint `fp` at `pose`.
fn gap_to_robot(fp: &Footprint, pose: [f64; 3], p: [f64; 2]) -> f64 {
    let (s, c) = pose[2].sin_cos();
    fp.circles()
        .iter()
        .map(|ci| {
            let q = [
                pose[0] + c * ci.center[0] - s * ci.center[1],
                pose[1] + s * ci.center[0] + c * ci.center[1],
            ];
            hypot(p, q) - ci.radius - 0.25
        })
        .fold(f64::INFINITY, f64::min)
}

/// Boxes, a triangle, an ell, posts and walls on a 10 m x 10 m floor.
fn clutter() -> Vec<Obstacle> {
    let circle = |name: &str, c: [f64; 2], r: f64| {
        obstacle(
            name,
            ObstacleShape::Circle {
                center: c,
                radius: r,
            },
        )
    };
    vec![
        room("room", 10.0),
        rect("box a", [2.0, 3.0], [2.0, 3.5]),
        rect("box b", [6.0, 8.0], [6.5, 7.0]),
        obstacle(
            "turned",
            ObstacleShape::Box {
                center: [7.0, 3.0],
                size: [1.5, 0.4],
                angle: 0.7,
            },
        ),
        obstacle(
            "triangle",
            ObstacleShape::Polygon {
                points: vec![[4.0, 5.0], [5.5, 5.0], [4.5, 6.5]],
            },
        ),
        obstacle(
            "ell",
            ObstacleShape::Polygon {
                points: vec![
                    [1.0, 6.0],
                    [3.0, 6.0],
                    [3.0, 6.5],
                    [1.5, 6.5],
                    [1.5, 8.5],
                    [1.0, 8.5],
                ],
            },
        ),
        circle("post 1", [5.0, 2.0], 0.3),
        circle("post 2", [8.5, 5.0], 0.4),
        segment("fence", [3.5, 8.0], [6.0, 9.0]),
    ]
}

#[test]
fn a_social_walker_is_never_inside_a_static_obstacle() {
    // six walkers crossing the clutter corner to corner and back, round and round
    let routes: [&[[f64; 2]]; 6] = [
        &[[0.5, 0.5], [9.5, 9.5]],
        &[[9.5, 0.5], [0.5, 9.5], [8.0, 1.0]],
        &[[0.5, 5.0], [9.5, 5.0]],
        &[[5.0, 0.5], [5.0, 9.5]],
        &[[2.5, 1.0], [2.5, 9.0], [8.0, 9.0]],
        &[[9.0, 8.0], [2.0, 7.5], [7.0, 1.5]],
    ];
    let mut obstacles = clutter();
    for (k, r) in routes.iter().enumerate() {
        obstacles.push(walker(&format!("walker {k}"), r, 1.2, true));
    }
    let statics = World::new(clutter()).unwrap();
    let mut world = World::new(obstacles).unwrap();
    let person = disc(0.25);
    // a robot (r 0.4 m) sweeps to and fro across the floor at 0.5 m/s, through the boxes too,
    // pushing walkers against them
    let fp = disc(0.4);
    let (mut walked, mut touching) = ([0.0f64; 6], [0usize; 6]);
    let mut last: Vec<[f64; 2]> = world.walkers().map(|(_, p)| p).collect();
    for step in 0..3000 {
        let t = step as f64 * DT;
        let phase = (0.05 * t).rem_euclid(2.0);
        let (x, vx) = if phase < 1.0 {
            (1.0 + 8.0 * phase, 0.4)
        } else {
            (9.0 - 8.0 * (phase - 1.0), -0.4)
        };
        world.step_walkers(t, DT, &fp, [x, 3.6, 0.0], [vx, 0.0, 0.0]);
        for (k, (_, q)) in world.walkers().enumerate() {
            let here = [q[0], q[1], 0.0];
            assert!(
                !statics.collides(&person, here, 0.0),
                "walker {k} at {q:?} at {t} s overlaps {:?}",
                statics.footprint_overlaps(&person, here, 0.0)
            );
            walked[k] += hypot(q, last[k]);
            last[k] = q;
            touching[k] += usize::from(statics.min_distance(&person, here, 0.0) < 0.05);
        }
    }
    // they walked (a walker has no path planning: one whose waypoint lies behind a long wall
    // stays at the wall, as the fence holds one here); the repulsion kept them off the walls
    for (k, m) in walked.iter().enumerate() {
        assert!(*m > 10.0, "walker {k} walked only {m:.1} m");
    }
    assert_eq!(touching, [0; 6], "within 5 cm of an obstacle");
}

#[test]
fn a_walker_pressed_against_a_wall_by_the_robot_is_not_pushed_through_it() {
    // walkers resting at their last waypoint, 0.35 m from a thin wall and from a box; the
    // robot (r 0.4 m) drives into each of them, on through the wall and into the box
    for wall in [
        segment("wall", [0.0, -5.0], [0.0, 5.0]),
        rect("box", [-2.0, 0.0], [-5.0, 5.0]),
    ] {
        let statics = World::new(vec![wall.clone()]).unwrap();
        let mut world = World::new(vec![
            wall,
            walker("p", &[[0.35, 1.0], [0.35, 0.0]], 1.0, false),
        ])
        .unwrap();
        let (person, fp) = (disc(0.25), disc(0.4));
        let mut closest = f64::INFINITY;
        for step in 0..100 {
            let t = step as f64 * DT;
            let x = 3.0 - 0.5 * t; // through x = 0 at t = 6 s
            world.step_walkers(t, DT, &fp, [x, 0.0, 0.0], [-0.5, 0.0, 0.0]);
            let (_, q) = world.walkers().next().unwrap();
            assert!(q[0] > 0.0, "pushed through the wall to {q:?} at {t} s");
            let gap = statics.min_distance(&person, [q[0], q[1], 0.0], 0.0);
            assert!(!statics.collides(&person, [q[0], q[1], 0.0], 0.0), "{q:?}");
            closest = closest.min(gap);
        }
        assert!(closest < 0.01, "never pressed against it: {closest}");
    }
}

#[test]
fn the_same_world_walks_the_same_way() {
    let make = || {
        let mut o = clutter();
        o.push(walker("a", &[[0.5, 0.5], [9.5, 9.5]], 1.0, true));
        o.push(walker("b", &[[9.5, 9.5], [0.5, 0.5]], 0.8, true));
        World::new(o).unwrap()
    };
    let (mut w1, mut w2) = (make(), make());
    let fp = disc(0.3);
    assert_eq!(
        walk(&mut w1, &fp, [5.0, 1.0, 0.0], 300),
        walk(&mut w2, &fp, [5.0, 1.0, 0.0], 300)
    );
}

#[test]
fn the_simulation_sees_social_walkers_where_the_model_puts_them() {
    // a person walking toward the robot's goal and back; the robot drives through
    let fp = disc(0.3);
    let run = || {
        let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
        let world =
            World::new(vec![walker("person", &[[6.0, 0.3], [0.0, 0.3]], 0.8, true)]).unwrap();
        let mut sim = Simulation::builder(fp.clone(), ctrl, [8.0, 0.0])
            .world(world)
            .start([0.0, 0.0, 0.0])
            .max_time(40.0)
            .build()
            .unwrap();
        sim.run()
    };
    let r = run();
    assert_eq!(r, run(), "the same scenario gives the same rows");
    assert_ne!(r.outcome, Outcome::Collided);
    let (name, track) = &r.walkers[0];
    assert_eq!(name, "person");
    assert_eq!(track.len(), r.trajectory.len());
    assert_eq!(track[0], [6.0, 0.3]);
    // the episode's clearance to it is the smallest gap between the robot and where the model
    // put it at each sample (to the spacing of the collision checks between samples)
    let closest = (r.trajectory.iter().zip(track))
        .map(|(s, p)| gap_to_robot(&fp, [s.x, s.y, s.yaw], *p))
        .fold(f64::INFINITY, f64::min);
    let clearance = r.clearance[0].1;
    assert!(
        closest >= clearance - 1e-9 && closest < clearance + 0.02,
        "{closest} {clearance}"
    );
    // and it walked
    assert!(hypot(*track.last().unwrap(), [6.0, 0.3]) > 0.5);
}

#[test]
fn a_social_walker_needs_a_route_and_a_clear_start() {
    let mut o = walker("p", &[[0.0, 0.0], [2.0, 0.0]], 1.0, false);
    assert_eq!(o.behavior, Behavior::Social);
    assert_eq!(o.center_at(1.0), None, "its place is the world's state");
    o.route = None;
    assert_eq!(o.validate().unwrap_err().argument(), "behavior");
    // starting inside a wall
    let e = World::new(vec![
        rect("wall", [-1.0, 1.0], [-1.0, 1.0]),
        walker("p", &[[0.0, 0.0], [2.0, 0.0]], 1.0, false),
    ])
    .unwrap_err();
    assert_eq!(e.argument(), "obstacles[1].waypoints");
    assert!(
        e.to_string().contains("clear of the static obstacles"),
        "{e}"
    );
    // a route walker is unchanged: its place is a function of time
    let route = Route::new(vec![[0.0, 0.0], [2.0, 0.0]], 1.0, false).unwrap();
    let w = Obstacle::walking("r", 0.25, route).unwrap();
    assert_eq!(w.behavior, Behavior::Route);
    let mut world = World::new(vec![w]).unwrap();
    assert!(!world.has_walkers());
    world.step_walkers(0.0, DT, &disc(0.3), AWAY, [0.0; 3]);
    assert!(close(world.cast([-1.0, 0.0], 0.0, 10.0, 1.0), 1.75, 1e-12));
}
