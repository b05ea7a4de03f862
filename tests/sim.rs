//! The simulator (`docs/ALGORITHM.md`, "Simulator"): ray casting, noise, kinematics, collision
//! and clearance, validation, and whole episodes including the paper-4.2 scenario
//! (`docs/ALGORITHM.md`, "Built-in scenarios").

mod common;
use common::*;
use fuzzyavoid::geometry;
use fuzzyavoid::sim::{
    EpisodeConfig, Lidar, LidarConfig, MotionConfig, Obstacle, ObstacleShape, Outcome, Simulation,
    World,
};
use fuzzyavoid::{Controller, Footprint, Params, SafetyConfig};
use std::f64::consts::{FRAC_PI_2, PI};

const INF: f64 = f64::INFINITY;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a == b) || (a - b).abs() <= tol
}

fn obstacle(name: &str, shape: ObstacleShape) -> Obstacle {
    Obstacle::new(name, shape).unwrap()
}

fn segment(name: &str, a: [f64; 2], b: [f64; 2]) -> Obstacle {
    obstacle(name, ObstacleShape::Segment { a, b })
}

fn rect(name: &str, x: [f64; 2], y: [f64; 2]) -> Obstacle {
    obstacle(name, ObstacleShape::from_ranges(x, y))
}

/// The paper-4.2 layout (`docs/ALGORITHM.md`, "Built-in scenarios").
fn paper_42_world() -> World {
    World::new(vec![
        segment("left wall", [-1.0, 1.2], [9.0, 1.2]),
        segment("right wall", [-1.0, -1.2], [9.0, -1.2]),
        rect("obstacle 1", [1.8, 2.2], [-1.2, -0.7]),
        rect("obstacle 2", [3.8, 4.2], [0.1, 1.2]),
        rect("obstacle 3", [5.7, 6.1], [-1.2, -0.3]),
    ])
    .unwrap()
}

/// One obstacle of every kind.
fn mixed_world() -> World {
    World::new(vec![
        obstacle(
            "disc",
            ObstacleShape::Circle {
                center: [2.0, 1.0],
                radius: 0.4,
            },
        ),
        obstacle(
            "tilted box",
            ObstacleShape::Box {
                center: [-2.0, 0.5],
                size: [0.8, 0.4],
                angle: 0.6,
            },
        ),
        obstacle(
            "triangle",
            ObstacleShape::Polygon {
                points: vec![[0.5, -2.5], [1.5, -1.6], [-0.5, -1.8]],
            },
        ),
        obstacle(
            "ell",
            ObstacleShape::Polygon {
                points: vec![
                    [2.5, -1.0],
                    [3.5, -1.0],
                    [3.5, 0.2],
                    [3.2, 0.2],
                    [3.2, -0.7],
                    [2.5, -0.7],
                ],
            },
        ),
        segment("wall", [-1.0, 2.5], [1.0, 2.6]),
        obstacle(
            "zigzag",
            ObstacleShape::Polyline {
                points: vec![[-3.0, -1.0], [-2.5, -2.0], [-2.0, -1.0], [-1.5, -2.0]],
            },
        ),
        Obstacle::moving("walker", [0.0, 1.5], 0.25, [0.3, -0.1]).unwrap(),
    ])
    .unwrap()
}

/// The same obstacles as parry shapes at time t, for reference ray casts.
fn reference_cast(world: &World, origin: [f64; 2], angle: f64, max: f64, t: f64) -> f64 {
    let dir = [angle.cos(), angle.sin()];
    let mut best = INF;
    for o in world.obstacles() {
        let hit = match &o.shape {
            ObstacleShape::Circle { radius, .. } => {
                let c = o.center_at(t).unwrap();
                geometry::cast_ray(
                    &geometry::ball(*radius),
                    &geometry::pose(c[0], c[1], 0.0),
                    origin,
                    dir,
                    max,
                )
            }
            ObstacleShape::Box {
                center,
                size,
                angle,
            } => geometry::cast_ray(
                &geometry::cuboid([size[0] / 2.0, size[1] / 2.0]),
                &geometry::pose(center[0], center[1], *angle),
                origin,
                dir,
                max,
            ),
            ObstacleShape::Polygon { points } => {
                // the boundary (closed polyline) is what a ray from outside meets first
                geometry::cast_ray(
                    &geometry::polyline(points, true),
                    &geometry::pose(0.0, 0.0, 0.0),
                    origin,
                    dir,
                    max,
                )
            }
            ObstacleShape::Segment { a, b } => geometry::cast_ray(
                &geometry::segment(*a, *b),
                &geometry::pose(0.0, 0.0, 0.0),
                origin,
                dir,
                max,
            ),
            ObstacleShape::Polyline { points } => geometry::cast_ray(
                &geometry::polyline(points, false),
                &geometry::pose(0.0, 0.0, 0.0),
                origin,
                dir,
                max,
            ),
        };
        if let Some(h) = hit {
            best = best.min(h);
        }
    }
    best
}

/// A tiny deterministic generator for test inputs.
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

// ---------------------------------------------------------------- ray casting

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
    };
    let ok = segment("ok", [0.0, 0.0], [1.0, 0.0]);
    assert_eq!(
        World::new(vec![ok, bad]).unwrap_err().argument(),
        "obstacles[1].radius"
    );
}

// ---------------------------------------------------------------- simulation setup

fn sim(
    fp: Footprint,
    params: Params,
    world: World,
    start: [f64; 3],
    goal: [f64; 2],
) -> fuzzyavoid::Result<Simulation> {
    let ctrl = Controller::new(fp.clone(), params)?;
    Simulation::new(
        fp,
        ctrl,
        world,
        start,
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig::new(goal),
    )
}

#[test]
fn start_and_goal_inside_obstacles_are_rejected() {
    let world = || {
        World::new(vec![
            rect("box", [1.0, 2.0], [-0.5, 0.5]),
            segment("wall", [-1.0, 1.0], [5.0, 1.0]),
        ])
        .unwrap()
    };
    let fp = disc(0.3);
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.8, 0.0, 0.0],
        [4.0, 0.0],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "start", "{e}");
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.0, 0.8, 0.0],
        [4.0, 0.0],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "start", "footprint across the wall: {e}");
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.0, 0.0, 0.0],
        [1.5, 0.2],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "goal", "{e}");
    let e = sim(
        fp.clone(),
        Params::default(),
        world(),
        [0.0, 0.0, 0.0],
        [2.0, 1.0],
    )
    .unwrap_err();
    assert_eq!(e.argument(), "goal", "on the wall: {e}");
    assert!(sim(fp, Params::default(), world(), [0.0, 0.0, 0.0], [4.0, 0.0]).is_ok());
}

#[test]
fn configuration_errors_name_the_field() {
    let fp = disc(0.3);
    let build = |start: [f64; 3], lidar: LidarConfig, motion: MotionConfig, ep: EpisodeConfig| {
        Simulation::new(
            fp.clone(),
            Controller::new(fp.clone(), Params::default()).unwrap(),
            World::new(vec![]).unwrap(),
            start,
            lidar,
            motion,
            ep,
        )
        .map(|_| ())
        .map_err(|e| e.argument().to_string())
    };
    let l = LidarConfig::default();
    let m = MotionConfig::default();
    let g = EpisodeConfig::new([3.0, 0.0]);
    assert_eq!(build([0.0, 0.0, 0.0], l, m, g), Ok(()));
    assert_eq!(build([f64::NAN, 0.0, 0.0], l, m, g).unwrap_err(), "start");
    let cases: Vec<(LidarConfig, MotionConfig, EpisodeConfig, &str)> = vec![
        (LidarConfig { beams: 0, ..l }, m, g, "beams"),
        (LidarConfig { fov: 0.0, ..l }, m, g, "fov"),
        (LidarConfig { fov: 7.0, ..l }, m, g, "fov"),
        (
            LidarConfig {
                range_max: 0.0,
                ..l
            },
            m,
            g,
            "range_max",
        ),
        (
            LidarConfig {
                noise_std: -0.1,
                ..l
            },
            m,
            g,
            "noise_std",
        ),
        (l, MotionConfig { a_max: 0.0, ..m }, g, "a_max"),
        (
            l,
            MotionConfig {
                alpha_max: f64::NAN,
                ..m
            },
            g,
            "alpha_max",
        ),
        (l, MotionConfig { dt: -0.1, ..m }, g, "dt"),
        (
            l,
            m,
            EpisodeConfig {
                goal: [INF, 0.0],
                ..g
            },
            "goal",
        ),
        (
            l,
            m,
            EpisodeConfig {
                goal_tolerance: -1.0,
                ..g
            },
            "goal_tolerance",
        ),
        (l, m, EpisodeConfig { max_time: 0.0, ..g }, "max_time"),
        (l, m, EpisodeConfig { max_time: INF, ..g }, "max_time"),
        (l, m, EpisodeConfig { max_time: 1e9, ..g }, "max_time"),
        (
            l,
            m,
            EpisodeConfig {
                stuck_window: 0.0,
                ..g
            },
            "stuck_window",
        ),
        (
            l,
            m,
            EpisodeConfig {
                stuck_distance: -1.0,
                ..g
            },
            "stuck_distance",
        ),
    ];
    for (lc, mc, ec, name) in cases {
        assert_eq!(build([0.0, 0.0, 0.0], lc, mc, ec).unwrap_err(), name);
    }
    // legal extremes
    assert_eq!(
        build(
            [0.0, 0.0, 0.0],
            LidarConfig {
                range_max: INF,
                beams: 1,
                ..l
            },
            m,
            EpisodeConfig {
                stuck_window: INF,
                ..g
            }
        ),
        Ok(())
    );
}

// ---------------------------------------------------------------- kinematics

#[test]
fn kinematics_respect_the_acceleration_limits() {
    let fp = arm_robot(45.0, 45.0);
    let motion = MotionConfig {
        a_max: 0.3,
        alpha_max: 30f64.to_radians(),
        dt: 0.1,
    };
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    // start facing away from the goal beside an obstacle, so the robot both accelerates and turns
    let mut s = Simulation::new(
        fp,
        ctrl,
        paper_42_world(),
        [0.0, 0.0, 2.5],
        LidarConfig::default(),
        motion,
        EpisodeConfig {
            max_time: 30.0,
            ..EpisodeConfig::new([7.0, 0.0])
        },
    )
    .unwrap();
    let r = s.run();
    let tr = &r.trajectory;
    assert!(tr.len() > 10);
    let world_v = |p: &fuzzyavoid::sim::Sample| {
        let (sn, c) = p.yaw.sin_cos();
        [c * p.vx - sn * p.vy, sn * p.vx + c * p.vy]
    };
    let (mut max_dv, mut max_dw, mut max_w) = (0.0f64, 0.0f64, 0.0f64);
    for w in tr.windows(2) {
        let (a, b) = (world_v(&w[0]), world_v(&w[1]));
        let dv = (b[0] - a[0]).hypot(b[1] - a[1]);
        max_dv = max_dv.max(dv);
        max_dw = max_dw.max((w[1].omega - w[0].omega).abs());
        max_w = max_w.max(w[1].omega.abs());
        // the pose integrates the followed velocity
        let dt = w[1].t - w[0].t;
        assert!(close(w[1].x - w[0].x, b[0] * dt, 1e-9));
        assert!(close(w[1].y - w[0].y, b[1] * dt, 1e-9));
        let dyaw = fuzzyavoid::angle::wrap(w[1].yaw - w[0].yaw);
        assert!(close(dyaw, w[1].omega * dt, 1e-9));
    }
    assert!(max_dv <= 0.3 * 0.1 + 1e-12, "velocity change {max_dv}");
    assert!(
        max_dw <= 30f64.to_radians() * 0.1 + 1e-12,
        "omega change {max_dw}"
    );
    assert!(
        max_dv > 0.029,
        "the limit was reached at least once: {max_dv}"
    );
    assert!(max_w > 0.0, "the robot turned");
    assert!(!r.collided);
    // totals agree with the trajectory
    let rot: f64 = tr
        .windows(2)
        .map(|w| w[1].omega.abs() * (w[1].t - w[0].t))
        .sum();
    assert!(close(r.total_rotation_deg, rot.to_degrees(), 1e-9));
    let len: f64 = tr
        .windows(2)
        .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
        .sum();
    assert!(close(r.path_length, len, 1e-9));
    let max_yaw = tr.iter().map(|p| p.yaw.abs()).fold(0.0, f64::max);
    assert!(close(r.max_abs_yaw_deg, max_yaw.to_degrees(), 1e-9));
    assert_eq!(r.cycles + 1, tr.len());
}

#[test]
fn fast_motion_cannot_skip_a_thin_wall() {
    // a blind robot (range 1 mm) driven at 0.5 m per cycle towards a goal behind a segment:
    // the intermediate checks must catch the crossing (the safety layer, which would not move
    // a robot that sees 1 mm, is off: this tests the simulator)
    let fp = disc(0.05);
    let ctrl = Controller::with_safety(fp.clone(), Params::default(), SafetyConfig::OFF).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        World::new(vec![segment("thin", [1.23, -1.0], [1.23, 1.0])]).unwrap(),
        [0.0, 0.0, 0.0],
        LidarConfig {
            range_max: 1e-3,
            ..LidarConfig::default()
        },
        MotionConfig {
            a_max: 100.0,
            alpha_max: 100.0,
            dt: 1.0,
        },
        EpisodeConfig::new([3.0, 0.0]),
    )
    .unwrap();
    let r = s.run();
    assert_eq!(r.outcome, Outcome::Collided, "{:?}", r.trajectory);
    let last = r.trajectory.last().unwrap();
    assert!(
        last.x > 1.23 - 0.05 - 0.021 && last.x <= 1.23,
        "contact pose {last:?}"
    );
    assert_eq!(r.min_clearance, 0.0);
    assert_eq!(r.clearance, vec![("thin".to_string(), 0.0)]);
}

// ---------------------------------------------------------------- episodes

#[test]
fn simulation_is_send() {
    fn send<T: Send>() {}
    send::<Simulation>();
    send::<World>();
    send::<Lidar>();
}

#[test]
fn empty_world_reaches_a_goal_three_metres_away() {
    for yaw in [0.0, FRAC_PI_2, -2.0] {
        let fp = arm_robot(45.0, 45.0);
        let mut s = sim(
            fp,
            Params::default(),
            World::new(vec![]).unwrap(),
            [1.0, -1.0, yaw],
            [4.0, -1.0],
        )
        .unwrap();
        assert_eq!(s.outcome(), Outcome::Running);
        let r = s.run();
        assert_eq!(r.outcome, Outcome::Reached, "yaw {yaw}: {r:?}");
        assert!(r.reached && !r.collided && !r.stuck);
        // 1 m at 0.5 m/s, then the goal MF slows the robot down over the last 2 m
        assert!(r.time > 6.0 && r.time < 30.0, "time {}", r.time);
        assert!(
            r.path_length > 2.85 && r.path_length < 3.3,
            "{}",
            r.path_length
        );
        assert_eq!(r.min_clearance, INF);
        assert!(r.clearance.is_empty());
        let p = s.pose();
        assert!((p[0] - 4.0).hypot(p[1] + 1.0) <= 0.1);
        assert_eq!(s.step(), Outcome::Reached, "an ended episode stays ended");
        assert_eq!(s.result().cycles, r.cycles);
    }
}

#[test]
fn dead_end_ends_stuck_or_timeout_never_collided() {
    // a closed room open only away from the goal's side: a U of walls around the goal side
    // (top, bottom, end wall), closed far behind the start
    let world = World::new(vec![
        segment("top", [-4.0, 1.0], [3.0, 1.0]),
        segment("bottom", [-4.0, -1.0], [3.0, -1.0]),
        segment("end", [3.0, -1.0], [3.0, 1.0]),
        segment("back", [-4.0, -1.0], [-4.0, 1.0]),
    ])
    .unwrap();
    for params in [Params::default(), Params::paper()] {
        let fp = arm_robot(45.0, 45.0);
        let ctrl = Controller::new(fp.clone(), params).unwrap();
        let mut s = Simulation::new(
            fp,
            ctrl,
            world.clone(),
            [0.0, 0.0, 0.0],
            LidarConfig::default(),
            MotionConfig::default(),
            EpisodeConfig {
                max_time: 60.0,
                ..EpisodeConfig::new([5.0, 0.0])
            },
        )
        .unwrap();
        let r = s.run();
        eprintln!(
            "dead end ({:?}): {} after {:.1} s at ({:.2}, {:.2}), min clearance {:.3}",
            params.mode,
            r.outcome,
            r.time,
            s.pose()[0],
            s.pose()[1],
            r.min_clearance
        );
        assert!(
            matches!(r.outcome, Outcome::Stuck | Outcome::Timeout),
            "{:?}",
            r.outcome
        );
        assert!(!r.collided && r.min_clearance > 0.0);
        assert!(r.time <= 60.0 + 1e-9);
    }
}

#[test]
fn every_episode_ends() {
    // a very short time limit and a goal behind walls: the loop is bounded by max_time
    let fp = disc(0.3);
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        paper_42_world(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig {
            max_time: 0.35,
            ..EpisodeConfig::new([7.0, 0.0])
        },
    )
    .unwrap();
    let r = s.run();
    assert_eq!(r.outcome, Outcome::Timeout);
    assert_eq!(r.cycles, 4);
    assert!(close(r.time, 0.4, 1e-12));
    // a goal right behind a long block, with a short stuck window
    let fp = disc(0.3);
    let ctrl = Controller::new(fp.clone(), Params::default()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        World::new(vec![rect("block", [0.9, 1.0], [-3.0, 3.0])]).unwrap(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig {
            stuck_window: 2.0,
            ..EpisodeConfig::new([1.5, 0.0])
        },
    )
    .unwrap();
    let r = s.run();
    assert_ne!(r.outcome, Outcome::Running);
    assert!(!r.collided, "{r:?}");
    assert!(r.time < 120.0);
}

#[test]
fn per_name_clearance_takes_the_minimum() {
    let world = World::new(vec![
        segment("wall", [-1.0, 1.0], [6.0, 1.0]),
        segment("wall", [-1.0, -1.5], [6.0, -1.5]),
        segment("end", [6.0, -1.5], [6.0, 1.0]),
    ])
    .unwrap();
    let fp = disc(0.3);
    let mut s = sim(fp, Params::default(), world, [0.0, 0.0, 0.0], [3.0, 0.0]).unwrap();
    let r = s.run();
    assert!(r.reached, "{:?}", r.outcome);
    assert_eq!(r.clearance.len(), 2);
    assert_eq!(r.clearance[0].0, "wall");
    assert_eq!(r.clearance[1].0, "end");
    assert!(r.clearance[0].1 <= 0.7 + 1e-9 && r.clearance[0].1 > 0.0);
    assert!(close(r.min_clearance, r.clearance[0].1, 0.0));
}

#[test]
fn paper_42_paper_mode() {
    let fp = arm_robot(45.0, 45.0);
    let ctrl = Controller::new(fp.clone(), Params::paper()).unwrap();
    let mut s = Simulation::new(
        fp,
        ctrl,
        paper_42_world(),
        [0.0, 0.0, 0.0],
        LidarConfig::default(),
        MotionConfig::default(),
        EpisodeConfig::new([7.0, 0.0]),
    )
    .unwrap();
    let start = std::time::Instant::now();
    let r = s.run();
    let wall = start.elapsed();
    let p = s.pose();
    eprintln!(
        "paper-4.2, paper mode: {} after {:.1} s ({} cycles, {:.1} ms wall per cycle in this \
         build), final pose ({:.3}, {:.3}, {:.1} deg), path {:.2} m, min clearance {:.3} m, \
         rotation {:.1} deg, max |yaw| {:.1} deg",
        r.outcome,
        r.time,
        r.cycles,
        wall.as_secs_f64() * 1e3 / r.cycles as f64,
        p[0],
        p[1],
        p[2].to_degrees(),
        r.path_length,
        r.min_clearance,
        r.total_rotation_deg,
        r.max_abs_yaw_deg
    );
    for (name, d) in &r.clearance {
        eprintln!("  clearance to {name}: {d:.3} m");
    }
    assert!(!r.collided, "{:?}", r.outcome);
    assert_ne!(r.outcome, Outcome::Running);
}

#[test]
fn moving_obstacle_is_sensed_where_it_is() {
    // a circle crossing the robot's view: the scan at the simulation time shows it
    let world = World::new(vec![Obstacle::moving(
        "walker",
        [2.0, -3.0],
        0.3,
        [0.0, 0.5],
    )
    .unwrap()])
    .unwrap();
    let mut lidar = Lidar::new(LidarConfig::default()).unwrap();
    let (amin, inc) = lidar.angles();
    let front = ((0.0 - amin) / inc).round() as usize;
    assert_eq!(lidar.scan(&world, [0.0, 0.0, 0.0], 0.0)[front], INF);
    assert!(close(
        lidar.scan(&world, [0.0, 0.0, 0.0], 6.0)[front],
        1.7,
        1e-12
    ));
}
