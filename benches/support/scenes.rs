//! Scenes shared by the benchmarks (`benches/step.rs`, `benches/profile.rs`) and the golden
//! test (`tests/golden.rs`): worlds of the built-in scenarios rebuilt with `fuzzyavoid::sim`, the
//! robots of the paper, and simulated scans taken in them.
#![allow(dead_code)]

use fuzzyavoid::sim::{Lidar, LidarConfig, Obstacle, ObstacleShape, World};
use fuzzyavoid::{Arm, Circle, Footprint, Side};
use std::f64::consts::TAU;

fn obstacle(name: &str, shape: ObstacleShape) -> Obstacle {
    Obstacle::new(name, shape).unwrap()
}

fn segment(name: &str, a: [f64; 2], b: [f64; 2]) -> Obstacle {
    obstacle(name, ObstacleShape::Segment { a, b })
}

fn rect(name: &str, x: [f64; 2], y: [f64; 2]) -> Obstacle {
    obstacle(name, ObstacleShape::from_ranges(x, y))
}

fn post(name: &str, center: [f64; 2], radius: f64) -> Obstacle {
    obstacle(name, ObstacleShape::Circle { center, radius })
}

/// The paper's arm robot (Table 1): body 0.35, arms r = 0.25, L = 0.25, axes (0, +-0.25).
pub fn arm_robot(left_deg: f64, right_deg: f64) -> Footprint {
    let arm = |side, y: f64, deg: f64| Arm {
        side,
        axis: [0.0, y],
        length: 0.25,
        radius: 0.25,
        angle: f64::to_radians(deg),
    };
    Footprint::with_arms(
        0.35,
        &[
            arm(Side::Left, 0.25, left_deg),
            arm(Side::Right, -0.25, right_deg),
        ],
    )
    .unwrap()
}

/// One circle at the origin.
pub fn disc(r: f64) -> Footprint {
    Footprint::from_circles(vec![Circle {
        center: [0.0, 0.0],
        radius: r,
    }])
    .unwrap()
}

/// paper-4.2 (`docs/ALGORITHM.md`, "Built-in scenarios"): a 2.4 m passage with three boxes.
pub fn paper_42() -> World {
    World::new(vec![
        segment("left wall", [-1.0, 1.2], [9.0, 1.2]),
        segment("right wall", [-1.0, -1.2], [9.0, -1.2]),
        rect("obstacle 1", [1.8, 2.2], [-1.2, -0.7]),
        rect("obstacle 2", [3.8, 4.2], [0.1, 1.2]),
        rect("obstacle 3", [5.7, 6.1], [-1.2, -0.3]),
    ])
    .unwrap()
}

/// paper-4.1 (`docs/ALGORITHM.md`, "Built-in scenarios"): two posts of radius 0.40 at x = 1.5,
/// y = +-(w_G / 2 + 0.40).
pub fn paper_41(w_gap: f64) -> World {
    let y = w_gap / 2.0 + 0.40;
    World::new(vec![
        post("upper", [1.5, y], 0.40),
        post("lower", [1.5, -y], 0.40),
    ])
    .unwrap()
}

/// The paper-4.1 situations: (name, footprint, psi deg, gap w_G).
pub fn situations() -> Vec<(&'static str, Footprint, f64, f64)> {
    vec![
        ("A1", disc(0.60), 0.0, 1.50),
        ("A2", arm_robot(0.0, 0.0), 0.0, 1.50),
        ("A3", arm_robot(0.0, 0.0), 0.0, 1.30),
        ("A4", arm_robot(0.0, 0.0), 90.0, 1.30),
        ("A5", arm_robot(0.0, 0.0), 90.0, 1.20),
        ("A6", arm_robot(45.0, 45.0), 0.0, 1.20),
        ("A7", arm_robot(45.0, 45.0), 90.0, 1.20),
        ("B1", arm_robot(90.0, 0.0), 90.0, 1.20),
        ("B2", arm_robot(90.0, 0.0), 72.0, 1.20),
    ]
}

/// The `slalom` scenario: three posts alternating across a 2.4 m passage.
pub fn slalom() -> World {
    World::new(vec![
        segment("left wall", [-1.0, 1.2], [10.0, 1.2]),
        segment("right wall", [-1.0, -1.2], [10.0, -1.2]),
        post("post 1", [2.0, -0.45], 0.15),
        post("post 2", [4.0, 0.45], 0.15),
        post("post 3", [6.0, -0.45], 0.15),
    ])
    .unwrap()
}

/// The `doorway-offset` scenario: a wall across a 3 m passage with a door at y -1.3..0.
pub fn doorway() -> World {
    World::new(vec![
        segment("left wall", [-1.0, 1.5], [9.0, 1.5]),
        segment("right wall", [-1.0, -1.5], [9.0, -1.5]),
        rect("wall above door", [3.4, 3.6], [0.0, 1.5]),
        rect("wall below door", [3.4, 3.6], [-1.5, -1.3]),
    ])
    .unwrap()
}

/// The `arm-asymmetric-gap` scenario: a 1.2 m opening between two blocks.
pub fn asymmetric_gap() -> World {
    World::new(vec![
        segment("left wall", [-1.0, 1.5], [8.0, 1.5]),
        segment("right wall", [-1.0, -1.5], [8.0, -1.5]),
        rect("left block", [2.8, 3.2], [0.6, 1.5]),
        rect("right block", [2.8, 3.2], [-1.5, -0.6]),
    ])
    .unwrap()
}

/// The `person-crossing` scenario: a corridor crossing with a person walking across it.
pub fn person_crossing() -> World {
    let poly = |name: &str, pts: &[[f64; 2]]| {
        obstacle(
            name,
            ObstacleShape::Polyline {
                points: pts.to_vec(),
            },
        )
    };
    World::new(vec![
        poly("left wall west", &[[-1.0, 1.2], [3.0, 1.2], [3.0, 5.0]]),
        poly("left wall east", &[[5.0, 5.0], [5.0, 1.2], [10.0, 1.2]]),
        poly("right wall west", &[[-1.0, -1.2], [3.0, -1.2], [3.0, -5.0]]),
        poly("right wall east", &[[5.0, -5.0], [5.0, -1.2], [10.0, -1.2]]),
        Obstacle::moving("person", [4.0, 3.5], 0.30, [0.0, -0.4]).unwrap(),
    ])
    .unwrap()
}

/// No obstacle at all.
pub fn empty() -> World {
    World::new(vec![]).unwrap()
}

/// A lidar scan (ranges, angle_min, angle_increment) of `world` from `pose` at time 0.
pub fn scan(world: &World, pose: [f64; 3], beams: usize, fov: f64, range_max: f64) -> Scan {
    let mut lidar = Lidar::new(LidarConfig {
        beams,
        fov,
        range_max,
        ..LidarConfig::default()
    })
    .unwrap();
    let ranges = lidar.scan(world, pose, 0.0).to_vec();
    let (angle_min, increment) = lidar.angles();
    Scan {
        ranges,
        angle_min,
        increment,
    }
}

/// A full-circle 4 m scan of `beams` beams.
pub fn full_scan(world: &World, pose: [f64; 3], beams: usize) -> Scan {
    scan(world, pose, beams, TAU, 4.0)
}

/// `scan` with every finite range moved by a deterministic pseudo-random amount in
/// `[-amplitude, amplitude]` m (range noise: the scan's straight walls break into short runs).
pub fn noisy(scan: &Scan, amplitude: f64) -> Scan {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let ranges = scan
        .ranges
        .iter()
        .map(|&r| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            if r.is_finite() {
                r + amplitude * (2.0 * u - 1.0)
            } else {
                r
            }
        })
        .collect();
    Scan {
        ranges,
        ..scan.clone()
    }
}

/// A polar scan and its layout.
#[derive(Debug, Clone)]
pub struct Scan {
    /// Ranges [m], `+inf` for no return.
    pub ranges: Vec<f64>,
    /// Angle of beam 0 [rad].
    pub angle_min: f64,
    /// Angle between beams [rad].
    pub increment: f64,
}

impl Scan {
    /// The scan as a `LaserScan` (sensor at the robot origin, every finite range valid).
    pub fn laser(&self) -> fuzzyavoid::LaserScan<'_> {
        fuzzyavoid::LaserScan::new(&self.ranges, self.angle_min, self.increment)
    }

    /// The returns as robot-frame points, in beam order.
    pub fn points(&self) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        self.laser().points_into(&mut out);
        out
    }

    /// Whether the beams cover the full circle.
    pub fn full_circle(&self) -> bool {
        self.laser().is_full_circle()
    }
}

/// The goal (world frame) expressed in the frame of a robot at `pose`.
pub fn goal_in_robot(goal: [f64; 2], pose: [f64; 3]) -> [f64; 2] {
    let (s, c) = pose[2].sin_cos();
    let g = [goal[0] - pose[0], goal[1] - pose[1]];
    [c * g[0] + s * g[1], -s * g[0] + c * g[1]]
}

/// The benchmark scene of issue "per-cycle speed": the paper-4.2 corridor next to obstacle 2,
/// where the gate is closed and movable gaps exist, arms at 45/45, goal (7, 0).
pub const CORRIDOR_POSE: [f64; 3] = [2.8, -0.2, 0.0];
/// The goal of the paper-4.2 scenario (world frame).
pub const CORRIDOR_GOAL: [f64; 2] = [7.0, 0.0];
/// A pose in the paper-4.2 corridor near the right wall: with the arms at 45/45 the wall is
/// 0.27 m from the right arm's centre, inside its margin (0.25 + d_s = 0.45 m) but clear of the
/// arm, as in many scans of the real logs (a robot squeezed past a wall or a doorway).
pub const WALL_POSE: [f64; 3] = [3.0, -0.5, 0.0];
