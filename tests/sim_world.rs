//! The simulated world and lidar (`docs/ALGORITHM.md`, "Simulator"): ray casting against every
//! shape, noise, collision and clearance, and the validation of obstacles.

mod common;
use common::worlds::*;
use common::*;
use fuzzyavoid::sim::{Behavior, Lidar, LidarConfig, Obstacle, ObstacleShape, World};
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn cast_circle_analytic() {
    let w = World::new(vec![obstacle(
        "c",
        ObstacleShape::Circle {
            center: [3.0, 0.0],
            radius: 1.0,
        },
    )])
    .unwrap();
    assert!(close(w.cast([0.0, 0.0], 0.0, 10.0, 0.0), 2.0, 1e-12));
    // tangent-ish ray: sin(a) = 0.5/3 -> hits at distance along - sqrt(r^2 - off^2)
    let a: f64 = 0.1;
    let off = 3.0 * a.sin();
    let expect = 3.0 * a.cos() - (1.0 - off * off).sqrt();
    assert!(close(w.cast([0.0, 0.0], a, 10.0, 0.0), expect, 1e-12));
    assert_eq!(w.cast([0.0, 0.0], PI, 10.0, 0.0), INF);
    assert_eq!(w.cast([0.0, 0.0], 0.0, 1.5, 0.0), INF, "beyond max_range");
    assert_eq!(w.cast([3.2, 0.1], 1.0, 10.0, 0.0), 0.0, "from inside");
    // above the circle: misses
    assert_eq!(w.cast([0.0, 1.01], 0.0, 10.0, 0.0), INF);
}

#[test]
fn cast_box_analytic() {
    // 2 x 1 box at (3, 0) turned by 90 degrees: spans x 2.5..3.5, y -1..1
    let w = World::new(vec![obstacle(
        "b",
        ObstacleShape::Box {
            center: [3.0, 0.0],
            size: [2.0, 1.0],
            angle: FRAC_PI_2,
        },
    )])
    .unwrap();
    assert!(close(w.cast([0.0, 0.0], 0.0, 10.0, 0.0), 2.5, 1e-12));
    assert!(close(w.cast([3.0, 3.0], -FRAC_PI_2, 10.0, 0.0), 2.0, 1e-12));
    let a = 0.3f64;
    assert!(close(
        w.cast([0.0, 0.0], a, 10.0, 0.0),
        2.5 / a.cos(),
        1e-12
    ));
    assert_eq!(w.cast([0.0, 0.0], 0.5, 10.0, 0.0), INF); // tan(0.5) * 2.5 > 1 and > 1 at x 3.5
    assert_eq!(w.cast([3.0, 0.0], 2.0, 10.0, 0.0), 0.0, "from inside");
    // 45 degree box corner straight ahead
    let d = World::new(vec![obstacle(
        "diamond",
        ObstacleShape::Box {
            center: [2.0, 0.0],
            size: [1.0, 1.0],
            angle: PI / 4.0,
        },
    )])
    .unwrap();
    assert!(close(
        d.cast([0.0, 0.0], 0.0, 10.0, 0.0),
        2.0 - 0.5 * 2f64.sqrt(),
        1e-12
    ));
}

#[test]
fn cast_polygons_analytic() {
    // convex triangle with its left edge on x = 1
    let tri = World::new(vec![obstacle(
        "t",
        ObstacleShape::Polygon {
            points: vec![[1.0, -1.0], [2.0, 0.0], [1.0, 1.0]],
        },
    )])
    .unwrap();
    assert!(close(tri.cast([0.0, 0.0], 0.0, 10.0, 0.0), 1.0, 1e-12));
    assert!(close(tri.cast([3.0, 0.0], PI, 10.0, 0.0), 1.0, 1e-12));
    assert_eq!(tri.cast([1.2, 0.0], 0.4, 10.0, 0.0), 0.0, "from inside");
    // non-convex U (opening to +x): a ray into the notch hits the notch's back wall
    let u = World::new(vec![obstacle(
        "u",
        ObstacleShape::Polygon {
            points: vec![
                [1.0, -1.0],
                [3.0, -1.0],
                [3.0, -0.5],
                [2.0, -0.5],
                [2.0, 0.5],
                [3.0, 0.5],
                [3.0, 1.0],
                [1.0, 1.0],
            ],
        },
    )])
    .unwrap();
    assert!(close(u.cast([5.0, 0.0], PI, 10.0, 0.0), 3.0, 1e-12));
    assert!(close(u.cast([5.0, 0.75], PI, 10.0, 0.0), 2.0, 1e-12));
    assert!(close(u.cast([0.0, 0.0], 0.0, 10.0, 0.0), 1.0, 1e-12));
    assert_eq!(
        u.cast([2.5, 0.0], PI, 10.0, 0.0),
        0.5,
        "in the notch, outside"
    );
    assert_eq!(u.cast([1.5, 0.0], 0.0, 10.0, 0.0), 0.0, "inside the solid");
}

#[test]
fn cast_walls_analytic() {
    let w = World::new(vec![
        segment("s", [2.0, -1.0], [2.0, 1.0]),
        obstacle(
            "p",
            ObstacleShape::Polyline {
                points: vec![[-1.0, 1.0], [-2.0, 0.0], [-1.0, -1.0]],
            },
        ),
    ])
    .unwrap();
    assert!(close(w.cast([0.0, 0.0], 0.0, 10.0, 0.0), 2.0, 1e-12));
    assert!(close(w.cast([0.0, 0.0], PI, 10.0, 0.0), 2.0, 1e-12));
    assert!(close(
        w.cast([0.0, 0.0], 0.75 * PI, 10.0, 0.0),
        2f64.sqrt(),
        1e-12
    ));
    // a wall has no inside: from behind it, rays pass the open end
    assert_eq!(w.cast([-1.5, 0.0], 0.0, 10.0, 0.0), 3.5);
    assert!(close(
        w.cast([-1.5, 0.0], -FRAC_PI_2, 10.0, 0.0),
        0.5,
        1e-12
    ));
    // parallel to the upper edge, out through the open end, above the segment
    assert_eq!(w.cast([-1.5, 0.0], PI / 4.0, 10.0, 0.0), INF);
    assert!(close(w.cast([-1.5, 0.0], PI, 10.0, 0.0), 0.5, 1e-12));
}

#[test]
fn cast_matches_parry_on_random_rays() {
    let w = mixed_world();
    let mut rng = Lcg(7);
    let mut hits = 0;
    for _ in 0..20_000 {
        let o = [rng.range(-4.0, 4.0), rng.range(-3.0, 3.0)];
        let t = rng.range(0.0, 3.0);
        if w.contains_point(o, t) {
            continue;
        }
        let a = rng.range(-PI, PI);
        let mine = w.cast(o, a, 5.0, t);
        let reference = reference_cast(&w, o, a, 5.0, t);
        assert!(
            close(mine, reference, 1e-9),
            "origin {o:?} angle {a} t {t}: {mine} vs parry {reference}"
        );
        hits += mine.is_finite() as usize;
    }
    assert!(hits > 5000, "too few hits to mean anything: {hits}");
}

#[test]
fn lidar_scan_matches_single_casts() {
    let worlds = [mixed_world(), paper_42_world()];
    let configs = [
        LidarConfig::default(),
        LidarConfig {
            beams: 271,
            fov: 270f64.to_radians(),
            range_max: 3.0,
            ..LidarConfig::default()
        },
        LidarConfig {
            beams: 7,
            fov: 0.4,
            range_max: INF,
            ..LidarConfig::default()
        },
        LidarConfig {
            beams: 1,
            fov: 0.1,
            ..LidarConfig::default()
        },
    ];
    let mut rng = Lcg(11);
    for world in &worlds {
        for cfg in configs {
            let mut lidar = Lidar::new(cfg).unwrap();
            let (amin, inc) = lidar.angles();
            for _ in 0..40 {
                let pose = [
                    rng.range(-3.0, 8.0),
                    rng.range(-1.1, 1.1),
                    rng.range(-PI, PI),
                ];
                let t = rng.range(0.0, 2.0);
                if world.contains_point([pose[0], pose[1]], t) {
                    continue;
                }
                let ranges = lidar.scan(world, pose, t).to_vec();
                assert_eq!(ranges.len(), cfg.beams);
                for (k, &r) in ranges.iter().enumerate() {
                    let a = pose[2] + amin + k as f64 * inc;
                    let single = world.cast([pose[0], pose[1]], a, cfg.range_max, t);
                    // a grazing beam may flip between hit and miss under 1e-15 of rotation
                    let grazing = (world.cast([pose[0], pose[1]], a + 1e-9, cfg.range_max, t)
                        - world.cast([pose[0], pose[1]], a - 1e-9, cfg.range_max, t))
                    .abs()
                        > 1e-6;
                    assert!(
                        grazing || close(r, single, 1e-9),
                        "pose {pose:?} beam {k}: scan {r} vs cast {single}"
                    );
                }
            }
        }
    }
}

#[test]
fn scan_layout_and_robot_frame() {
    // a wall 2 m in front of a robot facing +y
    let w = World::new(vec![segment("w", [-5.0, 2.0], [5.0, 2.0])]).unwrap();
    let mut lidar = Lidar::new(LidarConfig::default()).unwrap();
    let (amin, inc) = lidar.angles();
    assert_eq!(amin, -PI);
    let r = lidar.scan(&w, [0.0, 0.0, FRAC_PI_2], 0.0).to_vec();
    let front = ((0.0 - amin) / inc).round() as usize;
    assert!(close(r[front], 2.0, 1e-12));
    assert_eq!(r[0], INF, "behind (robot -x = world -y) sees nothing");
    // beyond range_max: +inf
    let far = World::new(vec![segment("w", [-5.0, 5.0], [5.0, 5.0])]).unwrap();
    assert!(lidar
        .scan(&far, [0.0, 0.0, 0.0], 0.0)
        .iter()
        .all(|r| *r == INF));
}

// ---------------------------------------------------------------- noise

#[test]
fn noise_is_deterministic_per_seed() {
    let world = paper_42_world();
    let cfg = |seed| LidarConfig {
        noise_std: 0.02,
        seed,
        ..LidarConfig::default()
    };
    let pose = [0.5, 0.1, 0.2];
    let scan = |seed, times: usize| {
        let mut l = Lidar::new(cfg(seed)).unwrap();
        let mut out = Vec::new();
        for _ in 0..times {
            out = l.scan(&world, pose, 0.0).to_vec();
        }
        out
    };
    let a = scan(3, 1);
    let b = scan(3, 1);
    let c = scan(4, 1);
    assert_eq!(a, b, "same seed, same scan");
    assert_ne!(a, c, "different seed, different scan");
    assert_ne!(scan(3, 2), a, "successive scans draw fresh noise");
    let exact = Lidar::new(LidarConfig::default())
        .unwrap()
        .scan(&world, pose, 0.0)
        .to_vec();
    let mut n = 0;
    let (mut s1, mut s2) = (0.0, 0.0);
    for (x, e) in a.iter().zip(&exact) {
        assert_eq!(
            x.is_finite(),
            e.is_finite(),
            "noise never creates or removes a hit"
        );
        if x.is_finite() {
            assert!(*x >= 0.0);
            let d = x - e;
            s1 += d;
            s2 += d * d;
            n += 1;
        }
    }
    let sd = (s2 / n as f64 - (s1 / n as f64).powi(2)).sqrt();
    assert!((sd - 0.02).abs() < 0.003, "noise sd {sd}");
    // a noisy range stays >= 0 even with huge noise
    let mut l = Lidar::new(LidarConfig {
        noise_std: 10.0,
        ..LidarConfig::default()
    })
    .unwrap();
    assert!(l.scan(&world, pose, 0.0).iter().all(|r| *r >= 0.0));
}

// ---------------------------------------------------------------- geometry queries

#[test]
fn collision_and_distances_analytic() {
    let fp = arm_robot(45.0, 45.0);
    let world = World::new(vec![
        segment("wall", [-5.0, 1.0], [5.0, 1.0]),
        obstacle(
            "post",
            ObstacleShape::Circle {
                center: [3.0, 0.0],
                radius: 0.5,
            },
        ),
    ])
    .unwrap();
    // arms at 45 deg: left arm centre (0.25 cos45, 0.25 + 0.25 sin45), radius 0.25
    let top = 0.25 + 0.25 * 45f64.to_radians().sin() + 0.25;
    let mut d = Vec::new();
    world.distances(&fp, [0.0, 0.0, 0.0], 0.0, &mut d);
    assert_eq!(d.len(), 2);
    assert!(close(d[0], 1.0 - top, 1e-12), "{} vs {}", d[0], 1.0 - top);
    // post: nearest circle is an arm (front-most x = 0.25 cos45 + 0.25) or the body (0.35)
    let arm_c = [
        0.25 * 45f64.to_radians().cos(),
        0.25 + 0.25 * 45f64.to_radians().sin(),
    ];
    let arm_d = (3.0 - arm_c[0]).hypot(arm_c[1]) - 0.75;
    let body_d = 3.0 - 0.35 - 0.5;
    assert!(close(d[1], arm_d.min(body_d), 1e-12));
    assert!(!world.collides(&fp, [0.0, 0.0, 0.0], 0.0));
    assert_eq!(world.min_distance(&fp, [0.0, 0.0, 0.0], 0.0), d[0]);
    // turned by 90 degrees, (x, y) -> (-y, x): both arm centres end at y = 0.25 cos45, above
    // the body's top
    world.distances(&fp, [0.0, 0.0, FRAC_PI_2], 0.0, &mut d);
    assert!(close(
        d[0],
        (1.0f64 - 0.35).min(1.0 - 0.25 * 45f64.to_radians().cos() - 0.25),
        1e-12
    ));
    // overlapping poses
    assert!(
        world.collides(&fp, [0.0, 0.35, 0.0], 0.0),
        "arm into the wall"
    );
    assert!(
        !world.collides(&fp, [0.0, 0.3, 0.0], 0.0),
        "arm just below the wall"
    );
    assert!(
        world.collides(&fp, [2.3, -0.2, 0.0], 0.0),
        "body into the post"
    );
    world.distances(&fp, [2.3, -0.2, 0.0], 0.0, &mut d);
    assert_eq!(d[1], 0.0);
    assert_eq!(
        world.footprint_overlaps(&fp, [2.3, -0.2, 0.0], 0.0),
        Some(1)
    );
    // just clear vs just touching
    let disc = disc(0.5);
    assert!(!world.collides(&disc, [0.0, 0.4999, 0.0], 0.0));
    assert!(world.collides(&disc, [0.0, 0.5001, 0.0], 0.0));
}

#[test]
fn solid_interiors_count() {
    let world = World::new(vec![
        obstacle(
            "big box",
            ObstacleShape::Box {
                center: [0.0, 0.0],
                size: [4.0, 4.0],
                angle: 0.3,
            },
        ),
        obstacle(
            "ell",
            ObstacleShape::Polygon {
                points: vec![
                    [10.0, 0.0],
                    [14.0, 0.0],
                    [14.0, 1.0],
                    [11.0, 1.0],
                    [11.0, 4.0],
                    [10.0, 4.0],
                ],
            },
        ),
    ])
    .unwrap();
    let small = disc(0.1);
    // deep inside: overlapping although far from every edge
    assert!(world.collides(&small, [0.0, 0.0, 0.0], 0.0));
    assert!(world.collides(&small, [10.5, 0.5, 0.0], 0.0));
    assert!(world.contains_point([10.5, 3.5], 0.0));
    // in the notch of the ell: outside
    assert!(!world.contains_point([12.5, 2.5], 0.0));
    assert!(!world.collides(&small, [12.5, 2.5, 0.0], 0.0));
    let mut d = Vec::new();
    world.distances(&small, [12.5, 2.5, 0.0], 0.0, &mut d);
    assert!(close(d[1], 1.5 - 0.1, 1e-12), "{}", d[1]);
}

#[test]
fn moving_circle_position_at_time() {
    let o = Obstacle::moving("walker", [1.0, 2.0], 0.3, [0.5, -0.25]).unwrap();
    assert_eq!(o.center_at(0.0), Some([1.0, 2.0]));
    assert_eq!(o.center_at(4.0), Some([3.0, 1.0]));
    assert!(o.is_moving());
    let world = World::new(vec![o]).unwrap();
    // ray along y = 1 from x = 0: the circle is at x = 3 at t = 4
    assert!(close(world.cast([0.0, 1.0], 0.0, 10.0, 4.0), 2.7, 1e-12));
    assert_eq!(world.cast([0.0, 1.0], 0.0, 10.0, 0.0), INF);
    let fp = disc(0.2);
    let mut d = Vec::new();
    world.distances(&fp, [3.0, 0.0, 0.0], 4.0, &mut d);
    assert!(close(d[0], 0.5, 1e-12));
    assert!(world.collides(&fp, [3.0, 0.6, 0.0], 4.0));
    assert!(!world.collides(&fp, [3.0, 0.6, 0.0], 0.0));
    // a moving box is refused
    let mut bad = Obstacle::new("b", ObstacleShape::from_ranges([0.0, 1.0], [0.0, 1.0])).unwrap();
    bad.velocity = [1.0, 0.0];
    assert_eq!(
        World::new(vec![bad]).unwrap_err().argument(),
        "obstacles[0].velocity"
    );
}

#[test]
fn obstacle_validation_names_the_field() {
    let e = |s: ObstacleShape| Obstacle::new("x", s).unwrap_err().argument().to_string();
    assert_eq!(
        e(ObstacleShape::Circle {
            center: [0.0, 0.0],
            radius: 0.0
        }),
        "radius"
    );
    assert_eq!(
        e(ObstacleShape::Circle {
            center: [f64::NAN, 0.0],
            radius: 1.0
        }),
        "center"
    );
    assert_eq!(
        e(ObstacleShape::Box {
            center: [0.0, 0.0],
            size: [1.0, -1.0],
            angle: 0.0
        }),
        "size"
    );
    assert_eq!(
        e(ObstacleShape::Box {
            center: [0.0, 0.0],
            size: [1.0, 1.0],
            angle: INF
        }),
        "angle"
    );
    assert_eq!(
        e(ObstacleShape::Polygon {
            points: vec![[0.0, 0.0], [1.0, 0.0]]
        }),
        "points"
    );
    assert_eq!(
        e(ObstacleShape::Segment {
            a: [1.0, 1.0],
            b: [1.0, 1.0]
        }),
        "b"
    );
    assert_eq!(
        e(ObstacleShape::Polyline {
            points: vec![[0.0, 0.0]]
        }),
        "points"
    );
    assert_eq!(
        Obstacle::moving("m", [0.0, 0.0], 1.0, [f64::NAN, 0.0])
            .unwrap_err()
            .argument(),
        "velocity"
    );
    let bad = Obstacle {
        name: "raw".into(),
        shape: ObstacleShape::Circle {
            center: [0.0, 0.0],
            radius: -1.0,
        },
        velocity: [0.0, 0.0],
        route: None,
        behavior: Behavior::Route,
    };
    let ok = segment("ok", [0.0, 0.0], [1.0, 0.0]);
    assert_eq!(
        World::new(vec![ok, bad]).unwrap_err().argument(),
        "obstacles[1].radius"
    );
}

// ---------------------------------------------------------------- simulation setup

#[test]
fn a_walker_is_where_its_route_takes_it() {
    use fuzzyavoid::sim::Route;
    // a person walking 0 -> (4, 0) -> (4, 2) at 1 m/s, then staying there
    let route = Route::new(vec![[0.0, 0.0], [4.0, 0.0], [4.0, 2.0]], 1.0, false).unwrap();
    let w = Obstacle::walking("person", 0.3, route.clone()).unwrap();
    assert!(w.is_moving());
    assert_eq!(w.center_at(5.0), Some([4.0, 1.0]));
    assert_eq!(w.center_at(60.0), Some([4.0, 2.0]));
    let world = World::new(vec![w]).unwrap();
    // the lidar sees it where it is at each time
    let along_x = world.cast([-2.0, 0.0], 0.0, 20.0, 0.0);
    assert!((along_x - 1.7).abs() < 1e-9, "{along_x}");
    assert!(world.cast([-2.0, 0.0], 0.0, 20.0, 5.0).is_infinite());
    let up = world.cast([4.0, 5.0], -std::f64::consts::FRAC_PI_2, 20.0, 60.0);
    assert!((up - 2.7).abs() < 1e-9, "{up}");
    assert!(world.obstacle_at([2.0, 0.0], 2.0).is_some());
    assert!(world.obstacle_at([2.0, 0.0], 0.0).is_none());
    // only circles walk, centred on the first waypoint, and not with a velocity as well
    let mut off = Obstacle::walking("p", 0.3, route.clone()).unwrap();
    off.shape = ObstacleShape::Circle {
        center: [1.0, 0.0],
        radius: 0.3,
    };
    assert_eq!(off.validate().unwrap_err().argument(), "waypoints");
    let mut both = Obstacle::walking("p", 0.3, route).unwrap();
    both.velocity = [1.0, 0.0];
    assert_eq!(both.validate().unwrap_err().argument(), "waypoints");
}
