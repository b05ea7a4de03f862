//! Scans of simple simulator worlds for the occupancy-grid tests (`tests/nav_grid.rs`,
//! `tests/nav_grid_input.rs`).

#![allow(dead_code)]

use fuzzyavoid::nav::{GridConfig, OccupancyGrid};
use fuzzyavoid::sim::{Lidar, LidarConfig, Obstacle, ObstacleShape, World};
use fuzzyavoid::LaserScan;

/// The default lidar (1440 beams, full circle) with this `range_max`.
pub fn new_lidar(range_max: f64) -> Lidar {
    Lidar::new(LidarConfig {
        range_max,
        ..LidarConfig::default()
    })
    .unwrap()
}

/// `ranges` as a scan of `lidar`'s layout (sensor at the robot origin).
pub fn scan_of<'a>(lidar: &Lidar, ranges: &'a [f64]) -> LaserScan<'a> {
    let (angle_min, inc) = lidar.angles();
    let mut s = LaserScan::new(ranges, angle_min, inc);
    s.range_max = lidar.config().range_max;
    s
}

/// Scan `world` from `pose` at `time` and insert the scan.
pub fn observe(grid: &mut OccupancyGrid, lidar: &mut Lidar, world: &World, pose: [f64; 3], t: f64) {
    let ranges = lidar.scan(world, pose, t).to_vec();
    grid.insert_scan(pose, &scan_of(lidar, &ranges), t).unwrap();
}

pub fn segment(a: [f64; 2], b: [f64; 2]) -> Obstacle {
    Obstacle::new("wall", ObstacleShape::Segment { a, b }).unwrap()
}

pub fn no_decay() -> GridConfig {
    GridConfig {
        decay: f64::INFINITY,
        ..GridConfig::default()
    }
}

/// Centres of all cells of the window, row by row.
pub fn centres(grid: &OccupancyGrid) -> Vec<[f64; 2]> {
    let (lo, _) = grid.window();
    let (res, n) = (grid.resolution(), grid.side_cells());
    let mut v = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            v.push([
                lo[0] + (i as f64 + 0.5) * res,
                lo[1] + (j as f64 + 0.5) * res,
            ]);
        }
    }
    v
}

/// Ranges of `lidar` with the beams at robot-frame angles within `half` rad of 0 set by `f`
/// (`f(k)`, k counting those beams) and the others `+inf`.
pub fn sector_scan(lidar: &Lidar, half: f64, f: impl Fn(usize) -> f64) -> Vec<f64> {
    let (angle_min, inc) = lidar.angles();
    let mut k_in = 0;
    (0..lidar.config().beams)
        .map(|k| {
            let a = angle_min + k as f64 * inc;
            if a.abs() <= half {
                k_in += 1;
                f(k_in - 1)
            } else {
                f64::INFINITY
            }
        })
        .collect()
}
