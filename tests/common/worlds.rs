//! Worlds and helpers of the simulator tests (`tests/sim.rs`, `tests/sim_world.rs`).

#![allow(dead_code)]

use fuzzyavoid::geometry;
use fuzzyavoid::sim::{Obstacle, ObstacleShape, World};

pub const INF: f64 = f64::INFINITY;

pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a == b) || (a - b).abs() <= tol
}

pub fn obstacle(name: &str, shape: ObstacleShape) -> Obstacle {
    Obstacle::new(name, shape).unwrap()
}

pub fn segment(name: &str, a: [f64; 2], b: [f64; 2]) -> Obstacle {
    obstacle(name, ObstacleShape::Segment { a, b })
}

pub fn rect(name: &str, x: [f64; 2], y: [f64; 2]) -> Obstacle {
    obstacle(name, ObstacleShape::from_ranges(x, y))
}

/// The walls of a square room, x and y in 0..`side`, as one closed polyline.
pub fn room(name: &str, side: f64) -> Obstacle {
    let points = vec![
        [0.0, 0.0],
        [side, 0.0],
        [side, side],
        [0.0, side],
        [0.0, 0.0],
    ];
    obstacle(name, ObstacleShape::Polyline { points })
}

/// The paper-4.2 layout (`docs/ALGORITHM.md`, "Built-in scenarios").
pub fn paper_42_world() -> World {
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
pub fn mixed_world() -> World {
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
pub fn reference_cast(world: &World, origin: [f64; 2], angle: f64, max: f64, t: f64) -> f64 {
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
pub struct Lcg(pub u64);
impl Lcg {
    pub fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

// ---------------------------------------------------------------- ray casting
